"""`rules`: the paper's stronger contextual baseline — lexicon + place + people → hazard and level.

Every detector (one per hazard, `detectors`) and every two-word reading (`situations`) looks at the
normalised caption and the place; the highest level found wins, ties going to the more dangerous
hazard (`HAZARD_ORDER`). That precedence is code; the words are data. Sign text is never read.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from functools import lru_cache

from services.reasoner.findings import Finding, to_assessment
from services.reasoner.rules import detectors as d
from services.reasoner.rules import safety_net
from services.reasoner.rules.context import Place, place_of
from services.reasoner.rules.situations import READINGS
from services.reasoner.rules.text import normalise
from services.reasoner.scene import SceneInput
from shared.contracts import Assessment, Context, Source
from shared.policy import Level

Detector = Callable[[str, Place], Finding | None]
Backstop = Callable[[SceneInput, str], Finding | None]  # (scene, normalised caption) → a raised finding

DETECTORS: tuple[Detector, ...] = (
    d.weapon, d.fire_smoke, d.person_down, d.distress, d.sharp_object, d.unattended_item, d.spill, d.obstruction,
    d.trash,
    *READINGS,  # two-word situations: a structure failing, a parcel ticking, a person at an edge, ...
)
HAZARD_ORDER = (  # ties break in this order: the more dangerous category names the hazard
    "weapon", "fire_smoke", "sharp_object", "person_down", "distress", "unattended_item", "spill",
    "obstruction", "trash", "none",
)
NO_CUE = "no hazard cue in the caption"


def best(findings: list[Finding]) -> Finding:
    """Highest level wins; ties go to the hazard listed first in HAZARD_ORDER ('none' last)."""
    if not findings:
        return Finding("none", Level.LOW, [NO_CUE], cue=False)
    return max(findings, key=best_key)


def best_key(f: Finding) -> tuple[int, bool, int, int]:
    return (f.level.rank, f.hazard != "none", -HAZARD_ORDER.index(f.hazard), f.concern)


def detect(text: str, place: Place) -> Finding:
    """The winning finding for a normalised caption in a place; a Low one goes past the safety net, which may
    lean it to Medium (a person in an abnormal state, something hazard-like near the vulnerable). A copy
    each call: callers may keep it."""
    found = _detect(text, place)
    return replace(found, reasons=list(found.reasons))


@lru_cache(maxsize=1024)
def _detect(text: str, place: Place) -> Finding:
    # POST /v1/assessments reads each caption twice, for admission (`triage_level`) and to answer; the
    # vocabulary is fixed at import, so the second reading is the first one's result.
    finding = best([f for detector in DETECTORS if (f := detector(text, place)) is not None])
    if finding.level is Level.LOW and (leaned := safety_net.lean(text, place)) is not None:
        return leaned
    return finding


def every_finding(text: str, place: Place) -> list[Finding]:
    """Every hazard a detector found above Low, one finding per hazard (its highest), best first: a scene
    may hold several (fire and a person on the floor). Copies: callers may keep them."""
    return [replace(f, reasons=list(f.reasons)) for f in _every(text, place)]


@lru_cache(maxsize=1024)
def _every(text: str, place: Place) -> tuple[Finding, ...]:
    found: dict[str, Finding] = {}
    for detector in DETECTORS:
        f = detector(text, place)
        if f is not None and f.hazard != "none" and f.level > Level.LOW:
            kept = found.get(f.hazard)
            found[f.hazard] = f if kept is None else best([kept, f])
    return tuple(sorted(found.values(), key=lambda f: best_key(f), reverse=True))


def find(scene: SceneInput) -> Finding:
    text = normalise(scene)
    return detect(text, place_of(scene.context, text))


class RulesReasoner:
    """Lexicon, place and people → hazard and level; templates for the message. No network, no model.

    Extension point: evidence beside the caption (the CAM classifier's object hints) joins in
    `find`, between normalising and choosing the best finding."""

    name = "rules"
    source = Source.RULES

    def __init__(self, backstop: Backstop | None = None) -> None:
        self.backstop = backstop  # may only raise a caption in which no detector found anything

    def find(self, scene: SceneInput) -> Finding:
        finding = find(scene)
        if self.backstop is not None and not finding.cue:
            raised = self.backstop(scene, normalise(scene))
            if raised is not None and raised.level.rank > finding.level.rank:
                return raised
        return finding

    def find_all(self, scene: SceneInput) -> list[Finding]:
        """The winning finding first, then every other hazard a detector found above Low (several hazards
        in one scene); just the winner when it is Low or no rule cue decided it."""
        first = self.find(scene)
        if not first.cue or first.level is Level.LOW:
            return [first]
        text = normalise(scene)
        return [first, *(f for f in every_finding(text, place_of(scene.context, text)) if f.hazard != first.hazard)]

    def assess(self, scene: SceneInput) -> Assessment:
        return to_assessment(self.find(scene), scene.context.zone, reasoner=self.name)


_PLAIN = RulesReasoner()


def triage(caption: str, context: Context) -> Assessment:
    """The rules triage of a caption in a context: no model, no network, about a millisecond.
    (`Engine.triage` is the same with the semantic backstop once its model has loaded.)"""
    return _PLAIN.assess(SceneInput.build(caption, context))
