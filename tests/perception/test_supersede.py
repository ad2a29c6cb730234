"""Perception behind: a newer frame from the same robot and zone takes a queued older one's place.

The captioner is the real tiny BLIP behind a gate (a threading.Event), so "BLIP is busy with a frame"
is a state the test holds, not a race it hopes to win."""

from __future__ import annotations

import asyncio
import threading
from collections.abc import AsyncIterator, Sequence
from dataclasses import dataclass

import pytest
from PIL import Image

from services.perception.batcher import DynamicBatcher
from services.perception.captioner import Captioner
from services.perception.worker import PerceptionWorker, decode_image
from shared import topology
from shared.bus import Bus, NotAcknowledged
from shared.contracts import Box, Context, HeatmapSummary, ObjectHint, Observation, Scene
from shared.keys import Topic, key
from tests.perception.conftest import SceneInbox, observation, sample


class GatedCaptioner:
    """The tiny BLIP, held at a gate: `entered` is set while a batch waits at it."""

    def __init__(self, captioner: Captioner) -> None:
        self.captioner = captioner
        self.gate = threading.Event()
        self.entered = threading.Event()
        self.batches: list[int] = []

    def __call__(self, images: Sequence[Image.Image]) -> list[str]:
        self.entered.set()
        self.gate.wait(20)
        self.batches.append(len(images))
        return self.captioner(images)


@dataclass
class Rig:
    worker: PerceptionWorker
    gated: GatedCaptioner
    bus: Bus

    async def send(self, obs: Observation) -> None:
        await self.bus.deliver(key(obs.robot_id, Topic.OBSERVATION), obs, deadline_s=5)

    async def busy(self) -> Observation:
        """A frame the captioner is working on (held at the gate)."""
        first = frame(seed=1)
        await self.send(first)
        assert await asyncio.to_thread(self.gated.entered.wait, 5)
        return first


@pytest.fixture
async def rig(bus: Bus, tiny_captioner: Captioner) -> AsyncIterator[Rig]:
    gated = GatedCaptioner(tiny_captioner)
    settled = asyncio.Event()
    settled.set()
    batcher: DynamicBatcher[Image.Image, str] = DynamicBatcher(gated, max_batch=1, max_wait_s=0, max_queue=16)
    worker = PerceptionWorker(bus, tiny_captioner, batcher, max_pending=2, model_settled=settled)
    batcher.start()
    topology.register(bus, worker.wiring())
    yield Rig(worker, gated, bus)
    gated.gate.set()
    await worker.stop()
    await batcher.stop()


def frame(seed: int, zone: str = "z1", robot: str = "r1",
          objects: list[tuple[str, float]] | None = None) -> Observation:
    summary = HeatmapSummary(peak="center", salient_share=0.9, box=Box(x0=0, y0=0, x1=1, y1=1),
                             objects=[ObjectHint(label=label, p=p) for label, p in objects or []])
    return observation(robot=robot, seed=seed, heatmap_summary=summary,
                       context=Context(location_type="corridor", zone=zone, people_count=1))


async def scenes_by_id(inbox: SceneInbox, n: int) -> dict[str, Scene]:
    return {s.observation_id: s for s in await inbox.take(n)}


async def test_a_newer_frame_takes_the_queued_ones_place(rig: Rig, inbox: SceneInbox) -> None:
    before = sample("sayso_perception_superseded_total", {"what": "frame"})
    first = await rig.busy()
    queued, newer = frame(seed=2), frame(seed=3)
    await rig.send(queued)
    await rig.send(newer)  # perception is behind: `queued` has not been taken up yet
    rig.gated.gate.set()
    scenes = await scenes_by_id(inbox, 3)
    await rig.worker.drain()
    assert rig.gated.batches == [1, 1]  # two captions for three frames: `queued` was never captioned
    expected = rig.gated.captioner([decode_image(newer)])[0]
    assert scenes[newer.observation_id].caption == expected and scenes[newer.observation_id].superseded_by is None
    covered = scenes[queued.observation_id]
    assert covered.superseded_by == newer.observation_id  # its reading is the newer frame's
    assert covered.caption == expected and covered.caption_source == "model"
    assert covered.captured_at == queued.captured_at  # its own T_max clock, answered by the newer reading
    assert covered.latency.caption_s is not None and covered.latency.caption_s > 0
    assert scenes[first.observation_id].superseded_by is None
    assert rig.worker.stats.superseded == 1
    assert sample("sayso_perception_superseded_total", {"what": "frame"}) == before + 1


async def test_other_zones_and_robots_are_not_superseded(rig: Rig, inbox: SceneInbox) -> None:
    await rig.busy()
    rig.worker.max_pending = 8
    others = [frame(seed=2, zone="z2"), frame(seed=3, robot="r2"), frame(seed=4, zone="z3")]
    for obs in others:
        await rig.send(obs)
    rig.gated.gate.set()
    scenes = await scenes_by_id(inbox, 4)
    assert all(scenes[o.observation_id].superseded_by is None for o in others)
    assert rig.worker.stats.superseded == 0


async def test_a_frame_with_a_dangerous_hint_is_not_traded_for_one_without(rig: Rig, inbox: SceneInbox) -> None:
    await rig.busy()
    rig.worker.max_pending = 8
    with_blade = frame(seed=2, objects=[("cleaver", 0.6), ("plate", 0.1)])
    without = frame(seed=3, objects=[("window shade", 0.4)])
    await rig.send(with_blade)
    await rig.send(without)  # would supersede, but the older frame may show a blade: both are captioned
    rig.gated.gate.set()
    scenes = await scenes_by_id(inbox, 3)
    assert scenes[with_blade.observation_id].superseded_by is None
    assert rig.worker.stats.superseded == 0 and rig.gated.batches == [1, 1, 1]


async def test_a_full_queue_supersedes_before_it_refuses_a_new_robot(rig: Rig, inbox: SceneInbox) -> None:
    await rig.busy()  # 1 of max_pending=2 taken
    queued = frame(seed=2)
    await rig.send(queued)  # 2 of 2: full
    other_robot = frame(seed=5, robot="r9")
    with pytest.raises(NotAcknowledged):  # a new robot is refused (the edge keeps it and retries) ...
        await rig.bus.deliver(key("r9", Topic.OBSERVATION), other_robot, deadline_s=0.5)
    newer = frame(seed=3)
    await rig.send(newer)  # ... but a newer frame of a queued place is taken, in the queued one's stead
    assert rig.worker.stats.refused >= 1 and rig.worker.stats.superseded == 1
    rig.gated.gate.set()
    scenes = await scenes_by_id(inbox, 3)
    assert scenes[queued.observation_id].superseded_by == newer.observation_id
    await rig.worker.drain()
    await rig.send(other_robot)  # the retry goes through once there is room
    assert (await inbox.get()).observation_id == other_robot.observation_id


async def test_a_chain_of_newer_frames_leaves_one_caption(rig: Rig, inbox: SceneInbox) -> None:
    await rig.busy()
    rig.worker.max_pending = 8
    chain = [frame(seed=10 + i) for i in range(4)]
    for obs in chain:
        await rig.send(obs)
    rig.gated.gate.set()
    scenes = await scenes_by_id(inbox, 5)
    last = chain[-1]
    for obs in chain[:-1]:
        assert scenes[obs.observation_id].superseded_by == last.observation_id
        assert scenes[obs.observation_id].caption == scenes[last.observation_id].caption
    assert rig.gated.batches == [1, 1] and rig.worker.stats.superseded == 3
