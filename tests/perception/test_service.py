"""The perception component on a real zenoh bus: observations in, scenes out, degraded but never down."""

from __future__ import annotations

import asyncio
import time
from pathlib import Path
from typing import Any

import httpx
import pytest

from services.perception.batcher import DynamicBatcher
from services.perception.captioner import Captioner, native_bf16
from services.perception.crop import adds_content, salient_crop
from services.perception.service import PerceptionComponent, create_component
from services.perception.worker import PerceptionWorker, decode_image
from shared.bus import Bus, NotAcknowledged
from shared.contracts import Box, Context, Latency
from shared.http import build_app
from shared.keys import Topic, key
from shared.settings import Settings
from tests.perception.conftest import SceneInbox, Start, make_settings, observation, sample, summary

MISSING = "/nonexistent/captioner"


async def send(bus: Bus, obs: Any, robot: str | None = None) -> None:
    await bus.deliver(key(robot or obs.robot_id, Topic.OBSERVATION), obs, deadline_s=10)


def http(component: PerceptionComponent, settings: Settings | None = None) -> httpx.AsyncClient:
    app = build_app([component], settings or component.settings)
    return httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://perception")


async def test_the_frame_caption_comes_first_and_the_crop_caption_follows_as_an_update(
    bus: Bus, inbox: SceneInbox, start: Start, tiny_captioner_dir: Path
) -> None:
    component = await start(tiny_captioner_dir, caption_max_tokens=8)
    obs = observation(seed=5, latency=Latency(camera_s=0.01, heatmap_s=0.08))
    await send(bus, obs)
    first = await inbox.get()
    assert first.observation_id == obs.observation_id and first.robot_id == "r1" and first.revision == 0
    assert first.context == obs.context and first.captured_at == obs.captured_at
    assert first.caption_source == "model" and first.caption_error is None
    # The frame from the decoded JPEG, the region from ψ(H, X) of it: what the service's BLIP says of each.
    decoded = decode_image(obs)
    assert obs.heatmap_summary is not None
    crop = salient_crop(decoded, obs.heatmap_summary.box)
    assert crop is not None and crop.size != decoded.size
    reference = component.captioner
    assert first.caption == reference([decoded])[0]
    assert first.region_caption is None  # the first decision does not wait for the crop
    assert first.heatmap_summary == obs.heatmap_summary
    assert first.overlay_jpeg == obs.overlay_jpeg
    assert first.latency.camera_s == 0.01 and first.latency.heatmap_s == 0.08
    assert first.latency.caption_s is not None and 0 < first.latency.caption_s < 30
    region = reference([crop])[0]
    assert adds_content(first.caption, region)  # this crop's caption names other words: it is sent
    update = await inbox.get()
    assert (update.observation_id, update.revision, update.caption) == (obs.observation_id, 1, first.caption)
    assert update.region_caption == region
    assert update.latency.caption_s is not None and update.latency.caption_s >= first.latency.caption_s
    await component.worker.drain()
    status = component.status()["observations"]
    assert status["published"] == 1 and status["region_updates"] == 1


async def test_with_frame_waits_for_both_captions_in_one_scene(
    bus: Bus, inbox: SceneInbox, start: Start, tiny_captioner_dir: Path
) -> None:
    component = await start(tiny_captioner_dir, caption_max_tokens=8, caption_region="with_frame")
    obs = observation(seed=5)
    await send(bus, obs)
    scene = await inbox.get()
    decoded = decode_image(obs)
    assert obs.heatmap_summary is not None
    crop = salient_crop(decoded, obs.heatmap_summary.box)
    assert crop is not None
    # Both in one pass (int8 scales activations over the batch, so the reference is the same pair).
    assert [scene.caption, scene.region_caption] == component.captioner([decoded, crop])
    assert scene.revision == 0
    await component.worker.drain()
    assert inbox.queue.empty() and component.status()["observations"]["region_updates"] == 0


