"""Two dispatchers on one PostgreSQL database, each on its own bus session (its own replica id), one
virtual clock: what they decide together happens once — the T_max fallback of an observation both saw, an
incident for one key whichever of them the assessments reach, a re-notification of an unacknowledged
High, an on-call step (issue 16) even when both sweeps read the incident before either took it; and a
silence set through one mutes the other. (Real concurrency: tests/dispatcher/test_store.py
for the lock and the claims, tests/e2e/test_scale_out.py for processes killed mid-run.)"""

from __future__ import annotations

from collections.abc import AsyncIterator, Iterator
from contextlib import asynccontextmanager
from datetime import timedelta
from pathlib import Path

import pytest
from pydantic import SecretStr

from services.dispatcher.clock import VirtualClock
from services.dispatcher.service import DispatcherComponent
from shared import topology
from shared.bus import Bus, BusConfig
from shared.contracts import IncidentState, Silence
from shared.keys import Topic, key
from shared.procs import free_port
from shared.settings import Settings
from tests.dispatcher.conftest import Running, assessment, observation
from tests.dispatcher.harness import Receiver, Robot, SmtpServer, until


@asynccontextmanager
async def two_dispatchers(settings: Settings, pg_url: str, clock: VirtualClock) -> AsyncIterator[tuple[Running,
                                                                                                       Running]]:
    port = free_port()
    first = Bus(BusConfig(mode="peer", listen=[f"tcp/127.0.0.1:{port}"], ack_timeout_s=0.5))
    second = Bus(BusConfig(mode="peer", connect=[f"tcp/127.0.0.1:{port}"], ack_timeout_s=0.5))
    await first.connect()
    await second.connect()
    Robot(first).serve()
    shared_db = settings.model_copy(update={"db_url": SecretStr(pg_url), "tts": "none"})
    components = [DispatcherComponent(shared_db, bus, clock=clock) for bus in (first, second)]
    try:
        for component, bus in zip(components, (first, second), strict=True):
            await topology.start(component, bus)
        yield Running(components[0], clock, first), Running(components[1], clock, second)
    finally:
        for component in components:
            await component.stop()
        await second.close()
        await first.close()


@pytest.fixture
async def pair(settings: Settings, pg_url: str, clock: VirtualClock) -> AsyncIterator[tuple[Running, Running]]:
    async with two_dispatchers(settings, pg_url, clock) as running:
        yield running


async def test_the_fallback_of_an_observation_both_saw_fires_once(pair: tuple[Running, Running]) -> None:
    a, b = pair
    obs = observation(robot="r1", zone="hall")
    a.bus.publish(key("r1", Topic.OBSERVATION), obs)
    await until(lambda: all(r.dispatcher.tmax is not None and obs.observation_id in r.dispatcher.tmax._timers
                            for r in pair), what="both dispatchers' clocks armed")
    await a.advance(25)
    await a.sent()
    await b.sent()
    decisions = list(a.dispatcher.store.deliveries(observation_id=obs.observation_id))
    latest = a.dispatcher.store.latest_observation_decision(obs.observation_id)
    assert latest is not None and latest.source.value == "fallback"
    assert len({r.decision_id for r in decisions}) == 1  # one decision, whoever's clock fired


async def test_one_incident_for_a_key_whichever_dispatcher_decides(pair: tuple[Running, Running],
                                                                  webhook: Receiver) -> None:
    a, b = pair
    for n in range(6):
        runner = (a, b)[n % 2]
        await runner.dispatcher.accept(assessment(robot="r1", zone="hall", clock=runner.clock))
    incidents = a.dispatcher.store.active_incidents(robot_id="r1", zone="hall")
    assert len(incidents) == 1 and len(incidents[0].incident.history) == 6
    await until(lambda: len(webhook.processed) >= 1, what="the announcement")
    await a.sent()
    await b.sent()
    assert len(webhook.processed) == 1  # the five repeats folded into it, by either dispatcher


