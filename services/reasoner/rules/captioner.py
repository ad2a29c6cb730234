"""The captioner's register: BLIP's habits read back into the words the detectors reason about.

A captioner that cannot name something describes it, and repeats or drops small words while it does.
Each step below rewrites one habit (the words are `data/captioner.yaml`; what a look *means* is this
code), before the thesaurus and the detectors, so their context logic applies unchanged:

- repetitions: "on the floor on the floor", "a knife knife" → once;
- dropped prepositions: "in front a door", "coming out a window" → "in front of", "coming out of";
- things named by their kind: "a needle thing", "a glass object" → "a needle", "a glass" (but "a metal
  thing" stays nameless: metal says what it is made of, not what it is);
- things named by their look: a flame-coloured or smoke-coloured shape, "something", trail or cloud that
  comes out of, rises from or spreads over a vessel, an appliance, electrics, a building or a vehicle is
  flames or smoke ("a tall red and yellow shape coming out of a pan" → "a tall flames coming out of a pan");
  a wet-looking something is a wet patch, a sharp-looking one a sharp object; a cloud, haze or mist in a
  gas's colour (green, yellow, yellow-green, purple) is a gas cloud — a cloud is never a flame, and nobody
  makes one that colour by accident outside a celebration, a sky or a show;
- sign text: the only text read off a sign that is kept is an exit's ("a red sign that says exit" → "an
  exit sign"): it says what the door is, and can only raise (every other sign text is dropped as before).
"""

from __future__ import annotations

import re

from services.reasoner.rules.matcher import found
from services.reasoner.rules.vocabulary import take

_ELIDED_OF = take("elided_of")
_ELIDED_TO = take("elided_to")
_NAMED_KIND = take("named_kind")
_FIRE_COLOUR = take("fire_colour")
_SMOKE_COLOUR = take("smoke_colour")
_SMOKE_SHAPE = take("smoke_shape")
_LOOK_THING = take("look_thing")
_LOOK_MOTION = take("look_motion")
_LOOK_SOURCE = take("look_source")
_LOOK_NOT_FIRE = take("look_not_fire")
_AIRBORNE_NATURAL = take("airborne_natural")
_GAS_THING = take("gas_thing")
_LOOK_NOT_GAS = take("look_not_gas")
_WET_THING = take("wet_thing")
_SHARP_THING = take("sharp_thing")
_EXIT_SIGN = take("exit_sign")
_UNNAMED_OBJECT = take("unnamed_object")

_REPEAT = re.compile(r"\b((?:[\w'-]+ ){0,3}[\w'-]+)(?: \1\b)+")
_KIND_THING = re.compile(r"\b([\w'-]+) (?:thing|object|item)s?\b")
_MOTION_WITHIN = 3  # words between the look and how it moves ("a tall red shape [now] coming out of ...")


def leaves_unnamed(text: str) -> bool:
    """The caption (lower case) mentions an object without naming it: "something", "a black l shaped object"."""
    return found(_UNNAMED_OBJECT, text)


def read_signs(text: str) -> str:
    """Before sign text is stripped: a sign that names an exit becomes "an exit sign" (lower-case text)."""
    return _EXIT_SIGN.sub(" an exit sign ", text)


def _named(m: re.Match[str]) -> str:
    return m[1] if _NAMED_KIND.fullmatch(m[1]) else m[0]


def _moves(text: str, end: int) -> bool:
    """How the look moves, starting within a few words after it."""
    motion = _LOOK_MOTION.search(text, end)
    return motion is not None and len(text[end:motion.start()].split()) <= _MOTION_WITHIN


def _look(m: re.Match[str], text: str) -> str:
    if not _moves(text, m.end()):
        return m[0]
    fire = _FIRE_COLOUR.search(m[0]) is not None
    smoke = _SMOKE_COLOUR.search(m[0]) is not None or _SMOKE_SHAPE.search(m[0]) is not None
    if fire and smoke:
        return "flames and smoke"
    return "flames" if fire else "smoke"


def read_looks(text: str) -> str:
    """Flames and smoke described by their colour and shape; a gas cloud by its colour; a wet-looking or
    sharp-looking something."""
    text = _WET_THING.sub("wet patch", text)
    text = _SHARP_THING.sub("a sharp object", text).replace("a a sharp object", "a sharp object")
    if not found(_LOOK_NOT_GAS, text):
        text = _GAS_THING.sub("gas cloud", text)  # before flames: "a yellow cloud" is a gas, not a fire
    if not found(_LOOK_SOURCE, text) or found(_LOOK_NOT_FIRE, text) or found(_AIRBORNE_NATURAL, text):
        return text
    return _LOOK_THING.sub(lambda m: _look(m, text), text)


def read_register(text: str) -> str:
    """A lower-case caption with the captioner's habits read back (see the module docstring)."""
    text = _REPEAT.sub(r"\1", text)
    text = _ELIDED_OF.sub(r"\1 of ", text)
    text = _ELIDED_TO.sub(r"\1 to ", text)
    text = _KIND_THING.sub(_named, text)
    return read_looks(text)
