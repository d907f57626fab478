"""The report as text: Markdown (report.md, table4.md, stdout) and CSV (episodes.csv,
table4.csv)."""

import csv
import io

from eyecontact_review.compare import compare_methods
from eyecontact_review.constants import PAPER_TABLE3, SITUATIONS, sorted_methods
from eyecontact_review.stats import pairs


def fmt(x, nd=2):
    return "—" if x is None else f"{x:.{nd}f}"


def fmt_p(p):
    if p is None:
        return "—"
    return "<0.0001" if p < 0.0001 else f"{p:.4f}"


def md_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def md_effect(name, e):
    if e is None:
        return None
    return [name, fmt(e["SS"], 3), e["df"], fmt(e.get("MS"), 3),
            fmt(e.get("F"), 2) if "F" in e else "", fmt_p(e.get("p")) if "p" in e else "",
            fmt_p(e.get("p_gg")) if "p_gg" in e else "",
            fmt(e.get("eta2"), 3) if "eta2" in e else "",
            fmt(e.get("partial_eta2"), 3) if "partial_eta2" in e else ""]


def md_pairwise(tests, paired=True):
    rows = []
    for t in tests:
        n = t["n"] if paired else "/".join(str(k) for k in t["n"])
        rows.append([f"{t['a']} vs. {t['b']}", n, fmt(t["mean_diff"], 3), fmt(t["t"], 2),
                     fmt_p(t["p"]), fmt_p(t["p_bonferroni"]), t.get("note", "")])
    return md_table(["pair", "n", "mean diff", "t", "p", "p (Bonferroni)", ""], rows)


def md_plain_sections(rep):
    """Table 2, Figure 10 and Table 3 without the paper's values."""
    L = []
    methods = rep["methods"]
    L += ["## Table 2 — success ratio, mean (SD) over participants", ""]
    rows = []
    for m in methods:
        r = [m]
        for s in SITUATIONS:
            d = rep["success"][m][s]
            r.append("—" if d["n"] == 0 else f"{fmt(d['mean'])} ({fmt(d['sd'])}), n={d['n']}")
        rows.append(r)
    L += [md_table(["method"] + list(SITUATIONS), rows) if rows else "(no episodes)", ""]

    L += ["## Figure 10 — overall success ratio", ""]
    rows = [[m, f"{100 * d['ratio']:.0f} %", f"{d['successes']} / {d['episodes']}",
             d["participants"]] for m, d in rep["overall_detail"].items()]
    L += [md_table(["method", "success ratio", "successes / episodes", "participants"], rows)
          if rows else "(no episodes)", ""]

    L += ["## Table 3 — gazing time (s)", ""]
    g = rep["gaze_time_s"]
    ga = rep["anova"]["gaze_time_M3_M4"]
    gm = [m for m in methods if g[m]["n"] > 0]
    if gm:
        ftxt = ("—" if ga.get("F") is None else
                f"F({ga['df'][0]},{ga['df'][1]}) = {ga['F']:.2f} (p {fmt_p(ga['p'])}), "
                f"η² = {fmt(ga['eta2'])}")
        L.append(md_table([""] + gm + ["F (p), M3 vs. M4"], [
            ["Mean"] + [fmt(g[m]["mean"]) for m in gm] + [ftxt],
            ["Var"] + [fmt(g[m]["var"]) for m in gm] + [""],
            ["n"] + [g[m]["n"] for m in gm] + [""]]))
        if ga.get("error"):
            L.append(f"\nM3 vs. M4: {ga['error']}.")
    else:
        L.append("(no gaze times)")
    L.append("")
    return L


def md_delta(c):
    """A `difference_in_se` cell as "+0.01 (+0.12 SE)"."""
    if c["difference"] is None:
        return "—"
    d = f"{c['difference']:+.2f}"
    if c["difference_se"] is not None:
        return f"{d} ({c['difference_se']:+.2f} SE)"
    return f"{d} (SD 0, no SE)" if c["se"] is not None else f"{d} (n < 2, no SE)"


