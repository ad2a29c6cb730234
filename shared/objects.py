"""What the Grad-CAM classifier's ImageNet classes can hint at: object hints (`HeatmapSummary.objects`).

An ImageNet-1k classifier knows no "knife on the floor", but a few of its 1000 classes are objects a
hazard report cares about: a cleaver or a revolver, a bucket or a mop, a bin, a backpack. This table
maps those classes (by the first name of the label, as `heatmap_summary.objects` carries it) to the
hazard they hint at. It is shared because two stages read it: the reasoner (object-level evidence,
`services/reasoner/hints.py`) and perception (a queued frame with a dangerous hint is never superseded
by one without). A hint is a cue, never a finding: the classifier was not trained on hazards, and the
reasoner never lets a hint alone make a High.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from shared.contracts import ObjectHint

# A class counts as a hint from this probability on (ImageNet's 1000-way softmax spreads its mass:
# a clear photo of one object is often 0.3-0.9, a cluttered scene's top-1 0.1-0.3).
MIN_P = 0.2

# ImageNet class (first name of the label) → the hazard it hints at.
OBJECT_HAZARDS: dict[str, str] = {
    # weapons
    "revolver": "weapon",
    "rifle": "weapon",
    "assault rifle": "weapon",
    "bow": "weapon",
    "cannon": "weapon",
    "missile": "weapon",
    "projectile": "weapon",
    # blades and sharps
    "cleaver": "sharp_object",
    "letter opener": "sharp_object",
    "hatchet": "sharp_object",
    "chain saw": "sharp_object",
    "syringe": "sharp_object",
    # open flame
    "torch": "fire_smoke",
    "matchstick": "fire_smoke",
    "lighter": "fire_smoke",
    # wet floors
    "bucket": "spill",
    "swab": "spill",
    "water jug": "spill",
    # waste
    "ashcan": "trash",
    "plastic bag": "trash",
    "carton": "trash",
    # belongings left behind
    "backpack": "unattended_item",
    "mailbag": "unattended_item",
    "purse": "unattended_item",
    # things in the way
    "shopping cart": "obstruction",
    "barrow": "obstruction",
    "crate": "obstruction",
    # a person who may be down
    "stretcher": "person_down",
}

# How to say a class in a sentence where ImageNet's first name is obscure.
SPOKEN = {"swab": "mop", "ashcan": "bin", "barrow": "wheelbarrow", "chain saw": "chainsaw", "bow": "bow (weapon)"}

# Hints that, in a shared place and with no caption, are worth a person's look (a Medium "please verify").
DANGEROUS = frozenset({"weapon", "sharp_object"})


@dataclass(frozen=True)
class Hint:
    label: str
    p: float
    hazard: str

    @property
    def dangerous(self) -> bool:
        return self.hazard in DANGEROUS

    @property
    def spoken(self) -> str:
        return SPOKEN.get(self.label.lower(), self.label)

    def words(self) -> str:
        return f"{self.label} ({self.p:.2f})"


def hints(objects: Iterable[ObjectHint], min_p: float = MIN_P) -> list[Hint]:
    """The objects that hint at a hazard, most probable first."""
    found = [Hint(o.label, o.p, OBJECT_HAZARDS[o.label.lower()]) for o in objects
             if o.p >= min_p and o.label.lower() in OBJECT_HAZARDS]
    return sorted(found, key=lambda h: -h.p)


def dangerous(objects: Iterable[ObjectHint]) -> list[Hint]:
    return [h for h in hints(objects) if h.dangerous]
