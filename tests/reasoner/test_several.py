"""Several hazards in one scene, and languages, on the reasoner's side (issue #16 items 2 and 6): the
rules return every hazard above Low as findings, worst first, with one combined message; an LLM may
answer with a list (old single answers stay valid); messages, templates and the prompt follow the
zone's language."""

from __future__ import annotations

import re
from dataclasses import replace

import pytest

from services.reasoner.engine import Engine
from services.reasoner.llm import prompt
from services.reasoner.llm.client import LLMClient
from services.reasoner.messages import message_for, register, templates
from services.reasoner.several import normalise_answer
from shared.contracts import LANGUAGES, Assessment, AssessmentEvent, Context
from shared.decide import make_decision
from shared.policy import Level
from tests.reasoner.conftest import scene
from tests.reasoner.fake_llm import GOOD, FakeLLM

FIRE_AND_DOWN = "flames and thick smoke rising from a bin while a man lies unconscious on the floor"
RULES = Engine("rules")


async def test_rules_return_fire_and_a_person_down_as_two_findings() -> None:
    v = await RULES.final(scene(FIRE_AND_DOWN, zone="corridor-2"), 5)
    a = v.assessment
    assert [(f.hazard, f.criticality_level) for f in a.findings] == [("fire_smoke", Level.HIGH),
                                                                      ("person_down", Level.HIGH)]
    assert a.hazard == "fire_smoke" and a.criticality_level is Level.HIGH  # the top level is the worst
    assert a.message.startswith("Warning: fire and a person on the floor in corridor 2. Leave corridor 2 now")
    assert register(a.message) is Level.HIGH
    assert a.findings[1].message.startswith("Check on the person down in corridor 2 now")
    d = make_decision(AssessmentEvent(observation_id="o1", robot_id="r1", captured_at=v_time(),
                                      context=Context(location_type="corridor", zone="corridor-2"),
                                      assessment=a, source=v.source))
    assert [(f.hazard, f.criticality, f.alarm) for f in d.findings] == [("fire_smoke", Level.HIGH, True),
                                                                         ("person_down", Level.HIGH, True)]


def v_time():  # type: ignore[no-untyped-def]
    from datetime import UTC, datetime
    return datetime.now(UTC)


@pytest.mark.parametrize("caption", ["a chef slicing bread with a knife", "a person lying on the floor",
                                     "water spilled across the corridor floor",
                                     "a man lying unconscious on the floor"])  # down + distress: one thing
async def test_one_hazard_stays_a_single_answer(caption: str) -> None:
    v = await RULES.final(scene(caption, "kitchen" if "chef" in caption else "corridor"), 5)
    assert v.assessment.findings == []


async def test_an_llm_list_of_findings_is_taken_and_an_old_answer_still_is(fake_llm: FakeLLM) -> None:
    down = {k: v for k, v in GOOD.items()}
    fire = {**GOOD, "hazard": "fire_smoke", "risk_score": 9.5, "message": "Leave now by the nearest exit.",
            "rationale": "flames"}
    fake_llm.reset("good")
    # the model puts the person first, lists the fire, repeats a hazard and adds a "none": all tidied
    fake_llm.answer = {**down, "findings": [down, fire, {**fire, "risk_score": 8}, {**GOOD, "hazard": "none",
                                                                                     "risk_score": 0}]}
    llm = LLMClient(fake_llm.base_url, "fake-model", request_timeout_s=2.0, max_retries=0)
    engine = Engine("llm", llm=llm)
    v = await engine.final(scene("a man on the floor near a burning bin"), 3)
    assert [f.hazard for f in v.assessment.findings] == ["fire_smoke", "person_down"]
    assert v.assessment.hazard == "fire_smoke"
    assert v.assessment.message.startswith("Warning: fire and a person on the floor in corridor 2f.")
    fake_llm.answer = dict(GOOD)  # no findings key at all: an older model's answer
    v = await engine.final(scene("a man on the floor"), 3)
    assert v.assessment.findings == [] and v.assessment.hazard == "person_down"
    await engine.aclose()
    sent = fake_llm.requests[0]
    assert "findings" in sent["messages"][0]["content"]


def test_normalising_puts_the_worst_on_top() -> None:
    low = Assessment(hazard="trash", criticality_level=Level.LOW, time_sensitivity="Near Future",
                     feasibility="Robot", risk_score=2, message="I noticed litter in lobby. Could someone pick it up?")
    spill = {"hazard": "spill", "criticality_level": "Medium", "time_sensitivity": "Soon", "feasibility": "PoC",
             "risk_score": 6, "message": "Caution: a spill in lobby. Please avoid the wet area."}
    a = normalise_answer(Assessment.model_validate({**low.model_dump(), "findings": [spill]}), "lobby")
    assert a.hazard == "spill" and [f.hazard for f in a.findings] == ["spill", "trash"]
    assert a.message == "Caution: a spill and litter in lobby. Please avoid the wet area."
    assert normalise_answer(low, "lobby") == low


@pytest.mark.parametrize("language", [x for x in LANGUAGES if x != "en"])
def test_every_template_in_every_language_is_in_its_register(language: str) -> None:
    for hazard in [*templates(language).hazards, "unknown_kind"]:  # type: ignore[arg-type]
        for level in Level:
            m = message_for(hazard, level, "corridor-2f", language)  # type: ignore[arg-type]
            assert register(m, language) is level, (language, m)  # type: ignore[arg-type]
            assert "corridor 2f" in m and 1 <= len(re.findall(r"[.!?]+", m)) <= 3, m
            if level is Level.HIGH:
                assert len(m.split()) <= 25, m
            if level is Level.LOW:
                assert "?" in m, m


@pytest.mark.parametrize(("language", "opening", "question"), [
    ("es", "Atención: fuego y una persona en el suelo en corridor 2.", "Diga sí o ayuda."),
    ("fr", "Alerte : un feu et une personne à terre dans corridor 2.", "Dites oui ou aide."),
    ("de", "Warnung: Feuer und eine Person am Boden in corridor 2.", "Sagen Sie ja oder Hilfe."),
])
async def test_local_answers_speak_the_zones_language(language: str, opening: str, question: str) -> None:
    several = await RULES.final(replace(scene(FIRE_AND_DOWN, zone="corridor-2"), language=language), 5)  # type: ignore[arg-type]
    assert several.assessment.message.startswith(opening) and several.language == language
    asked = await RULES.final(replace(scene("an old man lying on a bench, not moving much", zone="corridor-2"),
                                      language=language), 5)  # type: ignore[arg-type]
    assert (asked.assessment.hazard, asked.assessment.criticality_level) == ("person_down", Level.MEDIUM)
    assert asked.assessment.message.endswith(question) and "?" in asked.assessment.message  # it asks


def test_the_llm_is_asked_for_the_zones_language() -> None:
    spanish = prompt.messages(replace(scene("a man on the floor"), language="es"))
    assert "write every message in Spanish (es)" in spanish[0]["content"]
    assert "Spanish" not in prompt.messages(scene("a man on the floor"))[0]["content"]
