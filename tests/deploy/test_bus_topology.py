"""What docs/operations.md says about replicas and router meshes, run on real routers and sessions.

- Plain receivers on one key (not replicas of a stage: no liveliness token, e.g. a version before
  issue 13) all receive each acknowledged hand-off, as before; replicas of a stage share them instead
  (tests/shared/test_replicas.py).
- zenoh's sub-chunk wildcard (`$*`) partitions robots by id prefix: the mechanism a per-replica robot
  group would use.
- Two `sayso router` processes meshed with `--connect` carry the acknowledged hand-off between
  clients attached to different routers.
"""

from __future__ import annotations

import asyncio
import signal
import subprocess
import sys
from collections.abc import AsyncIterator, Iterator

import pytest

from shared.bus import Bus, BusConfig
from shared.contracts import Context, Observation
from shared.keys import Topic, all_robots, key
from tests.conftest import REPO, RouterProcess, free_port, wait_for_port


class Replica:
    """A stand-in for one perception process: its own bus session, serving observations."""

    def __init__(self, endpoint: str, pattern: str) -> None:
        self.bus = Bus(BusConfig(mode="client", connect=[endpoint]))
        self.pattern = pattern
        self.seen: list[str] = []

    async def start(self) -> None:
        await self.bus.connect()

        async def accept(obs: Observation, _key: str) -> None:
            self.seen.append(obs.observation_id)

        self.bus.serve(self.pattern, Observation, accept)


def observation(robot: str) -> Observation:
    return Observation(robot_id=robot, context=Context(location_type="corridor", zone="z1"), image=b"\xff\xd8jpeg")


@pytest.fixture
async def edge(router: RouterProcess) -> AsyncIterator[Bus]:
    bus = Bus(BusConfig(mode="client", connect=[router.endpoint], ack_timeout_s=0.5))
    await bus.connect()
    yield bus
    await bus.close()


async def deliver_until_acked_by(bus: Bus, robot: str, acks: int, tries: int = 40) -> Observation:
    """Deliver fresh observations until one is acknowledged by `acks` receivers (declarations take a
    moment to propagate through the router), and return that one."""
    for _ in range(tries):
        obs = observation(robot)
        if await bus.deliver(key(robot, Topic.OBSERVATION), obs, deadline_s=5) >= acks:
            return obs
        await asyncio.sleep(0.05)
    raise AssertionError(f"never acknowledged by {acks} receivers")


async def test_plain_receivers_on_the_same_key_each_receive_each_observation(router: RouterProcess, edge: Bus) -> None:
    replicas = [Replica(router.endpoint, all_robots(Topic.OBSERVATION)) for _ in range(2)]
    try:
        for replica in replicas:
            await replica.start()
        obs = await deliver_until_acked_by(edge, "r1", acks=2)
        # Both replicas handled the same observation: the work is duplicated, not shared.
        assert all(obs.observation_id in replica.seen for replica in replicas)
    finally:
        for replica in replicas:
            await replica.bus.close()


async def test_replicas_keyed_by_robot_id_prefix_split_the_robots(router: RouterProcess, edge: Bus) -> None:
    ward3 = Replica(router.endpoint, "sayso/ward3-$*/observation")
    ward4 = Replica(router.endpoint, "sayso/ward4-$*/observation")
    try:
        await ward3.start()
        await ward4.start()
        first = await deliver_until_acked_by(edge, "ward3-r1", acks=1)
        second = await deliver_until_acked_by(edge, "ward4-r7", acks=1)
        more = observation("ward3-r2")
        assert await edge.deliver(key("ward3-r2", Topic.OBSERVATION), more, deadline_s=5) == 1
        assert first.observation_id in ward3.seen and more.observation_id in ward3.seen
        assert second.observation_id in ward4.seen
        assert not set(ward3.seen) & set(ward4.seen)
    finally:
        await ward3.bus.close()
        await ward4.bus.close()


@pytest.fixture
def meshed_router(router: RouterProcess) -> Iterator[str]:
    """A second `sayso router`, connected to the first one: `sayso router --listen B --connect A`."""
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    proc = subprocess.Popen(
        [sys.executable, "-m", "services.cli", "router", "--listen", endpoint, "--connect", router.endpoint],
        cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    try:
        wait_for_port(port)
        yield endpoint
    finally:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()


async def test_a_hand_off_crosses_a_mesh_of_two_routers(router: RouterProcess, meshed_router: str) -> None:
    # The dispatcher side on router A, a robot's edge on router B.
    site = Replica(router.endpoint, all_robots(Topic.OBSERVATION))
    robot = Bus(BusConfig(mode="client", connect=[meshed_router], ack_timeout_s=0.5))
    try:
        await site.start()
        await robot.connect()
        obs = await deliver_until_acked_by(robot, "r9", acks=1)
        assert obs.observation_id in site.seen
    finally:
        await robot.close()
        await site.bus.close()
