"""`baseline`: the paper's object-level fixed priority. Object identity alone decides.

"knife" → High anywhere, "gun" → High even when it is a toy, a flame → High even on a cake.
It shares the lexicon's object terms with `rules` but reads none of the context around them —
exactly the failure mode (over-escalation, alarm fatigue) the paper's context-aware pipeline fixes.
"""

from __future__ import annotations

from services.reasoner.findings import Finding, to_assessment
from services.reasoner.rules import lexicon as lx
from services.reasoner.rules.reasoner import best
from services.reasoner.rules.text import normalise
from services.reasoner.scene import SceneInput
from shared.contracts import Assessment, Source
from shared.policy import Level

# Object → fixed priority, the way a detector-plus-table system assigns it.
_PRIORITY: tuple[tuple[str, Level, tuple[object, ...]], ...] = (
    ("weapon", Level.HIGH, (lx.FIREARM, lx.OTHER_WEAPON)),
    ("sharp_object", Level.HIGH, (lx.SHARP,)),
    ("fire_smoke", Level.HIGH, (lx.FIRE,)),
    ("distress", Level.HIGH, (lx.DISTRESS_SEVERE, lx.DISTRESS_MEDICAL)),
    ("spill", Level.MEDIUM, (lx.SPILL,)),
    ("obstruction", Level.MEDIUM, (lx.OBSTRUCTING, lx.STRUCTURAL)),
    ("trash", Level.LOW, (lx.TRASH,)),
)


def find(scene: SceneInput) -> Finding:
    t = normalise(scene)
    no_fire_names = lx.FIRE_NAMES.sub(" ", t)
    found: list[Finding] = []
    for hazard, level, patterns in _PRIORITY:
        text = no_fire_names if hazard == "fire_smoke" else t
        if any(p.search(text) for p in patterns):  # type: ignore[attr-defined]
            found.append(Finding(hazard, level, [f"object class {hazard} → fixed priority {level.value}"]))
    if lx.found(lx.PERSON, t) and (lx.found(lx.DOWN_STRONG, t) or lx.found(lx.DOWN_WEAK, t)):
        found.append(Finding("person_down", Level.HIGH, ["person in a lying posture → fixed priority High"]))
    if lx.found(lx.ITEM, t) and lx.found(lx.UNATTENDED, t):
        found.append(Finding("unattended_item", Level.MEDIUM, ["unattended item → fixed priority Medium"]))
    return best(found)


class BaselineReasoner:
    name = "baseline"
    source = Source.BASELINE

    def assess(self, scene: SceneInput) -> Assessment:
        return to_assessment(find(scene), scene.context.zone, reasoner=self.name)
