"""The edge capture component: wiring of intake, Grad-CAM, documents, bus and robot side.

`create_component(settings, bus)` is what the composition root (services/cli.py) and the patrol
runner call. `start()` registers the bus handlers and begins loading the model in the background;
the component serves at once, degraded until the model is ready (or for good if it cannot load).
"""

from __future__ import annotations

import asyncio
from collections.abc import Callable

from fastapi import APIRouter

from services.edge_capture.api import make_router
from services.edge_capture.catchup import CatchUp
from services.edge_capture.documents import DocumentStore
from services.edge_capture.explainer import Explainer
from services.edge_capture.intake import Limits
from services.edge_capture.pipeline import EdgePipeline
from services.edge_capture.robot_side import RobotSide
from shared.bus import Bus, split_endpoints
from shared.http import Problem
from shared.keys import Topic
from shared.settings import Settings
from shared.topology import Subscription, Wire


class EdgeComponent:
    name = "edge"

    def __init__(self, settings: Settings, bus: Bus) -> None:
        self.settings = settings
        self.bus = bus
        self.limits = Limits(
            max_bytes=settings.max_image_bytes,
            max_pixels=settings.max_image_pixels,
            min_side=settings.min_image_side,
            max_side=settings.edge_max_side,
        )
        self.explainer = Explainer(
            settings.cam_model,
            device=settings.device,
            threshold=settings.cam_threshold,
            side=settings.model_image_side,
            threads=settings.cam_threads,
            models_dir=settings.models_dir,
        )
        # Decoding a 40 MP upload takes ~120 MB: two at a time keep the edge well under 1 GB.
        self.intake_slots = asyncio.Semaphore(2)
        self.documents = DocumentStore(settings.edge_documents_max)
        self.pipeline = EdgePipeline(settings, bus, self.explainer, self.documents)
        self.catchup = CatchUp(bus, self.documents, settings.edge_catchup_s)
        self.robot_side = RobotSide(split_endpoints(settings.edge_robots))
        self.extra_problems: list[Problem] = []  # e.g. a patrol source that would not open
        self.problem_sources: list[Callable[[], list[Problem]]] = []  # e.g. the ROS 2 link's live state
        self._router: APIRouter | None = None

    def router(self) -> APIRouter:
        if self._router is None:
            self._router = make_router(self)
        return self._router

    def wiring(self) -> list[Wire]:
        """Scenes, decisions and delivery updates for the observation documents; the robots' nearby alerts."""
        return [Subscription(Topic.SCENE, self.documents.on_scene),
                Subscription(Topic.DECISION, self.documents.on_decision),
                Subscription(Topic.DELIVERY, self.documents.on_delivery),
                *self.robot_side.wiring()]

    async def start(self) -> None:
        self.catchup.start()
        self.explainer.start_loading()

    async def stop(self) -> None:
        await self.catchup.stop()
        await self.pipeline.stop()
        self.explainer.close()

    def problems(self) -> list[Problem]:
        found = list(self.extra_problems)
        for source in self.problem_sources:
            found.extend(source())
        cam = self.explainer.problem()
        if cam is not None:
            found.append(Problem("edge", cam))
        oldest = self.pipeline.oldest_pending_s()
        if oldest > 5 * self.settings.ack_timeout_s:
            found.append(
                Problem(
                    "edge",
                    f"{self.pipeline.pending} observations wait for perception to acknowledge them "
                    f"(oldest {oldest:.0f} s); is perception running and the bus connected?",
                )
            )
        return found


def create_component(settings: Settings, bus: Bus) -> EdgeComponent:
    return EdgeComponent(settings, bus)
