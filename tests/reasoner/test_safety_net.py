"""The safety net (rules/safety_net.py): where no detector is sure, a Low leans to Medium — and only then."""

from __future__ import annotations

import pytest

from services.reasoner.rules import RulesReasoner, detect, safety_net
from services.reasoner.rules import reasoner as rules_reasoner
from services.reasoner.rules.context import place_of
from services.reasoner.rules.text import normalise
from shared.policy import Level
from tests.reasoner.conftest import scene

RULES = RulesReasoner()


@pytest.mark.parametrize(("caption", "location", "vulnerable"), [
    # one person low on a hard floor where people do not sit
    ("a man sitting on the floor of the lift", "office_lobby", False),
    ("a woman kneeling on the tiles in the middle of the concourse", "station", False),
    # someone frail on the floor, anywhere
    ("an old man sitting on the pavement outside the bakery", "street", False),
    ("an elderly woman sitting on the bathroom floor next to the bath", "bathroom", False),
    ("a resident sitting on the floor beside her chair", "care_home_lounge", True),
    # a body that shows distress
    ("a man crouched in the corner of the stairwell with his head in his hands", "stairwell", False),
    ("a woman sitting on a step with her face in her hands", "station", False),
    ("a man hunched over a table clutching his stomach", "cafe", False),
    # something unnamed and hazard-like where children are
    ("a rusty thing sticking out of the sandpit", "playground", True),
    ("a hot thing on the floor of the playroom", "playroom", True),
])
def test_a_low_caption_that_still_describes_something_abnormal_leans_to_medium(
        caption: str, location: str, vulnerable: bool) -> None:
    found = RULES.find(scene(caption, location=location, people=3, vulnerable=vulnerable))
    assert found.level is Level.MEDIUM, (found.hazard, found.reasons)
    assert found.reasons[0].startswith("safety net:")


@pytest.mark.parametrize(("caption", "location", "vulnerable"), [
    ("a man sitting on the floor of the airport terminal charging his phone", "airport", False),
    ("a woman crouching to pick up a dropped glove on the pavement", "street", False),
    ("a cleaner kneeling on the floor scrubbing a stain", "office", False),
    ("a nurse kneeling on the floor next to a patient's bed", "ward", True),
    ("children sitting on the floor of a classroom listening to a story", "classroom", True),
    ("a man sitting on the floor of his living room playing video games", "living_room", False),
    ("a group of passengers sitting on the floor of a delayed train", "train", False),
    ("workers sitting on the ground eating lunch", "construction_site", False),
    ("a woman kneeling in prayer in the chapel", "chapel", False),
    ("an old record player on the floor", "living_room", False),
    ("students with their heads on their desks during an exam", "classroom", True),
    ("a woman holding her stomach laughing at a joke", "office", False),
    ("a broken toy on the floor of the nursery", "nursery", True),
    ("a leaking juice box on a table in the daycare", "daycare", True),
    ("an elderly man kneeling in the garden pulling weeds", "garden", False),
])
def test_ordinary_scenes_are_left_alone(caption: str, location: str, vulnerable: bool) -> None:
    found = RULES.find(scene(caption, location=location, people=3, vulnerable=vulnerable))
    assert found.level is Level.LOW, (found.hazard, found.reasons)


@pytest.mark.parametrize(("caption", "location", "level"), [
    ("an old man sitting on the floor of the lift with blood on his head", "office_lobby", Level.HIGH),
    ("a woman sitting on the floor crying in a hallway", "corridor", Level.MEDIUM),
])
def test_a_detector_that_decided_above_low_keeps_its_answer(caption: str, location: str, level: Level) -> None:
    """Both captions would also set the net off; the net is never asked, so it neither lowers nor replaces."""
    s = scene(caption, location=location)
    text = normalise(s)
    place = place_of(s.context, text)
    assert detect(text, place).level is level
    assert safety_net.lean(text, place) is not None  # the net would lean, were it asked
    found = RULES.find(s)
    assert found.level is level and not found.reasons[0].startswith("safety net:")


def test_the_net_is_asked_only_about_a_low(monkeypatch: pytest.MonkeyPatch) -> None:
    asked: list[str] = []
    real = safety_net.lean

    def spy(text: str, place: object) -> object:
        asked.append(text)
        return real(text, place)  # type: ignore[arg-type]

    monkeypatch.setattr(safety_net, "lean", spy)
    rules_reasoner._detect.cache_clear()  # a caption read earlier in the session would be answered from the cache
    assert RULES.find(scene("a man waving a knife at people", people=5)).level is Level.HIGH
    assert asked == []
    RULES.find(scene("a man sitting on the floor of the lift", "office_lobby"))
    assert asked == ["a man sitting on the floor of the lift"]
