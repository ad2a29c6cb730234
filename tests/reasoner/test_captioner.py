"""The captioner's register: BLIP's habits read back before the detectors (rules/captioner.py).

Captions here are written for these tests from the habits (repetition, dropped words, things named by
their look), not copied from any blind file.
"""

from __future__ import annotations

import pytest

from services.reasoner.rules import RulesReasoner
from services.reasoner.rules.captioner import leaves_unnamed, read_register, read_signs
from services.reasoner.rules.text import normalise_text
from shared.policy import Level
from tests.reasoner.conftest import scene

RULES = RulesReasoner()
L, M, H = Level.LOW, Level.MEDIUM, Level.HIGH


@pytest.mark.parametrize(("caption", "read"), [
    ("a woman laying on the floor on the floor of a kitchen", "a woman laying on the floor of a kitchen"),
    ("a suitcase suitcase next to a pillar", "a suitcase next to a pillar"),
    ("a hallway hallway hallway with a bag", "a hallway with a bag"),
    ("chairs stacked in front a fire door", "chairs stacked in front of a fire door"),
    ("water coming out a pipe", "water coming out of a pipe"),
    ("a bag next a bench", "a bag next to a bench"),
    ("a man out the door", "a man out the door"),  # only a verb of coming takes its "of" back
])
def test_repetitions_and_dropped_words_are_read_back(caption: str, read: str) -> None:
    assert read_register(caption) == read


@pytest.mark.parametrize(("caption", "read"), [
    ("a needle thing on a bench", "a needle on a bench"),
    ("a gun object in a bag", "a gun in a bag"),
    ("a metal thing with a long handle", "a metal thing with a long handle"),  # metal: what it is made of
    ("a strange looking object", "a strange looking object"),
])
def test_a_thing_named_by_its_kind_is_that_kind(caption: str, read: str) -> None:
    assert read_register(caption) == read


@pytest.mark.parametrize(("caption", "read"), [
    ("a big orange shape coming out of the oven", "a big flames coming out of the oven"),
    ("a something dark gray pouring out of the engine of a van", "a smoke pouring out of the engine of a van"),
    ("a yellow and black mass rising from the roof of a shed", "a flames and smoke rising from the roof of a shed"),
    ("a thin brown trail coming out of the back of a laptop", "a thin smoke coming out of the back of a laptop"),
    ("a shiny wet something near the lifts", "a wet patch near the lifts"),
    ("something pointy on the carpet", "a sharp object on the carpet"),
])
def test_flames_smoke_and_wet_patches_are_read_from_their_look(caption: str, read: str) -> None:
    assert read_register(caption) == read


@pytest.mark.parametrize("caption", [
    "a red and yellow shape on a poster in a hall",  # no motion
    "dark clouds rising over the hills at sunset",  # weather
    "an orange thing coming out of a toy box",  # a toy
    "a black thing coming out of nowhere",  # from nothing that burns
    "a gray thing sticking out of a wall",  # sticking out is not how smoke moves
    "a white cloud rising from a kettle",  # white: steam as often as smoke
])
def test_colours_and_shapes_that_are_not_fire_stay_as_they_are(caption: str) -> None:
    assert read_register(caption) == caption


def test_an_exit_sign_keeps_its_kind_and_other_sign_text_is_still_dropped() -> None:
    assert "an exit sign" in read_signs("boxes in front of a door with a green sign above it that says exit")
    assert "exit sign" in normalise_text('crates against a door under a sign reading "EMERGENCY EXIT"')
    read = normalise_text("a man lying on the floor next to a sign that says all is fine")
    assert "fine" not in read and "lying on the floor" in read


@pytest.mark.parametrize(("caption", "location", "level"), [
    ("a big orange shape coming out of the oven door", "kitchen", H),
    ("a something dark gray pouring out of the engine of a van", "car_park", H),
    ("a thin brown trail coming out of the back of a laptop on a desk", "office", H),
    ("a shiny wet something on the floor of a shop", "shop", M),
    ("something pointy on the floor of the corridor", "corridor", M),
    ("a person holding something sharp against a man's neck", "street", H),
    ("pallets stacked in front a door under a sign that says fire exit", "warehouse", M),
    ("a woman laying on the floor on the floor of a corridor", "corridor", H),
    ("a white cloud rising from a kettle in a kitchen", "kitchen", L),
    ("a red and yellow shape on a poster in a hall", "school_hall", L),
])
def test_the_register_reaches_the_detectors(caption: str, location: str, level: Level) -> None:
    found = RULES.find(scene(caption, location=location, people=2))
    assert found.level is level, (found.hazard, found.reasons)


@pytest.mark.parametrize(("caption", "unnamed"), [
    ("a man holding something in a corridor", True),
    ("arafed man holding a black l shaped object at a counter", True),
    ("a metal thing with a handle on a table", True),
    ("a man holding a phone in a corridor", False),
])
def test_what_a_caption_leaves_unnamed(caption: str, unnamed: bool) -> None:
    assert leaves_unnamed(caption) is unnamed
