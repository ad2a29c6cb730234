"""Hybrid is never worse than rules, with any LLM: a rule cue decides without asking; elsewhere the LLM
may only raise, and only when the semantic model finds the caption close to the LLM's hazard."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from services.reasoner.engine import Engine
from services.reasoner.evaluation.evaluate import Expected, ScenarioRow, run_eval
from services.reasoner.llm.client import LLMClient
from services.reasoner.llm.guard import k_of
from services.reasoner.rules import find, normalise
from services.reasoner.scene import SceneInput
from services.reasoner.semantic import SemanticReasoner
from services.reasoner.semantic.reasoner import SUPPORT_FLOOR
from shared.contracts import Source
from shared.policy import Level
from tests.reasoner.conftest import scene
from tests.reasoner.fake_llm import GOOD, TOY, UNREAD_POSTURE, FakeLLM

DATA = Path(__file__).with_name("data")


@pytest.fixture(scope="module")
def semantic() -> SemanticReasoner:
    s = SemanticReasoner()
    s.load()
    if not s.ready:
        pytest.skip(f"MiniLM not available: {s.status()}")
    return s


def engine(server: FakeLLM, semantic: SemanticReasoner) -> Engine:
    return Engine("hybrid", llm=LLMClient(server.base_url, "fake", max_retries=0, request_timeout_s=5),
                  semantic=semantic)


async def test_a_rule_cue_decides_without_the_llm(fake_llm: FakeLLM, semantic: SemanticReasoner) -> None:
    fake_llm.answer = dict(TOY)  # an LLM that would lower it
    e = engine(fake_llm, semantic)
    verdicts = [v async for v in e.run(scene("a man pointing a gun at people in the lobby", "lobby"), 5)]
    await e.aclose()
    assert [(v.final, v.source) for v in verdicts] == [(True, Source.RULES)] and fake_llm.requests == []
    assert k_of(verdicts[0].assessment) is Level.HIGH and verdicts[0].llm_level is None


async def test_a_confirmed_raise_is_taken(fake_llm: FakeLLM, semantic: SemanticReasoner) -> None:
    e = engine(fake_llm, semantic)
    triage, final = [v async for v in e.run(scene(UNREAD_POSTURE), 5)]
    await e.aclose()
    assert not triage.final and triage.source is Source.RULES and k_of(triage.assessment) < Level.HIGH
    assert final.source is Source.LLM and k_of(final.assessment) is Level.HIGH
    assert "confirmed by the semantic model" in final.assessment.rationale


async def test_an_unconfirmed_raise_or_a_lowering_is_refused(fake_llm: FakeLLM, semantic: SemanticReasoner) -> None:
    e = engine(fake_llm, semantic)
    quiet = [v async for v in e.run(scene("a quiet office at night with the blinds down", "office"), 5)]
    fake_llm.reset("good")
    fake_llm.answer = {**TOY, "hazard": "person_down"}
    lowered = [v async for v in e.run(scene(UNREAD_POSTURE), 5)]
    await e.aclose()
    assert quiet[-1].source is Source.RULES and k_of(quiet[-1].assessment) is Level.LOW
    assert quiet[-1].llm_level is Level.HIGH and "not confirmed" in quiet[-1].assessment.rationale
    assert lowered[-1].source is Source.RULES and lowered[-1].llm_level is Level.LOW
    assert k_of(lowered[-1].assessment) == k_of(lowered[0].assessment)


def no_cue_rows() -> list[ScenarioRow]:
    """Every regression caption where rules found no cue: the only ones hybrid asks an LLM about."""
    rows = []
    for path in sorted(DATA.glob("heldout*.jsonl")):
        for line in path.read_text(encoding="utf-8").splitlines():
            if line.strip():
                r = json.loads(line)
                row = ScenarioRow(id=f"{path.stem}-{r['id']}", caption=r["caption"], location_type=r["location_type"],
                                  people_count=r.get("people_count", 0),
                                  vulnerable_present=r.get("vulnerable_present", False),
                                  expected=Expected(**r["expected"]))
                if not find(SceneInput.build(row.caption, row.context())).cue:
                    rows.append(row)
    return rows


def test_the_gate_confirms_no_hazard_on_any_regression_caption_without_a_cue(semantic: SemanticReasoner) -> None:
    """Whatever hazard an LLM names at High, the second opinion stays below the floor on all of them."""
    rows = no_cue_rows()
    assert len(rows) > 150
    best = max((sim, h, r.caption) for r in rows
               for h, sim in semantic.supports(normalise(SceneInput.build(r.caption, r.context()))).items())
    assert best[0] < SUPPORT_FLOOR, best


async def test_an_llm_that_always_cries_high_changes_nothing(fake_llm: FakeLLM, semantic: SemanticReasoner) -> None:
    """The adversary, through the whole engine and `sayso eval`'s counting, on 60 of those captions."""
    fake_llm.answer = dict(GOOD)
    rows = no_cue_rows()[::3][:60]
    e = engine(fake_llm, semantic)
    hybrid, _ = await run_eval(rows, e, 20.0)
    await e.aclose()
    rules, _ = await run_eval(rows, Engine("rules", semantic=semantic), 20.0)
    assert hybrid["llm_changes"]["asked"] == len(rows) and hybrid["llm_changes"]["raised"] == 0
    assert hybrid["llm_changes"]["refused"] == len(rows)
    assert hybrid["criticality_accuracy"] == rules["criticality_accuracy"]
