"""One look for every figure: Okabe–Ito colours (told apart with any common colour-vision deficiency),
and a marker and a hatch for each level and each reasoner, so nothing depends on colour alone."""

from __future__ import annotations

import io
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass

import matplotlib
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from shared.policy import Level

DPI = 110  # the page shows figures at up to 1000 px wide: 9 in × 110 dpi keeps text at its size


@dataclass(frozen=True)
class Look:
    colour: str
    marker: str
    hatch: str
    label: str = ""


LEVELS: dict[str, Look] = {
    "Low": Look("#0072B2", "o", "", "Low"),
    "Medium": Look("#E69F00", "s", "//", "Medium"),
    "High": Look("#D55E00", "^", "xx", "High"),
    # expectations that accept two levels
    "Low/Medium": Look("#56B4E9", "P", "..", "Low or Medium"),
    "Medium/High": Look("#CC79A7", "D", "\\\\", "Medium or High"),
    "Low/Medium/High": Look("#666666", "X", "++", "any level"),
    "Low/High": Look("#666666", "X", "++", "Low or High"),
}
# the bands of Eq. 8 behind the risk scores: light tints of the level colours
BAND_TINTS = {"Low": "#E3EEF7", "Medium": "#FBEFD9", "High": "#F9E1D6"}
_REASONERS = (
    Look("#009E73", "o", ""), Look("#CC79A7", "s", "///"), Look("#0072B2", "D", "..."),
    Look("#E69F00", "v", "xxx"), Look("#555555", "P", "\\\\\\"),
)
# Eq. 14's terms, each with its own colour and hatch
STAGES: dict[str, Look] = {
    "camera_s": Look("#56B4E9", "", "", "T_camera (decode)"),
    "heatmap_s": Look("#009E73", "", "//", "T_heatmap (Grad-CAM)"),
    "caption_s": Look("#F0E442", "", "..", "T_caption (BLIP)"),
    "llm_s": Look("#D55E00", "", "xx", "T_llm (reasoner)"),
    "comm_s": Look("#CC79A7", "", "\\\\", "T_comm (first delivery)"),
}


def expected_key(levels: Sequence[str]) -> str:
    """'Medium/High' for an expectation that accepts both, in rank order."""
    ranked = sorted({Level(x) for x in levels}, key=lambda x: x.rank)
    return "/".join(x.value for x in ranked)


def reasoner_look(index: int) -> Look:
    return _REASONERS[index % len(_REASONERS)]


@contextmanager
def theme() -> Iterator[None]:
    with matplotlib.rc_context({
        "font.size": 11, "axes.titlesize": 12, "axes.labelsize": 11, "legend.fontsize": 10,
        "xtick.labelsize": 10, "ytick.labelsize": 10, "axes.spines.top": False, "axes.spines.right": False,
        "hatch.linewidth": 0.8,
    }):
        yield


def new_figure(width_in: float, height_in: float) -> Figure:
    fig = Figure(figsize=(width_in, height_in), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def png(fig: Figure) -> bytes:
    """The figure as PNG bytes, the same for the same input (no software or date stamp)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()
