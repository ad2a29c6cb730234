"""REST submit → edge (Grad-CAM) → zenoh router process → perception (BLIP) → the scene arrives.

Three processes besides the test: `sayso router`, `sayso serve edge` and `sayso serve perception`,
all on loopback with the tiny models `sayso models tiny` writes. The test's own bus client plays
the reasoner: it serves the scene key, so perception's acknowledged hand-off completes.
"""

from __future__ import annotations

import asyncio
import io
from collections.abc import AsyncIterator, Awaitable, Callable
from pathlib import Path

import httpx
import numpy as np
import pytest
from PIL import Image

from services.perception.crop import crop_box_px
from shared.bus import Bus, BusConfig
from shared.contracts import Scene
from shared.keys import Topic, all_robots
from tests.conftest import RouterProcess
from tests.e2e.conftest import ServeFactory, ServiceProcess

pytestmark = pytest.mark.slow

WIDTH, HEIGHT = 320, 240


def frame_jpeg(seed: int) -> bytes:
    """A frame with structure (gradient, noise, a bright block lower left) for the classifier."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:HEIGHT, 0:WIDTH]
    arr = np.stack([x * 255 // (WIDTH - 1), y * 255 // (HEIGHT - 1), (x + y) % 256], -1)
    arr = (arr + rng.integers(0, 40, size=arr.shape)).clip(0, 255).astype(np.uint8)
    arr[HEIGHT // 2 :, : WIDTH // 3] = 250
    buf = io.BytesIO()
    Image.fromarray(arr, "RGB").save(buf, "JPEG", quality=90)
    return buf.getvalue()


class Scenes:
    """Scenes the test's bus client acknowledges, by observation id."""

    def __init__(self, bus: Bus) -> None:
        self.by_id: dict[str, Scene] = {}  # the first scene of each observation (revision 0)
        self.updates: dict[str, Scene] = {}  # a revision 1 (the crop's caption), when perception sent one
        self.arrived = asyncio.Event()

        async def on_scene(scene: Scene, _key: str) -> None:
            (self.updates if scene.revision else self.by_id).setdefault(scene.observation_id, scene)
            self.arrived.set()

        bus.serve(all_robots(Topic.SCENE), Scene, on_scene)

    async def wait_for(self, observation_id: str, timeout: float = 60.0) -> Scene:
        async with asyncio.timeout(timeout):
            while observation_id not in self.by_id:
                self.arrived.clear()
                await self.arrived.wait()
        return self.by_id[observation_id]


@pytest.fixture
async def reasoner_side(router: RouterProcess) -> AsyncIterator[Scenes]:
    bus = Bus(BusConfig(mode="client", connect=[router.endpoint]))
    scenes = Scenes(bus)
    await bus.connect()
    yield scenes
    await bus.close()


async def eventually(check: Callable[[], Awaitable[bool]], timeout: float, what: str) -> None:
    deadline = asyncio.get_running_loop().time() + timeout
    while not await check():
        if asyncio.get_running_loop().time() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        await asyncio.sleep(0.1)


async def models_loaded(service: ServiceProcess, timeout: float = 90.0) -> None:
    async with httpx.AsyncClient(base_url=service.base_url) as client:

        async def loaded() -> bool:
            body = (await client.get("/readyz")).json()
            return not [p for p in body["degraded"] if p["component"] == service.name]

        await eventually(loaded, timeout, f"{service.name} to load its model")


async def submit(edge: ServiceProcess, seed: int, **fields: str) -> str:
    form = {"robot_id": "rover-1", "zone": "kitchen-1", "location_type": "kitchen", "people_count": "2",
            "vulnerable_present": "false", **fields}
    async with httpx.AsyncClient(base_url=edge.base_url, timeout=30) as client:
        r = await client.post("/v1/observations", data=form,
                              files={"image": ("frame.jpg", frame_jpeg(seed), "image/jpeg")})
    assert r.status_code == 202, r.text
    observation_id: str = r.json()["observation_id"]
    return observation_id


