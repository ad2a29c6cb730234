"""Object hints (the CAM classifier's top classes) as evidence: without a caption, and beside one."""

from __future__ import annotations

import asyncio
import json
import re
from datetime import UTC, datetime
from pathlib import Path

import pytest

from services.reasoner.engine import Engine
from services.reasoner.hints import review, without_caption
from services.reasoner.rules.context import Place, place_of
from services.reasoner.rules.vocabulary import DATA as RULES_DATA
from services.reasoner.rules.vocabulary import vocabulary
from services.reasoner.scene import SceneInput
from services.reasoner.service import create_component
from shared import topology
from shared.bus import Bus
from shared.contracts import UNKNOWN_HAZARD, Box, Context, HeatmapSummary, Latency, ObjectHint, Scene, Source
from shared.keys import Topic, key
from shared.places import PLACES_FILE, load_places, recognised, unrecognised_warning
from shared.policy import Level
from shared.settings import Settings
from tests.reasoner.test_worker import Inbox

DATA = Path(__file__).with_name("data")
NO_CAPTION = "No caption: no captioner is loaded: weights missing. The reasoner decides on the object hints."


def heatmap(*objects: tuple[str, float]) -> HeatmapSummary:
    return HeatmapSummary(peak="center", salient_share=0.2, box=Box(x0=0.3, y0=0.3, x1=0.6, y1=0.6),
                          objects=[ObjectHint(label=label, p=p) for label, p in objects])


def scene(caption: str, location: str, *objects: tuple[str, float], people: int = 1) -> SceneInput:
    error = None if caption else NO_CAPTION
    return SceneInput.build(caption, Context(location_type=location, zone="zone-a", people_count=people),
                            heatmap=heatmap(*objects), caption_error=error)


# -- no caption: the object-level decision --------------------------------------------------------------


@pytest.mark.parametrize("label", ["cleaver", "revolver", "assault rifle", "letter opener"])
@pytest.mark.parametrize("location", ["corridor", "lobby", "train station", "waiting room"])
def test_a_dangerous_hint_in_a_shared_place_is_a_medium_please_verify(label: str, location: str) -> None:
    a = without_caption(scene("", location, (label, 0.55), ("plate", 0.1)))
    assert a.criticality_level is Level.MEDIUM
    assert a.hazard in ("weapon", "sharp_object")
    assert "Please check it" in a.message and label in a.message
    assert f"{label} (0.55)" in a.rationale and "no caption" in a.rationale and "never makes a High" in a.rationale


@pytest.mark.parametrize("location", ["kitchen", "office", "bedroom", "warehouse", "playroom"])
def test_a_dangerous_hint_elsewhere_is_low_and_named(location: str) -> None:
    a = without_caption(scene("", location, ("cleaver", 0.7)))
    assert a.criticality_level is Level.LOW and a.hazard == "sharp_object"
    assert "cleaver (0.70)" in a.rationale and "cleaver" in a.message


def test_no_dangerous_hint_is_low_unknown_with_the_classes_named() -> None:
    a = without_caption(scene("", "corridor", ("window shade", 0.41), ("bucket", 0.3), ("wall clock", 0.1)))
    assert (a.criticality_level, a.hazard) == (Level.LOW, UNKNOWN_HAZARD)  # never "none": no alarm reset blind
    assert "window shade (0.41)" in a.rationale and "bucket (0.30) (spill) is not a dangerous object" in a.rationale
    assert "weights missing" in a.rationale  # why there was no caption


def test_a_weak_hint_does_not_count() -> None:
    a = without_caption(scene("", "corridor", ("revolver", 0.12), ("wall", 0.1)))
    assert a.criticality_level is Level.LOW and a.hazard == UNKNOWN_HAZARD


def test_a_hint_alone_never_makes_a_high_whatever_the_context() -> None:
    for location in ("corridor", "school corridor", "airport terminal", "hospital ward"):
        for people in (0, 1, 50):
            a = without_caption(scene("", location, ("revolver", 0.99), people=people))
            assert a.criticality_level is not Level.HIGH
            assert a.risk_score < 8


# -- a caption with hints beside it ------------------------------------------------------------------------


def rules_then_review(inp: SceneInput) -> tuple[Level, str, str]:
    engine = Engine("rules")
    assessment, source = engine.triage(inp)
    assert source is Source.RULES
    return assessment.criticality_level, assessment.hazard, assessment.rationale


def test_a_dangerous_hint_names_what_the_caption_leaves_unnamed() -> None:
    plain = rules_then_review(scene("a man holding something in a corridor", "corridor"))
    hinted = rules_then_review(scene("a man holding something in a corridor", "corridor", ("revolver", 0.6)))
    assert plain[0] is Level.LOW
    assert hinted[0] is Level.MEDIUM and hinted[1] == "weapon"
    assert "revolver (0.60)" in hinted[2] and "please verify" in hinted[2]


def test_a_blade_hint_where_blades_are_tools_does_not_raise() -> None:
    level, _, why = rules_then_review(scene("a man holding something", "kitchen", ("cleaver", 0.6)))
    assert level is Level.LOW and "object hints: cleaver (0.60)" in why


def test_a_caption_that_names_the_object_keeps_its_own_reading() -> None:
    high = rules_then_review(scene("a man waving a knife at people in a corridor", "corridor", ("cleaver", 0.5)))
    assert high[0] is Level.HIGH and "object hints: cleaver (0.50)" in high[2]
    calm = rules_then_review(scene("a cat sleeping on a sofa", "corridor", ("revolver", 0.4)))
    assert calm[0] is Level.LOW  # the caption says what it is: the hint is named, not believed


