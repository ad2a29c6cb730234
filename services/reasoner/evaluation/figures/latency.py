"""The latency budget (Eq. 14) as measured through `sayso up` (`--pipeline`): per reasoner, the mean of
T_camera, T_heatmap, T_caption, T_llm and T_comm stacked, the p95 of T_total marked, against T_max.

Two panels: the stages at a scale where they can be read, and the same bars against T_max to scale.
A stage that did not run (T_caption with captions supplied) is said in the legend, not drawn.
"""

from __future__ import annotations

from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from services.reasoner.evaluation.figures.style import STAGES, new_figure
from services.reasoner.evaluation.results import Run


def _stack(ax: Axes, runs: list[Run]) -> None:
    for y, run in enumerate(runs):
        left = 0.0
        for stage, look in STAGES.items():
            figures = run.summary["stage_latency"].get(stage)
            if not figures:
                continue
            width = float(figures["mean_s"])
            ax.barh(y, width, left=left, height=0.55, color=look.colour, hatch=look.hatch, edgecolor="black",
                    linewidth=0.6, zorder=2)
            left += width
        total = run.summary["stage_latency"].get("total_s")
        if total:
            ax.plot([total["p95_s"]], [y], marker="D", color="black", markersize=7, linestyle="none", zorder=3)


def _unit(seconds: float) -> tuple[float, str]:
    return (1000.0, "ms") if seconds < 2.0 else (1.0, "s")


def draw(runs: list[Run], t_max_s: float) -> Figure:
    fig = new_figure(10.0, 1.3 * len(runs) + 2.6)
    near, whole = fig.subplots(1, 2, sharey=True, width_ratios=(3, 2))
    _stack(near, runs)
    _stack(whole, runs)
    widest = max((float(run.summary["stage_latency"].get("total_s", {}).get("p95_s", 0.0)) for run in runs),
                 default=0.0)
    widest = max(widest, max(sum(float(f["mean_s"]) for s, f in run.summary["stage_latency"].items()
                                 if s in STAGES) for run in runs))
    scale, unit = _unit(widest)
    near.set_xlim(0, widest * 1.15 or 1.0)
    near.xaxis.set_major_formatter(lambda v, _: f"{v * scale:g}")
    near.set_xlabel(f"time from capture ({unit}), mean per stage")
    near.set_title("the stages, readable", loc="left")
    near.set_yticks(range(len(runs)), [run.reasoner for run in runs])
    near.invert_yaxis()
    whole.set_xlim(0, t_max_s * 1.08)
    whole.axvline(t_max_s, color="black", linewidth=2, zorder=3)
    whole.text(t_max_s, -0.4, f"T_max = {t_max_s:g} s ", ha="right", va="top", fontsize=10,
               bbox={"facecolor": "white", "edgecolor": "none", "pad": 1})
    whole.set_xlabel("time from capture (s), to scale")
    for y, run in enumerate(runs):
        total = run.summary["stage_latency"].get("total_s")
        if total:
            share = float(total["mean_s"]) / t_max_s
            whole.text(float(total["p95_s"]) + t_max_s * 0.02, y, f"mean T_total {float(total['mean_s']):.3g} s "
                       f"= {share:.1%} of T_max", va="center", fontsize=9)
    whole.set_title("against T_max", loc="left")
    for ax in (near, whole):
        ax.grid(axis="x", color="#DDDDDD", zorder=0)
    ran = {s for run in runs for s in run.summary["stage_latency"]}
    handles: list[Artist] = [
        Patch(facecolor=look.colour if stage in ran else "white", hatch=look.hatch, edgecolor="black",
              label=look.label if stage in ran else f"{look.label}: did not run")
        for stage, look in STAGES.items()]
    handles.append(Line2D([], [], marker="D", color="black", linestyle="none", label="p95 of T_total"))
    fig.legend(handles=handles, loc="outside lower center", ncol=3, frameon=False)
    return fig
