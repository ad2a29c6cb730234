"""No poison in the dispatcher (issue #10, finding 3): `captured_at=9999-12-31T23:59:59+00:00` made
`deadline_for` raise OverflowError, so the assessment's hand-off was retried for ever and neither the
alert nor the T_max fallback ever came. Every value a contract accepts must now be handled: a
capture time in the future or older than T_max counts T_max from receipt, and the fallback still
fires. Checked over the real bus, and over arbitrary valid messages with hypothesis."""

from __future__ import annotations

from datetime import UTC, datetime, timedelta, timezone
from typing import Any

from hypothesis import HealthCheck, Phase, assume, given, settings
from hypothesis import strategies as st
from prometheus_client import REGISTRY

from services.dispatcher.timing import clock_deadline, delivery_deadline, seconds_between
from shared.contracts import (
    Assessment,
    AssessmentEvent,
    Context,
    DeliveryStatus,
    Latency,
    Observation,
    Source,
)
from shared.keys import Topic, key
from shared.policy import Feasibility, Level, TimeSensitivity
from tests.dispatcher.conftest import Running, assessment, observation
from tests.dispatcher.harness import Receiver, Robot, until

FAR_FUTURE = datetime(9999, 12, 31, 23, 59, 59, tzinfo=UTC)


def _retries(topic: str) -> float:
    return REGISTRY.get_sample_value("sayso_bus_retries_total", {"topic": topic}) or 0.0


async def test_a_far_future_assessment_is_acknowledged_once_and_delivered(running: Running, robot: Robot,
                                                                          webhook: Receiver) -> None:
    event = assessment(clock=running.clock)
    event.captured_at = FAR_FUTURE
    retries = _retries("assessment")
    await running.bus.deliver(key("r1", Topic.ASSESSMENT), event, deadline_s=10)  # acknowledged: stored
    assert _retries("assessment") == retries  # on the first try, not after a retry loop
    rows = running.dispatcher.store.deliveries(observation_id=event.observation_id)
    assert rows and all(r.delivery.status is not DeliveryStatus.DEAD_LETTER for r in rows)
    # Ordered as if captured on receipt: T_max from now, not from the year 9999.
    assert all(seconds_between(running.clock.now(), r.deadline) == 20 for r in rows)
    await until(lambda: len(webhook.processed) == 1 and bool(robot.speech), what="the alert delivered")


async def test_the_t_max_fallback_fires_for_a_far_future_observation(running: Running, robot: Robot) -> None:
    obs = observation()
    obs.captured_at = FAR_FUTURE
    running.bus.publish(key("r1", Topic.OBSERVATION), obs)  # what the edge does; the dispatcher observes
    running.bus.subscribe(key("r1", Topic.OBSERVATION), Observation, running.dispatcher.on_observation)
    running.bus.publish(key("r1", Topic.OBSERVATION), obs)
    await until(lambda: running.dispatcher.store.watch(obs.observation_id) is not None, what="the clock started")
    await running.advance(20)
    rows = running.dispatcher.store.deliveries(observation_id=obs.observation_id)
    assert rows
    found = running.dispatcher.store.decision(rows[0].decision_id)
    assert found is not None and found[0].source is Source.FALLBACK and found[0].captured_at == FAR_FUTURE
    await until(lambda: any(s.observation_id == obs.observation_id for s in robot.speech), what="fallback spoken")


def test_deadlines_are_total_at_the_ends_of_the_calendar() -> None:
    now = datetime(2026, 1, 1, tzinfo=UTC)
    ends = [datetime.min, datetime.max, datetime.min.replace(tzinfo=timezone(timedelta(hours=14))),
            datetime.max.replace(tzinfo=timezone(timedelta(hours=-14))), FAR_FUTURE, now - timedelta(hours=1)]
    for captured in ends:
        assert delivery_deadline(captured, now, 20) == now + timedelta(seconds=20)
    assert delivery_deadline(now - timedelta(seconds=5), now, 20) == now + timedelta(seconds=15)
    assert delivery_deadline(now.replace(tzinfo=None), now, 20) == now + timedelta(seconds=20)  # naive is UTC
    for spent in (0.0, 1e308, float("inf")):
        assert now <= clock_deadline(now, 20, spent) <= now + timedelta(seconds=20)
    assert clock_deadline(now, 20, 2.0) == now + timedelta(seconds=18)


# -- any valid message ----------------------------------------------------------------------------

