"""The latency budget (Eq. 14) as measured through `sayso up` (`--pipeline`), in two panels:

- per stage (T_camera, T_heatmap, T_caption, T_llm, T_comm, and T_total), one bar per reasoner with
  its mean and a whisker to its p95, on a log scale, so a 1 ms stage and a 5 s one both read;
- per reasoner, the stages' means stacked into T_total against T_max, to scale: the budget itself.

A stage that did not run (T_caption with captions supplied; T_heatmap without Grad-CAM weights) is
said on its axis label and in the legend, not drawn.
"""

from __future__ import annotations

from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from matplotlib.ticker import FuncFormatter

from services.reasoner.evaluation.figures.style import STAGES, new_figure, reasoner_look
from services.reasoner.evaluation.results import Run

ROWS = (*STAGES, "total_s")


def _tick(value: float, _: object = None) -> str:
    return f"{value * 1000:g} ms" if value < 1 else f"{value:g} s"


def _ms(value: float) -> str:
    """Three significant figures, in ms below a second."""
    return f"{value * 1000:.3g} ms" if value < 1 else f"{value:.3g} s"


def _per_stage(ax: Axes, runs: list[Run]) -> None:
    height = 0.8 / len(runs)
    lowest = min((float(f["mean_s"]) for run in runs for f in run.summary["stage_latency"].values()
                  if float(f["mean_s"]) > 0), default=1e-3)
    for i, run in enumerate(runs):
        look = reasoner_look(i)
        for y, stage in enumerate(ROWS):
            figures = run.summary["stage_latency"].get(stage)
            if not figures:
                continue
            mean, p95 = max(float(figures["mean_s"]), lowest / 2), float(figures["p95_s"])
            centre = y - 0.4 + height * (i + 0.5)
            ax.barh(centre, mean, height * 0.9, color=look.colour, hatch=look.hatch, edgecolor="black",
                    linewidth=0.6, zorder=2)
            ax.plot([mean, max(mean, p95)], [centre, centre], color="black", linewidth=1.2, zorder=3)
            ax.plot([max(mean, p95)], [centre], marker="|", color="black", markersize=9, zorder=3)
    ran = {s for run in runs for s in run.summary["stage_latency"]}
    names = {**{s: look.label for s, look in STAGES.items()}, "total_s": "T_total (Eq. 14)"}
    ax.set_yticks(range(len(ROWS)), [names[s] if s in ran else f"{names[s]}\n(did not run)" for s in ROWS])
    ax.invert_yaxis()
    ax.set_xscale("log")
    ax.set_xlim(lowest / 4, None)
    ax.xaxis.set_major_formatter(FuncFormatter(_tick))
    ax.set_xlabel("mean per stage, whisker to the p95 (log scale)")
    ax.grid(axis="x", color="#DDDDDD", zorder=0)
    ax.set_title("each stage", loc="left")


def _budget(ax: Axes, runs: list[Run], t_max_s: float) -> None:
    for y, run in enumerate(runs):
        left = 0.0
        for stage, look in STAGES.items():
            figures = run.summary["stage_latency"].get(stage)
            if figures:
                ax.barh(y, float(figures["mean_s"]), left=left, height=0.5, color=look.colour, hatch=look.hatch,
                        edgecolor="black", linewidth=0.5, zorder=2)
                left += float(figures["mean_s"])
        total = run.summary["stage_latency"].get("total_s")
        if total:
            ax.text(t_max_s * 0.97, y - 0.3, f"mean {_ms(float(total['mean_s']))}, p95 {_ms(float(total['p95_s']))}"
                    f" = {float(total['mean_s']) / t_max_s:.1%} of T_max", ha="right", va="bottom", fontsize=9)
    ax.axvline(t_max_s, color="black", linewidth=2, zorder=3)
    ax.text(t_max_s, len(runs) - 0.5, f"T_max = {t_max_s:g} s ", ha="right", va="bottom", fontsize=10)
    ax.set_xlim(0, t_max_s * 1.04)
    ax.set_ylim(len(runs) - 0.5, -0.7)
    ax.set_yticks(range(len(runs)), [run.reasoner for run in runs])
    ax.set_xlabel("T_total from capture (s), to scale")
    ax.grid(axis="x", color="#DDDDDD", zorder=0)
    ax.set_title("the budget: stages stacked against T_max", loc="left")


def draw(runs: list[Run], t_max_s: float) -> Figure:
    fig = new_figure(12.0, max(4.6, 0.55 * len(runs) * len(ROWS) * 0.45 + 2.6))
    stages, budget = fig.subplots(1, 2, width_ratios=(1.25, 1))
    _per_stage(stages, runs)
    _budget(budget, runs, t_max_s)
    # one legend under each panel: the reasoners' looks on the left, the stages' on the right
    reasoners: list[Artist] = [
        Patch(facecolor=reasoner_look(i).colour, hatch=reasoner_look(i).hatch, edgecolor="black", label=run.reasoner)
        for i, run in enumerate(runs)]
    stages.legend(handles=reasoners, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=min(5, len(runs)),
                  frameon=False, title="reasoner", title_fontsize=10)
    ran = {s for run in runs for s in run.summary["stage_latency"]}
    parts: list[Artist] = [Patch(facecolor=look.colour, hatch=look.hatch, edgecolor="black", label=look.label)
                           for stage, look in STAGES.items() if stage in ran]
    budget.legend(handles=parts, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, frameon=False,
                  title="stage (stacked)", title_fontsize=10)
    return fig
