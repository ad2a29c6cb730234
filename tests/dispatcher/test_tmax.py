"""T_max (Eq. 14) on virtual time: the clock starts at capture; the fallback goes out with
source `fallback`; a late assessment updates the incident (escalation delivered, else recorded)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pytest
from prometheus_client import REGISTRY

from services.dispatcher.clock import settle
from shared.contracts import UNKNOWN_HAZARD, Channel, Latency, Source, SuppressionReason
from shared.policy import Level
from shared.settings import Settings
from tests.dispatcher.conftest import Running, assessment, low, medium, observation
from tests.dispatcher.harness import Receiver, Robot, until


def _sources(running: Running, observation_id: str) -> set[Source]:
    """Which reasoners' decisions produced the deliveries of one observation."""
    found = [running.dispatcher.store.decision(r.decision_id)
             for r in running.dispatcher.store.deliveries(observation_id=observation_id)]
    return {f[0].source for f in found if f is not None}


async def test_no_assessment_by_t_max_delivers_the_unknown_fallback(running: Running, robot: Robot,
                                                                     webhook: Receiver) -> None:
    obs = observation(camera_s=1.5, heatmap_s=0.5)  # 2 s spent before the dispatcher saw it
    await running.dispatcher.on_observation(obs, "sayso/r1/observation")
    await running.advance(17.9)
    assert running.dispatcher.store.deliveries(observation_id=obs.observation_id) == []
    await running.advance(0.2)  # 18.1 s after it was seen = 20.1 s after capture
    rows = running.dispatcher.store.deliveries(observation_id=obs.observation_id)
    assert {r.delivery.channel for r in rows} >= {Channel.SPEECH, Channel.ALARM, Channel.WEBHOOK}
    found = running.dispatcher.store.decision(rows[0].decision_id)
    assert found is not None
    decision = found[0]
    assert decision.source is Source.FALLBACK and decision.hazard == UNKNOWN_HAZARD
    assert decision.criticality is Level.MEDIUM and "could not assess" in decision.message
    await until(lambda: bool(webhook.processed) and bool(robot.speech), what="fallback delivered")
    assert robot.speech[0].text == decision.message

    # The LLM answers late with something no worse: recorded, not re-announced.
    late = await running.dispatcher.accept(low(observation_id=obs.observation_id, clock=running.clock))
    assert late is not None and late.source is Source.LLM
    after = running.dispatcher.store.deliveries(observation_id=obs.observation_id)
    assert [r.delivery.delivery_id for r in after] == [r.delivery.delivery_id for r in rows]
    assert late.incident_id
    row = running.dispatcher.store.incident(late.incident_id)
    assert row is not None and row.incident.history[-1].announced is False
    assert row.incident.suppressed[-1].reason is SuppressionReason.COOLDOWN
    assert "late" in row.incident.suppressed[-1].detail
    # ... and the "unknown" placeholder incident is closed as superseded.
    assert decision.incident_id
    old = running.dispatcher.store.incident(decision.incident_id)
    assert old is not None and old.incident.state.value == "resolved"


async def test_late_escalation_is_delivered(running: Running, robot: Robot, webhook: Receiver,
                                            coordination: Receiver) -> None:
    obs = observation()
    await running.dispatcher.on_observation(obs, "sayso/r1/observation")
    await running.advance(21)
    await until(lambda: len(webhook.processed) == 1, what="fallback")
    late = await running.dispatcher.accept(assessment(observation_id=obs.observation_id, clock=running.clock))
    assert late is not None and late.criticality is Level.HIGH
    await until(lambda: len(webhook.processed) == 2 and len(coordination.processed) == 2, what="escalation")


async def test_final_in_time_cancels_the_clock(running: Running, robot: Robot) -> None:
    obs = observation()
    await running.dispatcher.on_observation(obs, "sayso/r1/observation")
    await running.advance(5)
    d = await running.dispatcher.accept(medium(observation_id=obs.observation_id, clock=running.clock))
    assert d is not None and d.source is Source.LLM
    await running.advance(60)
    assert _sources(running, obs.observation_id) == {Source.LLM}


async def test_low_triage_is_held_then_used_as_fallback(running: Running, robot: Robot) -> None:
    obs = observation()
    await running.dispatcher.on_observation(obs, "sayso/r1/observation")
    triage = medium(observation_id=obs.observation_id, final=False, source=Source.RULES, clock=running.clock)
    assert await running.dispatcher.accept(triage) is None  # held, nothing sent yet
    await settle()
    assert running.dispatcher.store.deliveries(observation_id=obs.observation_id) == []
    await running.advance(20)
    rows = running.dispatcher.store.deliveries(observation_id=obs.observation_id)
    assert rows
    found = running.dispatcher.store.decision(rows[0].decision_id)
    assert found is not None and found[0].source is Source.FALLBACK and found[0].hazard == "spill"


