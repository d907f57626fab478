"""Tests of the review tool (issue 8): the package tools/eyecontact_review and its launcher
tools/eyecontact-review.

Run: /usr/bin/python3 -m unittest discover -s tests/review -v   (ctest: label "review")

The session folders are written here, by hand, with chosen outcomes, so every expected number
below is worked out in the comments rather than taken from the tool. The mixed ANOVA is checked
against a split-plot example worked with the textbook bracket formulas in exact fractions.
"""

import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
from fractions import Fraction as Fr

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.normpath(os.path.join(HERE, "..", "..", "tools"))
TOOL = os.path.join(TOOLS, "eyecontact-review")
PACKAGE = os.path.join(TOOLS, "eyecontact_review")
PYTHON = "/usr/bin/python3"  # Debian's, with python3-pandas & co. (another may be first on PATH)

if TOOLS not in sys.path:
    sys.path.insert(0, TOOLS)
from eyecontact_review import analysis, compare, constants, load, questionnaire  # noqa: E402
from eyecontact_review import stats as review_stats  # noqa: E402


def run_tool(*args):
    return subprocess.run([PYTHON, TOOL, *args], capture_output=True, text=True, timeout=300)


# ------------------------------------------------------------------------------------------------
# Hand-made session folders

def write_session(root, name, start, episodes=(), end=True, tail=None, empty=False, extra=()):
    folder = os.path.join(root, name)
    os.makedirs(folder)
    path = os.path.join(folder, "events.jsonl")
    with open(path, "w") as f:
        if empty:
            return folder
        f.write(json.dumps({"t": 0, "type": "session_start", "version": "0.1.0",
                            "config_sha256": "0" * 64, **start}) + "\n")
        f.write('{"t":1.0,"type":"state","from":"IDLE","to":"OBSERVE"}\n')
        f.write('{"t":1.5,"type":"body","id":0,"x":1.0,"y":0.2,"theta_deg":3.0}\n')
        for line in extra:
            f.write(line + "\n")
        for i, ep in enumerate(episodes):
            f.write(json.dumps({"t": 70.0 + i, "type": "episode", **ep}) + "\n")
        if end:
            f.write('{"t":120.0,"type":"session_end","reason":"duration","ticks":3600,'
                    '"overruns":0,"records_lost":0}\n')
        if tail is not None:
            f.write(tail)  # no newline: a line cut short
    return folder


def episode(outcome, method, situation, gaze=None, censored=False, actions=("HT",)):
    ep = {"outcome": outcome, "method": method, "situation": situation,
          "actions": list(actions)}
    if outcome == "success" or gaze is not None:
        ep.update(response_action=actions[-1], response_latency_s=1.25, gaze_time_s=gaze,
                  gaze_censored=censored)
    else:
        # The daemon leaves gaze_censored out without a response.
        ep.update(response_action=None, response_latency_s=None, gaze_time_s=None)
    return ep


# The study: 4 participants x 4 methods; P1, P2 in CFOV (simulated, scripted CFOV), P3, P4 in
# OFOV (real sessions: situation null in session_start, taken from the episode).
#            M1       M2          M3     M4
#   P1 CFOV  S(2.0)   S(2.0)      S(1.0) S(2.2)      + an aborted M1 session (gaze 9.9)
#   P2 CFOV  F        S(3.0), F   S(1.2) S(2.5)      (M3 file ends with a cut line)
#   P3 OFOV  F        F           S(1.1) S(2.8)
#   P4 OFOV  F        S(2.5)      F      S(10.0, censored)
# plus an empty events.jsonl and a session (P5) without an episode.
STUDY = {
    "P1": ("CFOV", True, {"M1": ["S2.0"], "M2": ["S2.0"], "M3": ["S1.0"], "M4": ["S2.2"]}),
    "P2": ("CFOV", True, {"M1": ["F"], "M2": ["S3.0", "F"], "M3": ["S1.2"], "M4": ["S2.5"]}),
    "P3": ("OFOV", False, {"M1": ["F"], "M2": ["F"], "M3": ["S1.1"], "M4": ["S2.8"]}),
    "P4": ("OFOV", False, {"M1": ["F"], "M2": ["S2.5"], "M3": ["F"], "M4": ["C10.0"]}),
}


def make_study(root):
    seed = 100
    for p, (sit, sim, cells) in STUDY.items():
        for m, codes in cells.items():
            for k, code in enumerate(codes):
                seed += 1
                sid = f"2026-{p}-{m}-{k}"
                start = {"condition": m, "participant": p, "session": sid, "seed": seed,
                         "sim": sim, "situation": sit if sim else None}
                ep_sit = sit
                if p == "P1" and m == "M2":
                    ep_sit = "NPFOV"  # recognised otherwise; the scripted CFOV counts
                if code == "F":
                    ep = episode("failure", m, ep_sit, actions=("HT", "HS", "RT"))
                else:
                    ep = episode("success", m, ep_sit, gaze=float(code[1:]),
                                 censored=code[0] == "C")
                tail = '{"t":120.0,"type":"sess' if (p == "P2" and m == "M3") else None
                write_session(os.path.join(root, "study", p), sid, start, [ep],
                              end=tail is None, tail=tail)
    write_session(os.path.join(root, "study", "P1"), "2026-P1-M1-aborted",
                  {"condition": "M1", "participant": "P1", "session": "2026-P1-M1-aborted",
                   "seed": 7, "sim": True, "situation": "CFOV"},
                  [episode("aborted", "M1", "CFOV", gaze=9.9)])
    write_session(os.path.join(root, "study"), "crashed-at-start", {}, empty=True)
    write_session(os.path.join(root, "study"), "2026-P5-M1",
                  {"condition": "M1", "participant": "P5", "session": "2026-P5-M1", "seed": 9,
                   "sim": False, "situation": None})


SD_1_0 = math.sqrt(0.5)        # SD of {1, 0} with n − 1: sqrt(((.5)² + (.5)²) / 1)
SD_1_HALF = math.sqrt(0.125)   # SD of {1, 0.5}: sqrt(2 · 0.25² / 1)


# ------------------------------------------------------------------------------------------------
# The textbook computation (Keppel & Wickens, A x (B x S)): bracket terms in exact fractions


def bracket_split_plot(groups):
    """groups: list (A levels) of lists (subjects) of lists (B levels) of numbers."""
    b = len(groups[0][0])
    N = sum(len(g) for g in groups)
    a = len(groups)
    vals = [Fr(x) for g in groups for s in g for x in s]
    Y = sum(x * x for x in vals)
    T = sum(vals)
    bT = T * T / (N * b)
    bA = sum(Fr(sum(Fr(x) for s in g for x in s)) ** 2 / (b * len(g)) for g in groups)
    bB = sum(Fr(sum(Fr(s[k]) for g in groups for s in g)) ** 2 / N for k in range(b))
    bAB = sum(Fr(sum(Fr(s[k]) for s in g)) ** 2 / len(g) for g in groups for k in range(b))
    bS = sum(Fr(sum(Fr(x) for x in s)) ** 2 / b for g in groups for s in g)
    ss = {"A": bA - bT, "S/A": bS - bA, "B": bB - bT, "AB": bAB - bA - bB + bT,
          "BxS/A": Y - bAB - bS + bA, "total": Y - bT}
    df = {"A": a - 1, "S/A": N - a, "B": b - 1, "AB": (a - 1) * (b - 1),
          "BxS/A": (N - a) * (b - 1)}
    F = {"B": (ss["B"] / df["B"]) / (ss["BxS/A"] / df["BxS/A"])}
    if a > 1:
        F["A"] = (ss["A"] / df["A"]) / (ss["S/A"] / df["S/A"])
        F["AB"] = (ss["AB"] / df["AB"]) / (ss["BxS/A"] / df["BxS/A"])
    return ss, df, F


