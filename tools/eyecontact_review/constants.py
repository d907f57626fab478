"""The study's design and the paper's published values ("A Robotic Framework for Making Eye
Contact with Humans"), for --compare-paper."""

# The viewing situations in paper order (Table 2's columns, §6.2) and the four built-in
# attention-capture methods (the daemon's study conditions).
SITUATIONS = ("CFOV", "NPFOV", "FPFOV", "OFOV")
BUILTIN_METHODS = ("M1", "M2", "M3", "M4")
OUTCOMES = ("success", "failure", "aborted")
# Table 3 compares only M3 and M4 (§6.6.1: "due to their similar attention capturing plan").
GAZE_ANOVA_METHODS = ("M3", "M4")

PAPER_SOURCE = "the paper, §6.6.1"
# §6.1: 48 participants, 12 in each viewing situation; every Table 2 cell is over 12.
PAPER_PARTICIPANTS_PER_SITUATION = 12
# Table 2 "Summary of success ratio of capturing participant's attention against each action in
# different viewing conditions": mean (SD) per method x situation, as printed. (M3 OFOV reads
# 0.92 (0.39): with 12 ratios of 0/1 a mean of 0.92 is 11 of 12, whose SD is 0.29; it is kept as
# published.)
PAPER_TABLE2 = {
    "M1": {"CFOV": (0.92, 0.29), "NPFOV": (0.84, 0.39), "FPFOV": (0.08, 0.29),
           "OFOV": (0.08, 0.29)},
    "M2": {"CFOV": (1.0, 0.0), "NPFOV": (0.92, 0.29), "FPFOV": (0.84, 0.39),
           "OFOV": (0.16, 0.39)},
    "M3": {"CFOV": (1.0, 0.0), "NPFOV": (0.92, 0.29), "FPFOV": (0.92, 0.29),
           "OFOV": (0.92, 0.39)},
    "M4": {"CFOV": (1.0, 0.0), "NPFOV": (0.92, 0.29), "FPFOV": (0.92, 0.29),
           "OFOV": (0.92, 0.29)},
}
# Figure 10 "Overall success ratio of capturing attention", as given in the text of §6.6.1: "a
# substantial 93% of target participants' attention was captured by the proposed method [M4],
# while only 48% and 73% of their attention was captured by methods 1, and 2". M3's overall is
# not stated: it is the mean of M3's Table 2 row (0.94), marked "from Table 2".
PAPER_OVERALL_TEXT = {"M1": 0.48, "M2": 0.73, "M4": 0.93}
PAPER_OVERALL = {
    m: (PAPER_OVERALL_TEXT[m], "text of §6.6.1") if m in PAPER_OVERALL_TEXT else
    (round(sum(PAPER_TABLE2[m][s][0] for s in SITUATIONS) / len(SITUATIONS), 4),
     "from Table 2")
    for m in BUILTIN_METHODS}
# Table 3 "Results of total time spent on gazing at two robots": mean and variance (s, s²) of
# M4 and M3, and the one-way ANOVA F(1,95) = 445.9, p < 0.0001, η² = 0.8 (the F's degrees of
# freedom and η² are from the text). The text gives 2.46 s and 1.13 s for the means; the table
# is used.
PAPER_TABLE3 = {"M3": {"mean": 1.1, "var": 0.01}, "M4": {"mean": 2.51, "var": 0.13}}
PAPER_GAZE_ANOVA = {"F": 445.9, "df": [1, 95], "p": "<0.0001", "eta2": 0.8}


def method_order_key(m):
    """The built-in methods in paper order, then any other method by name."""
    if m in BUILTIN_METHODS:
        return (0, BUILTIN_METHODS.index(m), m)
    return (1, 0, str(m))


def sorted_methods(methods):
    """The distinct methods of `methods` in paper order."""
    return sorted(set(methods), key=method_order_key)
