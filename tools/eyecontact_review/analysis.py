"""The study's numbers from the episode rows: Table 2 (success ratio per method and situation),
Figure 10 (overall success ratio), Table 3 (gazing time), the ANOVAs and the pairwise tests of
§6.6. The unit of Table 2 and of the ANOVAs is a participant's success ratio in a cell: the
fraction of their non-aborted episodes there that succeeded."""

import warnings

import numpy as np
import pandas as pd

from eyecontact_review import stats
from eyecontact_review.constants import GAZE_ANOVA_METHODS, SITUATIONS, sorted_methods

EPISODE_COLUMNS = ("participant", "method", "situation", "outcome", "gaze_time_s",
                   "gaze_censored")


def episode_frame(rows):
    """The non-aborted episodes as a DataFrame, with `success` (bool) and `censored` (bool)."""
    valid = [r for r in rows if r["outcome"] in ("success", "failure")]
    df = pd.DataFrame(valid, columns=list(EPISODE_COLUMNS))
    df["success"] = (df["outcome"] == "success").astype(bool)
    df["censored"] = df["gaze_censored"].map(lambda v: v is True).astype(bool)
    return df


def participant_cells(episodes):
    """One row per method x situation x participant (episodes of a known situation only):
    successes, episodes and their ratio."""
    known = episodes[episodes["situation"].notna()]
    cells = (known.groupby(["method", "situation", "participant"])["success"]
             .agg(successes="sum", episodes="size").reset_index())
    cells["ratio"] = cells["successes"] / cells["episodes"]
    return cells


def analyse(rows):
    """Everything except the questionnaire, as plain data (the JSON report)."""
    episodes = episode_frame(rows)
    methods = sorted_methods(episodes["method"])
    cells = participant_cells(episodes)
    notes = []
    multi = int((cells["episodes"] > 1).sum())
    if multi:
        notes.append(f"{multi} participant cell(s) hold more than one episode; their success "
                     f"ratio is the fraction of successful episodes.")
    gaze, gaze_vals = gaze_times(episodes, methods)
    anova = {"mixed": mixed_anova(cells, methods),
             "gaze_time_M3_M4": gaze_oneway(gaze_vals),
             "paper_style_between": paper_style_between(cells)}
    overall_detail = overall_success(episodes, methods)
    return {"methods": methods, "situations": list(SITUATIONS),
            "success": success_table(cells, methods),
            "overall": {m: d["ratio"] for m, d in overall_detail.items()},
            "overall_detail": overall_detail, "gaze_time_s": gaze,
            "anova": anova, "pairwise": pairwise(cells, methods), "notes": notes}


def success_table(cells, methods):
    """Table 2: per method and situation the mean and sample SD over participants of their
    success ratios, n = participants, and the episodes behind them."""
    by_cell = {k: g for k, g in cells.groupby(["method", "situation"])}
    table = {}
    for m in methods:
        table[m] = {}
        for s in SITUATIONS:
            g = by_cell.get((m, s), cells.iloc[0:0])
            d = stats.summary(g["ratio"])
            table[m][s] = {"mean": d["mean"], "sd": d["sd"], "n": d["n"],
                           "successes": int(g["successes"].sum()),
                           "episodes": int(g["episodes"].sum())}
    return table


def overall_success(episodes, methods):
    """Figure 10: N_L / N_A over every non-aborted episode of a method (§6.5.1), and the mean
    and SD over participants of their own overall ratio."""
    out = {}
    for m, g in episodes.groupby("method"):
        per_participant = stats.summary(g.groupby("participant")["success"].mean())
        k, n = int(g["success"].sum()), len(g)
        out[m] = {"ratio": k / n, "successes": k, "episodes": n,
                  "participants": per_participant["n"],
                  "participant_mean": per_participant["mean"],
                  "participant_sd": per_participant["sd"]}
    return {m: out[m] for m in methods}


def gaze_times(episodes, methods):
    """Table 3: the gazing time of the successful episodes that have one; censored ones (gaze
    cut by the daemon's timeout) are left out and counted. Returns (table, the values per
    method in episode order)."""
    timed = episodes[episodes["success"] & episodes["gaze_time_s"].notna()]
    table, values = {}, {}
    for m in methods:
        g = timed[timed["method"] == m]
        xs = [float(v) for v in g.loc[~g["censored"], "gaze_time_s"]]
        d = stats.summary(xs)
        values[m] = xs
        table[m] = {"mean": d["mean"], "var": d["var"], "sd": d["sd"], "n": d["n"],
                    "censored_excluded": int(g["censored"].sum())}
    return table, values


def gaze_oneway(gaze_vals):
    """Table 3: one-way ANOVA of the episodes' gazing time between M3 and M4."""
    res = {"groups": list(GAZE_ANOVA_METHODS)}
    xs = [gaze_vals.get(m, []) for m in GAZE_ANOVA_METHODS]
    if any(len(x) == 0 for x in xs) or sum(len(x) for x in xs) < 3:
        res["error"] = "needs gaze times in both M3 and M4 (and at least 3 in all)"
        return res
    res.update(stats.oneway_anova(xs))
    return res


