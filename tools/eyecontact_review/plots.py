"""The figures as PNG files: Figure 9 (success ratio per method and situation), Figure 10
(overall success ratio), with --compare-paper beside the paper's bars, and Figure 11 (the
questionnaire). matplotlib draws with its Agg backend (no display needed)."""

import numpy as np

from eyecontact_review.compare import compare_methods
from eyecontact_review.constants import SITUATIONS


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def figure9(rep, path):
    """Success ratio per method x situation, SD error bars (paper Figure 9). With the paper's
    values (--compare-paper) each method's bar stands beside the paper's, hatched."""
    if rep.get("paper"):
        return figure9_compare(rep, path)
    plt = _pyplot()
    methods = rep["methods"]
    fig, ax = plt.subplots(figsize=(7, 4), dpi=100)
    width = 0.8 / max(1, len(methods))
    x = np.arange(len(SITUATIONS))
    for i, m in enumerate(methods):
        # An empty cell draws nothing (NaN), an SD of one participant no error bar.
        means = [rep["success"][m][s]["mean"] for s in SITUATIONS]
        sds = [rep["success"][m][s]["sd"] for s in SITUATIONS]
        ax.bar(x + (i - (len(methods) - 1) / 2) * width,
               [np.nan if v is None else v for v in means], width,
               yerr=[0 if v is None else v for v in sds], capsize=3, label=m)
    ax.set_xticks(x, SITUATIONS)
    ax.set_ylabel("success ratio")
    ax.set_ylim(0, 1.45)
    ax.set_title("Success ratio per method and viewing situation (mean, SD)")
    if methods:
        ax.legend(ncol=len(methods), loc="upper center", frameon=False)
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)


def _style_legend(ax, methods, colors, paper_label, ncol_extra=2):
    """One legend: a colour per method, then "this study" (solid) and the paper (hatched)."""
    from matplotlib.patches import Patch
    handles = [Patch(facecolor=colors[m], label=m) for m in methods]
    handles += [Patch(facecolor="0.55", edgecolor="0.2", label="this study"),
                Patch(facecolor="white", edgecolor="0.2", hatch="///", label=paper_label)]
    ax.legend(handles=handles, ncol=len(methods) + ncol_extra, loc="upper center",
              frameon=False, fontsize=8, handlelength=1.5, columnspacing=1.0)


def figure9_compare(rep, path):
    plt = _pyplot()
    pp = rep["paper"]["table2"]
    methods = compare_methods(rep)
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    colors = {m: cycle[i % len(cycle)] for i, m in enumerate(methods)}
    fig, ax = plt.subplots(figsize=(9, 4.5), dpi=100)
    slot = 0.84 / max(1, len(methods))   # one method: its bar and the paper's
    width = slot / 2
    x = np.arange(len(SITUATIONS))
    for i, m in enumerate(methods):
        left = x + (i - (len(methods) - 1) / 2) * slot - width / 2
        ours = rep["success"].get(m)
        means = [ours[s]["mean"] if ours else None for s in SITUATIONS]
        sds = [ours[s]["sd"] if ours else None for s in SITUATIONS]
        ax.bar(left, [np.nan if v is None else v for v in means], width,
               yerr=[0 if v is None else v for v in sds], capsize=2, color=colors[m],
               edgecolor="0.2", linewidth=0.5, error_kw={"elinewidth": 0.8})
        if m in pp:
            ax.bar(left + width, [pp[m][s]["mean"] for s in SITUATIONS], width,
                   yerr=[pp[m][s]["sd"] for s in SITUATIONS], capsize=2, color="white",
                   edgecolor=colors[m], hatch="///", linewidth=0.8,
                   error_kw={"elinewidth": 0.8, "ecolor": "0.35"})
    ax.set_xticks(x, SITUATIONS)
    ax.set_ylabel("success ratio")
    ax.set_ylim(0, 1.5)
    ax.set_title("Success ratio per method and viewing situation (mean, SD): this study "
                 "and the paper")
    _style_legend(ax, methods, colors, "paper (Table 2)")
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)


def figure10(rep, path):
    """Overall success ratio per method (paper Figure 10); with --compare-paper beside the
    paper's."""
    if rep.get("paper"):
        return figure10_compare(rep, path)
    plt = _pyplot()
    methods = rep["methods"]
    fig, ax = plt.subplots(figsize=(5, 4), dpi=100)
    vals = [100 * rep["overall"][m] for m in methods]
    bars = ax.bar(methods, vals, color="tab:blue")
    for b_, v, m in zip(bars, vals, methods):
        d = rep["overall_detail"][m]
        ax.text(b_.get_x() + b_.get_width() / 2, v + 2, f"{v:.0f} %\n{d['successes']}/"
                f"{d['episodes']}", ha="center", va="bottom", fontsize=8)
    ax.set_ylim(0, 120)
    ax.set_ylabel("success ratio (%)")
    ax.set_title("Overall success ratio of capturing attention")
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)


def figure10_compare(rep, path):
    plt = _pyplot()
    pp = rep["paper"]["overall"]
    methods = compare_methods(rep)
    fig, ax = plt.subplots(figsize=(6, 4), dpi=100)
    x = np.arange(len(methods))
    width = 0.38
    for k, m in enumerate(methods):
        d = rep["overall_detail"].get(m)
        if d is not None:
            v = 100 * d["ratio"]
            ax.bar(x[k] - width / 2, v, width, color="tab:blue", edgecolor="0.2",
                   linewidth=0.5)
            ax.text(x[k] - width / 2, v + 2, f"{v:.0f} %\n{d['successes']}/{d['episodes']}",
                    ha="center", va="bottom", fontsize=7)
        if m in pp:
            v = 100 * pp[m]["ratio"]
            ax.bar(x[k] + width / 2, v, width, color="white", edgecolor="tab:blue",
                   hatch="///", linewidth=0.8)
            note = "\nfrom\nTable 2" if pp[m]["source"] == "from Table 2" else ""
            ax.text(x[k] + width / 2, v + 2, f"{v:.0f} %{note}", ha="center", va="bottom",
                    fontsize=7)
    from matplotlib.patches import Patch
    ax.legend(handles=[Patch(facecolor="tab:blue", edgecolor="0.2", label="this study"),
                       Patch(facecolor="white", edgecolor="tab:blue", hatch="///",
                             label="paper (Figure 10)")],
              ncol=2, loc="upper center", frameon=False, fontsize=8)
    ax.set_xticks(x, methods)
    ax.set_ylim(0, 135)
    ax.set_ylabel("success ratio (%)")
    ax.set_title("Overall success ratio: this study and the paper")
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)


def figure11(q, path):
    """Questionnaire means per item and method with SD error bars (paper Figure 11)."""
    plt = _pyplot()
    items, methods = q["items"], q["methods"]
    fig, ax = plt.subplots(figsize=(7, 4), dpi=100)
    width = 0.8 / max(1, len(methods))
    x = np.arange(len(items))
    for i, m in enumerate(methods):
        d = [q["table"][it][m] for it in items]
        ax.bar(x + (i - (len(methods) - 1) / 2) * width, [e["mean"] or 0 for e in d], width,
               yerr=[e["sd"] or 0 for e in d], capsize=3, label=m)
    ax.set_xticks(x, items)
    ax.set_ylim(0, q["likert"][1] + 1.5)
    ax.set_ylabel("score")
    ax.legend(ncol=len(methods), loc="upper center", frameon=False)
    ax.set_title("Questionnaire (mean, SD)")
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)
