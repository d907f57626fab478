"""The statistical tests, on plain numbers: descriptive summaries, the split-plot (mixed) ANOVA,
the one-way ANOVA, t-tests and the Bonferroni correction.

scipy and statsmodels do the work where they have the test: `scipy.stats.f_oneway`,
`ttest_rel`, `ttest_ind` and the F distribution, `statsmodels.stats.multitest.multipletests`.
The split-plot ANOVA (one between and one within factor, with Greenhouse-Geisser ε and η²) is
worked out here: neither scipy nor statsmodels has it (statsmodels' AnovaRM takes within factors
only and gives no sums of squares, which η² needs); the tests check it against statsmodels.

A result that has no value (an SD of one number, an F without error variance) is None, so the
JSON report says null rather than NaN or infinity.
"""

import itertools
import math
import warnings

import numpy as np
import pandas as pd
from scipy import stats as sps
from statsmodels.stats.multitest import multipletests


def tiny(x, scale):
    """Whether x is zero up to rounding, relative to `scale` (at least 1)."""
    return abs(x) <= 1e-12 * max(1.0, abs(scale))


def value(x):
    """A numpy or pandas scalar as a float, None for NaN (pandas' "no value")."""
    return None if x is None or pd.isna(x) else float(x)


def summary(values):
    """mean, sample SD and sample variance (n − 1) and n of `values`: None where there are too
    few values (no mean of nothing, no SD of one value)."""
    s = pd.Series(values, dtype=float)
    return {"mean": value(s.mean()), "sd": value(s.std(ddof=1)), "var": value(s.var(ddof=1)),
            "n": int(s.count())}


def pairs(levels):
    """Every pair of `levels`, in order: (a, b), (a, c), …, (b, c), …"""
    return list(itertools.combinations(levels, 2))


# ------------------------------------------------------------------------------------------------
# Analyses of variance


def f_test(ss, df, ss_err, df_err, scale):
    """F, p for an effect over its error term; None where the error term has no variance or no
    degrees of freedom (e.g. 0/1 data that never varies inside a cell)."""
    if df <= 0 or df_err <= 0 or tiny(ss_err, scale):
        return None, None
    F = (ss / df) / (ss_err / df_err)
    return float(F), float(sps.f.sf(F, df, df_err))


def gg_epsilon(blocks):
    """Greenhouse-Geisser epsilon of the within factor from the covariance matrix pooled over
    the between groups (each block's rows are subjects, columns the within levels)."""
    b = blocks[0].shape[1]
    dof = sum(Y.shape[0] - 1 for Y in blocks)
    if b < 3 or dof <= 0:
        return 1.0 if b == 2 else None
    S = sum((Y - Y.mean(0)).T @ (Y - Y.mean(0)) for Y in blocks) / dof
    # Orthonormal (normalised Helmert) contrasts.
    C = np.zeros((b - 1, b))
    for k in range(1, b):
        C[k - 1, :k] = 1.0
        C[k - 1, k] = -k
        C[k - 1] /= math.sqrt(k * (k + 1))
    M = C @ S @ C.T
    den = (b - 1) * np.trace(M @ M)
    if tiny(den, 1.0):
        return None
    eps = float(np.trace(M) ** 2 / den)
    return min(1.0, max(1.0 / (b - 1), eps))


def split_plot_anova(groups, levels):
    """Mixed-design (split-plot) ANOVA, A x (B x S): one between factor A (the keys of `groups`,
    subjects nested in it), one within factor B (`levels`, the columns). groups maps each A level
    to an (n_j x b) array, one row per subject, complete data. With one group it is the one-way
    repeated-measures ANOVA. Sums of squares (Kirk; Keppel & Wickens ch. 19):
      SS_A     = b Σ_j n_j (Ȳ_j − Ȳ)²             df a−1
      SS_S/A   = b Σ_i (Ȳ_i − Ȳ)² − SS_A          df N−a     (error for A)
      SS_B     = N Σ_k (Ȳ_k − Ȳ)²                 df b−1
      SS_AB    = Σ_jk n_j (Ȳ_jk − Ȳ)² − SS_A − SS_B   df (a−1)(b−1)
      SS_BxS/A = SS_total − the above             df (N−a)(b−1)   (error for B and AB)
    η² = SS_effect / SS_total; partial η² = SS_effect / (SS_effect + SS_its_error)."""
    names = list(groups)
    blocks = [np.array(groups[g], dtype=float, order="C") for g in names]
    Y = np.vstack(blocks)
    N, b = Y.shape
    a = len(blocks)
    gm = Y.mean()
    ss_total = float(((Y - gm) ** 2).sum())
    ss_subjects = float(b * ((Y.mean(1) - gm) ** 2).sum())
    ss_a = float(b * sum(B.shape[0] * (B.mean() - gm) ** 2 for B in blocks))
    ss_sa = ss_subjects - ss_a
    ss_b = float(N * ((Y.mean(0) - gm) ** 2).sum())
    ss_cells = float(sum(B.shape[0] * ((B.mean(0) - gm) ** 2).sum() for B in blocks))
    ss_ab = ss_cells - ss_a - ss_b
    ss_e = ss_total - ss_subjects - ss_b - ss_ab

    def clean(x):  # a difference of sums that is zero but for rounding (possibly below zero)
        return 0.0 if tiny(x, ss_total) else x

    ss_sa, ss_ab, ss_e = clean(ss_sa), clean(ss_ab), clean(ss_e)
    df_a, df_sa, df_b = a - 1, N - a, b - 1
    df_ab, df_e = (a - 1) * (b - 1), (N - a) * (b - 1)
    eps = gg_epsilon(blocks)

    def effect(ss, df, ss_err, df_err, within):
        F, p = f_test(ss, df, ss_err, df_err, ss_total)
        out = {"SS": ss, "df": df, "MS": ss / df if df else None, "F": F, "df_error": df_err,
               "p": p,
               "eta2": ss / ss_total if not tiny(ss_total, 1.0) else None,
               "partial_eta2": (ss / (ss + ss_err)) if not tiny(ss + ss_err, 1.0) else None}
        if within:
            out["gg_epsilon"] = eps
            out["p_gg"] = (float(sps.f.sf(F, df * eps, df_err * eps))
                           if F is not None and eps is not None else None)
        return out

    def error(ss, df):
        return {"SS": ss, "df": df, "MS": ss / df if df else None}

    eff = {}
    if a > 1:
        eff["between"] = effect(ss_a, df_a, ss_sa, df_sa, False)
        eff["subjects_within_between"] = error(ss_sa, df_sa)
    else:
        eff["subjects"] = error(ss_sa, df_sa)
    eff["within"] = effect(ss_b, df_b, ss_e, df_e, True)
    if a > 1:
        eff["interaction"] = effect(ss_ab, df_ab, ss_e, df_e, True)
    eff["within_x_subjects"] = error(ss_e, df_e)
    eff["total"] = {"SS": ss_total, "df": N * b - 1}
    return {"subjects": N, "levels": {"between": names, "within": list(levels)},
            "effects": eff}


