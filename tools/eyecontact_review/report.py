"""The whole review as one JSON-ready object (report.json, --format json): the episodes'
statistics, the notes that say how they were computed, the input's counts and warnings, and
optionally the questionnaire and the comparison with the paper."""

import json
import math

import numpy as np

from eyecontact_review.analysis import analyse
from eyecontact_review.compare import compare_with_paper
from eyecontact_review.load import load_episodes
from eyecontact_review.questionnaire import analyse_questionnaire, load_questionnaire


def build_report(dirs, questionnaire=None, likert=(1, 7), compare_paper=False):
    """Reads the session folders `dirs` (and the questionnaire CSV, first, so that a bad one
    fails before the sessions are read). Returns (report, episode rows). Raises InputError."""
    q_rows = load_questionnaire(questionnaire, likert) if questionnaire else None
    rows, info = load_episodes(dirs)
    rep = analyse(rows)
    c = info["counts"]
    notes = [
        "Success ratio (Table 2, Figure 9): for each participant the fraction of their "
        "successful episodes in a method × situation cell (N_L / N_A), then the mean and the "
        "sample SD (n − 1) over participants, as in the paper's Table 2; n = participants.",
        "Overall (Figure 10): N_L / N_A over every non-aborted episode of a method (§6.5.1); "
        "report.json's overall_detail also gives the mean over participants.",
        "Situation: a simulated session counts in the situation its virtual participant was "
        "scripted into (session_start.situation); a real session in the situation recognised "
        "for its episode.",
        f"Aborted episodes are excluded from every ratio and statistic: {c['aborted']} "
        f"excluded (still listed in episodes.csv).",
        "Gazing time (Table 3): successful episodes with a gaze time; censored ones (gaze cut "
        "by the daemon's timeout) are excluded and counted. Variance is the sample variance "
        "(n − 1). One-way ANOVA between M3 and M4 over episodes, as in §6.6.1.",
        "Mixed ANOVA: split-plot sums of squares on the per-participant success ratio per "
        "method; participants need every method and a single situation. η² = SS / SS_total, "
        "partial η² = SS / (SS + SS_error); p (GG) is Greenhouse-Geisser corrected.",
        "Pairwise: paired t-tests between methods (each participant's ratio over all their "
        "situations for the overall family), Welch t-tests between situations; Bonferroni "
        "multiplies p by the number of pairs in the family (6 for 4 levels), capped at 1.",
    ] + rep.pop("notes")
    if c["situation_mismatch_sim"]:
        notes.append(f"{c['situation_mismatch_sim']} simulated episode(s) were recognised in "
                     f"another situation than scripted (episodes.csv: episode_situation).")
    if c["no_situation"]:
        notes.append(f"{c['no_situation']} episode(s) without a known situation: in the "
                     f"overall ratio only.")
    if c["without_episode"]:
        notes.append(f"{c['without_episode']} session(s) have no episode (nothing counted).")
    report = {"tool": "eyecontact-review", "format_version": 1, "inputs": list(dirs),
              "counts": c, **rep, "notes": notes, "warnings": info["warnings"]}
    if q_rows is not None:
        report["questionnaire"] = analyse_questionnaire(q_rows, questionnaire, likert)
    if compare_paper:
        report["paper"] = compare_with_paper(report)
    return json_clean(report), rows



def json_clean(x):
    """x with numpy scalars as Python numbers and NaN or infinity as None (JSON null)."""
    if isinstance(x, dict):
        return {str(k): json_clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_clean(v) for v in x]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(float(x)) else None
    return x



def report_json(report):
    """The report as report.json's text."""
    return json.dumps(report, indent=2, ensure_ascii=False) + "\n"
