"""No poison message on the bus (issue #10, finding 3, bus side): a handler that keeps failing, or a
message that is not its contract, is answered for good — stored as a dead message, logged once,
counted — and the sender stops. Nothing is retried forever."""

from __future__ import annotations

import asyncio
import logging
import subprocess
import sys
import time
from pathlib import Path

import pytest
from prometheus_client import REGISTRY

from shared.bus import Bus, BusConfig, MessageDead, MessageRejected
from shared.contracts import Context, Observation, Scene
from shared.dead_messages import read_dead_messages
from shared.keys import Topic, all_robots, key
from tests.conftest import REPO, RouterProcess

PEER = [sys.executable, str(Path(__file__).with_name("bus_peer.py"))]


def metric(name: str, **labels: str) -> float:
    return REGISTRY.get_sample_value(name, labels) or 0.0


def obs(robot: str = "r1") -> Observation:
    return Observation(robot_id=robot, context=Context(location_type="lab", zone="z"))


async def peer_bus(tmp_path: Path, **kw: object) -> Bus:
    bus = Bus(BusConfig(mode="peer", dead_path=tmp_path / "dead.db", **kw))  # type: ignore[arg-type]
    await bus.connect()
    return bus


async def test_handler_that_keeps_failing_is_stored_dead_and_the_sender_stops(
        tmp_path: Path, caplog: pytest.LogCaptureFixture) -> None:
    bus = await peer_bus(tmp_path, handler_attempts=3)
    calls = 0

    async def broken(_obs: Observation, _key: str) -> None:
        nonlocal calls
        calls += 1
        raise OverflowError("date value out of range")

    try:
        bus.serve(all_robots(Topic.OBSERVATION), Observation, broken)
        sent = obs("poison1")
        before = metric("sayso_bus_dead_messages_total", topic="observation", reason="handler_failed")
        t0 = time.monotonic()
        with caplog.at_level(logging.WARNING, logger="sayso.bus"), pytest.raises(MessageDead):
            await bus.publish_acked(key("poison1", Topic.OBSERVATION), sent, deadline_s=30)
        assert time.monotonic() - t0 < 5, "the sender kept retrying a message its receiver gave up on"
        assert calls == 3  # exactly SAYSO_BUS_HANDLER_ATTEMPTS runs, then no more
        errors = [r for r in caplog.records if r.levelno >= logging.ERROR and "handler for" in r.getMessage()]
        assert len(errors) == 1 and "dead message" in errors[0].getMessage()  # logged at ERROR once
        assert metric("sayso_bus_dead_messages_total", topic="observation", reason="handler_failed") == before + 1
        [dead] = read_dead_messages(tmp_path / "dead.db")  # durable, with the error and the message itself
        assert dead.reason == "handler_failed" and dead.attempts == 3 and "OverflowError" in dead.error
        assert Observation.model_validate_json(dead.payload).observation_id == sent.observation_id
        assert bus.dead.count == 1 and bus.dead.latest is not None
        # The bus is not stuck behind it: the next message is handled as ever.
        bus.serve(all_robots(Topic.SCENE), Scene, _ok)
        scene = Scene(observation_id=sent.observation_id, robot_id="poison1", context=sent.context,
                      captured_at=sent.captured_at, caption="a clear corridor")
        assert await bus.publish_acked(key("poison1", Topic.SCENE), scene, deadline_s=5) == 1
    finally:
        await bus.close()


async def _ok(_msg: Scene, _key: str) -> None:
    return None


