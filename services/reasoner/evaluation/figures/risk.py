"""Risk scores ρ per scenario against the bands of Eq. 8 (Low ρ < 5, Medium 5–8, High ≥ 8), marked
by the level the row expects: the paper's risk-classification figure, one panel per reasoner.

A miss (final k not among the expected levels) is ringed and named. k can sit above ρ's band (the
safety floor raises it, never lowers it), so a ring, not the band, says whether a row was right.
"""

from __future__ import annotations

import math

from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from services.reasoner.evaluation.figures.style import BAND_TINTS, LEVELS, expected_key, new_figure
from services.reasoner.evaluation.results import Run

BANDS = (("Low", 0.0, 5.0, "Low  ρ < 5"), ("Medium", 5.0, 8.0, "Medium  5 ≤ ρ < 8"), ("High", 8.0, 10.0, "High  ρ ≥ 8"))
LEGEND_ORDER = ("Low", "Low/Medium", "Medium", "Medium/High", "High", "Low/High", "Low/Medium/High")
MAX_NAMED_TICKS = 40  # beyond this many rows, every n-th id is written under the axis
MAX_NAMED_MISSES = 60  # beyond this many rows, misses are ringed but not named (the page lists them)


def draw(runs: list[Run]) -> Figure:
    n = len(runs[0].rows)
    width = min(16.0, max(9.0, 0.28 * n + 3.0))
    fig = new_figure(width, 2.9 * len(runs) + 1.2)
    axes = fig.subplots(len(runs), 1, sharex=True, squeeze=False)[:, 0]
    seen: dict[str, None] = {}
    any_failed = False
    top = 11.6 if n <= MAX_NAMED_MISSES else 10.4  # room above ρ = 10 for the names of misses
    for ax, run in zip(axes, runs, strict=True):
        for level, low, high, label in BANDS:
            ax.axhspan(low, top if level == "High" else high, color=BAND_TINTS[level], zorder=0)
            ax.text(1.005, (low + high) / 2, label, transform=ax.get_yaxis_transform(),
                    va="center", ha="left", fontsize=10)
        for edge in (5.0, 8.0):
            ax.axhline(edge, color="#555555", linewidth=0.8, linestyle="--", zorder=1)
        misses = failed = 0
        for x, r in enumerate(run.rows):
            if "error" in r:  # no ρ to draw: a cross on the axis, in the legend, and on the page's lists
                failed += 1
                ax.scatter([x], [0.35], marker="x", s=70, color="black", linewidth=2, zorder=4, clip_on=False)
                continue
            key = expected_key(r["expected"]["criticality"])
            look = LEVELS[key]
            seen[key] = None
            ax.scatter([x], [r["risk_score"]], marker=look.marker, s=60, color=look.colour, edgecolor="black",
                       linewidth=0.7, zorder=3)
            if not r["criticality_ok"]:
                misses += 1
                ax.scatter([x], [r["risk_score"]], marker="o", s=260, facecolor="none", edgecolor="black",
                           linewidth=1.6, zorder=4)
                if n > MAX_NAMED_MISSES:
                    continue
                lift = 11 if misses % 2 else 25  # neighbouring names alternate in height
                ax.annotate(f"{r['id']} → {r['criticality']}", (x, r["risk_score"]), xytext=(0, lift),
                            textcoords="offset points", ha="center", fontsize=9, zorder=5,
                            bbox={"boxstyle": "round,pad=0.15", "facecolor": "white", "edgecolor": "none",
                                  "alpha": 0.8})
        ax.set_ylim(0, top)
        ax.set_yticks([0, 2, 4, 5, 6, 8, 10])
        ax.spines["left"].set_bounds(0, 10)
        ax.set_ylabel("risk score ρ")
        ax.set_xlim(-0.7, n - 0.3)
        title = f"{run.reasoner}: {misses} of {n} scenarios got a level they do not expect"
        ax.set_title(title + (f", {failed} got no decision" if failed else ""), loc="left")
        any_failed = any_failed or failed > 0
    step = 1 if n <= MAX_NAMED_TICKS else math.ceil(n / MAX_NAMED_TICKS)
    ids = [r["id"] for r in runs[0].rows]
    axes[-1].set_xticks(range(0, n, step), ids[::step], rotation=90 if max(map(len, ids)) > 3 or n > 20 else 0)
    axes[-1].set_xlabel("scenario")
    handles = [Line2D([], [], linestyle="none", marker=LEVELS[k].marker, markersize=8, color=LEVELS[k].colour,
                      markeredgecolor="black", label=f"expected {LEVELS[k].label}")
               for k in LEGEND_ORDER if k in seen]
    handles.append(Line2D([], [], linestyle="none", marker="o", markersize=14, markerfacecolor="none",
                          markeredgecolor="black", label="miss: its final k (named) not expected"))
    if any_failed:
        handles.append(Line2D([], [], linestyle="none", marker="x", markersize=9, markeredgewidth=2, color="black",
                              label="no decision (no ρ)"))
    fig.legend(handles=handles, loc="outside upper center", ncol=3, frameon=False)
    return fig
