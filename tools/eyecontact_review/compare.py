"""--compare-paper: the paper's published values (constants.PAPER_*) beside ours, with the
differences in units of our standard error."""

import math

from eyecontact_review.constants import (PAPER_GAZE_ANOVA, PAPER_OVERALL,
                                         PAPER_PARTICIPANTS_PER_SITUATION, PAPER_SOURCE,
                                         PAPER_TABLE2, PAPER_TABLE3, SITUATIONS,
                                         sorted_methods)
from eyecontact_review.stats import tiny


def compare_methods(rep):
    """Our methods and the paper's, in paper order (a method only one side has shows "—" on
    the other)."""
    return sorted_methods(list(rep["methods"]) + list(PAPER_TABLE2))


def difference_in_se(ours, sd, n, published):
    """ours − published, also in units of the standard error of our mean (SD / √n). An SE of 0
    (every value the same) gives 0 for no difference and null otherwise; n < 2 gives null."""
    out = {"difference": None, "se": None, "difference_se": None}
    if ours is None:
        out["note"] = "no data of ours"
        return out
    d = ours - published
    out["difference"] = d
    if sd is None or n < 2:
        out["note"] = "fewer than 2 values: no SE"
        return out
    se = sd / math.sqrt(n)
    out["se"] = se
    if tiny(se, 1.0):
        if tiny(d, 1.0):
            out["difference_se"] = 0.0
        else:
            out["note"] = "our SD is 0: the difference has no SE units"
    else:
        out["difference_se"] = d / se
    return out


def compare_with_paper(rep):
    """The published values beside ours: the report's `paper` object. Each cell holds the
    published numbers and ours − paper (`difference`), our SE and the difference in SE units
    (`difference_se`)."""
    t2 = {}
    for m, cells in PAPER_TABLE2.items():
        t2[m] = {}
        for s in SITUATIONS:
            mean, sd = cells[s]
            d = rep["success"].get(m, {}).get(s, {"mean": None, "sd": None, "n": 0})
            t2[m][s] = {"mean": mean, "sd": sd, "n": PAPER_PARTICIPANTS_PER_SITUATION,
                        **difference_in_se(d["mean"], d["sd"], d["n"], mean)}
    ov = {}
    for m, (ratio, source) in PAPER_OVERALL.items():
        d = rep["overall_detail"].get(m)
        cmp = (difference_in_se(d["ratio"], d["participant_sd"], d["participants"], ratio)
               if d else difference_in_se(None, None, 0, ratio))
        ov[m] = {"ratio": ratio, "source": source, **cmp}
    t3 = {}
    for m, pub in PAPER_TABLE3.items():
        g = rep["gaze_time_s"].get(m, {"mean": None, "var": None, "sd": None, "n": 0})
        t3[m] = {"mean": pub["mean"], "var": pub["var"],
                 **difference_in_se(g["mean"], g["sd"], g["n"], pub["mean"]),
                 "var_difference": None if g["var"] is None else g["var"] - pub["var"]}
    return {
        "source": PAPER_SOURCE,
        "table2": t2, "overall": ov, "table3": t3, "gaze_anova_M3_M4": dict(PAPER_GAZE_ANOVA),
        "notes": [
            "Published values: Table 2 (mean (SD) over 12 participants per situation), the "
            "overall ratios of Figure 10 as stated in the text of §6.6.1 (M1 48 %, M2 73 %, "
            "M4 93 %; M3's is not stated, so it is the mean of its Table 2 row, "
            f"{100 * PAPER_OVERALL['M3'][0]:.0f} %, marked \"from Table 2\"), and Table 3 "
            "(mean and variance of the gazing time of M3 and M4; F(1,95) = 445.9 and η² = 0.8 "
            "from the text).",
            "Δ = ours − paper. In SE units it is divided by the standard error of our mean, "
            "SD / √n: Table 2 over our participants in the cell, Table 3 over our episodes, "
            "Figure 10 over our participants (the SD of their overall ratios). Where our SD is "
            "0 there is no SE; only Δ is given.",
            "As published, Table 2's M3 OFOV cell is 0.92 (0.39), yet 11 of 12 gives an SD of "
            "0.29; M4's 93 % in the text is not the mean of its Table 2 row (0.94); the text's "
            "gazing times (M4 2.46 s, M3 1.13 s) differ from Table 3's (2.51 s, 1.1 s), which "
            "are the ones used.",
            "The paper prints its ratios with two decimals (11 of 12 = 0.917 as 0.92), so a Δ "
            "below 0.01 is rounding.",
        ],
    }
