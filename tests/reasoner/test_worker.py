"""Scenes in, assessments out, on a real zenoh session (in-process peer)."""

from __future__ import annotations

import asyncio
from datetime import UTC, datetime

from services.reasoner.service import create_component
from services.reasoner.worker import llm_budget_s
from shared import topology
from shared.bus import Bus
from shared.contracts import AssessmentEvent, Context, Latency, Scene, Source
from shared.keys import Topic, all_robots, key
from shared.policy import Level
from shared.settings import Settings
from tests.reasoner.fake_llm import TOY, UNREAD_POSTURE, FakeLLM

OVERLAY = b"\xff\xd8fake-jpeg-overlay\xff\xd9"


def a_scene(caption: str, location: str = "corridor", obs: str = "obs1") -> Scene:
    return Scene(observation_id=obs, robot_id="robot1",
                 context=Context(location_type=location, zone="corridor-2f", people_count=2),
                 captured_at=datetime.now(UTC), caption=caption, overlay_jpeg=OVERLAY,
                 latency=Latency(camera_s=0.1, heatmap_s=0.2, caption_s=0.3))


class Inbox:
    """Plays the dispatcher: serves the assessment key and keeps what arrives."""

    def __init__(self, bus: Bus) -> None:
        self.events: list[AssessmentEvent] = []
        self.changed = asyncio.Event()
        bus.serve(all_robots(Topic.ASSESSMENT), AssessmentEvent, self._on)

    async def _on(self, event: AssessmentEvent, _key: str) -> None:
        self.events.append(event)
        self.changed.set()

    async def wait_final(self, n_final: int = 1, timeout: float = 10.0) -> list[AssessmentEvent]:
        async def until() -> None:
            while sum(e.final for e in self.events) < n_final:
                self.changed.clear()
                await self.changed.wait()
        await asyncio.wait_for(until(), timeout)
        return self.events


async def test_local_mode_sends_one_final_assessment_with_overlay_and_latency(bus: Bus) -> None:
    inbox = Inbox(bus)
    component = create_component(Settings(reasoner="rules"), bus)
    await topology.start(component, bus)
    await bus.deliver(key("robot1", Topic.SCENE), a_scene("a man holding a knife near other people"),
                      deadline_s=5)
    events = await inbox.wait_final()
    await component.stop()
    assert len(events) == 1
    e = events[0]
    assert e.final and e.source is Source.RULES and e.assessment.criticality_level is Level.HIGH
    assert e.overlay_jpeg == OVERLAY
    assert e.latency.caption_s == 0.3 and e.latency.llm_s is not None and e.latency.llm_s < 1.0
    assert e.caption == "a man holding a knife near other people"


async def test_hybrid_sends_triage_then_llm_final(bus: Bus, fake_llm: FakeLLM) -> None:
    """No rule reads this caption: the triage goes out at once, then the LLM's raise (confirmed by
    the semantic model) as the final answer."""
    inbox = Inbox(bus)
    component = create_component(Settings(llm_base_url=fake_llm.base_url, llm_max_retries=0), bus)
    await topology.start(component, bus)
    assert component.engine.mode == "hybrid" and component.engine.semantic.wait_ready(120)
    await bus.deliver(key("robot1", Topic.SCENE), a_scene(UNREAD_POSTURE), deadline_s=5)
    events = await inbox.wait_final()
    await component.stop()
    assert [e.final for e in events] == [False, True]
    triage, final = events
    assert triage.source is Source.RULES and final.source is Source.LLM
    assert triage.assessment.criticality_level < Level.HIGH and final.assessment.criticality_level is Level.HIGH
    assert final.latency.llm_s is not None and triage.latency.llm_s is not None
    assert final.latency.llm_s >= triage.latency.llm_s


async def test_hybrid_does_not_ask_the_llm_where_a_rule_decided(bus: Bus, fake_llm: FakeLLM) -> None:
    fake_llm.answer = dict(TOY)
    inbox = Inbox(bus)
    component = create_component(Settings(llm_base_url=fake_llm.base_url, llm_max_retries=0), bus)
    await topology.start(component, bus)
    await bus.deliver(key("robot1", Topic.SCENE), a_scene("a man holding a knife near other people"), deadline_s=5)
    events = await inbox.wait_final()
    await component.stop()
    assert [(e.final, e.source) for e in events] == [(True, Source.RULES)]
    assert events[0].assessment.criticality_level is Level.HIGH and fake_llm.requests == []


async def test_hybrid_with_a_dead_llm_sends_the_triage_again_as_final(bus: Bus, fake_llm: FakeLLM) -> None:
    fake_llm.reset("500")
    inbox = Inbox(bus)
    settings = Settings(llm_base_url=fake_llm.base_url, llm_max_retries=0, t_max_s=3)
    component = create_component(settings, bus)
    await topology.start(component, bus)
    await bus.deliver(key("robot1", Topic.SCENE), a_scene(UNREAD_POSTURE), deadline_s=5)
    events = await inbox.wait_final()
    await component.stop()
    assert [e.final for e in events] == [False, True]
    assert events[1].source is Source.RULES and "LLM unavailable" in events[1].assessment.rationale
    assert events[1].assessment.criticality_level is events[0].assessment.criticality_level


async def test_a_resent_scene_is_assessed_once(bus: Bus) -> None:
    inbox = Inbox(bus)
    component = create_component(Settings(reasoner="rules"), bus)
    await topology.start(component, bus)
    s = a_scene("a trash bag in a hallway", obs="dup1")
    await bus.deliver(key("robot1", Topic.SCENE), s, deadline_s=5)
    await bus.deliver(key("robot1", Topic.SCENE), s, deadline_s=5)
    await inbox.wait_final()
    await component.worker.drain()
    await component.stop()
    assert len(inbox.events) == 1


def test_llm_budget_is_what_is_left_of_t_max() -> None:
    lat = Latency(camera_s=1.0, heatmap_s=1.5, caption_s=2.5)
    assert llm_budget_s(20.0, lat) == 20.0 - 5.0 - 1.0
    assert llm_budget_s(5.0, Latency()) == 4.5