def oneway_anova(samples):
    """One-way between-groups ANOVA of the samples (one per group): F and p from
    scipy.stats.f_oneway, df, η² = SS_between / SS_total and the group sizes. F and p are None
    where no sample varies (scipy would give an infinite F) or there is no error df."""
    xs = [np.asarray(x, dtype=float) for x in samples]
    allx = np.concatenate(xs)
    gm = allx.mean()
    ss_t = float(((allx - gm) ** 2).sum())
    ss_b = float(sum(len(x) * (x.mean() - gm) ** 2 for x in xs))
    ss_w = ss_t - ss_b
    df_b, df_w = len(xs) - 1, len(allx) - len(xs)
    if df_b <= 0 or df_w <= 0 or tiny(ss_w, ss_t):
        F = p = None
    else:
        F, p = (float(v) for v in sps.f_oneway(*xs))
    return {"F": F, "df": [df_b, df_w], "p": p,
            "eta2": ss_b / ss_t if not tiny(ss_t, 1.0) else None, "n": [len(x) for x in xs]}


# ------------------------------------------------------------------------------------------------
# t-tests and the correction for multiple comparisons


def paired_t(x, y):
    """Paired t-test of x − y (scipy.stats.ttest_rel). Degenerate cases (every difference the
    same) are named rather than given an infinite t."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    d = x - y
    n = len(d)
    out = {"n": n, "mean_diff": float(d.mean()) if n else None, "t": None, "df": n - 1,
           "p": None}
    if n < 2:
        out["note"] = "fewer than 2 pairs"
        return out
    if tiny(float(d.std(ddof=1)), 1.0):
        if tiny(float(d.mean()), 1.0):
            out.update(t=0.0, p=1.0, note="identical")
        else:
            out["note"] = "every difference the same (t undefined)"
        return out
    with warnings.catch_warnings():  # near-constant 0/1 data: scipy warns, the result stands
        warnings.simplefilter("ignore")
        t, p = sps.ttest_rel(x, y)
    out.update(t=float(t), p=float(p))
    return out


def welch_t(x, y):
    """Welch's t-test of two independent samples (scipy.stats.ttest_ind, unequal variances),
    degenerate cases named as in paired_t."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    out = {"n": [len(x), len(y)], "mean_diff": float(x.mean() - y.mean()) if len(x) and len(y)
           else None, "t": None, "p": None}
    if len(x) < 2 or len(y) < 2:
        out["note"] = "fewer than 2 participants in a group"
        return out
    if tiny(float(x.var(ddof=1) + y.var(ddof=1)), 1.0):
        if tiny(out["mean_diff"], 1.0):
            out.update(t=0.0, p=1.0, note="identical")
        else:
            out["note"] = "no variance in either group (t undefined)"
        return out
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t, p = sps.ttest_ind(x, y, equal_var=False)
    out.update(t=float(t), p=float(p))
    return out


def bonferroni(tests):
    """Adds p_bonferroni and comparisons to each test of one family (in place; returns them).
    The family's size is every test in it, those without a p (a degenerate pair) included:
    they enter multipletests as NaN, which counts them and leaves their corrected p empty."""
    if tests:
        p = np.array([np.nan if t["p"] is None else t["p"] for t in tests], dtype=float)
        corrected = multipletests(p, method="bonferroni")[1]
        for t, pc in zip(tests, corrected):
            t["p_bonferroni"] = value(pc)
            t["comparisons"] = len(tests)
    return tests
