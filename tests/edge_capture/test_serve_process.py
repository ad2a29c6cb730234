"""`sayso serve edge --source folder:...` as its own process, on a zenoh router, as on a robot:
frames become observations on the bus, and the robot side acknowledges alerts across processes."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest

from shared.bus import Bus, BusConfig
from shared.contracts import AlarmState, Level, Observation
from shared.keys import Topic, all_robots, key
from shared.procs import free_port
from tests.edge_capture.conftest import encode, eventually, scene_image

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def router() -> Iterator[str]:
    endpoint = f"tcp/127.0.0.1:{free_port()}"
    proc = subprocess.Popen([sys.executable, "-m", "services.cli", "router", "--listen", endpoint], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    yield endpoint
    proc.terminate()
    proc.wait(10)


async def test_patrol_process_publishes_and_acknowledges(router: str, tiny_cam: Path, tmp_path: Path) -> None:
    frames = tmp_path / "frames"
    frames.mkdir()
    for i in range(2):
        (frames / f"{i}.jpg").write_bytes(encode(scene_image(seed=i)))
    port = free_port()
    env = {**os.environ, "SAYSO_ZENOH_MODE": "client", "SAYSO_ZENOH_CONNECT": router,
           "SAYSO_CAM_MODEL": str(tiny_cam), "HF_HUB_OFFLINE": "1", "SAYSO_LOG_LEVEL": "WARNING"}
    env.pop("SAYSO_API_TOKEN", None)
    bus = Bus(BusConfig(mode="client", connect=[router]))
    seen: list[Observation] = []

    async def on_obs(obs: Observation, _key: str) -> None:
        seen.append(obs)

    bus.serve(all_robots(Topic.OBSERVATION), Observation, on_obs)
    await bus.connect()
    edge = subprocess.Popen(
        [sys.executable, "-m", "services.cli", "serve", "edge", "--source", f"folder:{frames}", "--fps", "10",
         "--host", "127.0.0.1", "--port", str(port), "--robot", "rover-9", "--zone", "dock",
         "--location-type", "loading dock"],
        cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
    )
    try:
        await eventually(lambda: len({o.observation_id for o in seen}) == 2, timeout=60)
        assert {o.robot_id for o in seen} == {"rover-9"}
        assert {o.context.location_type for o in seen} == {"loading dock"}
        assert all(o.heatmap_summary is not None for o in seen)

        alarm = AlarmState(robot_id="rover-9", zone="dock", on=True, criticality=Level.HIGH)
        assert await bus.deliver(key("rover-9", Topic.ALARM), alarm, deadline_s=20) >= 1
        async with httpx.AsyncClient(base_url=f"http://127.0.0.1:{port}") as client:

            async def alarm_shown() -> bool:
                try:
                    body = (await client.get("/v1/robots/rover-9/alerts")).json()
                except httpx.HTTPError:
                    return False
                return bool(body["alarm_on"])

            await eventually(alarm_shown, timeout=20)
            ready = (await client.get("/readyz")).json()
            assert ready["status"] == "ready", ready
    finally:
        edge.terminate()
        try:
            edge.wait(15)
        except subprocess.TimeoutExpired:
            edge.kill()
        await bus.close()
