"""ROS 2 on both sides, end to end, with no ROS installation: `sayso serve edge --source ros2:...` as its own
process on a `sayso router`; perception (tiny BLIP), the rules reasoner and the dispatcher in one process on
the same router; and a "robot": a plain zenoh-python session on the router, where zenoh-bridge-ros2dds would
put the robot's topics, publishing CDR CompressedImage frames and decoding the hazard topics with rosbags.

Frames published on the bridge key are decided; a dispatched fire puts the zone into the Nav2 keepout
mask and speaks on hazard/speech; the zone reported clear takes it out again.
"""

from __future__ import annotations

import asyncio
import json
import os
import subprocess
import sys
from collections.abc import AsyncIterator, Iterator
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest

from services.cli import build_server_app
from services.edge_capture.ros2.messages import Codec
from services.edge_capture.ros2.site import SiteMap
from shared.procs import free_port, stop_process
from shared.settings import Settings
from tests.conftest import REPO, RouterProcess
from tests.edge_capture.conftest import eventually
from tests.edge_capture.ros2.conftest import SITE, Robot, compressed_sample

pytestmark = [pytest.mark.slow, pytest.mark.filterwarnings("ignore::UserWarning")]


@pytest.fixture
def ros2_edge(router: RouterProcess, tiny_models: Path, tmp_path: Path) -> Iterator[str]:
    config = tmp_path / "robot1.yaml"
    config.write_text(json.dumps({"namespace": "/robot1", "zone": "kitchen-1", "site": SITE}))
    port = free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("SAYSO_")}
    env.update({"SAYSO_ZENOH_MODE": "client", "SAYSO_ZENOH_CONNECT": router.endpoint, "HF_HUB_OFFLINE": "1",
                "SAYSO_CAM_MODEL": str(tiny_models / "cam"), "SAYSO_LOG_LEVEL": "WARNING"})
    log = (tmp_path / "edge.log").open("wb")
    proc = subprocess.Popen(
        [sys.executable, "-m", "services.cli", "serve", "edge", "--source", "ros2:/camera/image_raw/compressed",
         "--ros2-config", str(config), "--robot", "r1", "--fps", "2", "--host", "127.0.0.1", "--port", str(port)],
        cwd=REPO, env=env, stdout=log, stderr=subprocess.STDOUT)
    yield f"http://127.0.0.1:{port}"
    stop_process(proc)
    log.close()


@pytest.fixture
async def cloud(router: RouterProcess, tiny_models: Path, tmp_path: Path) -> AsyncIterator[httpx.AsyncClient]:
    settings = Settings(zenoh_mode="client", zenoh_connect=router.endpoint, captioner=str(tiny_models / "captioner"),
                        db_path=tmp_path / "sayso.db", reasoner="rules", tts="none", cooldown_s=0)
    app = build_server_app(["perception", "reasoner", "dispatcher"], settings)
    lifespan = app.router.lifespan_context(app)
    await lifespan.__aenter__()
    client = httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://cloud")
    yield client
    await client.aclose()
    await lifespan.__aexit__(None, None, None)


def decoded(robot: Robot, key_expr: str, typename: str) -> list[Any]:
    codec = Codec("humble")
    return [codec.decode(s.payload.to_bytes(), typename) for s in robot.got(key_expr)]


async def test_a_ros2_robot_feeds_frames_and_hears_hazards_and_the_keepout(
        router: RouterProcess, ros2_edge: str, cloud: httpx.AsyncClient) -> None:
    robot = await asyncio.to_thread(Robot, router.endpoint)
    try:
        for k in ("robot1/hazard/status", "robot1/hazard/speech", "robot1/keepout_filter_mask"):
            robot.listen(k)
        async with httpx.AsyncClient(base_url=ros2_edge) as edge:

            async def edge_ready() -> bool:
                try:
                    body = (await edge.get("/readyz")).json()
                except httpx.HTTPError:
                    return False
                return not any("Grad-CAM" in p["detail"] or "session not open" in p["detail"]
                               for p in body.get("degraded", []))

            await eventually(edge_ready, timeout=90)

            # 1. Frames on the bridge key become decided observations, and each decision a DiagnosticArray.
            codec = Codec("humble")
            frame = compressed_sample(codec)

            async def decided() -> Any:
                robot.put("robot1/camera/image_raw/compressed", frame)
                return decoded(robot, "robot1/hazard/status", "diagnostic_msgs/msg/DiagnosticArray")

            statuses = await eventually(decided, timeout=60)
            values = {kv.key: kv.value for kv in statuses[0].status[0].values}
            doc = (await edge.get(f"/v1/observations/{values['observation_id']}")).json()
            assert doc["status"] == "decided" and doc["robot_id"] == "r1" and doc["zone"] == "kitchen-1"
            assert doc["decision"]["hazard"] == values["hazard"] and doc["heatmap_summary"] is not None

            # 2. A fire, dispatched: spoken on hazard/speech, and the zone keeps Nav2 out.
            r = await cloud.post("/v1/assessments", json={
                "robot_id": "r1", "zone": "kitchen-1", "location_type": "kitchen", "dispatch": True,
                "caption": "flames and thick black smoke rising from a pan on the stove", "people_count": 1})
            assert r.status_code == 200, r.text
            fire = r.json()
            assert fire["hazard"] == "fire_smoke" and fire["criticality"] == "High"

            grid = SiteMap.model_validate(SITE)
            zone_cells = grid.mask({"kitchen-1"})

            def masked() -> bool:
                masks = decoded(robot, "robot1/keepout_filter_mask", "nav_msgs/msg/OccupancyGrid")
                return bool(masks) and np.array_equal(masks[-1].data.reshape(10, 20), zone_cells)

            await eventually(masked, timeout=30)

            def fire_spoken() -> list[Any]:  # earlier frames' own messages may still land after it: find the fire's
                return [s for s in decoded(robot, "robot1/hazard/speech", "std_msgs/msg/String")
                        if s.data == fire["message"] or s.data.startswith(fire["message"][:20])]

            await eventually(fire_spoken, 30)

            # 3. The zone reported clear: the incident resolves and the keepout clears.
            r = await cloud.post("/v1/assessments", json={
                "robot_id": "r1", "zone": "kitchen-1", "location_type": "kitchen", "dispatch": True,
                "caption": "an empty clean kitchen floor"})
            assert r.status_code == 200 and r.json()["hazard"] == "none", r.text

            def cleared() -> bool:
                masks = decoded(robot, "robot1/keepout_filter_mask", "nav_msgs/msg/OccupancyGrid")
                return bool(masks) and not masks[-1].data.any()

            await eventually(cleared, timeout=30)
            incident = (await cloud.get("/v1/incidents", params={"robot_id": "r1", "zone": "kitchen-1"})).json()
            assert any(i["state"] == "resolved" and i["hazard"] == fire["hazard"] for i in incident["incidents"])
    finally:
        await asyncio.to_thread(robot.close)
