"""The backstop's thresholds by cross-validation (semantic/calibration.py): pure, no model needed."""

from __future__ import annotations

import pytest

from services.reasoner.semantic import calibration as cal
from services.reasoner.semantic.reasoner import BACKSTOP_FLOOR, BACKSTOP_HAZARDS, BACKSTOP_LEVELS, BACKSTOP_MARGIN
from shared.policy import Level


def ex(group: str, positive: bool, similarity: float, margin: float) -> cal.Example:
    return cal.Example(group, positive, similarity, margin)


def test_features_take_the_closest_wanted_description_and_its_margin_over_the_rest() -> None:
    labels = [("person_down", Level.HIGH), ("none", Level.LOW), ("spill", Level.MEDIUM), ("weapon", Level.HIGH)]
    sims = [0.50, 0.30, 0.62, 0.90]
    similarity, margin, index = cal.features(sims, labels, ("person_down", "spill"), (Level.MEDIUM, Level.HIGH))
    assert index == 2 and similarity == pytest.approx(0.62)
    assert margin == pytest.approx(0.62 - 0.90)  # the weapon description is a rival: it is not wanted
    assert cal.features(sims, labels, ("trash",), (Level.HIGH,)) == (0.0, 0.0, -1)


def test_choose_prefers_the_pair_that_raises_the_positives_and_not_the_negatives() -> None:
    examples = [ex("a", True, 0.70, 0.30), ex("a", True, 0.60, 0.20), ex("b", False, 0.65, 0.05),
                ex("b", False, 0.40, 0.30), ex("c", True, 0.55, 0.22)]
    t = cal.choose(examples, cost=20)
    assert cal.counts(examples, t) == (3, 0)
    assert t.margin > 0.05 and t.floor <= 0.55
    # ties go to the strictest pair: nothing is gained below 0.55 and 0.20
    assert (t.floor, t.margin) == (0.55, 0.2)


def test_a_cheap_false_raise_buys_recall_an_expensive_one_does_not() -> None:
    examples = [ex("a", True, 0.60, 0.10)] * 5 + [ex("a", False, 0.60, 0.10)]
    assert cal.counts(examples, cal.choose(examples, cost=1)) == (5, 1)
    assert cal.counts(examples, cal.choose(examples, cost=20)) == (0, 0)


def test_cross_validation_scores_each_file_with_thresholds_chosen_without_it() -> None:
    examples = [ex("a", True, 0.70, 0.30), ex("a", False, 0.45, 0.01), ex("b", True, 0.72, 0.25),
                ex("b", False, 0.50, 0.02), ex("c", True, 0.48, 0.18), ex("c", False, 0.75, 0.28)]
    folds = cal.cross_validate(examples, cost=20)
    assert [f.group for f in folds] == ["a", "b", "c"]
    by = {f.group: f for f in folds}
    for f in folds:
        others = [e for e in examples if e.group != f.group]
        assert f.chosen == cal.choose(others, cost=20)
    # c's negative looks like a positive to thresholds learned on a and b: held out, it is a false raise
    assert by["c"].false_raises == 1 and by["a"].false_raises == by["b"].false_raises == 0
    assert sum(f.positives for f in folds) == 3 and sum(f.negatives for f in folds) == 3


def test_the_shipped_backstop_can_be_what_the_calibration_chooses() -> None:
    """`sayso bench backstop` measures the shipped pair against the grid's choice (docs/reasoner.md); the pair
    must lie on the grid, and the backstop may raise only to Medium or High and never for a weapon."""
    assert BACKSTOP_FLOOR in cal.FLOORS and BACKSTOP_MARGIN in cal.MARGINS
    assert "weapon" not in BACKSTOP_HAZARDS and set(BACKSTOP_LEVELS) == {Level.MEDIUM, Level.HIGH}
