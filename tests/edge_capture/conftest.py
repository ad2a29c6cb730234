"""Fixtures for the edge: a tiny real ResNet on disk, a real in-process zenoh peer, the real app."""

from __future__ import annotations

import asyncio
import io
import os
from collections.abc import AsyncIterator, Callable
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any

os.environ.setdefault("HF_HUB_OFFLINE", "1")  # a hub download attempt would hang ≈ 24 s

import httpx
import numpy as np
import pytest
from PIL import Image

from services.edge_capture.service import EdgeComponent, create_component
from services.edge_capture.tiny import write_tiny_cam
from shared import topology
from shared.bus import Bus, BusConfig
from shared.http import build_app
from shared.settings import Settings


@pytest.fixture(scope="session")
def tiny_cam(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("models") / "cam"
    write_tiny_cam(path)
    return path


def scene_image(width: int = 320, height: int = 240, mode: str = "RGB", seed: int = 0) -> Image.Image:
    """A frame with structure (gradient + a bright block) so the classifier has something to see."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:height, 0:width]
    base = np.stack([x * 255 // max(1, width - 1), y * 255 // max(1, height - 1), (x + y) % 256], -1)
    arr = (base + rng.integers(0, 40, size=base.shape)).clip(0, 255).astype(np.uint8)
    arr[height // 2 :, : width // 3] = 250  # a bright object, lower left
    img = Image.fromarray(arr, "RGB")
    return img if mode == "RGB" else img.convert(mode)


def encode(img: Image.Image, fmt: str = "JPEG", **params: Any) -> bytes:
    buf = io.BytesIO()
    img.save(buf, fmt, **params)
    return buf.getvalue()


@pytest.fixture
def jpeg_bytes() -> bytes:
    return encode(scene_image())


FORM = {"robot_id": "r1", "zone": "kitchen-1", "location_type": "kitchen", "people_count": "2",
        "vulnerable_present": "false"}


class EdgeHarness:
    def __init__(self, app: Any, component: EdgeComponent, bus: Bus, client: httpx.AsyncClient) -> None:
        self.app = app
        self.component = component
        self.bus = bus
        self.client = client

    async def post(self, data: bytes, *, filename: str = "frame.jpg", params: dict[str, str] | None = None,
                   headers: dict[str, str] | None = None, **fields: str) -> httpx.Response:
        form = {**FORM, **fields}
        return await self.client.post(
            "/v1/observations", data=form, files={"image": (filename, data, "application/octet-stream")},
            params=params, headers=headers,
        )


EdgeFactory = Callable[..., Any]


@pytest.fixture
async def make_edge(tiny_cam: Path) -> AsyncIterator[EdgeFactory]:
    """Start the real edge app (lifespan included) on a fresh in-process zenoh peer."""
    stacks: list[Any] = []

    async def factory(*, wait_model: bool = True, bus_handlers: Callable[[Bus], None] | None = None,
                      **overrides: Any) -> EdgeHarness:
        settings = Settings(**{"cam_model": str(tiny_cam), **overrides})
        bus = Bus(BusConfig(mode="peer"))
        await bus.connect()
        if bus_handlers is not None:
            bus_handlers(bus)
        component = create_component(settings, bus)

        async def close_bus() -> None:
            await bus.close()

        app = build_app([component], settings, on_shutdown=[close_bus],
                        on_started=lambda c: topology.register(bus, component.wiring()))
        lifespan = app.router.lifespan_context(app)
        await lifespan.__aenter__()
        client = httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://edge")
        stacks.append((lifespan, client))
        if wait_model:
            assert await asyncio.to_thread(component.explainer.wait_loaded, 60)
        return EdgeHarness(app, component, bus, client)

    yield factory
    for lifespan, client in reversed(stacks):
        await client.aclose()
        await lifespan.__aexit__(None, None, None)


class Downstream:
    """What the cloud stages look like from the edge, on the real bus: it acknowledges each
    observation (as perception does) and, when asked, answers with a scene, a decision and a
    delivery (as perception and the dispatcher publish them)."""

    def __init__(self, *, decide: bool = True) -> None:
        self.decide = decide
        self.observations: list[Any] = []
        self.arrived = asyncio.Event()
        self.bus: Bus | None = None

    def register(self, bus: Bus) -> None:
        from shared.contracts import Observation
        from shared.keys import Topic, all_robots

        self.bus = bus
        bus.serve(all_robots(Topic.OBSERVATION), Observation, self.on_observation)

    async def on_observation(self, obs: Any, _key: str) -> None:
        if any(o.observation_id == obs.observation_id for o in self.observations):
            return  # idempotent by observation id, as the real stages are
        self.observations.append(obs)
        self.arrived.set()
        if self.decide:
            asyncio.get_running_loop().create_task(self.answer(obs))

    async def answer(self, obs: Any) -> None:
        from shared.contracts import (
            Assessment,
            AssessmentEvent,
            Channel,
            Delivery,
            DeliveryStatus,
            Feasibility,
            Level,
            Recipient,
            Scene,
            Source,
            TimeSensitivity,
        )
        from shared.decide import make_decision
        from shared.keys import Topic, key

        assert self.bus is not None
        latency = obs.latency.model_copy(update={"caption_s": 0.03})
        scene = Scene(observation_id=obs.observation_id, robot_id=obs.robot_id, context=obs.context,
                      captured_at=obs.captured_at, caption=obs.caption or "a knife on a corridor floor",
                      region_caption="a knife", heatmap_summary=obs.heatmap_summary, latency=latency)
        self.bus.publish(key(obs.robot_id, Topic.SCENE), scene)
        event = AssessmentEvent(
            observation_id=obs.observation_id, robot_id=obs.robot_id, context=obs.context,
            captured_at=obs.captured_at, source=Source.RULES, caption=scene.caption,
            assessment=Assessment(hazard="sharp_object", criticality_level=Level.HIGH,
                                  time_sensitivity=TimeSensitivity.IMMEDIATE,
                                  feasibility=Feasibility.HELP_NEEDED, risk_score=8.5,
                                  message="A knife is on the floor. Keep clear; help is on the way."),
            latency=latency.model_copy(update={"llm_s": 0.01}),
        )
        self.bus.publish(key(obs.robot_id, Topic.DECISION), make_decision(event))
        # Stored with the decision, delivered 0.25 s later (the dispatcher's clock): T_comm = 0.25 s.
        stored = datetime.now(UTC)
        self.bus.publish(key(obs.robot_id, Topic.DELIVERY), Delivery(
            observation_id=obs.observation_id, channel=Channel.EMAIL, recipient=Recipient.REMOTE,
            status=DeliveryStatus.DELIVERED, attempts=1, idempotency_key=f"{obs.observation_id}:email",
            created_at=stored, updated_at=stored + timedelta(seconds=0.25)))


async def eventually(check: Callable[[], Any], timeout: float = 10.0) -> Any:
    """Poll a condition the system reaches asynchronously (bus round trips), bounded."""
    deadline = asyncio.get_running_loop().time() + timeout
    while True:
        value = await check() if asyncio.iscoroutinefunction(check) else check()
        if value:
            return value
        if asyncio.get_running_loop().time() > deadline:
            raise AssertionError("condition not reached in time")
        await asyncio.sleep(0.02)
