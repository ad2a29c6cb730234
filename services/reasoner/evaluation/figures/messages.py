"""Message quality per level (issue 12, item 5): words per message and Flesch reading ease, every
delivered message a point (the mean a bar across them), and the shares that meet the register's
rules, each against its target: High ≤ 25 words with an instruction first, reading ease ≥ 70, a Low
message an inquiry."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.legend_handler import HandlerTuple
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from services.reasoner.evaluation.figures.style import new_figure, reasoner_look
from services.reasoner.evaluation.quality import HIGH_MAX_WORDS, MIN_READING_EASE, reading_ease, words
from services.reasoner.evaluation.results import Row, Run

LEVEL_NAMES = ("Low", "Medium", "High")
SHARES = (("High", "instruction_first", "High:\ninstruction first"),
          ("High", "within_25_words", "High:\n≤ 25 words"),
          ("Low", "inquiry", "Low:\nstays an inquiry"))


def delivered(rows: list[Row], level: str) -> list[str]:
    return [r["message"] for r in rows if "error" not in r and r["hazard_detected"] and r["criticality"] == level]


def _strip(ax: Axes, runs: list[Run], measure: Callable[[str], float]) -> None:
    """Per level, per reasoner: each message a point, spread evenly across its slot; the mean a bar."""
    slot = 0.8 / len(runs)
    for i, run in enumerate(runs):
        look = reasoner_look(i)
        for g, level in enumerate(LEVEL_NAMES):
            values = [measure(m) for m in delivered(run.rows, level)]
            if not values:
                continue
            centre = g - 0.4 + slot * (i + 0.5)
            spread = [centre + slot * 0.7 * ((k + 0.5) / len(values) - 0.5) for k in range(len(values))]
            ax.scatter(spread, values, marker=look.marker, s=22, color=look.colour, edgecolor="black",
                       linewidth=0.4, zorder=3, alpha=0.85)
            mean = sum(values) / len(values)
            ax.plot([centre - slot * 0.42, centre + slot * 0.42], [mean, mean], color="black", linewidth=2.2,
                    zorder=4)
    ax.set_xticks(range(len(LEVEL_NAMES)), LEVEL_NAMES)
    ax.set_xlim(-0.5, len(LEVEL_NAMES) - 0.5)
    ax.set_xlabel("final k of the message")
    ax.grid(axis="y", color="#DDDDDD", zorder=0)


def draw(runs: list[Run]) -> Figure:
    fig = new_figure(12.0, 4.4)
    count, ease, shares = fig.subplots(1, 3, width_ratios=(1, 1, 1.05))
    _strip(count, runs, lambda m: float(len(words(m))))
    count.plot([1.55, 2.5], [HIGH_MAX_WORDS] * 2, color="black", linestyle="--", linewidth=1.2)
    count.text(2.45, HIGH_MAX_WORDS + 0.6, f"High target ≤ {HIGH_MAX_WORDS}", ha="right", fontsize=9)
    count.set_ylabel("words per message")
    count.set_ylim(0, max(HIGH_MAX_WORDS + 6, count.get_ylim()[1]))
    count.set_title("length", loc="left")
    _strip(ease, runs, reading_ease)
    ease.axhline(MIN_READING_EASE, color="black", linestyle="--", linewidth=1.2)
    ease.text(-0.45, MIN_READING_EASE - 5, f"target ≥ {MIN_READING_EASE:g}", fontsize=9, va="top")
    ease.set_ylabel("Flesch reading ease (higher: plainer)")
    ease.set_ylim(min(40.0, ease.get_ylim()[0]), 121)
    ease.set_title("reading ease", loc="left")
    width = 0.8 / len(runs)
    for i, run in enumerate(runs):
        look = reasoner_look(i)
        quality = run.summary["message_quality"]
        xs, values = [], []
        for g, (level, key, _) in enumerate(SHARES):
            if key in quality.get(level, {}):
                xs.append(g - 0.4 + width * (i + 0.5))
                values.append(100 * float(quality[level][key]))
        bars = shares.bar(xs, values, width * 0.92, color=look.colour, hatch=look.hatch, edgecolor="black",
                          linewidth=0.7, zorder=2)
        shares.bar_label(bars, [f"{v:.0f}" for v in values], padding=2, fontsize=9)
    shares.axhline(100, color="black", linestyle="--", linewidth=1.2)
    shares.set_xticks(range(len(SHARES)), [label for _, _, label in SHARES])
    shares.set_ylim(0, 112)
    shares.set_ylabel("% of that level's messages (target 100)")
    shares.grid(axis="y", color="#DDDDDD", zorder=0)
    shares.set_title("register rules", loc="left")
    # a reasoner's legend entry shows both its bar (colour, hatch) and its points (marker)
    handles: list[Any] = [
        (Patch(facecolor=look.colour, hatch=look.hatch, edgecolor="black"),
         Line2D([], [], linestyle="none", marker=look.marker, markersize=7, color=look.colour,
                markeredgecolor="black"))
        for look in (reasoner_look(i) for i in range(len(runs)))]
    handles += [Line2D([], [], color="black", linewidth=2.2), Line2D([], [], color="black", linestyle="--")]
    labels = [run.reasoner for run in runs] + ["mean", "target"]
    fig.legend(handles, labels, loc="outside lower center", ncol=len(handles), frameon=False,
               handler_map={tuple: HandlerTuple(ndivide=None, pad=0.6)}, handlelength=3.2)
    return fig