# Two groups of three subjects, three within levels.
TEXTBOOK = {"a1": [[1, 3, 5], [2, 3, 7], [3, 6, 6]],
            "a2": [[2, 3, 4], [3, 4, 5], [3, 4, 3]]}


class MixedAnovaTextbook(unittest.TestCase):
    """The split-plot example worked by hand:
         ΣY² = 291, T = 67 (a1: 36, a2: 31; B sums 14, 23, 30)
         [T] = 67²/18 = 4489/18        [A] = (36² + 31²)/9 = 2257/9
         [B] = (14² + 23² + 30²)/6 = 1625/6
         [AB] = (6² + 12² + 18² + 8² + 11² + 12²)/3 = 833/3    (cell sums)
         [S] = (9² + 12² + 15² + 9² + 12² + 10²)/3 = 775/3      (subject sums)
         SS_A = [A] − [T] = 25/18       SS_S/A = [S] − [A] = 68/9
         SS_B = [B] − [T] = 193/9       SS_AB = [AB] − [A] − [B] + [T] = 49/9
         SS_BxS/A = ΣY² − [AB] − [S] + [A] = 52/9          SS_total = 749/18
         F_A = (25/18)/(68/9 / 4) = 25/34 (df 1, 4)
         F_B = (193/9 / 2)/(52/9 / 8) = 193/13 (df 2, 8)
         F_AB = (49/9 / 2)/(52/9 / 8) = 49/13 (df 2, 8)"""

    def test_bracket_terms_give_the_hand_values(self):
        ss, df, F = bracket_split_plot(list(TEXTBOOK.values()))
        self.assertEqual(ss["A"], Fr(25, 18))
        self.assertEqual(ss["S/A"], Fr(68, 9))
        self.assertEqual(ss["B"], Fr(193, 9))
        self.assertEqual(ss["AB"], Fr(49, 9))
        self.assertEqual(ss["BxS/A"], Fr(52, 9))
        self.assertEqual(ss["total"], Fr(749, 18))
        self.assertEqual((F["A"], F["B"], F["AB"]), (Fr(25, 34), Fr(193, 13), Fr(49, 13)))

    def test_tool_matches_the_hand_values(self):
        from scipy import stats
        res = review_stats.split_plot_anova(TEXTBOOK, ["b1", "b2", "b3"])
        e = res["effects"]
        self.assertEqual(res["subjects"], 6)
        A, B, AB = e["between"], e["within"], e["interaction"]
        self.assertAlmostEqual(A["F"], 25 / 34, places=12)
        self.assertAlmostEqual(B["F"], 193 / 13, places=12)
        self.assertAlmostEqual(AB["F"], 49 / 13, places=12)
        self.assertEqual((A["df"], A["df_error"]), (1, 4))
        self.assertEqual((B["df"], B["df_error"]), (2, 8))
        self.assertEqual((AB["df"], AB["df_error"]), (2, 8))
        self.assertAlmostEqual(e["subjects_within_between"]["SS"], 68 / 9, places=12)
        self.assertAlmostEqual(e["within_x_subjects"]["SS"], 52 / 9, places=12)
        self.assertAlmostEqual(e["total"]["SS"], 749 / 18, places=12)
        self.assertEqual(e["total"]["df"], 17)
        self.assertAlmostEqual(A["p"], stats.f.sf(25 / 34, 1, 4), places=12)
        self.assertAlmostEqual(B["p"], stats.f.sf(193 / 13, 2, 8), places=12)
        # η² = SS / SS_total; partial η² = SS / (SS + SS_error)
        self.assertAlmostEqual(B["eta2"], (193 / 9) / (749 / 18), places=12)
        self.assertAlmostEqual(B["partial_eta2"], 193 / (193 + 52), places=12)
        self.assertAlmostEqual(A["partial_eta2"], (25 / 18) / (25 / 18 + 68 / 9), places=12)
        self.assertAlmostEqual(AB["eta2"], (49 / 9) / (749 / 18), places=12)

    def test_greenhouse_geisser_epsilon(self):
        # ε from the eigenvalues λ of the pooled covariance in orthonormal contrast space:
        # (Σλ)² / ((b − 1) Σλ²), computed here independently of the tool's trace formula.
        import numpy as np
        blocks = [np.array(v, float) for v in TEXTBOOK.values()]
        S = sum((Y - Y.mean(0)).T @ (Y - Y.mean(0)) for Y in blocks) / 4
        C = np.array([[1, -1, 0], [1, 1, -2]], float)
        C /= np.linalg.norm(C, axis=1)[:, None]
        lam = np.linalg.eigvalsh(C @ S @ C.T)
        expected = lam.sum() ** 2 / (2 * (lam ** 2).sum())
        from scipy import stats
        e = review_stats.split_plot_anova(TEXTBOOK, ["b1", "b2", "b3"])["effects"]["within"]
        self.assertAlmostEqual(e["gg_epsilon"], expected, places=12)
        self.assertLess(e["gg_epsilon"], 1.0)
        self.assertAlmostEqual(e["p_gg"], stats.f.sf(193 / 13, 2 * expected, 8 * expected),
                               places=12)
        # Spherical data: deviations from the level means are the orthogonal contrasts
        # (1,1,-1,-1), (1,-1,1,-1), (1,-1,-1,1), so the covariance is (4/3)·I and ε = 1.
        cs = {"g": [[1, 3, 5], [1, 1, 3], [-1, 3, 3], [-1, 1, 5]]}
        e = review_stats.split_plot_anova(cs, ["x", "y", "z"])["effects"]["within"]
        self.assertAlmostEqual(e["gg_epsilon"], 1.0, places=12)

    def test_unbalanced_groups_against_statsmodels(self):
        # Independent oracle: residual sums of squares of nested OLS models (subjects nested in
        # A), unequal group sizes. (anova_lm's sequential table is not usable here: the subject
        # dummies are collinear with A, and it then over-counts.)
        import numpy as np
        import pandas as pd
        import statsmodels.formula.api as smf
        rng = np.random.default_rng(3)
        groups, rows, sid = {}, [], 0
        for g, n in (("g1", 3), ("g2", 5), ("g3", 4)):
            groups[g] = []
            for _ in range(n):
                sid += 1
                base = rng.normal()
                vals = [base + k * 0.3 * (g == "g2") + rng.normal() for k in range(4)]
                groups[g].append(vals)
                rows += [(g, f"s{sid}", f"b{k}", v) for k, v in enumerate(vals)]
        df = pd.DataFrame(rows, columns=["A", "S", "B", "y"])
        ssr = {f: smf.ols(f, data=df).fit().ssr for f in
               ("y ~ 1", "y ~ C(A)", "y ~ C(S)", "y ~ C(S) + C(B)",
                "y ~ C(S) + C(B) + C(A):C(B)")}
        e = review_stats.split_plot_anova(groups, ["b0", "b1", "b2", "b3"])["effects"]
        self.assertAlmostEqual(e["between"]["SS"], ssr["y ~ 1"] - ssr["y ~ C(A)"], places=9)
        self.assertAlmostEqual(e["subjects_within_between"]["SS"],
                               ssr["y ~ C(A)"] - ssr["y ~ C(S)"], places=9)
        self.assertAlmostEqual(e["within"]["SS"], ssr["y ~ C(S)"] - ssr["y ~ C(S) + C(B)"],
                               places=9)
        self.assertAlmostEqual(e["interaction"]["SS"], ssr["y ~ C(S) + C(B)"] -
                               ssr["y ~ C(S) + C(B) + C(A):C(B)"], places=9)
        self.assertAlmostEqual(e["within_x_subjects"]["SS"],
                               ssr["y ~ C(S) + C(B) + C(A):C(B)"], places=9)
        self.assertEqual(e["within_x_subjects"]["df"], 27)  # (12 − 3)(4 − 1)
        self.assertEqual(e["subjects_within_between"]["df"], 9)
        self.assertEqual((e["between"]["df"], e["interaction"]["df"]), (2, 6))
        # …and the bracket terms in exact arithmetic agree on these unequal groups too.
        ss, df_, F = bracket_split_plot([[[Fr(x) for x in r] for r in g]
                                         for g in groups.values()])
        self.assertAlmostEqual(e["between"]["F"], float(F["A"]), places=9)
        self.assertAlmostEqual(e["within"]["F"], float(F["B"]), places=9)
        self.assertAlmostEqual(e["interaction"]["F"], float(F["AB"]), places=9)

    def test_one_group_is_the_repeated_measures_anova(self):
        import pandas as pd
        from statsmodels.stats.anova import AnovaRM
        data = [[2, 3, 5, 6], [3, 4, 5, 5], [1, 3, 6, 6]]
        e = review_stats.split_plot_anova({"all": data}, ["M1", "M2", "M3", "M4"])["effects"]
        self.assertAlmostEqual(e["within"]["F"], 323 / 23, places=12)  # bracket terms below
        ss, df, F = bracket_split_plot([data])
        self.assertEqual(F["B"], Fr(323, 23))
        long = pd.DataFrame([(f"p{i}", f"M{k + 1}", v) for i, r in enumerate(data)
                             for k, v in enumerate(r)], columns=["p", "m", "y"])
        rm = AnovaRM(long, "y", "p", within=["m"]).fit().anova_table
        self.assertAlmostEqual(e["within"]["F"], rm.loc["m", "F Value"], places=9)
        self.assertAlmostEqual(e["within"]["p"], rm.loc["m", "Pr > F"], places=9)