async def test_low_triage_is_superseded_by_the_final_answer(running: Running, robot: Robot) -> None:
    obs = observation()
    await running.dispatcher.on_observation(obs, "sayso/r1/observation")
    await running.dispatcher.accept(low(observation_id=obs.observation_id, final=False, source=Source.RULES,
                                        clock=running.clock))
    final = await running.dispatcher.accept(medium(observation_id=obs.observation_id, clock=running.clock))
    assert final is not None and final.hazard == "spill"
    await running.advance(60)
    assert _sources(running, obs.observation_id) == {Source.LLM}


async def test_high_triage_goes_out_at_once(running: Running, robot: Robot, coordination: Receiver) -> None:
    obs = observation()
    await running.dispatcher.on_observation(obs, "sayso/r1/observation")
    d = await running.dispatcher.accept(assessment(observation_id=obs.observation_id, final=False,
                                                   source=Source.RULES, clock=running.clock))
    assert d is not None and d.source is Source.RULES
    await until(lambda: len(coordination.processed) == 2, what="High triage delivered")
    # The final answer agrees: folded into the incident, no second set.
    final = await running.dispatcher.accept(assessment(observation_id=obs.observation_id, clock=running.clock))
    assert final is not None and final.incident_id == d.incident_id
    # ... as the same announcement: the triage's deliveries, no cooldown filed against itself.
    assert final.delivery_ids == d.delivery_ids and final.delivery_ids
    assert d.incident_id is not None
    row = running.dispatcher.store.incident(d.incident_id)
    assert row is not None and not row.incident.suppressed and len(row.incident.history) == 1
    await running.advance(30)
    assert len(coordination.processed) == 2


async def test_fallback_uses_the_last_known_criticality(running: Running, robot: Robot) -> None:
    await running.dispatcher.accept(assessment(zone="lab", clock=running.clock))  # High fire earlier
    obs = observation(zone="lab")
    await running.dispatcher.on_observation(obs, "sayso/r1/observation")
    await running.advance(20)
    rows = running.dispatcher.store.deliveries(observation_id=obs.observation_id)
    found = running.dispatcher.store.decision(rows[0].decision_id)
    assert found is not None
    assert found[0].source is Source.FALLBACK and found[0].criticality is Level.HIGH
    assert "last alert here was High" in found[0].message and "lab" in found[0].rationale


async def test_t_max_clock_survives_a_restart(
    make_dispatcher: Callable[..., Any], settings: Settings, robot: Robot
) -> None:
    first = await make_dispatcher(settings)
    obs = observation()
    await first.dispatcher.on_observation(obs, "sayso/r1/observation")
    await first.component.stop()
    second = await make_dispatcher(settings)
    await second.advance(20)
    assert second.dispatcher.store.deliveries(observation_id=obs.observation_id)


def _total_histogram() -> tuple[float, float]:
    """(count, sum) of sayso_total_seconds, the histogram the T_max alert reads."""
    count = REGISTRY.get_sample_value("sayso_total_seconds_count") or 0.0
    total = REGISTRY.get_sample_value("sayso_total_seconds_sum") or 0.0
    return count, total


async def test_fallback_latency_is_the_wait_since_capture(running: Running, robot: Robot,
                                                          webhook: Receiver) -> None:
    before = _total_histogram()
    obs = observation(camera_s=1.5, heatmap_s=0.5)  # captured 2 s before the dispatcher saw it
    await running.dispatcher.on_observation(obs, "sayso/r1/observation")
    await running.advance(18.1)
    rows = running.dispatcher.store.deliveries(observation_id=obs.observation_id)
    assert rows
    found = running.dispatcher.store.decision(rows[0].decision_id)
    assert found is not None and found[0].source is Source.FALLBACK
    # T_max is 20 s: the fallback was decided when it ran out, 20 s after capture, and says so.
    assert found[0].latency.total_s == pytest.approx(20.0, abs=0.01)
    assert found[0].latency.camera_s == 1.5  # the stages that ran are still reported as measured
    await until(lambda: _total_histogram()[0] > before[0], what="first delivery observed")
    count, total = _total_histogram()
    assert count - before[0] == 1 and total - before[1] >= 20.0  # in the T_max alert's range


async def test_held_triage_fallback_reports_the_wait_not_the_triage_latency(running: Running,
                                                                            robot: Robot) -> None:
    obs = observation()
    await running.dispatcher.on_observation(obs, "sayso/r1/observation")
    triage = medium(observation_id=obs.observation_id, final=False, source=Source.RULES, clock=running.clock)
    triage.latency = Latency(caption_s=0.2, llm_s=0.001)
    assert await running.dispatcher.accept(triage) is None
    await running.advance(20)
    rows = running.dispatcher.store.deliveries(observation_id=obs.observation_id)
    found = running.dispatcher.store.decision(rows[0].decision_id)
    assert found is not None and found[0].source is Source.FALLBACK and found[0].hazard == "spill"
    total = found[0].latency.total_s
    assert total is not None and 19.9 <= total <= 20.1
