"""The perception component on a real zenoh bus: observations in, scenes out, degraded but never down."""

from __future__ import annotations

import asyncio
from collections.abc import AsyncIterator, Callable
from pathlib import Path
from typing import Any

import httpx
import pytest

from services.perception.batcher import DynamicBatcher
from services.perception.captioner import Captioner
from services.perception.crop import salient_crop
from services.perception.service import PerceptionComponent, create_component
from services.perception.worker import PerceptionWorker, decode_image
from shared import topology
from shared.bus import Bus, NotAcknowledged
from shared.contracts import Box, Latency
from shared.http import build_app
from shared.keys import Topic, key
from shared.settings import Settings
from tests.perception.conftest import SceneInbox, make_settings, observation, sample, summary

MISSING = "/nonexistent/captioner"
Start = Callable[..., Any]


@pytest.fixture
async def start(bus: Bus) -> AsyncIterator[Start]:
    """start(captioner_path, **settings) -> a started component whose model has settled."""
    started: list[PerceptionComponent] = []

    async def go(captioner: Path | str, **overrides: Any) -> PerceptionComponent:
        component = create_component(make_settings(captioner, **overrides), bus)
        await topology.start(component, bus)
        await asyncio.wait_for(component.model_settled.wait(), 30)
        started.append(component)
        return component

    yield go
    for component in started:
        await component.stop()


async def send(bus: Bus, obs: Any, robot: str | None = None) -> None:
    await bus.deliver(key(robot or obs.robot_id, Topic.OBSERVATION), obs, deadline_s=10)


def http(component: PerceptionComponent, settings: Settings | None = None) -> httpx.AsyncClient:
    app = build_app([component], settings or component.settings)
    return httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://perception")


async def test_scene_has_frame_and_region_captions_and_timings(
    bus: Bus, inbox: SceneInbox, start: Start, tiny_captioner_dir: Path, tiny_captioner: Captioner
) -> None:
    component = await start(tiny_captioner_dir, caption_max_tokens=8)
    obs = observation(seed=5, latency=Latency(camera_s=0.01, heatmap_s=0.08))
    await send(bus, obs)
    scene = await inbox.get()
    assert scene.observation_id == obs.observation_id and scene.robot_id == "r1"
    assert scene.context == obs.context and scene.captured_at == obs.captured_at
    assert scene.caption_source == "model"
    # The frame from the decoded JPEG, the region from ψ(H, X) of it: what the tiny BLIP says of each.
    decoded = decode_image(obs)
    assert obs.heatmap_summary is not None
    crop = salient_crop(decoded, obs.heatmap_summary.box)
    assert crop is not None and crop.size != decoded.size
    assert scene.caption == tiny_captioner([decoded])[0]
    assert scene.region_caption == tiny_captioner([crop])[0]
    assert scene.heatmap_summary == obs.heatmap_summary
    assert scene.overlay_jpeg == obs.overlay_jpeg
    assert scene.latency.camera_s == 0.01 and scene.latency.heatmap_s == 0.08
    assert scene.latency.caption_s is not None and 0 < scene.latency.caption_s < 30
    await component.worker.drain()
    assert component.status()["observations"]["published"] == 1


async def test_whole_frame_box_gets_no_region_caption(
    bus: Bus, inbox: SceneInbox, start: Start, tiny_captioner_dir: Path
) -> None:
    await start(tiny_captioner_dir)
    await send(bus, observation(heatmap_summary=summary(Box(x0=0, y0=0, x1=1, y1=1))))
    await send(bus, observation(heatmap_summary=None))
    for scene in await inbox.take(2):
        assert scene.caption and scene.region_caption is None


