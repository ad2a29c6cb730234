"""The perception service: BLIP captions for every robot's observations, published as scenes.

`create_component(settings, bus)` is what `sayso up` and `sayso serve perception` call. The model
loads in a background thread; until it has (or when it cannot), the service is up and degraded:
`/readyz` names what is missing, `sayso_model_ready{model="captioner"}` is 0, observations that
bring a client caption still flow through, and the others get a scene at once with `caption_error`
(after at most SAYSO_CAPTION_GRACE_S while the model is still loading).
"""

from __future__ import annotations

import asyncio
import threading
from functools import partial
from typing import Any

from fastapi import APIRouter
from PIL import Image

from services.perception.batcher import DynamicBatcher
from services.perception.captioner import Captioner, set_torch_threads
from services.perception.worker import PerceptionWorker, VisionImages
from shared.bus import Bus, split_endpoints
from shared.http import GUARDED, Problem
from shared.settings import Settings


class PerceptionComponent:
    name = "perception"

    def __init__(self, settings: Settings, bus: Bus) -> None:
        self.settings = settings
        self.bus = bus
        self.captioner = Captioner(
            settings.captioner, device=settings.device, max_new_tokens=settings.caption_max_tokens,
            quantize=settings.caption_quantize, models_dir=settings.models_dir,
        )
        self.batcher: DynamicBatcher[Image.Image, str] = DynamicBatcher(
            self.captioner,
            max_batch=settings.caption_batch_size,
            max_wait_s=settings.caption_batch_wait_ms / 1000,
            max_queue=2 * settings.caption_queue_max,  # a frame and its crop per observation
            thread_init=partial(set_torch_threads, settings.caption_threads),
        )
        self.model_settled = asyncio.Event()
        self.worker = PerceptionWorker(
            bus,
            self.captioner,
            self.batcher,
            max_pending=settings.caption_queue_max,
            model_settled=self.model_settled,
            robots=split_endpoints(settings.perception_robots),
            grace_s=settings.caption_grace_s,
            region=settings.caption_region,
            vision=VisionImages(settings.llm_image_max_side, settings.llm_image_max_bytes,
                                settings.skip_caption_for_vision) if settings.vision else None,
        )
        self._loader: threading.Thread | None = None

    def router(self) -> APIRouter:
        router = APIRouter(tags=["perception"])

        @router.get("/v1/perception/status", dependencies=GUARDED)
        async def status() -> dict[str, Any]:
            return self.status()

        return router

    async def start(self) -> None:
        self.batcher.start()
        self.worker.register()
        loop = asyncio.get_running_loop()

        def load() -> None:
            try:
                self.captioner.load()
            finally:
                if not loop.is_closed():
                    loop.call_soon_threadsafe(self.model_settled.set)

        # A daemon thread, not the loop's executor: a hub lookup that hangs must not delay shutdown.
        self._loader = threading.Thread(target=load, name="sayso-captioner-load", daemon=True)
        self._loader.start()

    async def stop(self) -> None:
        await self.worker.stop()
        await self.batcher.stop()

    def problems(self) -> list[Problem]:
        problem = self.captioner.problem()
        return [Problem(self.name, problem)] if problem else []

    def status(self) -> dict[str, Any]:
        c, b, w = self.captioner, self.batcher, self.worker
        return {
            "captioner": {
                "source": c.source,
                "state": c.state.value,
                "quantize": c.quantize if c.device == "cpu" else "none",
                "device": c.device,
                "max_new_tokens": c.max_new_tokens,
                "problem": c.problem(),
            },
            "batching": {
                "max_batch": b.max_batch,
                "max_wait_ms": b.max_wait_s * 1000,
                "queued_images": b.depth,
                "images": b.stats.requests,
                "batches": b.stats.batches,
                "largest_batch": b.stats.largest,
                "mean_batch": round(b.stats.mean, 3),
                "failed_batches": b.stats.failed_batches,
            },
            "observations": {
                "serving": w.patterns,
                "pending": w.pending,
                "max_pending": w.max_pending,
                "received": w.stats.received,
                "published": w.stats.published,
                "duplicates": w.stats.duplicates,
                "refused": w.stats.refused,
                "superseded": w.stats.superseded,
                "images_for_vlm": w.vision is not None,
                "caption_skipped_for_vlm": w.skip_caption,
                "region_updates": w.stats.region_updates,
                "no_caption": dict(w.stats.no_caption),
                "dropped": dict(w.stats.dropped),
            },
        }


def create_component(settings: Settings, bus: Bus) -> PerceptionComponent:
    return PerceptionComponent(settings, bus)
