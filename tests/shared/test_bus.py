"""The bus over a real `sayso router` process: byte-exact exchange, reconnection, acknowledged hand-off."""

from __future__ import annotations

import asyncio
import subprocess
import sys
import time
from collections.abc import AsyncIterator
from pathlib import Path

import cv2
import numpy as np
import pytest
import zenoh

from shared.bus import Bus, BusConfig, NotAcknowledged, Urgency
from shared.contracts import Context, Observation, Scene
from shared.ids import InvalidId
from shared.keys import Topic, all_robots, key
from tests.conftest import REPO, RouterProcess

PEER = [sys.executable, str(Path(__file__).with_name("bus_peer.py"))]


def jpeg_of_about(size: int) -> bytes:
    rng = np.random.default_rng(7)
    side = 160
    while True:
        img = rng.integers(0, 255, (side, side, 3), dtype=np.uint8)
        ok, buf = cv2.imencode(".jpg", img, [cv2.IMWRITE_JPEG_QUALITY, 90])
        assert ok
        if len(buf) >= size:
            return bytes(buf)
        side += 20


def peer(*args: str) -> subprocess.Popen[str]:
    return subprocess.Popen([*PEER, *args], cwd=REPO, stdout=subprocess.PIPE, text=True,
                            env={**__import__("os").environ, "PYTHONPATH": str(REPO)})


@pytest.fixture
async def client(router: RouterProcess) -> AsyncIterator[Bus]:
    bus = Bus(BusConfig(mode="client", connect=[router.endpoint]))
    await bus.connect()
    yield bus
    await bus.close()


async def test_observation_with_100kb_jpeg_crosses_two_processes_byte_exact(
    router: RouterProcess, client: Bus, tmp_path: Path
) -> None:
    image = jpeg_of_about(100_000)
    assert image[:2] == b"\xff\xd8" and len(image) >= 100_000
    (tmp_path / "img.jpg").write_bytes(image)
    echo = peer("echo", router.endpoint)
    try:
        assert echo.stdout is not None and echo.stdout.readline().strip() == "ready"
        got: asyncio.Queue[Scene] = asyncio.Queue()

        async def on_scene(scene: Scene, _key: str) -> None:
            await got.put(scene)

        client.subscribe(all_robots(Topic.SCENE), Scene, on_scene)
        obs = Observation(robot_id="r1", context=Context(location_type="corridor", zone="z1"), image=image)
        back = None
        for _ in range(50):  # the echo's subscription needs a moment to propagate through the router
            client.publish(key("r1", Topic.OBSERVATION), obs)
            try:
                back = await asyncio.wait_for(got.get(), 0.2)
                break
            except TimeoutError:
                continue
        assert back is not None, "no echo through the router"
        assert back.observation_id == obs.observation_id
        assert back.overlay_jpeg == image  # the JPEG went there and back, byte for byte
        assert back.caption == f"{len(image)} bytes"
    finally:
        echo.kill()
        echo.wait()


async def test_acked_send_during_router_outage_arrives_after_restart(router: RouterProcess, client: Bus,
                                                                     tmp_path: Path) -> None:
    received: list[Observation] = []
    arrived = asyncio.Event()

    async def on_observation(obs: Observation, _key: str) -> None:
        received.append(obs)
        arrived.set()

    client.serve(all_robots(Topic.OBSERVATION), Observation, on_observation)
    (tmp_path / "img.jpg").write_bytes(b"\xff\xd8" + b"x" * 5000)

    router.kill()  # SIGKILL: no goodbye to the clients
    sender = peer("send", router.endpoint, "r7", str(tmp_path / "img.jpg"))
    try:
        assert sender.stdout is not None
        sent_id = sender.stdout.readline().strip()
        await asyncio.sleep(1.0)  # the sender is retrying into the void
        assert not received
        router.start()  # same port
        await asyncio.wait_for(arrived.wait(), 20)
        assert [o.observation_id for o in received] == [sent_id]
        assert received[0].image == b"\xff\xd8" + b"x" * 5000
        assert sender.wait(20) == 0 and "acked" in sender.stdout.read()
    finally:
        sender.kill()
    assert len(received) == 1  # retries were deduplicated


async def test_clients_resubscribe_after_router_restart(router: RouterProcess, client: Bus) -> None:
    other = Bus(BusConfig(mode="client", connect=[router.endpoint]))
    await other.connect()
    try:
        got: asyncio.Queue[Observation] = asyncio.Queue()

        async def on_obs(obs: Observation, _key: str) -> None:
            await got.put(obs)

        client.subscribe(all_robots(Topic.OBSERVATION), Observation, on_obs)
        router.kill()
        router.start()
        t0 = time.monotonic()
        obs = Observation(robot_id="r2", context=Context(location_type="lab", zone="z"))
        while True:
            other.publish(key("r2", Topic.OBSERVATION), obs, Urgency.REAL_TIME)
            try:
                assert (await asyncio.wait_for(got.get(), 0.1)).observation_id == obs.observation_id
                break
            except TimeoutError:
                assert time.monotonic() - t0 < 15, "clients did not reconnect within 15 s"
        assert client.status() is None
    finally:
        await other.close()


async def test_acked_send_gives_up_at_its_deadline(client: Bus) -> None:
    obs = Observation(robot_id="r3", context=Context(location_type="lab", zone="z"))
    t0 = time.monotonic()
    with pytest.raises(NotAcknowledged):
        await client.publish_acked(key("r3", Topic.OBSERVATION), obs, deadline_s=0.5)
    assert time.monotonic() - t0 < 2.5


async def test_failed_handler_is_not_acknowledged(client: Bus) -> None:
    calls = 0

    async def flaky(obs: Observation, _key: str) -> None:
        nonlocal calls
        calls += 1
        if calls == 1:
            raise RuntimeError("disk full")

    client.serve(all_robots(Topic.OBSERVATION), Observation, flaky)
    obs = Observation(robot_id="r4", context=Context(location_type="lab", zone="z"))
    assert await client.publish_acked(key("r4", Topic.OBSERVATION), obs, deadline_s=10) == 1
    assert calls == 2  # first attempt failed, unacknowledged, retried, handled


def test_plain_zenoh_client_talks_through_sayso_router(router: RouterProcess) -> None:
    conf = zenoh.Config()
    conf.insert_json5("mode", '"client"')
    conf.insert_json5("connect/endpoints", f'["{router.endpoint}"]')
    conf.insert_json5("scouting/multicast/enabled", "false")
    a, b = zenoh.open(conf), zenoh.open(conf)
    try:
        got: list[bytes] = []
        sub = b.declare_subscriber("demo/**", lambda s: got.append(s.payload.to_bytes()))
        deadline = time.monotonic() + 10
        while not got and time.monotonic() < deadline:
            a.put("demo/x", b"hello")
            time.sleep(0.05)
        assert got and got[0] == b"hello"
        sub.undeclare()
    finally:
        a.close()
        b.close()


@pytest.mark.parametrize("bad", ["r/*", "$x", "a" * 65, "", "r/1", "**"])
def test_bad_robot_id_never_becomes_a_key(bad: str) -> None:
    with pytest.raises(InvalidId):
        key(bad, Topic.OBSERVATION)