async def test_invalid_message_is_rejected_at_once_not_retried(tmp_path: Path,
                                                               caplog: pytest.LogCaptureFixture) -> None:
    bus = await peer_bus(tmp_path)
    handled: list[Observation] = []

    async def on_obs(o: Observation, _key: str) -> None:
        handled.append(o)

    try:
        bus.serve(all_robots(Topic.OBSERVATION), Observation, on_obs)
        not_an_observation = Scene(observation_id="o1", robot_id="r9", context=Context(location_type="lab", zone="z"),
                                   captured_at=obs().captured_at, caption="wrong contract on this key")
        retries = metric("sayso_bus_retries_total", topic="observation")
        t0 = time.monotonic()
        with caplog.at_level(logging.ERROR, logger="sayso.bus"), pytest.raises(MessageRejected, match="caption"):
            await bus.publish_acked(key("r9", Topic.OBSERVATION), not_an_observation, deadline_s=30)
        assert time.monotonic() - t0 < 2
        assert metric("sayso_bus_retries_total", topic="observation") == retries  # not sent a second time
        assert metric("sayso_bus_refused_total", topic="observation", reason="invalid") >= 1
        assert sum("rejected by its receiver as invalid" in r.getMessage() for r in caplog.records) == 1
        assert not handled
        [dead] = read_dead_messages(tmp_path / "dead.db")
        assert dead.reason == "invalid" and "extra" in dead.error.lower()
    finally:
        await bus.close()


async def test_hung_handler_counts_as_failed_and_ends_dead(tmp_path: Path) -> None:
    bus = await peer_bus(tmp_path, handler_attempts=2, handler_timeout_s=0.3)
    runs = 0

    async def hangs(_obs: Observation, _key: str) -> None:
        nonlocal runs
        runs += 1
        await asyncio.Event().wait()

    try:
        bus.serve(all_robots(Topic.OBSERVATION), Observation, hangs)
        t0 = time.monotonic()
        with pytest.raises(MessageDead):
            await bus.publish_acked(key("r5", Topic.OBSERVATION), obs("r5"), deadline_s=30)
        assert time.monotonic() - t0 < 5 and runs == 2
        [dead] = bus.dead.recent()
        assert "SAYSO_BUS_HANDLER_TIMEOUT_S" in dead.error
    finally:
        await bus.close()


async def test_slow_handler_runs_once_and_its_retries_wait_for_it(tmp_path: Path) -> None:
    """A handler slower than the sender's acknowledgement timeout: the retries that arrive meanwhile
    wait for the run in progress instead of being acknowledged before it has finished (or running it twice)."""
    bus = await peer_bus(tmp_path, ack_timeout_s=0.2, handler_timeout_s=5.0)
    runs = 0
    finished = False

    async def slow(_obs: Observation, _key: str) -> None:
        nonlocal runs, finished
        runs += 1
        await asyncio.sleep(0.8)
        finished = True

    try:
        bus.serve(all_robots(Topic.OBSERVATION), Observation, slow)
        assert await bus.publish_acked(key("r6", Topic.OBSERVATION), obs("r6"), deadline_s=10) == 1
        assert finished, "acknowledged before the handler had finished"
        assert runs == 1
    finally:
        await bus.close()


async def test_poison_across_processes_through_a_real_router(router: RouterProcess, tmp_path: Path) -> None:
    """A receiver in its own process whose handler always raises (as the dispatcher did for a far-future
    captured_at): the sender, in this process, stops within seconds; the receiver's file holds the message."""
    dead_file = tmp_path / "receiver-dead.db"
    receiver = subprocess.Popen([*PEER, "poison", router.endpoint, str(dead_file)], cwd=REPO,
                                stdout=subprocess.PIPE, text=True)
    sender = Bus(BusConfig(mode="client", connect=[router.endpoint]))
    await sender.connect()
    try:
        assert receiver.stdout is not None and receiver.stdout.readline().strip() == "ready"
        sent = obs("poison2")
        t0 = time.monotonic()
        with pytest.raises(MessageDead):
            await sender.publish_acked(key("poison2", Topic.OBSERVATION), sent, deadline_s=60)
        assert time.monotonic() - t0 < 15
        receiver.terminate()
        out = receiver.communicate(timeout=10)[0]
        assert out.count("call ") == 3  # three attempts, then dead; never a fourth
        [dead] = read_dead_messages(dead_file)
        assert dead.reason == "handler_failed" and "OverflowError" in dead.error
        assert Observation.model_validate_json(dead.payload).observation_id == sent.observation_id
    finally:
        receiver.kill()
        await sender.close()
