"""Interchangeable replicas of a stage over a real `sayso router` (shared/replicas.py, shared/bus.py):
rendezvous ownership, each hand-off handled by exactly one replica, a killed replica's robots taken over
within 2 s with nothing it had accepted lost (the sender's custody), a joiner taking its share at once."""

from __future__ import annotations

import asyncio
import subprocess
import sys
import time
from collections import Counter
from collections.abc import AsyncIterator, Callable
from dataclasses import dataclass, field

import pytest

from shared import replicas, topology
from shared.bus import Bus, BusConfig
from shared.contracts import Context, Observation, Scene
from shared.keys import Topic, key
from tests.conftest import REPO, RouterProcess

ROBOTS = [f"robot-{n}" for n in range(20)]


def observation(robot: str) -> Observation:
    return Observation(robot_id=robot, context=Context(location_type="corridor", zone="z1"),
                       caption="a box in the corridor")


# -- rendezvous, pure ---------------------------------------------------------------------------------


def test_rendezvous_spreads_robots_evenly_and_moves_only_what_it_must() -> None:
    robots = [f"r{n}" for n in range(2000)]
    four = {"a", "b", "c", "d"}
    owners = {r: replicas.owner(four, r) for r in robots}
    shares = Counter(owners.values())
    assert set(shares) == four and all(400 <= n <= 600 for n in shares.values()), shares
    # One leaves: only its robots move, and they spread over the other three.
    three = four - {"d"}
    moved = {r for r in robots if replicas.owner(three, r) != owners[r]}
    assert moved == {r for r, o in owners.items() if o == "d"}
    assert set(Counter(replicas.owner(three, r) for r in moved)) == three
    # One joins: it takes about a fifth, all of it from the others, and nothing else moves.
    five = four | {"e"}
    gained = {r for r in robots if replicas.owner(five, r) != owners[r]}
    assert all(replicas.owner(five, r) == "e" for r in gained) and 300 <= len(gained) <= 500
    assert replicas.owner(set(), "r1") is None


def test_replica_ids_and_keys() -> None:
    rid = replicas.new_replica_id()
    assert replicas.check_replica_id(rid) == rid
    with pytest.raises(ValueError, match="replica id"):
        replicas.check_replica_id("a/b")
    assert replicas.token_key("perception", "p1") == "sayso/@replicas/perception/p1"
    addressed = replicas.addressed("sayso/r1/observation", "p1")
    assert replicas.unaddressed(addressed) == "sayso/r1/observation"


# -- over a router --------------------------------------------------------------------------------------


@dataclass
class Replica:
    """A perception replica on its own session: records what it accepts; `finish` publishes the scene (the
    put that settles the sender's custody)."""

    bus: Bus
    finish: bool = True
    seen: list[tuple[str, str]] = field(default_factory=list)  # (robot, observation id)

    async def start(self) -> Replica:
        async def accept(obs: Observation, _key: str) -> None:
            self.seen.append((obs.robot_id, obs.observation_id))
            if self.finish:
                self.bus.publish(key(obs.robot_id, Topic.SCENE), Scene(
                    observation_id=obs.observation_id, robot_id=obs.robot_id, context=obs.context,
                    captured_at=obs.captured_at, caption=obs.caption or ""))

        topology.register(self.bus, [topology.HandOff(Topic.OBSERVATION, accept)])
        await self.bus.connect()
        return self

    @property
    def ids(self) -> set[str]:
        return {i for _, i in self.seen}


@pytest.fixture
async def make_bus(router: RouterProcess) -> AsyncIterator[Callable[..., Bus]]:
    made: list[Bus] = []

    def make(**config: object) -> Bus:
        bus = Bus(BusConfig(mode="client", connect=[router.endpoint], ack_timeout_s=0.5, **config))  # type: ignore[arg-type]
        made.append(bus)
        return bus

    yield make
    for bus in made:
        await bus.close()


async def sender(make_bus: Callable[..., Bus]) -> Bus:
    edge = make_bus()
    topology.declare_routes(edge)
    await edge.connect()
    return edge


