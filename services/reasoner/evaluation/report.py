"""`sayso eval … --report DIR`: DIR/index.html, one self-contained page a person can read without the
JSON, and the PNG figures it shows, beside it (the page inlines them too, so it travels alone).

The page (`page.py`): the scores against the paper's, ε and its parts, the confusion matrix with every
under- and over-escalation listed with its caption and rationale, the risk scores against the bands,
the latency budget (with `--pipeline`), message quality per level, and the paper's Table III for the
first rows. Several reasoners are compared side by side in every figure and table. Figures are drawn
with matplotlib's Agg renderer (`figures/`); matplotlib comes with the `report` extra.
"""

from __future__ import annotations

import os
from pathlib import Path

from services.reasoner.evaluation.results import Run
from services.reasoner.evaluation.scenarios import EvalError

FIGURES = ("epsilon", "confusion", "risk", "latency", "messages")


def prepare_report_dir(directory: Path) -> None:
    """Before any scoring: matplotlib is there and DIR can be written, else a sentence that says how."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise EvalError("--report needs matplotlib: pip install 'sayso[report]' (or .[report] in a checkout)") from None
    if directory.exists() and not directory.is_dir():
        raise EvalError(f"--report {directory}: is a file; give a directory (it is created if missing)")
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise EvalError(f"--report {directory}: cannot create it ({exc.strerror or exc})") from None
    if not os.access(directory, os.W_OK | os.X_OK):
        raise EvalError(f"--report {directory}: not writable; give a directory you can write to")


def render_figures(runs: list[Run], t_max_s: float) -> dict[str, bytes]:
    """Every figure as PNG bytes; the latency budget only where `--pipeline` measured it."""
    from services.reasoner.evaluation.figures import confusion, epsilon, latency, messages, risk
    from services.reasoner.evaluation.figures.style import png, theme

    out: dict[str, bytes] = {}
    with theme():
        out["epsilon"] = png(epsilon.draw(runs))
        out["confusion"] = png(confusion.draw(runs))
        out["risk"] = png(risk.draw(runs))
        if all(run.pipeline for run in runs):
            out["latency"] = png(latency.draw(runs, t_max_s))
        out["messages"] = png(messages.draw(runs))
    return out


def write_report(directory: Path, runs: list[Run], source: Path, t_max_s: float) -> Path:
    """Write the figures and DIR/index.html; returns the page's path. A figure this report does not
    draw is removed if an earlier report left it, so the directory matches the page."""
    from services.reasoner.evaluation.page import render

    figures = render_figures(runs, t_max_s)
    for name in FIGURES:
        path = directory / f"{name}.png"
        if name in figures:
            path.write_bytes(figures[name])
        elif path.exists():
            path.unlink()
    page = directory / "index.html"
    page.write_text(render(runs, figures, source.name, t_max_s), encoding="utf-8")
    return page