async def test_many_robots_are_captioned_in_fewer_forward_passes(
    bus: Bus, inbox: SceneInbox, start: Start, tiny_captioner_dir: Path, tiny_captioner: Captioner
) -> None:
    component = await start(tiny_captioner_dir, caption_batch_size=8, caption_batch_wait_ms=50,
                            caption_max_tokens=8)
    batches_before = sample("sayso_caption_batch_size_count")
    images_before = sample("sayso_caption_batch_size_sum")
    sent = [observation(robot=f"robot{r}", seed=100 + 10 * r + i, heatmap_summary=None)
            for r in range(4) for i in range(3)]
    await asyncio.gather(*(send(bus, obs) for obs in sent))
    scenes = {s.observation_id: s for s in await inbox.take(len(sent))}
    batches = sample("sayso_caption_batch_size_count") - batches_before
    images = sample("sayso_caption_batch_size_sum") - images_before
    assert images == len(sent)
    assert batches < len(sent), f"{len(sent)} observations took {batches} forward passes"
    assert component.status()["batching"]["largest_batch"] > 1
    expected: dict[str, str] = {}
    for obs in sent:
        expected[obs.observation_id] = tiny_captioner([decode_image(obs)])[0]
        scene = scenes[obs.observation_id]
        assert scene.robot_id == obs.robot_id
        assert scene.caption == expected[obs.observation_id], "a caption went to the wrong observation"
    assert len(set(expected.values())) >= 4  # distinct images, distinct captions: a mix-up would show


async def test_client_caption_flows_while_the_model_is_missing(
    bus: Bus, inbox: SceneInbox, start: Start
) -> None:
    component = await start(MISSING)
    obs = observation(caption="  a knife on the kitchen floor ", latency=Latency(camera_s=0.02, heatmap_s=0.1))
    await send(bus, obs)
    scene = await inbox.get()
    assert scene.caption == "a knife on the kitchen floor"
    assert scene.caption_source == "client" and scene.region_caption is None
    assert scene.latency.caption_s is None  # the caption stage did not run
    assert scene.latency.heatmap_s == 0.1 and scene.heatmap_summary == obs.heatmap_summary
    assert component.status()["captioner"]["state"] == "failed"


async def test_without_model_or_caption_nothing_is_published_and_it_is_counted(
    bus: Bus, inbox: SceneInbox, start: Start
) -> None:
    component = await start(MISSING)
    before = sample("sayso_perception_dropped_total", {"reason": "model_unavailable"})
    await send(bus, observation())  # acknowledged: retrying would not bring the model back
    await component.worker.drain()
    assert sample("sayso_perception_dropped_total", {"reason": "model_unavailable"}) == before + 1
    assert inbox.queue.empty()
    await send(bus, observation(caption="a person lying on the floor"))  # still serving
    assert (await inbox.get()).caption == "a person lying on the floor"


async def test_readyz_and_metrics_say_what_is_missing(start: Start) -> None:
    component = await start(MISSING)
    async with http(component) as client:
        ready = await client.get("/readyz")
        metrics_text = (await client.get("/metrics")).text
    assert ready.status_code == 200  # degraded, not down: client captions still flow
    body = ready.json()
    assert body["status"] == "degraded"
    [problem] = [p for p in body["degraded"] if p["component"] == "perception"]
    assert f"captioner weights not found at {MISSING}" in problem["detail"]
    assert "SAYSO_CAPTIONER" in problem["detail"] and "sayso models tiny" in problem["detail"]
    assert problem["fatal"] is False
    assert 'sayso_model_ready{model="captioner"} 0.0' in metrics_text


async def test_readyz_is_ready_with_a_model(start: Start, tiny_captioner_dir: Path) -> None:
    component = await start(tiny_captioner_dir)
    async with http(component) as client:
        body = (await client.get("/readyz")).json()
        status = (await client.get("/v1/perception/status")).json()
        metrics_text = (await client.get("/metrics")).text
    assert body["status"] == "ready" and body["degraded"] == []
    assert status["captioner"] == {"source": str(tiny_captioner_dir), "state": "ready", "device": "cpu",
                                   "max_new_tokens": 30, "problem": None}
    assert status["batching"]["max_batch"] == 8
    assert 'sayso_model_ready{model="captioner"} 1.0' in metrics_text