ids = st.from_regex(r"[A-Za-z0-9_-]{1,64}", fullmatch=True)
offsets = st.integers(min_value=-(24 * 60 - 1), max_value=24 * 60 - 1).map(lambda m: timezone(timedelta(minutes=m)))
times = st.one_of(st.datetimes(), st.datetimes(timezones=offsets), st.just(FAR_FUTURE), st.just(datetime.max))
seconds = st.one_of(st.none(), st.floats(min_value=0, max_value=1e308, allow_nan=False, allow_infinity=False))
latencies = st.builds(Latency, camera_s=seconds, heatmap_s=seconds, caption_s=seconds, llm_s=seconds,
                      comm_s=seconds, total_s=seconds)
contexts = st.builds(Context, location_type=st.sampled_from(["corridor", "kitchen", "lab 2"]), zone=ids,
                     people_count=st.integers(0, 100_000), vulnerable_present=st.booleans())


@st.composite
def assessments(draw: Any) -> Assessment:
    hazard = draw(st.sampled_from(["sharp_object", "weapon", "fire_smoke", "spill", "unknown", "none"]))
    level = draw(st.sampled_from([Level.LOW, Level.MEDIUM] if hazard == "none" else list(Level)))
    rho = draw(st.floats(min_value=0, max_value=4.99 if hazard == "none" else 10))
    message = draw(st.text(st.characters(codec="utf-8", exclude_categories=["Cs"]), min_size=1, max_size=600)
                   .filter(lambda t: t.strip() != ""))
    return Assessment(hazard=hazard, criticality_level=level, time_sensitivity=draw(st.sampled_from(TimeSensitivity)),
                      feasibility=draw(st.sampled_from(Feasibility)), risk_score=rho, message=message)


# No shrinking: each example runs the dispatcher for 21 virtual seconds, and a failure is reported
# with the example as drawn.
@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture],
          phases=[Phase.explicit, Phase.reuse, Phase.generate])
@given(st.data())
async def test_no_valid_message_makes_a_handler_raise(running: Running, robot: Robot, data: st.DataObject) -> None:
    """Whatever a valid observation and assessment carry (any capture time, offset or none; stage
    durations up to 1e308 s; 64-character ids; any message), the handlers return, the deliveries are
    sent, and an observation without an answer gets its fallback by T_max."""
    robot_id, context = data.draw(ids), data.draw(contexts)
    obs = Observation(observation_id=data.draw(ids), robot_id=robot_id, context=context,
                      captured_at=data.draw(times), latency=data.draw(latencies))
    event = AssessmentEvent(observation_id=data.draw(ids), robot_id=robot_id, context=context,
                            captured_at=data.draw(times), assessment=data.draw(assessments()),
                            source=data.draw(st.sampled_from([Source.LLM, Source.RULES])),
                            final=data.draw(st.booleans()), latency=data.draw(latencies))
    store = running.dispatcher.store
    # The dispatcher is shared by the examples: ids an earlier example used would make this one a
    # late answer for that one, which is a different story (tests/dispatcher/test_tmax.py).
    fresh = [i for i in (obs.observation_id, event.observation_id)
             if store.watch(i) is None and not store.deliveries(observation_id=i)]
    assume(obs.observation_id != event.observation_id and len(fresh) == 2)
    await running.dispatcher.on_observation(obs, f"sayso/{robot_id}/observation")
    await running.dispatcher.on_assessment(event, f"sayso/{robot_id}/assessment")
    await running.drive(21)  # past T_max: the observation's fallback, the held triage's too
    assert running.dispatcher.store.deliveries(observation_id=obs.observation_id) or \
        running.dispatcher.store.watch(obs.observation_id) is not None
    found = [running.dispatcher.store.decision(r.decision_id)
             for r in running.dispatcher.store.deliveries(observation_id=obs.observation_id)]
    assert all(f is not None for f in found)
    watch = running.dispatcher.store.watch(obs.observation_id)
    assert watch is not None and watch.state.value == "fallback"  # the fallback went out
    # Every delivery is finished: delivered, or made moot by the next decision for the zone (an alarm /
    # light / navigation state superseded, or the incident resolved by a clear report in the same instant:
    # a fallback due at once, because the edge reported more than T_max spent, then the real answer).
    moot = ("superseded:", "resolved:")
    unfinished = [r.delivery for r in running.dispatcher.store.all_deliveries()
                  if r.delivery.status not in (DeliveryStatus.DELIVERED, DeliveryStatus.DEAD_LETTER)]
    failed = [r.delivery for r in running.dispatcher.store.all_deliveries()
              if r.delivery.status is DeliveryStatus.DEAD_LETTER
              and not any(m in (r.delivery.last_error or "") for m in moot)]
    assert not unfinished and not failed, [(d.channel, d.status, d.last_error) for d in unfinished + failed]