def test_review_never_lowers_and_never_raises_to_high() -> None:
    inp = scene("someone holding an object", "lobby", ("assault rifle", 0.9))
    engine = Engine("rules")
    base = engine.rules.assess(inp)
    for level in Level:
        raised = review(base.model_copy(update={"criticality_level": level, "risk_score":
                                                {Level.LOW: 2.0, Level.MEDIUM: 6.0, Level.HIGH: 8.5}[level]}), inp)
        assert raised.criticality_level >= level
        assert raised.criticality_level is not Level.HIGH or level is Level.HIGH


# -- the location type: open, and said -------------------------------------------------------------------


def test_an_unknown_location_type_is_read_as_an_ordinary_place_and_said() -> None:
    level, _, why = rules_then_review(scene("a knife on a table", "zorblax"))
    assert "location type 'zorblax' is not one I know: read as an ordinary place" in why
    assert level in (Level.LOW, Level.MEDIUM)
    assert "is not one I know" not in rules_then_review(scene("a knife on a table", "kitchen"))[2]
    assert unrecognised_warning("zorblax") is not None and unrecognised_warning("Hospital_Ward-3") is None


def _reads_a_place(location_type: str) -> bool:
    p: Place = place_of(Context(location_type=location_type, zone="z"), "")
    return any((p.food, p.care, p.children, p.play, p.home, p.private, p.shared, p.work, p.public_hub, p.outdoors))


def test_the_place_words_have_one_source_both_sides_read() -> None:
    """shared/data/places.yaml is the only place the place words live: the reasoner's vocabulary takes its
    families from that file (none from its own data), term for term."""
    families = load_places()
    v = vocabulary()
    from_file = {name for name, (path, _) in v.families.items() if path == PLACES_FILE}
    assert from_file == set(families)
    assert all(v.families[name][1].terms == fam.terms for name, fam in families.items())
    assert not (RULES_DATA / "places.yaml").exists()
    assert not any(name.endswith("_places") for name, (path, _) in v.families.items() if path != PLACES_FILE)


LOCATION_TYPES = sorted({json.loads(line)["location_type"] for path in sorted(DATA.glob("*.jsonl"))
                         for line in path.read_text(encoding="utf-8").splitlines() if line.strip()}
                        | {"zorblax", "Hospital_Ward-3", "train_carriage", "street_market", "plant_room", "moon base",
                           "convenience_store", "party_room", "shop-floor", "cold store", "storeroom"})


def test_the_edge_recognises_a_location_type_exactly_when_the_reasoner_reads_a_place_in_it() -> None:
    """The edge's warning (shared.places) and the reasoner's reading (context.py) must agree both ways, on every
    location type of the scenario files and a few odd ones: a family the reasoner does not read, or a place word
    the edge does not know, fails here."""
    disagree = [loc for loc in LOCATION_TYPES if recognised(loc) != _reads_a_place(loc)]
    assert disagree == []
    assert len(LOCATION_TYPES) > 100 and not recognised("zorblax") and recognised("train_carriage")


def test_every_plain_place_word_is_read_by_both() -> None:
    for name, family in load_places().items():
        for word in (t for t in family.terms if re.fullmatch(r"[a-z ]+", t)):
            assert recognised(word) and _reads_a_place(word), f"{name}: {word!r}"


# -- through the worker: no caption, a decision at once ---------------------------------------------------


async def test_a_scene_without_caption_is_decided_at_once_from_its_hints(bus: Bus) -> None:
    inbox = Inbox(bus)
    component = create_component(Settings(reasoner="rules"), bus)
    await topology.start(component, bus)
    try:
        s = Scene(observation_id="obs-nc", robot_id="robot1", captured_at=datetime.now(UTC), caption="",
                  caption_source="none", caption_error=NO_CAPTION, heatmap_summary=heatmap(("revolver", 0.7)),
                  context=Context(location_type="corridor", zone="corridor-2f", people_count=2),
                  latency=Latency(camera_s=0.01, heatmap_s=0.05, caption_s=0.01))
        await bus.deliver(key("robot1", Topic.SCENE), s, deadline_s=5)
        [event] = await inbox.wait_final()
    finally:
        await component.stop()
    assert event.final and event.source is Source.BASELINE
    assert event.assessment.criticality_level is Level.MEDIUM and event.assessment.hazard == "weapon"
    assert event.latency.llm_s is not None and event.latency.llm_s < 0.5


async def test_a_crop_update_is_delivered_only_when_it_changes_the_decision(bus: Bus) -> None:
    inbox = Inbox(bus)
    component = create_component(Settings(reasoner="rules"), bus)
    await topology.start(component, bus)

    def rev(obs: str, revision: int, region: str | None) -> Scene:
        return Scene(observation_id=obs, robot_id="robot1", captured_at=datetime.now(UTC),
                     caption="a man standing in a corridor", region_caption=region, revision=revision,
                     context=Context(location_type="corridor", zone="corridor-2f", people_count=2))

    try:
        for s in (rev("o1", 0, None), rev("o1", 1, "a man holding a knife"),
                  rev("o2", 0, None), rev("o2", 1, "a man in a grey coat")):
            await bus.deliver(key("robot1", Topic.SCENE), s, deadline_s=5)
        events = await inbox.wait_final(3)
        await asyncio.sleep(0.3)  # a fourth (unchanged) verdict would have arrived by now
    finally:
        await component.stop()
    by_obs = {(e.observation_id, e.assessment.criticality_level) for e in events}
    assert len(events) == 3
    assert ("o1", Level.HIGH) in by_obs  # the knife in the crop changed the decision: delivered
    assert sum(e.observation_id == "o2" for e in events) == 1  # the grey coat changed nothing: not sent