async def test_submitted_image_becomes_a_scene_with_captions_heatmap_and_timings(
    router: RouterProcess, serve: ServeFactory, tiny_models: Path, reasoner_side: Scenes
) -> None:
    perception = serve("perception", router.endpoint, captioner=str(tiny_models / "captioner"))
    edge = serve("edge", router.endpoint, cam_model=str(tiny_models / "cam"))
    await models_loaded(perception)
    await models_loaded(edge)

    observation_id = await submit(edge, seed=1)
    scene = await reasoner_side.wait_for(observation_id)
    assert scene.robot_id == "rover-1" and scene.context.zone == "kitchen-1"
    assert scene.context.location_type == "kitchen" and scene.context.people_count == 2
    assert scene.caption_source == "model" and scene.caption.strip()
    summary = scene.heatmap_summary
    assert summary is not None and summary.peak and 0 <= summary.salient_share <= 1
    assert summary.top_labels, "the edge's classifier labels travel with the scene"
    # The first decision waits for the frame only; ψ(H, X) follows as revision 1 when it adds words.
    assert scene.revision == 0 and scene.region_caption is None
    has_crop = crop_box_px(WIDTH, HEIGHT, summary.box) is not None
    latency = scene.latency
    assert latency.camera_s is not None and latency.heatmap_s is not None and latency.caption_s is not None
    assert 0 < latency.heatmap_s < 30 and 0 < latency.caption_s < 30
    assert scene.overlay_jpeg is not None and scene.overlay_jpeg[:2] == b"\xff\xd8"

    # A client caption skips the model and still flows through.
    captioned = await submit(edge, seed=2, caption="a knife on the kitchen floor")
    client_scene = await reasoner_side.wait_for(captioned)
    assert client_scene.caption == "a knife on the kitchen floor"
    assert client_scene.caption_source == "client" and client_scene.latency.caption_s is None

    # The edge saw the scene too (its observation document), across the router.
    async with httpx.AsyncClient(base_url=edge.base_url) as client:

        async def perceived() -> bool:
            doc = (await client.get(f"/v1/observations/{observation_id}")).json()
            return bool(doc["scene"]["caption"] == scene.caption and doc["status"] == "perceived")

        await eventually(perceived, 20, "the edge's document to show the caption")

        async def region_decided() -> bool:  # a crop: its caption was sent as an update, or added nothing
            text = (await client.get(f"{perception.base_url}/metrics")).text
            return any(line.startswith("sayso_perception_region_total{") and not line.endswith(" 0.0")
                       for line in text.splitlines())

        if has_crop:
            await eventually(region_decided, 20, "the crop's caption to be sent or found to add nothing")
        status = (await client.get(f"{perception.base_url}/v1/perception/status")).json()
    assert status["observations"]["published"] >= 2 and status["captioner"]["state"] == "ready"
    update = reasoner_side.updates.get(observation_id)
    assert status["observations"]["region_updates"] == (1 if update is not None else 0)
    if update is not None:
        assert update.caption == scene.caption and update.region_caption and has_crop


async def test_perception_without_weights_is_degraded_not_down(
    router: RouterProcess, serve: ServeFactory, tiny_models: Path, reasoner_side: Scenes
) -> None:
    missing = str(tiny_models / "no-such-captioner")
    perception = serve("perception", router.endpoint, captioner=missing)
    edge = serve("edge", router.endpoint, cam_model=str(tiny_models / "cam"))
    await models_loaded(edge)
    async with httpx.AsyncClient(base_url=perception.base_url) as client:

        async def failed() -> bool:
            body = (await client.get("/v1/perception/status")).json()
            return bool(body["captioner"]["state"] == "failed")

        await eventually(failed, 60, "perception to give up on the missing weights")
        ready = await client.get("/readyz")
        assert ready.status_code == 200 and ready.json()["status"] == "degraded"
        [problem] = [p for p in ready.json()["degraded"] if p["component"] == "perception"]
        assert f"captioner weights not found at {missing}" in problem["detail"]
        assert "SAYSO_CAPTIONER" in problem["detail"]

        uncaptioned = await submit(edge, seed=3)
        captioned = await submit(edge, seed=4, caption="a person lying on the corridor floor")
        scene = await reasoner_side.wait_for(captioned)
        assert scene.caption_source == "client" and scene.caption == "a person lying on the corridor floor"

        # No model and no caption: answered at once with caption_error (the reasoner decides on hints).
        answered = await reasoner_side.wait_for(uncaptioned, timeout=20)
        assert answered.caption == "" and answered.caption_source == "none"
        assert answered.caption_error is not None and "no captioner is loaded" in answered.caption_error
        text = (await client.get("/metrics")).text
        assert 'sayso_perception_no_caption_total{reason="captioner_unavailable"} 1.0' in text
        assert 'sayso_model_ready{model="captioner"} 0.0' in (await client.get("/metrics")).text
    assert perception.proc.poll() is None  # still up: no crash loop
