"""ε (Eq. 6) and its four parts as bars, one bar per reasoner in each group, beside what the paper
reports for BLIP + GPT-4 on its own runs (Section IV; it gives no ε_lat)."""

from __future__ import annotations

from matplotlib.artist import Artist
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from services.reasoner.evaluation.figures.style import new_figure, reasoner_look
from services.reasoner.evaluation.results import Run

PARTS = (
    ("hazard_accuracy", "ε_det\ndetection"),
    ("message_alignment", "ε_msg\nmessage alignment"),
    ("coordination", "ε_coord\ncoordination"),
    ("latency_compliance", "ε_lat\nlatency compliance"),
    ("epsilon", "ε\nEq. 6"),
)
PAPER = {"hazard_accuracy": 0.80, "message_alignment": 0.82, "coordination": 1.00, "epsilon": 0.81}


def draw(runs: list[Run]) -> Figure:
    fig = new_figure(9.0, 4.8)
    ax = fig.subplots()
    width = 0.8 / len(runs)
    for i, run in enumerate(runs):
        look = reasoner_look(i)
        xs = [g - 0.4 + width * (i + 0.5) for g in range(len(PARTS))]
        values = [float(run.summary[key]) for key, _ in PARTS]
        bars = ax.bar(xs, values, width * 0.92, color=look.colour, hatch=look.hatch, edgecolor="black",
                      linewidth=0.7, label=run.reasoner, zorder=2)
        ax.bar_label(bars, [f"{v:g}" for v in values], padding=2, fontsize=9)  # as in the JSON line
    for g, (key, _) in enumerate(PARTS):
        if key in PAPER:
            ax.plot([g - 0.45, g + 0.45], [PAPER[key]] * 2, color="black", linewidth=2, linestyle=(0, (4, 2)),
                    zorder=3)
    labels = [label for _, label in PARTS]
    if not all(run.pipeline for run in runs):  # in process, T_total is the reasoning stage alone
        labels[3] = "ε_lat\nreasoning only"
    ax.set_xticks(range(len(PARTS)), labels)
    ax.set_ylim(0, 1.12)
    ax.set_yticks([0, 0.2, 0.4, 0.6, 0.8, 1.0])
    ax.set_ylabel("score, 0 to 1 (higher is better)")
    ax.axvline(3.5, color="#999999", linewidth=0.8)
    ax.grid(axis="y", color="#DDDDDD", zorder=0)
    handles: list[Artist] = [Patch(facecolor=reasoner_look(i).colour, hatch=reasoner_look(i).hatch, edgecolor="black",
                     label=run.reasoner) for i, run in enumerate(runs)]
    handles.append(Line2D([], [], color="black", linewidth=2, linestyle=(0, (4, 2)),
                          label="paper, BLIP + GPT-4 (its own 60+ runs)"))
    fig.legend(handles=handles, loc="outside upper center", ncol=len(handles), frameon=False)
    return fig