def mixed_anova(cells, methods):
    """The two-way mixed ANOVA of §6.6 on the per-participant success ratios: method within,
    situation between. Only participants with every method and a single situation enter."""
    res = {"design": "mixed (split-plot): method within participants, situation between",
           "dv": "success ratio per participant per method", "between": "situation",
           "within": "method"}
    included, excluded = {}, {}
    for p, own in cells.groupby("participant"):
        sits = set(own["situation"])
        if len(sits) > 1:
            excluded[p] = "episodes in several situations (" + ", ".join(
                s for s in SITUATIONS if s in sits) + ")"
            continue
        ratio = dict(zip(own["method"], own["ratio"]))
        missing = [m for m in methods if m not in ratio]
        if missing:
            excluded[p] = "no episode for " + ", ".join(missing)
            continue
        included.setdefault(sits.pop(), []).append([float(ratio[m]) for m in methods])
    res["excluded_participants"] = excluded
    groups = {s: included[s] for s in SITUATIONS if s in included}
    n = sum(len(v) for v in groups.values())
    if len(methods) < 2:
        res["error"] = "needs at least 2 methods"
    elif len(groups) < 2:
        res["error"] = "needs participants in at least 2 situations"
    elif n - len(groups) < 1:
        res["error"] = "needs more participants than situations"
    if "error" in res:
        res["subjects"] = n
        return res
    out = stats.split_plot_anova(groups, methods)
    e = out.pop("effects")
    res.update(out)
    res["effects"] = {"situation": e["between"],
                      "participants_within_situation": e["subjects_within_between"],
                      "method": e["within"], "method_x_situation": e["interaction"],
                      "method_x_participants_within_situation": e["within_x_subjects"],
                      "total": e["total"]}
    return res


def paper_style_between(cells):
    """The paper reports F(3,176) for 192 interactions: a two-way ANOVA that treats every
    participant x method ratio as independent (statsmodels: OLS, type II sums of squares).
    Given for comparison only (it ignores that the four methods were measured on the same
    participants)."""
    res = {"design": "two-way between-subjects ANOVA (as the paper's degrees of freedom imply)"}
    if cells["method"].nunique() < 2 or cells["situation"].nunique() < 2:
        res["error"] = "needs at least 2 methods and 2 situations"
        return res
    try:
        import statsmodels.formula.api as smf
        from statsmodels.stats.anova import anova_lm
        df = cells[["method", "situation", "ratio"]]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            model = smf.ols("ratio ~ C(method) * C(situation)", data=df).fit()
            if model.df_resid <= 0:
                res["error"] = "no residual degrees of freedom"
                return res
            table = anova_lm(model, typ=2)
        ss_total = float(((df["ratio"] - df["ratio"].mean()) ** 2).sum())
        names = {"C(method)": "method", "C(situation)": "situation",
                 "C(method):C(situation)": "method_x_situation", "Residual": "residual"}
        eff = {}
        for idx, row in table.iterrows():
            key = names.get(idx, idx)
            d = {"SS": float(row["sum_sq"]), "df": float(row["df"])}
            if key != "residual":
                F = row["F"]
                d["F"] = float(F) if np.isfinite(F) else None
                d["p"] = float(row["PR(>F)"]) if np.isfinite(row["PR(>F)"]) else None
                d["eta2"] = d["SS"] / ss_total if ss_total > 0 else None
            eff[key] = d
        res["effects"] = eff
    except Exception as e:  # a rank-deficient design (empty cells) is reported, not fatal
        res["error"] = f"not computable: {e}"
    return res


def method_tests(wide, methods):
    """Paired t-tests between every pair of methods over the participants (rows of `wide`,
    one column per method) who have both, Bonferroni-corrected as one family."""
    wide = wide.reindex(columns=methods)
    tests = []
    for a, b in stats.pairs(methods):
        both = wide[[a, b]].dropna()
        t = stats.paired_t(both[a], both[b])
        t.update(a=a, b=b)
        tests.append(t)
    return stats.bonferroni(tests)


def pairwise(cells, methods):
    """§6.6: Bonferroni-corrected paired t-tests between methods (over all participants, and in
    each situation), and between situations for each method (Welch t-tests, the participants
    being different people). Each family is corrected for its own number of pairs."""
    # Each participant's ratio per method, over every situation of theirs.
    overall = cells.pivot_table(index="participant", columns="method", values="ratio",
                                aggfunc="mean")
    res = {"test": "paired t (methods), Welch t (situations); Bonferroni: p x pairs in family",
           "methods_overall": method_tests(overall, methods), "methods_by_situation": {},
           "situations_by_method": {}}
    for s in SITUATIONS:
        here = cells[cells["situation"] == s]
        if len(here):
            wide = here.pivot(index="participant", columns="method", values="ratio")
            res["methods_by_situation"][s] = method_tests(wide, methods)
    for m in methods:
        by_s = {s: g["ratio"] for s, g in cells[cells["method"] == m].groupby("situation")}
        present = [s for s in SITUATIONS if s in by_s]
        if len(present) < 2:
            continue
        tests = []
        for a, b in stats.pairs(present):
            t = stats.welch_t(by_s[a], by_s[b])
            t.update(a=a, b=b)
            tests.append(t)
        res["situations_by_method"][m] = stats.bonferroni(tests)
    return res