# ------------------------------------------------------------------------------------------------


class ReviewOfAStudy(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="review-test-")
        make_study(cls.tmp)
        cls.out = os.path.join(cls.tmp, "out")
        r = run_tool(os.path.join(cls.tmp, "study"), "--out", cls.out, "--format", "json")
        cls.proc = r
        cls.json = json.loads(r.stdout) if r.returncode == 0 else None

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def setUp(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)

    def test_counts_tolerate_cut_line_empty_record_and_no_episode(self):
        c = self.json["counts"]
        self.assertEqual(c["sessions"], 19)        # 18 with an episode + P5
        self.assertEqual(c["folders"], 20)         # + the empty record
        self.assertEqual(c["empty_records"], 1)
        self.assertEqual(c["without_episode"], 1)
        self.assertEqual(c["truncated_last_lines"], 1)
        self.assertEqual(c["undecodable_lines"], 0)
        self.assertEqual(c["episodes"], 18)
        self.assertEqual(c["aborted"], 1)
        self.assertEqual(c["situation_mismatch_sim"], 1)
        self.assertTrue(any("cut short" in w for w in self.json["warnings"]))
        self.assertTrue(any("empty" in w for w in self.json["warnings"]))

    def test_json_keys(self):
        j = self.json
        for key in ("success", "overall", "gaze_time_s", "anova", "pairwise", "counts",
                    "notes"):
            self.assertIn(key, j)
        self.assertEqual(list(j["success"]), ["M1", "M2", "M3", "M4"])
        for m in j["success"]:
            self.assertEqual(list(j["success"][m]), ["CFOV", "NPFOV", "FPFOV", "OFOV"])
            for cell in j["success"][m].values():
                self.assertLessEqual({"mean", "sd", "n"}, set(cell))
        for m in j["gaze_time_s"]:
            self.assertLessEqual({"mean", "var", "n"}, set(j["gaze_time_s"][m]))
        self.assertIn("mixed", j["anova"])
        self.assertIsInstance(j["overall"]["M1"], float)

    def test_table2_per_participant_then_mean_and_sd(self):
        s = self.json["success"]
        expect = {  # (mean, sd, n) from the STUDY table
            ("M1", "CFOV"): (0.5, SD_1_0, 2), ("M1", "OFOV"): (0.0, 0.0, 2),
            # P2's two M2 sessions (success, failure) make their ratio 0.5
            ("M2", "CFOV"): (0.75, SD_1_HALF, 2), ("M2", "OFOV"): (0.5, SD_1_0, 2),
            ("M3", "CFOV"): (1.0, 0.0, 2), ("M3", "OFOV"): (0.5, SD_1_0, 2),
            ("M4", "CFOV"): (1.0, 0.0, 2), ("M4", "OFOV"): (1.0, 0.0, 2),
        }
        for (m, sit), (mean, sd, n) in expect.items():
            with self.subTest(method=m, situation=sit):
                self.assertAlmostEqual(s[m][sit]["mean"], mean, places=12)
                self.assertAlmostEqual(s[m][sit]["sd"], sd, places=12)
                self.assertEqual(s[m][sit]["n"], n)
        # P1's M2 episode was recognised in NPFOV but the session was scripted CFOV.
        for m in s:
            self.assertEqual(s[m]["NPFOV"]["n"], 0)
            self.assertIsNone(s[m]["NPFOV"]["mean"])
            self.assertEqual(s[m]["FPFOV"]["n"], 0)

    def test_overall_excludes_aborted(self):
        o = self.json["overall"]
        # M1: P1 S (aborted one left out), P2-P4 F -> 1/4; M2: S, S, F, F, S -> 3/5
        self.assertAlmostEqual(o["M1"], 0.25)
        self.assertAlmostEqual(o["M2"], 0.6)
        self.assertAlmostEqual(o["M3"], 0.75)
        self.assertAlmostEqual(o["M4"], 1.0)
        d = self.json["overall_detail"]["M2"]
        self.assertEqual((d["successes"], d["episodes"], d["participants"]), (3, 5, 4))
        self.assertAlmostEqual(d["participant_mean"], (1 + 0.5 + 0 + 1) / 4)

    def test_gaze_time_table3_and_oneway_anova(self):
        g = self.json["gaze_time_s"]
        # M3: 1.0, 1.2, 1.1 -> mean 1.1, var (0.01 + 0.01 + 0) / 2 = 0.01
        self.assertAlmostEqual(g["M3"]["mean"], 1.1, places=12)
        self.assertAlmostEqual(g["M3"]["var"], 0.01, places=12)
        self.assertEqual(g["M3"]["n"], 3)
        # M4: 2.2, 2.5, 2.8 (P4's censored 10.0 excluded) -> mean 2.5, var 0.09
        self.assertAlmostEqual(g["M4"]["mean"], 2.5, places=12)
        self.assertAlmostEqual(g["M4"]["var"], 0.09, places=12)
        self.assertEqual((g["M4"]["n"], g["M4"]["censored_excluded"]), (3, 1))
        # M1: only P1's 2.0 (the aborted episode's 9.9 is left out); no variance with n = 1
        self.assertEqual(g["M1"]["n"], 1)
        self.assertAlmostEqual(g["M1"]["mean"], 2.0)
        self.assertIsNone(g["M1"]["var"])
        # grand mean 1.8; SS_b = 3·0.7² · 2 = 2.94, SS_w = 0.02 + 0.18 = 0.20, df 1, 4
        # F = 2.94 / (0.20 / 4) = 58.8; η² = 2.94 / 3.14
        a = self.json["anova"]["gaze_time_M3_M4"]
        self.assertAlmostEqual(a["F"], 58.8, places=9)
        self.assertEqual(a["df"], [1, 4])
        self.assertAlmostEqual(a["eta2"], 2.94 / 3.14, places=9)
        from scipy import stats
        F, p = stats.f_oneway([1.0, 1.2, 1.1], [2.2, 2.5, 2.8])
        self.assertAlmostEqual(a["p"], p, places=12)

    def test_mixed_anova_on_the_study(self):
        # Per-participant ratios (M1..M4): CFOV P1 [1,1,1,1], P2 [0,.5,1,1];
        # OFOV P3 [0,0,1,1], P4 [0,1,0,1].  Bracket terms: SS_A = 25/64, SS_S/A = 9/32,
        # SS_B = 75/64, SS_AB = 11/64, SS_BxS/A = 43/32 -> F_A = 25/9 (1, 2),
        # F_B = 75/43 (3, 6), F_AB = 11/43 (3, 6).
        h = Fr(1, 2)
        ss, df, F = bracket_split_plot([[[1, 1, 1, 1], [0, h, 1, 1]],
                                        [[0, 0, 1, 1], [0, 1, 0, 1]]])
        self.assertEqual((F["A"], F["B"], F["AB"]), (Fr(25, 9), Fr(75, 43), Fr(11, 43)))
        mx = self.json["anova"]["mixed"]
        self.assertNotIn("error", mx)
        self.assertEqual(mx["subjects"], 4)
        e = mx["effects"]
        self.assertAlmostEqual(e["situation"]["F"], 25 / 9, places=12)
        self.assertAlmostEqual(e["method"]["F"], 75 / 43, places=12)
        self.assertAlmostEqual(e["method_x_situation"]["F"], 11 / 43, places=12)
        self.assertEqual((e["situation"]["df"], e["situation"]["df_error"]), (1, 2))
        self.assertEqual((e["method"]["df"], e["method"]["df_error"]), (3, 6))
        self.assertAlmostEqual(e["method"]["eta2"], (75 / 64) / (215 / 64), places=12)
        self.assertAlmostEqual(e["method"]["partial_eta2"], 75 / (75 + 86), places=12)
        self.assertEqual(mx["excluded_participants"], {})

    def test_bonferroni_paired_t_between_methods(self):
        from scipy import stats
        tests = {(t["a"], t["b"]): t for t in self.json["pairwise"]["methods_overall"]}
        self.assertEqual(len(tests), 6)
        # M1 [1,0,0,0] vs M4 [1,1,1,1]: d = [0,-1,-1,-1], mean -0.75, SD 0.5, t = -0.75/(0.5/2)
        t = tests[("M1", "M4")]
        self.assertEqual(t["n"], 4)
        self.assertAlmostEqual(t["t"], -3.0, places=12)
        p = 2 * stats.t.sf(3.0, 3)
        self.assertAlmostEqual(t["p"], p, places=12)
        self.assertAlmostEqual(t["p_bonferroni"], min(1.0, 6 * p), places=12)
        # In CFOV, M3 and M4 are both [1, 1]: identical, p = 1
        cf = {(t["a"], t["b"]): t for t in self.json["pairwise"]["methods_by_situation"]["CFOV"]}
        self.assertEqual(cf[("M3", "M4")]["p"], 1.0)

    def test_episodes_csv(self):
        with open(os.path.join(self.out, "episodes.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 18)  # every episode, the aborted one included
        for col in ("participant", "situation", "method", "actions", "outcome",
                    "response_latency_s", "gaze_time_s", "session", "seed"):
            self.assertIn(col, rows[0])
        ab = [r for r in rows if r["outcome"] == "aborted"]
        self.assertEqual(len(ab), 1)
        self.assertEqual(ab[0]["seed"], "7")
        p1m2 = [r for r in rows if r["participant"] == "P1" and r["method"] == "M2"][0]
        self.assertEqual((p1m2["situation"], p1m2["episode_situation"]), ("CFOV", "NPFOV"))
        p3 = [r for r in rows if r["participant"] == "P3" and r["method"] == "M1"][0]
        self.assertEqual((p3["situation"], p3["sim"], p3["outcome"]), ("OFOV", "false",
                                                                        "failure"))
        self.assertEqual(p3["actions"], "HT HS RT")
        self.assertEqual(p3["session"], "2026-P3-M1-0")

    def test_out_files_and_pngs(self):
        for name in ("report.md", "episodes.csv", "report.json", "figure9.png",
                     "figure10.png"):
            self.assertTrue(os.path.isfile(os.path.join(self.out, name)), name)
        self.assertFalse(os.path.exists(os.path.join(self.out, "table4.md")))
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.image as mpimg
        for name, size in (("figure9.png", (400, 700)), ("figure10.png", (400, 500))):
            path = os.path.join(self.out, name)
            with open(path, "rb") as f:
                head = f.read(24)
            self.assertEqual(head[:8], b"\x89PNG\r\n\x1a\n")
            self.assertEqual(head[12:16], b"IHDR")
            img = mpimg.imread(path)
            self.assertEqual(img.shape[:2], size)
            self.assertGreater(float(img[..., :3].std()), 0.01)  # not a blank image
        with open(os.path.join(self.out, "report.json")) as f:
            self.assertEqual(json.load(f), self.json)

    def test_markdown_default_and_csv_format(self):
        r = run_tool(os.path.join(self.tmp, "study"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("## Table 2", r.stdout)
        self.assertIn("| M1 | 0.50 (0.71), n=2 | — | — | 0.00 (0.00), n=2 |", r.stdout)
        self.assertIn("## Table 3", r.stdout)
        self.assertIn("F(1,4) = 58.80", r.stdout)
        self.assertIn("mixed ANOVA", r.stdout)
        self.assertIn("1 aborted", r.stdout)
        with open(os.path.join(self.out, "report.md")) as f:
            self.assertEqual(f.read(), r.stdout)
        r = run_tool(os.path.join(self.tmp, "study"), "--format", "csv")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(self.out, "episodes.csv")) as f:
            self.assertEqual(r.stdout, f.read())

    def test_session_folder_given_directly_and_twice(self):
        one = os.path.join(self.tmp, "study", "P3", "2026-P3-M4-0")
        r = run_tool(one, one, os.path.join(self.tmp, "study", "P3"), "--format", "json")
        self.assertEqual(r.returncode, 0, r.stderr)
        j = json.loads(r.stdout)
        self.assertEqual(j["counts"]["sessions"], 4)  # the repeated folder counted once
        self.assertEqual(j["success"]["M4"]["OFOV"]["n"], 1)


class ReviewEdges(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="review-edge-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_missing_folder_and_folder_without_sessions_exit_2(self):
        r = run_tool(os.path.join(self.tmp, "nope"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("not a folder", r.stderr)
        os.makedirs(os.path.join(self.tmp, "empty"))
        r = run_tool(os.path.join(self.tmp, "empty"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("no session folder", r.stderr)
        r = run_tool(self.tmp, "--format", "xml")
        self.assertEqual(r.returncode, 2)

    def test_only_odd_sessions_still_report(self):
        write_session(self.tmp, "empty", {}, empty=True)
        write_session(self.tmp, "noep", {"condition": "M2", "participant": "P1",
                                         "session": "noep", "seed": 1, "sim": False,
                                         "situation": None})
        # the episode line itself cut short: a session without an episode
        write_session(self.tmp, "cut", {"condition": "M2", "participant": "P2", "session": "cut",
                                        "seed": 2, "sim": False, "situation": None}, end=False,
                      tail='{"t":70.1,"type":"episode","outcome":"succ')
        r = run_tool(self.tmp, "--format", "json")
        self.assertEqual(r.returncode, 0, r.stderr)
        j = json.loads(r.stdout)
        self.assertEqual(j["counts"]["sessions"], 2)
        self.assertEqual(j["counts"]["without_episode"], 2)
        self.assertEqual(j["counts"]["truncated_last_lines"], 1)
        self.assertEqual(j["success"], {})
        self.assertIn("error", j["anova"]["mixed"])
        r = run_tool(self.tmp, "--out", os.path.join(self.tmp, "o"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.isfile(os.path.join(self.tmp, "o", "figure9.png")))

    def test_device_faults_are_counted_per_session(self):
        start = {"condition": "M4", "participant": "P9", "session": "f", "seed": 1, "sim": True,
                 "situation": "OFOV"}
        # Two faults (a pulled laser cable: down + recovery = one fault; PTU garbage = one), a
        # hold of 2.5 s and one of 0.5 s: 3.0 s held.
        write_session(self.tmp, "faulty", start, [episode("failure", "M4", "OFOV")], extra=[
            '{"t":10.1,"type":"fault","device":"laser","what":"unplugged","recovered":false}',
            '{"t":10.1,"type":"hold","phase":"start","devices":["laser"]}',
            '{"t":12.1,"type":"fault","device":"laser","what":"unplugged","recovered":true,'
            '"down_s":2.0}',
            '{"t":12.6,"type":"hold","phase":"end","held_s":2.5}',
            '{"t":20.0,"type":"fault","device":"ptu","what":"garbage","recovered":true,"count":3}',
            '{"t":20.0,"type":"hold","phase":"start","devices":["ptu"]}',
            '{"t":20.5,"type":"hold","phase":"end","held_s":0.5}'])
        write_session(self.tmp, "clean", {**start, "participant": "P8", "session": "c"},
                      [episode("success", "M4", "OFOV", gaze=2.0)])
        out = os.path.join(self.tmp, "fo")
        r = run_tool(self.tmp, "--format", "json", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        j = json.loads(r.stdout)
        self.assertEqual(j["counts"]["sessions_with_faults"], 1)
        w = [x for x in j["warnings"] if "device fault" in x]
        self.assertEqual(len(w), 1)
        self.assertIn("2 device fault(s) (laser, ptu)", w[0])
        self.assertIn("3.0 s", w[0])
        with open(os.path.join(out, "episodes.csv")) as f:
            rows = {r["participant"]: r for r in csv.DictReader(f)}
        self.assertEqual((rows["P9"]["faults"], rows["P9"]["held_s"]), ("2", "3.0"))
        self.assertEqual((rows["P8"]["faults"], rows["P8"]["held_s"]), ("0", "0.0"))
        md = run_tool(self.tmp)
        self.assertIn("1 session(s) with device faults", md.stdout)

    def test_the_script_runs_with_debians_python(self):
        with open(TOOL) as f:
            self.assertEqual(f.readline().strip(), "#!/usr/bin/python3")
        self.assertTrue(os.access(TOOL, os.X_OK))


# ------------------------------------------------------------------------------------------------
# Questionnaire (Table 4)

GOOD_Q = """participant,method,item,score
Q1,M1,Attention capture,2
Q1,M2,Attention capture,3
Q1,M3,Attention capture,5
Q1,M4,Attention capture,6
Q2,M1,Attention capture,3
Q2,M2,Attention capture,4
Q2,M3,Attention capture,5
Q2,M4,Attention capture,5
Q3,M1,Attention capture,1
Q3,M2,Attention capture,3
Q3,M3,Attention capture,6
Q3,M4,Attention capture,6
Q1,M1,Overall,1
Q1,M2,Overall,2
Q1,M3,Overall,2
Q1,M4,Overall,5
Q2,M1,Overall,2
Q2,M2,Overall,2
Q2,M3,Overall,3
Q2,M4,Overall,6
Q3,M1,Overall,1
Q3,M2,Overall,1
Q3,M3,Overall,2
Q3,M4,Overall,5
"""


class Questionnaire(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="review-q-")
        make_study(cls.tmp)
        cls.q = os.path.join(cls.tmp, "q.csv")
        with open(cls.q, "w") as f:
            f.write(GOOD_Q)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def bad(self, text):
        path = os.path.join(self.tmp, "bad.csv")
        with open(path, "wb") as f:
            f.write(text.encode() if isinstance(text, str) else text)
        r = run_tool(os.path.join(self.tmp, "study"), "--questionnaire", path)
        self.assertEqual(r.returncode, 2, r.stdout)
        self.assertEqual(r.stdout, "")
        return r.stderr

    def test_good_file_table4(self):
        out = os.path.join(self.tmp, "out")
        r = run_tool(os.path.join(self.tmp, "study"), "--questionnaire", self.q, "--out", out,
                     "--format", "json")
        self.assertEqual(r.returncode, 0, r.stderr)
        q = json.loads(r.stdout)["questionnaire"]
        self.assertEqual(q["items"], ["Attention capture", "Overall"])
        t = q["table"]["Attention capture"]
        # M1: 2, 3, 1 -> mean 2, SD 1; M2: 3, 4, 3 -> 10/3, SD sqrt(1/3)
        self.assertAlmostEqual(t["M1"]["mean"], 2.0)
        self.assertAlmostEqual(t["M1"]["sd"], 1.0)
        self.assertAlmostEqual(t["M2"]["mean"], 10 / 3)
        self.assertAlmostEqual(t["M2"]["sd"], math.sqrt(1 / 3))
        self.assertAlmostEqual(t["M4"]["mean"], 17 / 3)
        self.assertEqual(t["M4"]["n"], 3)
        # Bracket terms: Attention F = 323/23, Overall F = 120, both df (3, 6)
        a = q["anova"]["Attention capture"]
        self.assertAlmostEqual(a["F"], 323 / 23, places=10)
        self.assertEqual((a["df"], a["df_error"]), (3, 6))
        self.assertAlmostEqual(q["anova"]["Overall"]["F"], 120.0, places=9)
        # Overall, M1 [1,2,1] vs M4 [5,6,5]: d = -4 every time: named, no t
        pw = {(t["a"], t["b"]): t for t in q["pairwise"]["Overall"]}
        self.assertIsNone(pw[("M1", "M4")]["t"])
        self.assertIn("same", pw[("M1", "M4")]["note"])
        # Attention, M1 [2,3,1] vs M2 [3,4,3]: d = [-1,-1,-2], mean -4/3, SD sqrt(1/3)
        pa = {(t["a"], t["b"]): t for t in q["pairwise"]["Attention capture"]}
        tt = (-4 / 3) / (math.sqrt(1 / 3) / math.sqrt(3))
        self.assertAlmostEqual(pa[("M1", "M2")]["t"], tt, places=10)
        self.assertEqual(pa[("M1", "M2")]["comparisons"], 6)
        for name in ("table4.md", "table4.csv", "figure11.png"):
            self.assertTrue(os.path.isfile(os.path.join(out, name)), name)
        with open(os.path.join(out, "table4.md")) as f:
            md = f.read()
        self.assertIn("| **M (SD)** | M1 | 2.00 (1.00) | 1.33 (0.58) |", md)
        self.assertIn("M3 vs. M4", md)
        with open(os.path.join(out, "report.md")) as f:
            self.assertIn("## Table 4", f.read())

    def test_bad_score_names_file_line_and_problem(self):
        err = self.bad("participant,method,item,score\nQ1,M1,Overall,2\nQ1,M2,Overall,8\n")
        self.assertIn("bad.csv:3: score 8 outside the Likert scale 1..7", err)

    def test_other_bad_rows(self):
        err = self.bad("participant,method,item,score\nQ1,M1,Overall,2\n"
                       "Q1,M2,Overall,2.5\nQ1,M3,Overall\nQ 1,M4,Overall,3\n"
                       "Q1,M1,Overall,4\n")
        self.assertIn("bad.csv:3: score '2.5' is not an integer", err)
        self.assertIn("bad.csv:4: 3 field(s), expected 4", err)
        self.assertIn("bad.csv:5: participant 'Q 1' is not an id", err)
        self.assertIn("bad.csv:6: second answer of Q1 for M1 / 'Overall' (first on line 2)", err)

    def test_bad_header_and_empty_file(self):
        err = self.bad("participant,method,question,score\nQ1,M1,Overall,2\n")
        self.assertIn("bad.csv:1: bad header: missing column(s) item; unknown column(s) "
                      "'question'", err)
        err = self.bad("")
        self.assertIn("bad.csv: empty file", err)
        err = self.bad("participant,method,item,score\n")
        self.assertIn("no answers", err)
        err = self.bad(b"participant,method,item,score\r\nQ1,M1,Overall,2\r\nQ\xff,M2,x,3\r\n")
        self.assertIn("bad.csv:3: not UTF-8 text", err)

    def test_header_in_another_order_and_likert_range(self):
        path = os.path.join(self.tmp, "five.csv")
        with open(path, "w") as f:
            f.write("score,item,method,participant\r\n5,Overall,M1,Q1\r\n")  # CRLF
        r = run_tool(os.path.join(self.tmp, "study"), "--questionnaire", path,
                     "--likert", "1-5", "--format", "json")
        self.assertEqual(r.returncode, 0, r.stderr)
        q = json.loads(r.stdout)["questionnaire"]
        self.assertEqual(q["table"]["Overall"]["M1"]["mean"], 5.0)
        self.assertIn("error", q["anova"]["Overall"])
        r = run_tool(os.path.join(self.tmp, "study"), "--questionnaire", path,
                     "--likert", "1-4")
        self.assertEqual(r.returncode, 2)
        self.assertIn("five.csv:2: score 5 outside the Likert scale 1..4", r.stderr)
        r = run_tool(os.path.join(self.tmp, "study"), "--likert", "7-1")
        self.assertEqual(r.returncode, 2)


# ------------------------------------------------------------------------------------------------
# --compare-paper


class ComparePaper(unittest.TestCase):
    """The study above beside the paper's published values. Expected differences, from STUDY:
       Table 2 M1 CFOV: ours 0.5 (SD √0.5, n 2) vs 0.92 -> Δ −0.42, SE √0.5/√2 = 0.5, −0.84 SE;
                M1 OFOV: ours 0 (SD 0) vs 0.08 -> Δ −0.08, no SE.
       Figure 10 M1: 1/4 vs 48 %; participant ratios [1, 0, 0, 0], SD 0.5, SE 0.25 ->
                Δ −0.23 = −0.92 SE. M3: 3/4 vs 94 % (mean of M3's Table 2 row: (1 + 3·0.92)/4).
       Table 3 M4: 2.2, 2.5, 2.8 (mean 2.5, SD 0.3) vs 2.51 -> Δ −0.01, SE 0.3/√3."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="review-cmp-")
        make_study(cls.tmp)
        cls.study = os.path.join(cls.tmp, "study")
        cls.plain_out = os.path.join(cls.tmp, "plain")
        cls.cmp_out = os.path.join(cls.tmp, "cmp")
        cls.plain = run_tool(cls.study, "--out", cls.plain_out, "--format", "json")
        cls.cmp = run_tool(cls.study, "--compare-paper", "--out", cls.cmp_out, "--format",
                           "json")
        cls.md = run_tool(cls.study, "--compare-paper")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def setUp(self):
        for r in (self.plain, self.cmp, self.md):
            self.assertEqual(r.returncode, 0, r.stderr)

    def test_published_constants(self):
        self.assertEqual(constants.PAPER_TABLE2["M1"]["CFOV"], (0.92, 0.29))
        self.assertEqual(constants.PAPER_TABLE2["M3"]["OFOV"], (0.92, 0.39))  # as printed
        self.assertEqual(constants.PAPER_OVERALL["M1"][0], 0.48)
        self.assertEqual(constants.PAPER_OVERALL["M2"][0], 0.73)
        self.assertEqual(constants.PAPER_OVERALL["M4"][0], 0.93)
        self.assertEqual(constants.PAPER_OVERALL["M3"], (0.94, "from Table 2"))
        self.assertEqual(constants.PAPER_TABLE3, {"M3": {"mean": 1.1, "var": 0.01},
                                               "M4": {"mean": 2.51, "var": 0.13}})

    def test_difference_in_se(self):
        c = compare.difference_in_se(0.5, math.sqrt(0.5), 2, 0.92)
        self.assertAlmostEqual(c["difference"], -0.42, places=12)
        self.assertAlmostEqual(c["se"], 0.5, places=12)
        self.assertAlmostEqual(c["difference_se"], -0.84, places=12)
        c = compare.difference_in_se(1.0, 0.0, 12, 1.0)        # both all-success: 0 SE
        self.assertEqual(c["difference_se"], 0.0)
        c = compare.difference_in_se(1.0, 0.0, 12, 0.92)       # no SE to measure it in
        self.assertIsNone(c["difference_se"])
        self.assertAlmostEqual(c["difference"], 0.08, places=12)
        c = compare.difference_in_se(1.0, None, 1, 0.92)
        self.assertIsNone(c["se"])
        self.assertIsNone(compare.difference_in_se(None, None, 0, 0.92)["difference"])

    def test_markdown_shows_ours_slash_paper(self):
        md = self.md.stdout
        self.assertIn("## Table 2 — success ratio, mean (SD) over participants: this study / "
                      "paper", md)
        self.assertIn("| M1 | ours / paper | 0.50 (0.71) / 0.92 (0.29) | — / 0.84 (0.39) | "
                      "— / 0.08 (0.29) | 0.00 (0.00) / 0.08 (0.29) |", md)
        self.assertIn("|  | Δ (SE), n | -0.42 (-0.84 SE), n=2 | —, n=0 | —, n=0 | "
                      "-0.08 (SD 0, no SE), n=2 |", md)
        self.assertIn("| M1 | 25 % / 48 % | -0.23 (-0.92 SE) | 1 / 4 | 4 |", md)
        self.assertIn("| M3 | 75 % / 94 % (from Table 2) | -0.19 (-0.76 SE) | 3 / 4 | 4 |", md)
        self.assertIn("| M4 | 100 % / 93 % | +0.07 (SD 0, no SE) | 4 / 4 | 4 |", md)
        self.assertIn("| Mean (ours / paper) | 2.00 / — | 2.50 / — | 1.10 / 1.10 | 2.50 / 2.51 "
                      "| F(1,4) = 58.80 (p 0.0016), η² = 0.94 / F(1,95) = 445.9 (p <0.0001), "
                      "η² = 0.8 |", md)
        self.assertIn("| Var (ours / paper) | — / — | 0.25 / — | 0.01 / 0.01 | 0.09 / 0.13 |", md)
        self.assertIn("-0.01 (-0.06 SE)", md)  # M4: −0.01 / (0.3/√3) = −0.058
        self.assertIn("mean of its Table 2 row", md)
        with open(os.path.join(self.cmp_out, "report.md")) as f:
            self.assertEqual(f.read(), md)
        plain = run_tool(self.study)
        self.assertNotIn("/ paper", plain.stdout)
        self.assertNotIn("0.92 (0.29)", plain.stdout)

    def test_json_paper_object(self):
        j = json.loads(self.cmp.stdout)
        self.assertNotIn("paper", json.loads(self.plain.stdout))
        p = j["paper"]
        for key in ("source", "table2", "overall", "table3", "gaze_anova_M3_M4", "notes"):
            self.assertIn(key, p)
        self.assertEqual(list(p["table2"]), ["M1", "M2", "M3", "M4"])
        c = p["table2"]["M1"]["CFOV"]
        self.assertEqual((c["mean"], c["sd"], c["n"]), (0.92, 0.29, 12))
        self.assertAlmostEqual(c["difference"], -0.42, places=9)
        self.assertAlmostEqual(c["difference_se"], -0.84, places=9)
        c = p["table2"]["M1"]["OFOV"]
        self.assertEqual(c["se"], 0.0)
        self.assertIsNone(c["difference_se"])
        self.assertIsNone(p["table2"]["M1"]["NPFOV"]["difference"])  # no data of ours
        for m in p["table2"]:
            for s, cell in p["table2"][m].items():
                self.assertIn("difference_se", cell)
        o = p["overall"]
        self.assertEqual((o["M3"]["ratio"], o["M3"]["source"]), (0.94, "from Table 2"))
        self.assertEqual(o["M1"]["ratio"], 0.48)
        self.assertAlmostEqual(o["M1"]["difference_se"], -0.92, places=9)
        t = p["table3"]["M4"]
        self.assertEqual((t["mean"], t["var"]), (2.51, 0.13))
        self.assertAlmostEqual(t["difference_se"], -0.01 / (0.3 / math.sqrt(3)), places=9)
        self.assertAlmostEqual(t["var_difference"], 0.09 - 0.13, places=9)
        self.assertEqual(p["gaze_anova_M3_M4"]["F"], 445.9)
        # Everything else is the same report.
        plain = json.loads(self.plain.stdout)
        j.pop("paper")
        self.assertEqual(j, plain)

    def test_pngs_written_and_differ_from_the_plain_ones(self):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.image as mpimg
        for name, size in (("figure9.png", (450, 900)), ("figure10.png", (400, 600))):
            path = os.path.join(self.cmp_out, name)
            with open(path, "rb") as f:
                data = f.read()
            self.assertEqual(data[:8], b"\x89PNG\r\n\x1a\n")
            with open(os.path.join(self.plain_out, name), "rb") as f:
                self.assertNotEqual(data, f.read(), name)
            img = mpimg.imread(path)
            self.assertEqual(img.shape[:2], size)
            self.assertGreater(float(img[..., :3].std()), 0.01)

    def test_methods_missing_on_our_side(self):
        # One M2 session only: the paper's M1, M3, M4 still show, ours "—".
        root = os.path.join(self.tmp, "one")
        write_session(root, "s", {"condition": "M2", "participant": "P1", "session": "s",
                                  "seed": 1, "sim": True, "situation": "FPFOV"},
                      [episode("success", "M2", "FPFOV", gaze=2.0)])
        out = os.path.join(self.tmp, "one-out")
        r = run_tool(root, "--compare-paper", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("| M1 | ours / paper | — / 0.92 (0.29) |", r.stdout)
        self.assertIn("| M3 | — / 94 % (from Table 2) | — | — | 0 |", r.stdout)
        self.assertIn("1.00 (—) / 0.84 (0.39)", r.stdout)
        self.assertIn("+0.16 (n < 2, no SE), n=1", r.stdout)
        for name in ("figure9.png", "figure10.png"):
            self.assertTrue(os.path.isfile(os.path.join(out, name)))


# ------------------------------------------------------------------------------------------------
# The modules one by one, on data small enough to work out by hand


class StatsOnSmallData(unittest.TestCase):
    def test_summary(self):
        d = review_stats.summary([1, 2, 3, 4])  # mean 2.5; Σ(x − 2.5)² = 5, / 3
        self.assertEqual((d["mean"], d["n"]), (2.5, 4))
        self.assertAlmostEqual(d["var"], 5 / 3, places=14)
        self.assertAlmostEqual(d["sd"], math.sqrt(5 / 3), places=14)
        d = review_stats.summary([5.0])
        self.assertEqual((d["mean"], d["sd"], d["var"], d["n"]), (5.0, None, None, 1))
        d = review_stats.summary([])
        self.assertEqual((d["mean"], d["sd"], d["var"], d["n"]), (None, None, None, 0))

    def test_oneway_anova(self):
        # Means 2, 3, 6 (grand mean 11/3): SS_b = 3 · (25 + 4 + 49)/9 = 26, df 2;
        # SS_w = 2 + 2 + 2 = 6, df 6 -> F = 13 / 1 = 13, η² = 26/32.
        from scipy import stats
        a = review_stats.oneway_anova([[1, 2, 3], [2, 3, 4], [5, 6, 7]])
        self.assertAlmostEqual(a["F"], 13.0, places=12)
        self.assertEqual((a["df"], a["n"]), ([2, 6], [3, 3, 3]))
        self.assertAlmostEqual(a["eta2"], 26 / 32, places=12)
        self.assertAlmostEqual(a["p"], stats.f.sf(13.0, 2, 6), places=14)
        # Two groups: the Table 3 case. Means 2, 5 (grand 3.5): SS_b = 6 · 1.5² = 13.5,
        # SS_w = 2 + 2 = 4, df 1, 4 -> F = 13.5.
        a = review_stats.oneway_anova([[1, 2, 3], [4, 5, 6]])
        self.assertAlmostEqual(a["F"], 13.5, places=12)
        self.assertAlmostEqual(a["eta2"], 13.5 / 17.5, places=12)
        # No variance inside the groups: no F (scipy's would be infinite), η² = 1.
        a = review_stats.oneway_anova([[1, 1], [2, 2]])
        self.assertIsNone(a["F"])
        self.assertIsNone(a["p"])
        self.assertEqual(a["eta2"], 1.0)

    def test_welch_and_paired_t(self):
        from scipy import stats
        # x: mean 2, var 1; y: mean 5, var 20/3. SE² = 1/3 + (20/3)/4 = 2 -> t = −3/√2;
        # Welch df = 2² / ((1/3)²/2 + (5/3)²/3) = 216/53.
        w = review_stats.welch_t([1, 2, 3], [2, 4, 6, 8])
        self.assertAlmostEqual(w["t"], -3 / math.sqrt(2), places=12)
        self.assertAlmostEqual(w["p"], 2 * stats.t.sf(3 / math.sqrt(2), 216 / 53), places=12)
        self.assertEqual((w["n"], w["mean_diff"]), ([3, 4], -3.0))
        # d = [1, 2, 3]: mean 2, SD 1, t = 2 / (1/√3) = 2√3, df 2.
        t = review_stats.paired_t([3, 5, 7], [2, 3, 4])
        self.assertAlmostEqual(t["t"], 2 * math.sqrt(3), places=12)
        self.assertAlmostEqual(t["p"], 2 * stats.t.sf(2 * math.sqrt(3), 2), places=12)
        self.assertEqual(t["df"], 2)
        self.assertIn("fewer", review_stats.paired_t([1], [2])["note"])
        self.assertIn("no variance", review_stats.welch_t([1, 1], [2, 2])["note"])

    def test_bonferroni_counts_every_pair_of_the_family(self):
        tests = review_stats.bonferroni([{"p": 0.01}, {"p": None}, {"p": 0.3}, {"p": 0.2}])
        self.assertEqual([t["comparisons"] for t in tests], [4] * 4)
        self.assertAlmostEqual(tests[0]["p_bonferroni"], 0.04, places=14)
        self.assertIsNone(tests[1]["p_bonferroni"])  # a degenerate pair still counts
        self.assertEqual(tests[2]["p_bonferroni"], 1.0)  # 1.2, capped
        self.assertAlmostEqual(tests[3]["p_bonferroni"], 0.8, places=14)
        self.assertEqual(review_stats.bonferroni([]), [])

    def test_pairs_in_order(self):
        self.assertEqual(review_stats.pairs(["M1", "M2", "M3"]),
                         [("M1", "M2"), ("M1", "M3"), ("M2", "M3")])


class ModuleBoundaries(unittest.TestCase):
    """load -> analysis without the command line, and the questionnaire reader."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="review-mod-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_load_then_analyse(self):
        # P1 (CFOV): M1 S, F -> 0.5; M2 S -> 1.  P2 (CFOV): M1 F -> 0; M2 S -> 1.
        start = {"sim": True, "situation": "CFOV"}
        for p, m, outcomes in (("P1", "M1", "SF"), ("P1", "M2", "S"), ("P2", "M1", "F"),
                               ("P2", "M2", "S")):
            eps = [episode("success" if o == "S" else "failure", m, "CFOV", gaze=1.0 + k)
                   for k, o in enumerate(outcomes)]
            write_session(self.tmp, f"{p}-{m}", {**start, "condition": m, "participant": p,
                                                 "session": f"{p}-{m}", "seed": 1}, eps)
        rows, info = load.load_episodes([self.tmp])
        self.assertEqual(len(rows), 5)
        self.assertEqual(info["counts"]["sessions"], 4)
        self.assertEqual([(r["participant"], r["method"]) for r in rows],
                         [("P1", "M1"), ("P1", "M1"), ("P1", "M2"), ("P2", "M1"), ("P2", "M2")])
        cells = analysis.participant_cells(analysis.episode_frame(rows))
        self.assertEqual(list(cells["ratio"]), [0.5, 0.0, 1.0, 1.0])  # M1 P1, M1 P2, M2 …
        rep = analysis.analyse(rows)
        self.assertEqual(rep["methods"], ["M1", "M2"])
        m1 = rep["success"]["M1"]["CFOV"]
        self.assertEqual((m1["mean"], m1["n"], m1["successes"], m1["episodes"]),
                         (0.25, 2, 1, 3))
        self.assertAlmostEqual(m1["sd"], math.sqrt(0.125), places=14)
        self.assertEqual(rep["overall"], {"M1": 1 / 3, "M2": 1.0})
        # M1 [0.5, 0] vs M2 [1, 1]: d = [−0.5, −1], mean −0.75, SD √0.125, t = −3, df 1
        t = rep["pairwise"]["methods_overall"][0]
        self.assertAlmostEqual(t["t"], -0.75 / (math.sqrt(0.125) / math.sqrt(2)), places=12)
        self.assertEqual(t["comparisons"], 1)
        self.assertEqual(rep["gaze_time_s"]["M2"]["n"], 2)
        self.assertIn("error", rep["anova"]["mixed"])  # one situation only

    def test_questionnaire_reader(self):
        self.assertEqual(questionnaire.parse_likert("1-5"), (1, 5))
        self.assertEqual(questionnaire.parse_likert(" 0 .. 10 "), (0, 10))
        with self.assertRaises(Exception):
            questionnaire.parse_likert("5-5")
        path = os.path.join(self.tmp, "q.csv")
        with open(path, "w") as f:
            f.write("item,score,participant,method\nOverall,3,Q1,M1\nOverall,5,Q1,M2\n")
        rows = questionnaire.load_questionnaire(path, (1, 7))
        self.assertEqual(rows, [("Q1", "M1", "Overall", 3), ("Q1", "M2", "Overall", 5)])
        q = questionnaire.analyse_questionnaire(rows, path, (1, 7))
        self.assertEqual(q["table"]["Overall"]["M2"], {"mean": 5.0, "sd": None, "n": 1})
        self.assertIn("error", q["anova"]["Overall"])


class Launcher(unittest.TestCase):
    """tools/eyecontact-review is a few lines that find the package next to it (the source
    tree) or in ../share/eyecontact/python (installed), and `python3 -m eyecontact_review` is
    the same command."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="review-launch-")
        write_session(cls.tmp, "s", {"condition": "M4", "participant": "P1", "session": "s",
                                     "seed": 1, "sim": True, "situation": "CFOV"},
                      [episode("success", "M4", "CFOV", gaze=2.0)])
        cls.session = os.path.join(cls.tmp, "s")
        cls.source = run_tool(cls.session, "--format", "json")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_the_launcher_is_thin(self):
        with open(TOOL) as f:
            code = [x for x in f if x.strip() and not x.lstrip().startswith("#")]
        self.assertLess(len(code), 25)
        self.assertTrue(any("from eyecontact_review.cli import main" in x for x in code))

    def test_installed_layout(self):
        # What `cmake --install` lays out: bin/eyecontact-review and the package under
        # share/eyecontact/python; run from another folder, through a symlink too.
        prefix = os.path.join(self.tmp, "prefix")
        os.makedirs(os.path.join(prefix, "bin"))
        shutil.copy2(TOOL, os.path.join(prefix, "bin"))
        shutil.copytree(PACKAGE, os.path.join(prefix, "share", "eyecontact", "python",
                                              "eyecontact_review"),
                        ignore=shutil.ignore_patterns("__pycache__"))
        link = os.path.join(self.tmp, "link-to-review")
        os.symlink(os.path.join(prefix, "bin", "eyecontact-review"), link)
        self.assertEqual(self.source.returncode, 0, self.source.stderr)
        for exe in (os.path.join(prefix, "bin", "eyecontact-review"), link):
            r = subprocess.run([PYTHON, exe, self.session, "--format", "json"], cwd=self.tmp,
                               capture_output=True, text=True, timeout=300)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(r.stdout, self.source.stdout)
        # Without the package the launcher fails (and does not find some other copy).
        shutil.rmtree(os.path.join(prefix, "share"))
        r = subprocess.run([PYTHON, os.path.join(prefix, "bin", "eyecontact-review"), "--help"],
                           cwd=self.tmp, capture_output=True, text=True, timeout=300,
                           env={**os.environ, "PYTHONPATH": ""})
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("eyecontact_review", r.stderr)

    def test_python_m_is_the_same_command(self):
        env = {**os.environ, "PYTHONPATH": TOOLS}
        r = subprocess.run([PYTHON, "-m", "eyecontact_review", self.session, "--format", "json"],
                           cwd=self.tmp, capture_output=True, text=True, timeout=300, env=env)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout, self.source.stdout)
        h1 = run_tool("--help")
        h2 = subprocess.run([PYTHON, "-m", "eyecontact_review", "--help"], cwd=self.tmp,
                            capture_output=True, text=True, timeout=300, env=env)
        self.assertEqual((h1.returncode, h2.returncode), (0, 0))
        self.assertEqual(h1.stdout, h2.stdout)
        self.assertIn("usage: eyecontact-review", h1.stdout)
        self.assertIn("exit codes: 0 ok, 2 bad command line or input, 73", h1.stdout)

    def test_cannot_write_exits_73(self):
        blocker = os.path.join(self.tmp, "a-file")
        with open(blocker, "w") as f:
            f.write("x")
        r = run_tool(self.session, "--out", os.path.join(blocker, "out"))
        self.assertEqual(r.returncode, 73)
        self.assertIn("cannot write in", r.stderr)
        self.assertEqual(r.stdout, "")


if __name__ == "__main__":
    unittest.main()