async def test_status_route_is_guarded_by_the_token(start: Start, tiny_captioner_dir: Path) -> None:
    component = await start(tiny_captioner_dir)
    settings = make_settings(tiny_captioner_dir, api_token="s3cret")
    async with http(component, settings) as client:
        assert (await client.get("/v1/perception/status")).status_code == 401
        ok = await client.get("/v1/perception/status", headers={"Authorization": "Bearer s3cret"})
    assert ok.status_code == 200 and "s3cret" not in ok.text


async def test_bad_observations_are_dropped_and_the_worker_lives_on(
    bus: Bus, inbox: SceneInbox, start: Start, tiny_captioner_dir: Path
) -> None:
    component = await start(tiny_captioner_dir)
    await send(bus, observation(image=b"this is not a jpeg"))
    await send(bus, observation(image=b""))
    await send(bus, observation(robot="r2"), robot="r1")  # claims r2 on r1's key
    await component.worker.drain()
    assert component.status()["observations"]["dropped"] == {"bad_image": 1, "no_image": 1, "robot_mismatch": 1}
    assert inbox.queue.empty()
    await send(bus, observation(seed=9))
    assert (await inbox.get()).caption


async def test_a_retried_observation_yields_one_scene(
    bus: Bus, inbox: SceneInbox, start: Start, tiny_captioner_dir: Path
) -> None:
    component = await start(tiny_captioner_dir)
    obs = observation(seed=3)
    await send(bus, obs)
    await send(bus, obs)  # the edge retrying after a lost acknowledgement
    await component.worker.drain()
    assert (await inbox.get()).observation_id == obs.observation_id
    assert inbox.queue.empty()
    assert component.status()["observations"]["duplicates"] == 1


async def test_a_full_queue_refuses_so_the_edge_keeps_the_observation(
    bus: Bus, inbox: SceneInbox, tiny_captioner: Captioner
) -> None:
    settled = asyncio.Event()  # the model still "loading": acknowledged work waits
    batcher: DynamicBatcher[Any, str] = DynamicBatcher(tiny_captioner, max_batch=4, max_wait_s=0, max_queue=4)
    worker = PerceptionWorker(bus, tiny_captioner, batcher, max_pending=1, model_settled=settled)
    batcher.start()
    topology.register(bus, worker.wiring())
    try:
        first, second = observation(seed=1), observation(seed=2)
        await send(bus, first)
        with pytest.raises(NotAcknowledged):
            await bus.deliver(key("r1", Topic.OBSERVATION), second, deadline_s=0.5)
        assert worker.stats.refused >= 1 and worker.pending == 1
        settled.set()
        assert (await inbox.get()).observation_id == first.observation_id
        await worker.drain()
        await send(bus, second)  # the retry is accepted once there is room
        assert (await inbox.get()).observation_id == second.observation_id
    finally:
        await worker.stop()
        await batcher.stop()


async def test_replicas_split_the_robots_by_id_pattern(
    bus: Bus, inbox: SceneInbox, start: Start, tiny_captioner_dir: Path
) -> None:
    ward3 = await start(tiny_captioner_dir, perception_robots="ward3-$*")
    ward4 = await start(tiny_captioner_dir, perception_robots="ward4-$*, robot-7")
    for robot in ("ward3-a", "ward3-b", "ward4-a", "robot-7"):
        await send(bus, observation(robot=robot, caption=f"seen by {robot}"))
    scenes = await inbox.take(4)
    assert sorted(s.robot_id for s in scenes) == ["robot-7", "ward3-a", "ward3-b", "ward4-a"]
    # Each observation was handled by exactly one replica: the work is shared, not duplicated.
    assert ward3.status()["observations"]["received"] == 2
    assert ward4.status()["observations"]["received"] == 2
    assert ward4.status()["observations"]["serving"] == ["sayso/ward4-$*/observation", "sayso/robot-7/observation"]


@pytest.mark.parametrize("bad", ["ward/3", "**", "a*", "ward$", "x" * 65, "$*$*"])
def test_a_robot_pattern_that_could_reach_other_keys_is_refused(bad: str, bus: Bus) -> None:
    with pytest.raises(ValueError, match="SAYSO_PERCEPTION_ROBOTS"):
        create_component(make_settings(MISSING, perception_robots=bad), bus)
