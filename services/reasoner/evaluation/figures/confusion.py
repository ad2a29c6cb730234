"""Criticality, expected × got, one matrix per reasoner. Under-escalations (got lower than expected)
sit below the diagonal, hatched one way; over-escalations above it, hatched the other.

A row that accepts several levels is counted at the accepted level nearest to what it got: on the
diagonal when it got one of them, else as the smallest error it made. So the High → Low cell counts
exactly the JSON line's under_escalations, and Low → High its over_escalations.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Patch, Rectangle

from services.reasoner.evaluation.figures.style import new_figure
from services.reasoner.evaluation.results import Row, Run
from shared.policy import Level

ORDER = (Level.LOW, Level.MEDIUM, Level.HIGH)


def expected_cell(expected: Sequence[str], got: Level) -> Level:
    """The accepted level a row is counted at: `got` itself when accepted, else the nearest (the
    higher on a tie, the safer reading)."""
    accepted = [Level(x) for x in expected]
    if got in accepted:
        return got
    return min(accepted, key=lambda x: (abs(x.rank - got.rank), -x.rank))


def counts(rows: list[Row]) -> np.ndarray:
    """3 × 3 counts, [expected][got], in ORDER; rows without a decision are left out."""
    matrix = np.zeros((3, 3), dtype=int)
    for r in rows:
        if "error" in r:
            continue
        got = Level(r["criticality"])
        matrix[ORDER.index(expected_cell(r["expected"]["criticality"], got))][ORDER.index(got)] += 1
    return matrix


def draw(runs: list[Run]) -> Figure:
    fig = new_figure(max(6.0, 4.2 * len(runs) + 0.6), 5.2)
    axes = fig.subplots(1, len(runs), squeeze=False)[0]
    for ax, run in zip(axes, runs, strict=True):
        matrix = counts(run.rows)
        peak = max(1, int(matrix.max()))
        ax.imshow(matrix, cmap="Greys", vmin=0, vmax=peak * 1.6, origin="upper")
        for i in range(3):
            for j in range(3):
                if i != j:  # under (got lower: j < i) and over (j > i) are hatched apart
                    ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="#333333",
                                           hatch="////" if j < i else "\\\\\\\\", linewidth=0))
                value = int(matrix[i][j])
                ax.text(j, i, str(value), ha="center", va="center", fontsize=15,
                        fontweight="bold" if value else "normal", color="black",
                        bbox={"boxstyle": "round,pad=0.25", "facecolor": "white", "edgecolor": "none"})
        for i, j in ((2, 0), (0, 2)):  # the cells the JSON line counts
            ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="black", linewidth=2.5))
        ax.set_xticks(range(3), [x.value for x in ORDER])
        ax.set_yticks(range(3), [x.value for x in ORDER])
        ax.set_xlabel("got (final k)")
        ax.set_ylabel("expected")
        ax.tick_params(length=0)
        for side in ax.spines.values():
            side.set_visible(False)
        right = int(np.trace(matrix))
        errors = sum("error" in r for r in run.rows)
        title = f"{run.reasoner}: {right} of {len(run.rows)} right"
        ax.set_title(title + (f" ({errors} without a decision)" if errors else ""))
    fig.legend(handles=[Patch(facecolor="white", edgecolor="#333333", hatch="////",
                              label="under: got a lower level than expected"),
                        Patch(facecolor="white", edgecolor="#333333", hatch="\\\\\\\\",
                              label="over: got a higher level than expected"),
                        Patch(facecolor="white", edgecolor="black", linewidth=2.5,
                              label="High → Low, Low → High: the JSON line's under- and over-escalations")],
               loc="outside lower center", ncol=1, frameon=False)
    return fig
