"""The backstop's thresholds, calibrated by cross-validation on the labelled regression files.

The backstop (`SemanticReasoner.backstop`) raises a caption no rule read to Medium when MiniLM finds it
close to a Medium or High description of a hazard (`BACKSTOP_HAZARDS`; weapons left out) and clearly
closer to it than to any other description. Two numbers decide "close" and "clearly": the similarity
floor and the margin over the best rival description. They are chosen here, not by hand:

- every labelled caption of `tests/reasoner/data/*.jsonl` (never a blind file before it is scored) is an
  example, as if no rule had read it: positive when its expected level admits Medium or High, negative
  when only Low is right;
- a pair (floor, margin) is scored by `true raises - COST * false raises` (a false Medium costs a person's
  check and an accuracy miss; COST = 20 keeps the backstop a conservative second opinion);
- leave-one-file-out: the pair is chosen on all files but one and scored on that one, for every file in
  turn (the cross-validated figures are what the backstop is expected to do on a file it never saw);
  the shipped pair is the one chosen on all files.

`sayso bench backstop` runs it with the real model and prints the figures; this module is pure (the
similarities in, the thresholds and counts out), so it is tested without a model.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from shared.policy import Level

COST = 20.0
FLOORS = tuple(round(0.40 + 0.01 * i, 2) for i in range(46))  # 0.40 .. 0.85
MARGINS = tuple(round(0.02 * i, 2) for i in range(21))  # 0.00 .. 0.40


@dataclass(frozen=True)
class Thresholds:
    floor: float
    margin: float


@dataclass(frozen=True)
class Example:
    """One labelled caption: its file (the cross-validation group), what is right for it, and its features."""

    group: str
    positive: bool  # Medium or High is an acceptable level: a raise to Medium is no error
    similarity: float  # to the closest description the backstop may raise to
    margin: float  # that similarity minus the closest other description's


def features(sims: Sequence[float], labels: Sequence[tuple[str, Level]], hazards: Iterable[str],
             levels: Iterable[Level]) -> tuple[float, float, int]:
    """(similarity, margin, index) of the closest description of one of `hazards` at one of `levels`."""
    hazards, levels = set(hazards), set(levels)
    wanted = [i for i, (h, level) in enumerate(labels) if h in hazards and level in levels]
    if not wanted:
        return 0.0, 0.0, -1
    best = max(wanted, key=lambda i: sims[i])
    rival = max((sims[i] for i in range(len(sims)) if i not in set(wanted)), default=0.0)
    return sims[best], sims[best] - rival, best


def raises(example: Example, t: Thresholds) -> bool:
    return example.similarity >= t.floor and example.margin >= t.margin


def counts(examples: Iterable[Example], t: Thresholds) -> tuple[int, int]:
    """(true raises, false raises) at `t`."""
    tp = fp = 0
    for e in examples:
        if raises(e, t):
            tp, fp = (tp + 1, fp) if e.positive else (tp, fp + 1)
    return tp, fp


def choose(examples: Sequence[Example], cost: float = COST, floors: Sequence[float] = FLOORS,
           margins: Sequence[float] = MARGINS) -> Thresholds:
    """The pair with the best utility; ties go to the stricter pair (higher floor, then higher margin)."""
    def key(pair: tuple[float, float]) -> tuple[float, float, float]:
        tp, fp = counts(examples, Thresholds(*pair))
        return tp - cost * fp, pair[0], pair[1]

    return Thresholds(*max(itertools.product(floors, margins), key=key))


@dataclass(frozen=True)
class Fold:
    group: str
    chosen: Thresholds
    true_raises: int
    false_raises: int
    positives: int
    negatives: int


def cross_validate(examples: Sequence[Example], cost: float = COST, floors: Sequence[float] = FLOORS,
                   margins: Sequence[float] = MARGINS) -> list[Fold]:
    """Leave one group (file) out: thresholds chosen on the others, counted on it."""
    folds = []
    for group in sorted({e.group for e in examples}):
        train = [e for e in examples if e.group != group]
        test = [e for e in examples if e.group == group]
        chosen = choose(train, cost, floors, margins)
        tp, fp = counts(test, chosen)
        folds.append(Fold(group, chosen, tp, fp, sum(e.positive for e in test), sum(not e.positive for e in test)))
    return folds