async def members(bus: Bus, n: int, timeout: float = 10.0) -> frozenset[str]:
    deadline = time.monotonic() + timeout
    while len(bus.members("perception")) != n:
        assert time.monotonic() < deadline, f"never saw {n} perception replicas: {bus.members('perception')}"
        await asyncio.sleep(0.02)  # liveliness tokens propagate through the router
    return bus.members("perception")


async def test_two_replicas_share_the_robots_each_observation_handled_once(make_bus: Callable[..., Bus]) -> None:
    a, b = await Replica(make_bus()).start(), await Replica(make_bus()).start()
    edge = await sender(make_bus)
    live = await members(edge, 2)
    sent = [observation(robot) for robot in ROBOTS for _ in range(3)]
    acks = await asyncio.gather(*(edge.deliver(key(o.robot_id, Topic.OBSERVATION), o, deadline_s=10) for o in sent))
    assert acks == [1] * len(sent)  # one receiver each, never both
    assert a.ids.isdisjoint(b.ids) and a.ids | b.ids == {o.observation_id for o in sent}
    assert a.seen and b.seen  # both have robots
    for replica in (a, b):  # every robot's frames at its rendezvous owner, and only there
        assert {replicas.owner(live, r) for r, _ in replica.seen} == {replica.bus.replica_id}
    await asyncio.sleep(0.2)
    assert edge.custody(Topic.OBSERVATION.value) == 0  # each settled by its scene


async def test_a_killed_replica_is_taken_over_within_2_s_and_what_it_held_is_not_lost(
        router: RouterProcess, make_bus: Callable[..., Bus]) -> None:
    doomed = subprocess.Popen([sys.executable, "-m", "tests.shared.bus_peer", "replica", router.endpoint, "doomed"],
                              cwd=REPO, stdout=subprocess.PIPE, text=True)
    try:
        assert doomed.stdout is not None and doomed.stdout.readline().strip() == "ready"
        survivor = await Replica(make_bus()).start()
        edge = await sender(make_bus)
        live = await members(edge, 2)
        theirs = [r for r in ROBOTS if replicas.owner(live, r) == "doomed"]
        assert theirs, "rendezvous gave the doomed replica no robot"
        held = [observation(r) for r in theirs]
        for o in held:  # accepted (acknowledged) by the doomed replica, which never finishes them
            assert await edge.deliver(key(o.robot_id, Topic.OBSERVATION), o, deadline_s=10) == 1
        assert edge.custody(Topic.OBSERVATION.value) == len(held)
        assert not survivor.ids & {o.observation_id for o in held}

        killed = time.monotonic()
        doomed.kill()
        deadline = killed + 5
        while not {o.observation_id for o in held} <= survivor.ids:
            assert time.monotonic() < deadline, "the survivor never got what the dead replica held"
            await asyncio.sleep(0.01)
        takeover_s = time.monotonic() - killed
        assert takeover_s <= 2.0, f"takeover took {takeover_s:.2f} s"
        assert await members(edge, 1) == {survivor.bus.replica_id}
        fresh = observation(theirs[0])  # the dead replica's robots now go to the survivor
        assert await edge.deliver(key(fresh.robot_id, Topic.OBSERVATION), fresh, deadline_s=5) == 1
        assert fresh.observation_id in survivor.ids
    finally:
        doomed.kill()
        doomed.wait(10)


async def test_a_joiner_takes_its_share_without_a_restart(make_bus: Callable[..., Bus]) -> None:
    first = await Replica(make_bus()).start()
    edge = await sender(make_bus)
    await members(edge, 1)
    for robot in ROBOTS:
        o = observation(robot)
        await edge.deliver(key(robot, Topic.OBSERVATION), o, deadline_s=10)
    assert len(first.seen) == len(ROBOTS)
    joiner = await Replica(make_bus()).start()
    live = await members(edge, 2)
    for robot in ROBOTS:
        o = observation(robot)
        await edge.deliver(key(robot, Topic.OBSERVATION), o, deadline_s=10)
    mine = {r for r in ROBOTS if replicas.owner(live, r) == joiner.bus.replica_id}
    assert mine and {r for r, _ in joiner.seen} == mine
    assert len(first.seen) == 2 * len(ROBOTS) - len(mine)