async def test_a_high_is_renotified_once_and_a_silence_holds_for_both(pair: tuple[Running, Running],
                                                                      webhook: Receiver) -> None:
    a, b = pair
    await a.dispatcher.accept(assessment(robot="r1", zone="hall", clock=a.clock))
    await until(lambda: len(webhook.processed) == 1, what="the announcement")
    await a.advance(a.dispatcher.settings.renotify_s + 1)
    for runner in pair:  # both sweep: the re-notification is re-checked under the zone's lock
        await runner.dispatcher.sweep()
    await a.sent()
    await b.sent()
    await until(lambda: len(webhook.processed) == 2, what="one reminder")
    row = a.dispatcher.store.active_incident("r1", "hall", "sharp_object")
    assert row is not None and row.renotified == 1
    # A silence set through one dispatcher's API mutes the other's decisions.
    a.dispatcher.add_silence(Silence(silence_id="s1", zone="quiet", starts_at=a.clock.now(),
                                     ends_at=a.clock.now() + timedelta(hours=1)))
    decided = await b.dispatcher.accept(assessment(robot="r2", zone="quiet", clock=b.clock))
    assert decided is not None and any(s.reason.value == "silenced" for s in decided.suppressed)


@pytest.fixture
def pager() -> Iterator[Receiver]:
    r = Receiver().start()
    yield r
    r.stop()


async def test_an_oncall_step_is_taken_once_when_both_dispatchers_find_it_due(
        settings: Settings, pg_url: str, clock: VirtualClock, tmp_path: Path, smtp: SmtpServer,
        pager: Receiver) -> None:
    chains = tmp_path / "oncall.yaml"
    chains.write_text(f"""
chains:
  remote:
    levels: [High]
    steps:
      - after_s: 0
        email: [duty-officer@example.org]
      - after_s: 300
        email: [deputy@example.org]
        webhook: ["{pager.url}/page"]
      - after_s: 900
        email: [site-manager@example.org]
""")
    settings.oncall_file, settings.renotify_s = chains, 3600  # the chain alone, no reminders in between
    async with two_dispatchers(settings, pg_url, clock) as (a, b):
        high = await a.dispatcher.accept(assessment(robot="r1", zone="hall", clock=a.clock))
        assert high is not None and high.incident_id
        await until(lambda: len([m for m in smtp.messages if m["To"] == "duty-officer@example.org"]) == 1,
                    what="step 1")
        # Dispatcher b's sweep read the incident before step 2 was taken (the race the lock closes) ...
        seen_by_b = b.dispatcher.store.incident(high.incident_id)
        assert seen_by_b is not None and seen_by_b.incident.oncall[0].steps_done == 1
        await a.advance(301)
        await a.dispatcher.sweep()  # ... step 2 is taken (by either sweeper: both run as the clock moves) ...
        await a.sent()
        await b.sent()
        await until(lambda: bool(pager.processed)
                    and any(m["To"] == "deputy@example.org" for m in smtp.messages), what="step 2")
        taken = a.dispatcher.store.incident(high.incident_id)
        assert taken is not None
        a.dispatcher.acknowledge(taken, "deputy")  # ... and acknowledged, through a ...
        await b.dispatcher.oncall_steps(seen_by_b, b.clock.now())  # ... then b acts on what it read: nothing
        await b.dispatcher.sweep()
        await a.sent()
        await b.sent()
        row = a.dispatcher.store.incident(high.incident_id)
        assert row is not None and row.incident.state is IncidentState.ACKNOWLEDGED
        steps = [h.message for h in row.incident.history if h.message.startswith("on-call")]
        assert [m.split(" of ")[0] for m in steps] == ["on-call step 1", "on-call step 2"]
        [progress] = row.incident.oncall
        assert progress.steps_done == 2 and progress.stopped == "acknowledged"
        assert len([m for m in smtp.messages if m["To"] == "deputy@example.org"]) == 1
        assert len(pager.processed) == 1
