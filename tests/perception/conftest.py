"""Perception fixtures: a tiny BLIP written once per session, an in-process bus, images, and an
inbox that plays the reasoner (it serves the scene key and acknowledges what arrives)."""

from __future__ import annotations

import asyncio
import io
from collections.abc import AsyncIterator, Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image
from prometheus_client import REGISTRY

from services.perception.captioner import Captioner
from services.perception.service import PerceptionComponent, create_component
from services.perception.tiny import write_tiny_captioner
from shared.bus import Bus
from shared.contracts import Box, Context, HeatmapSummary, LabelScore, Observation, Scene
from shared.keys import Topic, all_robots
from shared.settings import Settings

Start = Callable[..., Any]


@pytest.fixture(scope="session")
def tiny_captioner_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("models") / "captioner"
    write_tiny_captioner(path)
    return path


@pytest.fixture(scope="session")
def tiny_captioner(tiny_captioner_dir: Path) -> Captioner:
    captioner = Captioner(str(tiny_captioner_dir), device="cpu", max_new_tokens=8)
    captioner.load()
    assert captioner.ready, captioner.problem()
    return captioner


def make_settings(captioner: Path | str, **overrides: Any) -> Settings:
    return Settings(captioner=str(captioner), device="cpu", **overrides)


def noise_image(seed: int, size: tuple[int, int] = (160, 120)) -> Image.Image:
    rng = np.random.default_rng(seed)
    return Image.fromarray(rng.integers(0, 256, (size[1], size[0], 3), dtype=np.uint8))


def jpeg_bytes(image: Image.Image) -> bytes:
    buf = io.BytesIO()
    image.save(buf, format="JPEG", quality=95)
    return buf.getvalue()


def summary(box: Box | None = None) -> HeatmapSummary:
    return HeatmapSummary(
        peak="lower left",
        salient_share=0.12,
        box=box or Box(x0=0.1, y0=0.5, x1=0.4, y1=0.9),
        top_labels=[LabelScore(label="knife", probability=0.6)],
    )


def observation(robot: str = "r1", seed: int = 1, **fields: Any) -> Observation:
    base: dict[str, Any] = {
        "robot_id": robot,
        "context": Context(location_type="kitchen", zone="z1", people_count=2),
        "image": jpeg_bytes(noise_image(seed)),
        "heatmap_summary": summary(),
        "overlay_jpeg": b"\xff\xd8overlay",
    }
    base.update(fields)
    return Observation(**base)


def sample(name: str, labels: dict[str, str] | None = None) -> float:
    return REGISTRY.get_sample_value(name, labels or {}) or 0.0


class SceneInbox:
    """The next stage: serves `sayso/*/scene` on the bus and collects what it acknowledges."""

    def __init__(self, bus: Bus) -> None:
        self.queue: asyncio.Queue[Scene] = asyncio.Queue()

        async def on_scene(scene: Scene, _key: str) -> None:
            await self.queue.put(scene)

        bus.serve(all_robots(Topic.SCENE), Scene, on_scene)

    async def get(self, timeout: float = 10.0) -> Scene:
        return await asyncio.wait_for(self.queue.get(), timeout)

    async def take(self, n: int, timeout: float = 20.0) -> list[Scene]:
        return [await self.get(timeout) for _ in range(n)]


@pytest.fixture
def inbox(bus: Bus) -> SceneInbox:
    return SceneInbox(bus)


@pytest.fixture
async def start(bus: Bus) -> AsyncIterator[Start]:
    """start(captioner_path, **settings) -> a started component whose model has settled."""
    started: list[PerceptionComponent] = []

    async def go(captioner: Path | str, **overrides: Any) -> PerceptionComponent:
        component = create_component(make_settings(captioner, **overrides), bus)
        await component.start()
        await asyncio.wait_for(component.model_settled.wait(), 30)
        started.append(component)
        return component

    yield go
    for component in started:
        await component.stop()
