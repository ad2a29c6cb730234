"""The safety net: where no detector is sure, lean Medium rather than Low.

An under-escalation (a High read as Low) is the worst error this product can make, and a Medium that
someone checks is cheap. The detectors decide a Low when they find a harmless reading or nothing at
all; this module is asked only then, and raises to Medium (never High, never lower) when the caption
still describes:

- one person low on a hard floor (sitting, kneeling, crouching, hunched) where people do not sit there
  (not a home, a playroom, a classroom, a gym) and doing nothing that explains it (eating, praying,
  working, playing) with nobody already with them;
- a frail person (elderly, a patient, a care home's resident) on the floor at all, wherever it is: a
  fall is the likelier reading;
- a body that shows distress (the head in the hands or between the knees, clutching the stomach,
  rocking) in a scene not at play or at ease;
- something nobody named with a hazard-like property (sharp, leaking, sparking, wires) where children
  or the frail are.

Each reading is a composition of word families (`data/safety_net.yaml`); the order and the levels are
this code. The rationale says the net raised it, so a reviewer sees why a harmless-looking caption
became an alert.
"""

from __future__ import annotations

from services.reasoner.findings import Finding
from services.reasoner.rules import lexicon as lx
from services.reasoner.rules.context import Place
from services.reasoner.rules.matcher import belongs_to, follows
from services.reasoner.rules.vocabulary import take
from shared.policy import Level

_ONE_PERSON = take("one_person")
_FLOOR = take("floor_surface")
_FLOOR_ACTIVITY = take("floor_activity")
_ATTENDED = take("attended")
_FLOOR_NORMAL_PLACE = take("floor_normal_place")
_DISTRESS_BODY = take("distress_body")
_BODY_SAFE = take("body_safe")
_HAZARD_LOOK_THING = take("hazard_look_thing")
_SHARP_LOOK = take("sharp_look")
_WET_LOOK = take("wet_hazard_look")
_HOT_LOOK = take("hot_look")
_FRAIL = take("frail")

_POSTURE_GAP = 6  # words between a person and the posture that is theirs
_NET = "safety net"


def _low_on_the_floor(t: str) -> bool:
    """A low posture that belongs to one person, on a hard floor close by."""
    return (belongs_to(_ONE_PERSON, lx.LOW_POSTURE, t, before=_POSTURE_GAP)
            and follows(lx.LOW_POSTURE, _FLOOR, t, 3))


def _frail_on_the_floor(t: str, place: Place) -> bool:
    """Someone frail (elderly, a patient, a resident of a care place) on a hard floor, in any posture."""
    return (belongs_to(_FRAIL, _FLOOR, t, before=_POSTURE_GAP)
            or (place.care and belongs_to(_ONE_PERSON, _FLOOR, t, before=_POSTURE_GAP)))


def lean(t: str, place: Place) -> Finding | None:
    """A Medium finding when a Low caption still describes an abnormal person or a hazard-like thing near the
    vulnerable (see the module docstring); None when it does not."""
    attended = lx.found(_ATTENDED, t)
    at_ease = lx.found(_BODY_SAFE, t)
    if lx.found(lx.PERSON, t) and lx.found(_DISTRESS_BODY, t) and not at_ease and not attended:
        return Finding("distress", Level.MEDIUM, [f"{_NET}: a person whose body shows distress"])
    purposeful = lx.found(_FLOOR_ACTIVITY, t) or attended
    if not purposeful and _frail_on_the_floor(t, place):
        return Finding("person_down", Level.MEDIUM, [f"{_NET}: a frail person on the floor (a fall?)"], 1)
    floor_is_for_sitting = place.home or place.play or place.children or lx.found(_FLOOR_NORMAL_PLACE, t)
    if not purposeful and not floor_is_for_sitting and _low_on_the_floor(t):
        return Finding("person_down", Level.MEDIUM,
                       [f"{_NET}: a person sitting or kneeling on the floor where people do not"])
    if (place.vulnerable or place.children) and (m := _HAZARD_LOOK_THING.search(t)) is not None:
        hazard = ("sharp_object" if _SHARP_LOOK.search(m[0]) else "spill" if _WET_LOOK.search(m[0])
                  else "fire_smoke" if _HOT_LOOK.search(m[0]) else "unattended_item")
        return Finding(hazard, Level.MEDIUM, [f"{_NET}: something hazard-like near vulnerable people"], 1)
    return None