def md_compare_sections(rep):
    """Table 2, Figure 10 and Table 3 with the paper's values beside ours (--compare-paper)."""
    pp = rep["paper"]
    methods = compare_methods(rep)
    L = ["## Table 2 — success ratio, mean (SD) over participants: this study / paper", "",
         "Each method has two rows: our mean (SD) / the paper's (Table 2, n = 12 per cell), "
         "then Δ = ours − paper, in brackets in units of our standard error (SD / √n), and our "
         "n.", ""]
    rows = []
    for m in methods:
        ours = rep["success"].get(m)
        pub = pp["table2"].get(m)
        r1, r2 = [m, "ours / paper"], ["", "Δ (SE), n"]
        for s in SITUATIONS:
            d = ours[s] if ours else {"n": 0}
            a = "—" if d["n"] == 0 else f"{fmt(d['mean'])} ({fmt(d['sd'])})"
            b = f"{fmt(pub[s]['mean'])} ({fmt(pub[s]['sd'])})" if pub else "—"
            r1.append(f"{a} / {b}")
            r2.append((md_delta(pub[s]) if pub else "—") + f", n={d['n']}")
        rows += [r1, r2]
    L += [md_table(["method", ""] + list(SITUATIONS), rows), ""]

    L += ["## Figure 10 — overall success ratio: this study / paper", "",
          "The paper's overall ratios are those stated in the text of §6.6.1; M3's is not "
          "stated and is the mean of its Table 2 row. Δ = ours − paper, in brackets in units of "
          "our SE (the SD of our participants' overall ratios / √participants).", ""]
    rows = []
    for m in methods:
        d = rep["overall_detail"].get(m)
        pub = pp["overall"].get(m)
        a = "—" if d is None else f"{100 * d['ratio']:.0f} %"
        b = "—" if pub is None else f"{100 * pub['ratio']:.0f} %" + (
            " (from Table 2)" if pub["source"] == "from Table 2" else "")
        rows.append([m, f"{a} / {b}", md_delta(pub) if pub else "—",
                     "—" if d is None else f"{d['successes']} / {d['episodes']}",
                     0 if d is None else d["participants"]])
    L += [md_table(["method", "success ratio (ours / paper)", "Δ (SE)",
                    "successes / episodes", "participants"], rows), ""]

    L += ["## Table 3 — gazing time (s): this study / paper", "",
          "Ours / the paper's Table 3 (M3 and M4 only). Δ = our mean − the paper's, in brackets "
          "in units of our SE (SD / √n over our episodes).", ""]
    g = rep["gaze_time_s"]
    ga = rep["anova"]["gaze_time_M3_M4"]
    gm = sorted_methods([m for m in rep["methods"] if g[m]["n"] > 0] + list(PAPER_TABLE3))
    ours_f = ("—" if ga.get("F") is None else
              f"F({ga['df'][0]},{ga['df'][1]}) = {ga['F']:.2f} (p {fmt_p(ga['p'])}), "
              f"η² = {fmt(ga['eta2'])}")
    pa = pp["gaze_anova_M3_M4"]
    pub_f = (f"F({pa['df'][0]},{pa['df'][1]}) = {pa['F']:.1f} (p {pa['p']}), "
             f"η² = {fmt(pa['eta2'], 1)}")
    gg = {m: g.get(m, {"mean": None, "var": None, "n": 0}) for m in gm}
    t3 = pp["table3"]

    def pair(m, key):
        a = fmt(gg[m][key]) if gg[m]["n"] else "—"
        return f"{a} / {fmt(t3[m][key]) if m in t3 else '—'}"

    L.append(md_table([""] + gm + ["F (p), M3 vs. M4"], [
        ["Mean (ours / paper)"] + [pair(m, "mean") for m in gm] + [f"{ours_f} / {pub_f}"],
        ["Var (ours / paper)"] + [pair(m, "var") for m in gm] + [""],
        ["n (ours)"] + [gg[m]["n"] for m in gm] + [""],
        ["Δ mean (SE)"] + [md_delta(t3[m]) if m in t3 else "" for m in gm] + [""]]))
    if ga.get("error"):
        L.append(f"\nM3 vs. M4: {ga['error']}.")
    L.append("")
    return L