def test_a_crop_caption_that_only_repeats_the_frame_is_not_an_update() -> None:
    assert not adds_content("a knife on a kitchen floor", "a knife on the floor")
    assert not adds_content("a man standing in a corridor", "a blurry photo of a man")
    assert not adds_content("a man in a corridor", None) and not adds_content("a man", "")
    assert adds_content("a man standing in a corridor", "a man holding a knife")
    assert adds_content("a kitchen counter", "smoke rising from a pan")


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
    # fp32: int8 dynamic quantisation scales activations over the whole batch, so a caption may depend on
    # its batch-mates (docs/perception.md); this test is about routing each caption to its observation.
    component = await start(tiny_captioner_dir, caption_batch_size=8, caption_batch_wait_ms=50,
                            caption_max_tokens=8, caption_quantize="none")
    batches_before = sample("sayso_caption_batch_size_count")
    images_before = sample("sayso_caption_batch_size_sum")
    # Each in its own zone: frames from one robot and zone would supersede each other in the queue.
    sent = [observation(robot=f"robot{r}", seed=100 + 10 * r + i, heatmap_summary=None,
                        context=Context(location_type="kitchen", zone=f"z{i}", people_count=2))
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


async def test_without_a_model_the_scene_goes_out_at_once_with_caption_error(
    bus: Bus, inbox: SceneInbox, start: Start
) -> None:
    component = await start(MISSING)
    before = sample("sayso_perception_no_caption_total", {"reason": "captioner_unavailable"})
    obs = observation(latency=Latency(camera_s=0.01, heatmap_s=0.05))
    sent = time.perf_counter()
    await send(bus, obs)
    scene = await inbox.get()
    assert time.perf_counter() - sent < 1.0  # no wait for a model that is not there
    assert scene.observation_id == obs.observation_id and scene.caption == "" and scene.caption_source == "none"
    assert scene.caption_error is not None and scene.caption_error.startswith("No caption: no captioner is loaded")
    assert f"captioner weights not found at {MISSING}" in scene.caption_error
    assert "object hints" in scene.caption_error
    assert scene.heatmap_summary == obs.heatmap_summary  # the hints travel on to the reasoner
    assert sample("sayso_perception_no_caption_total", {"reason": "captioner_unavailable"}) == before + 1
    await send(bus, observation(caption="a person lying on the floor"))  # client captions still flow
    assert (await inbox.get()).caption == "a person lying on the floor"
    assert component.status()["observations"]["no_caption"] == {"captioner_unavailable": 1}


async def test_a_captioner_still_loading_past_the_grace_is_named_in_caption_error(
    bus: Bus, inbox: SceneInbox, tiny_captioner: Captioner
) -> None:
    settled = asyncio.Event()  # loading has not finished
    loading = Captioner("Salesforce/blip-image-captioning-base", device="cpu")
    loading.loading_since = time.monotonic() - 3
    batcher: DynamicBatcher[Any, str] = DynamicBatcher(tiny_captioner, max_batch=4, max_wait_s=0, max_queue=8)
    worker = PerceptionWorker(bus, loading, batcher, max_pending=4, model_settled=settled, grace_s=0.2)
    batcher.start()
    worker.register()
    try:
        sent = time.perf_counter()
        await send(bus, observation(seed=4))
        scene = await inbox.get()
        waited = time.perf_counter() - sent
        assert 0.2 <= waited < 1.0  # the grace, then at once
        assert scene.caption == "" and scene.caption_error is not None
        assert "Salesforce/blip-image-captioning-base is still loading (3 s so far)" in scene.caption_error
    finally:
        await worker.stop()
        await batcher.stop()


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
    quantize = status["captioner"].pop("quantize")
    assert status["captioner"] == {"source": str(tiny_captioner_dir), "state": "ready", "device": "cpu",
                                   "max_new_tokens": 30, "problem": None}
    assert quantize == ("int8-bf16" if native_bf16() else "int8")  # SAYSO_CAPTION_QUANTIZE's default, as applied
    assert status["batching"]["max_batch"] == 8
    assert 'sayso_model_ready{model="captioner"} 1.0' in metrics_text


async def test_status_route_is_guarded_by_the_token(start: Start, tiny_captioner_dir: Path) -> None:
    component = await start(tiny_captioner_dir)
    settings = make_settings(tiny_captioner_dir, api_token="s3cret")
    async with http(component, settings) as client:
        assert (await client.get("/v1/perception/status")).status_code == 401
        ok = await client.get("/v1/perception/status", headers={"Authorization": "Bearer s3cret"})
    assert ok.status_code == 200 and "s3cret" not in ok.text


async def test_bad_observations_are_answered_or_dropped_and_the_worker_lives_on(
    bus: Bus, inbox: SceneInbox, start: Start, tiny_captioner_dir: Path
) -> None:
    component = await start(tiny_captioner_dir)
    corrupt = observation(image=b"this is not a jpeg")
    await send(bus, corrupt)  # a known cause: answered with caption_error, not left to T_max
    scene = await inbox.get()
    assert scene.observation_id == corrupt.observation_id and scene.caption == ""
    assert scene.caption_error is not None and "the image did not decode" in scene.caption_error
    await send(bus, observation(image=b""))  # neither image nor caption: nothing to perceive
    await send(bus, observation(robot="r2"), robot="r1")  # claims r2 on r1's key
    await component.worker.drain()
    assert component.status()["observations"]["dropped"] == {"no_image": 1, "robot_mismatch": 1}
    assert component.status()["observations"]["no_caption"] == {"bad_image": 1}
    assert inbox.queue.empty()
    await send(bus, observation(seed=9, heatmap_summary=None))
    assert (await inbox.get()).caption


async def test_a_retried_observation_yields_one_scene(
    bus: Bus, inbox: SceneInbox, start: Start, tiny_captioner_dir: Path
) -> None:
    component = await start(tiny_captioner_dir)
    obs = observation(seed=3, heatmap_summary=None)  # no crop: one scene, no update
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
    worker = PerceptionWorker(bus, tiny_captioner, batcher, max_pending=1, model_settled=settled, grace_s=30)
    batcher.start()
    worker.register()
    try:
        # Another zone: a newer frame from the same robot and zone would supersede the first instead.
        first = observation(seed=1, heatmap_summary=None)
        second = observation(seed=2, heatmap_summary=None,
                             context=Context(location_type="kitchen", zone="z2", people_count=2))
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
