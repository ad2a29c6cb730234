"""Perception with a multimodal model downstream (SAYSO_LLM_VISION): the frame and the salient crop go to
the reasoner as bounded JPEG attachments of the acknowledged scene, observers' copy carries neither, and
BLIP may be skipped for such frames (SAYSO_CAPTION_SKIP_FOR_VLM, the paper's 5 s path)."""

from __future__ import annotations

import asyncio
import io
from pathlib import Path
from typing import Any

from PIL import Image

from shared.bus import Bus
from shared.contracts import Scene
from shared.keys import Topic, all_robots, key
from shared.settings import Settings
from tests.perception.conftest import SceneInbox, Start, jpeg_bytes, noise_image, observation

MISSING = "/nonexistent/captioner"


class Observers:
    """A plain subscriber on the scene key, as the edge's documents are."""

    def __init__(self, bus: Bus) -> None:
        self.scenes: list[Scene] = []
        self.arrived = asyncio.Event()

        async def on(scene: Scene, _key: str) -> None:
            self.scenes.append(scene)
            self.arrived.set()

        bus.subscribe(all_robots(Topic.SCENE), Scene, on)

    async def wait(self, n: int) -> list[Scene]:
        while len(self.scenes) < n:
            self.arrived.clear()
            await asyncio.wait_for(self.arrived.wait(), 10)
        return self.scenes


def big_observation(**fields: Any) -> Any:
    return observation(image=jpeg_bytes(noise_image(7, (1280, 960))), **fields)


def jpeg_size(data: bytes) -> tuple[int, int]:
    with Image.open(io.BytesIO(data)) as im:
        assert im.format == "JPEG" and {m for m, _ in im.applist} == {"APP0"}
        return im.size


async def send(bus: Bus, obs: Any) -> None:
    await bus.deliver(key(obs.robot_id, Topic.OBSERVATION), obs, deadline_s=10)


async def test_the_reasoner_gets_the_frame_and_crop_and_observers_get_neither(
        bus: Bus, inbox: SceneInbox, start: Start, tiny_captioner_dir: Path) -> None:
    observers = Observers(bus)
    await start(tiny_captioner_dir, llm_vision=True, llm_image_max_side=640, llm_image_max_bytes=64 * 1024)
    await send(bus, big_observation())
    first = await inbox.get()
    assert first.caption_source == "model" and first.caption  # BLIP still captions (hybrid's triage reads it)
    assert first.frame_jpeg is not None and first.crop_jpeg is not None
    assert len(first.frame_jpeg) <= 64 * 1024 and len(first.crop_jpeg) <= 64 * 1024
    width, height = jpeg_size(first.frame_jpeg)
    assert max(width, height) <= 640 and abs(width / height - 4 / 3) < 0.02  # noise compresses badly: smaller
    crop_w, crop_h = jpeg_size(first.crop_jpeg)
    # the salient box (0.1..0.4 × 0.5..0.9 of 1280x960, with its margin: about 500x500 px), not the 4:3 frame
    assert crop_w <= 640 and abs(crop_w / crop_h - 1.0) < 0.1
    [seen] = await observers.wait(1)
    assert seen.observation_id == first.observation_id and seen.frame_jpeg is None and seen.crop_jpeg is None
    assert seen.overlay_jpeg == first.overlay_jpeg  # the rest of the scene is the same
    update = await inbox.get()  # the crop's caption: the reasoner has the images from revision 0
    assert update.revision == 1 and update.frame_jpeg is None and update.crop_jpeg is None


async def test_without_vision_no_image_leaves_perception(bus: Bus, inbox: SceneInbox, start: Start,
                                                         tiny_captioner_dir: Path) -> None:
    await start(tiny_captioner_dir)
    await send(bus, big_observation())
    first = await inbox.get()
    assert first.caption and first.frame_jpeg is None and first.crop_jpeg is None


async def test_blip_is_skipped_for_frames_the_model_reads(bus: Bus, inbox: SceneInbox, start: Start,
                                                          tiny_captioner_dir: Path) -> None:
    component = await start(tiny_captioner_dir, llm_vision=True, caption_skip_for_vlm=True)
    await send(bus, big_observation())
    scene = await inbox.get()
    assert scene.caption == "" and scene.caption_source == "none" and scene.latency.caption_s is None
    assert scene.caption_error is not None and "SAYSO_CAPTION_SKIP_FOR_VLM" in scene.caption_error
    assert "multimodal model" in scene.caption_error
    assert scene.frame_jpeg is not None and scene.crop_jpeg is not None
    assert component.batcher.stats.requests == 0  # BLIP never ran
    status = component.status()["observations"]
    assert status["caption_skipped_for_vlm"] and status["no_caption"] == {"skipped_for_vlm": 1}
    await asyncio.sleep(0.3)
    assert inbox.queue.empty()  # and no crop caption follows


def test_vlm_mode_skips_blip_unless_told_otherwise() -> None:
    assert Settings(reasoner="vlm").skip_caption_for_vision
    assert not Settings(reasoner="vlm", caption_skip_for_vlm=False).skip_caption_for_vision
    assert Settings(llm_vision=True).vision and not Settings(llm_vision=True).skip_caption_for_vision
    assert Settings(llm_vision_model="gemini-2.0-flash").vision
    assert not Settings().vision and not Settings(caption_skip_for_vlm=True).skip_caption_for_vision
    assert not Settings(llm_vision=True, reasoner="rules").vision  # nobody would read the images


async def test_no_captioner_still_sends_the_images(bus: Bus, inbox: SceneInbox, start: Start) -> None:
    await start(MISSING, llm_vision=True)
    await send(bus, big_observation())
    scene = await inbox.get()
    assert scene.caption == "" and scene.caption_error is not None
    assert "decides on the images (a multimodal model)" in scene.caption_error
    assert scene.frame_jpeg is not None and scene.crop_jpeg is not None


async def test_a_client_caption_skips_blip_but_not_the_model(bus: Bus, inbox: SceneInbox, start: Start,
                                                             tiny_captioner_dir: Path) -> None:
    component = await start(tiny_captioner_dir, llm_vision=True)
    await send(bus, big_observation(caption="a toy gun on a shelf"))
    scene = await inbox.get()
    assert scene.caption == "a toy gun on a shelf" and scene.caption_source == "client"
    assert scene.frame_jpeg is not None and scene.crop_jpeg is not None
    assert component.batcher.stats.requests == 0


async def test_an_image_that_does_not_decode_goes_without_images(bus: Bus, inbox: SceneInbox, start: Start,
                                                                 tiny_captioner_dir: Path) -> None:
    await start(tiny_captioner_dir, llm_vision=True)
    await send(bus, observation(image=b"\xff\xd8\xff not a jpeg"))
    scene = await inbox.get()
    assert scene.caption == "" and scene.caption_error is not None and "did not decode" in scene.caption_error
    assert scene.frame_jpeg is None and scene.crop_jpeg is None