def render_md(rep):
    L = ["# eyecontact review", ""]
    c = rep["counts"]
    L.append(f"{c['sessions']} session(s) in {c['folders']} folder(s); {c['episodes']} "
             f"episode(s), {c['aborted']} aborted (excluded from the ratios); "
             f"{c['without_episode']} session(s) without an episode; {c['empty_records']} empty "
             f"record(s); {c['truncated_last_lines']} truncated last line(s); "
             f"{c['sessions_with_faults']} session(s) with device faults (the robot held still "
             f"meanwhile; `faults` and `held_s` in episodes.csv).")
    L.append("")
    if rep.get("paper"):
        L += md_compare_sections(rep)
    else:
        L += md_plain_sections(rep)

    L += ["## Two-way mixed ANOVA on the success ratio (method within, situation between)", ""]
    mx = rep["anova"]["mixed"]
    if mx.get("error"):
        L.append(f"Not computed: {mx['error']} ({mx.get('subjects', 0)} participant(s) with "
                 f"every method).")
    else:
        e = mx["effects"]
        rows = [md_effect("situation", e["situation"]),
                md_effect("participants within situation", e["participants_within_situation"]),
                md_effect("method", e["method"]),
                md_effect("method × situation", e["method_x_situation"]),
                md_effect("method × participants within situation",
                          e["method_x_participants_within_situation"]),
                ["total", fmt(e["total"]["SS"], 3), e["total"]["df"], "", "", "", "", "", ""]]
        L.append(f"{mx['subjects']} participant(s). Greenhouse-Geisser ε = "
                 f"{fmt(e['method'].get('gg_epsilon'), 3)}.")
        L.append("")
        L.append(md_table(["source", "SS", "df", "MS", "F", "p", "p (GG)", "η²", "partial η²"],
                          rows))
    if mx.get("excluded_participants"):
        L.append("")
        L.append("Left out: " + "; ".join(f"{p}: {why}" for p, why in
                                          mx["excluded_participants"].items()) + ".")
    L.append("")
    ps = rep["anova"]["paper_style_between"]
    if not ps.get("error"):
        e = ps["effects"]
        parts = [f"{k.replace('_x_', ' × ')} F({e[k]['df']:.0f},{e['residual']['df']:.0f}) = "
                 f"{fmt(e[k]['F'])}, η² = {fmt(e[k]['eta2'])}"
                 for k in ("method", "situation", "method_x_situation") if k in e]
        L += ["For comparison, the paper's between-subjects form (every participant × method "
              "ratio independent): " + "; ".join(parts) + ".", ""]

    pw = rep["pairwise"]
    L += ["## Pairwise comparisons (Bonferroni)", ""]
    if pw["methods_overall"]:
        L += ["Methods, paired t-tests over all participants:", "",
              md_pairwise(pw["methods_overall"]), ""]
    else:
        L += ["(fewer than 2 methods)", ""]
    for s, tests in pw["methods_by_situation"].items():
        if tests:
            L += [f"Methods in {s}:", "", md_pairwise(tests), ""]
    for m, tests in pw["situations_by_method"].items():
        L += [f"Situations for {m} (Welch t-tests):", "", md_pairwise(tests, paired=False), ""]

    if rep.get("questionnaire"):
        L += [render_table4_md(rep["questionnaire"]), ""]

    notes = rep["notes"] + (rep["paper"]["notes"] if rep.get("paper") else [])
    L += ["## Notes", ""] + [f"- {n}" for n in notes]
    if rep["warnings"]:
        L += ["", "## Warnings", ""] + [f"- {w}" for w in rep["warnings"]]
    return "\n".join(L) + "\n"


def render_table4_md(q):
    items, methods = q["items"], q["methods"]
    L = ["## Table 4 — questionnaire, mean (SD)", "",
         f"{q['answers']} answer(s) from {q['file']}, Likert {q['likert'][0]}–{q['likert'][1]}.",
         ""]
    rows = []
    for i, m in enumerate(methods):
        rows.append(["**M (SD)**" if i == 0 else "", m] +
                    [f"{fmt(q['table'][it][m]['mean'])} ({fmt(q['table'][it][m]['sd'])})"
                     if q["table"][it][m]["n"] else "—" for it in items])
    an = []
    for it in items:
        a = q["anova"][it]
        if a.get("error"):
            an.append(a["error"])
        elif a.get("F") is None:
            an.append("no error variance (F undefined)")
        else:
            an.append(f"F({a['df']},{a['df_error']}) = {a['F']:.2f}, p {fmt_p(a['p'])}, "
                      f"η² = {fmt(a['eta2'])}")
    rows.append(["**ANOVA**", "repeated measures"] + an)
    for i, (a, b) in enumerate(pairs(methods)):
        cells = []
        for it in items:
            t = next(t for t in q["pairwise"][it] if t["a"] == a and t["b"] == b)
            cells.append("const. diff." if t["p"] is None and t["n"] >= 2 else
                         fmt_p(t["p_bonferroni"]))
        rows.append(["**S. L (p)**" if i == 0 else "", f"{a} vs. {b}"] + cells)
    L.append(md_table(["", "method"] + items, rows))
    L.append("")
    L.append("S. L: Bonferroni-corrected p of paired t-tests; const. diff.: every participant's "
             "difference is the same, so t is undefined.")
    return "\n".join(L)


def table4_csv(q):
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(["item", "method", "mean", "sd", "n"])
    for it in q["items"]:
        for m in q["methods"]:
            d = q["table"][it][m]
            w.writerow([it, m, d["mean"], d["sd"], d["n"]])
    return out.getvalue()


CSV_COLUMNS = ("session", "participant", "method", "situation", "episode_situation", "sim",
               "seed", "outcome", "actions", "response_action", "response_latency_s",
               "gaze_time_s", "gaze_censored", "t_s", "faults", "held_s", "folder")


def episodes_csv(rows):
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for r in rows:
        w.writerow(["" if r[k] is None else ("true" if r[k] is True else "false"
                                             if r[k] is False else r[k]) for k in CSV_COLUMNS])
    return out.getvalue()
