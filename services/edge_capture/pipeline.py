"""From a normalised frame to a published observation: Grad-CAM, the document, the hand-off.

`accept` runs Grad-CAM (≈ 45 ms with EfficientNet-Lite0) and records the document; the bus hand-off runs
in the background so the caller (a 202, a patrol loop) never waits for an acknowledgement. The
hand-off keeps retrying until perception acknowledges, saying so in the document, and gives up
(status `failed`) only after SAYSO_EDGE_HANDOFF_S. The number of observations waiting for an
acknowledgement is bounded: beyond SAYSO_EDGE_PENDING_MAX new ones are refused (503) instead of
queueing forever.
"""

from __future__ import annotations

import asyncio
import logging
import time
from dataclasses import dataclass
from datetime import datetime

from services.edge_capture.documents import DocumentStore, Entry
from services.edge_capture.explainer import Explainer
from services.edge_capture.intake import Frame, encode_jpeg
from shared import metrics
from shared.bus import Bus, MessageRefused, NotAcknowledged, Urgency
from shared.contracts import Context, Latency, Observation, utcnow
from shared.keys import Topic, key
from shared.places import unrecognised_warning
from shared.settings import Settings

log = logging.getLogger("sayso.edge")

_ATTEMPT_MAX_S = 5.0  # longest acked-send window before the document is updated


class Overloaded(RuntimeError):
    """Too many observations are waiting for the bus; the caller should retry later."""


@dataclass(frozen=True)
class Capture:
    """What the caller knows about a frame besides its pixels."""

    robot_id: str
    context: Context
    caption: str | None = None
    captured_at: datetime | None = None
    camera_s: float = 0.0  # T_camera: grabbing / decoding and normalising the frame


class EdgePipeline:
    def __init__(self, settings: Settings, bus: Bus, explainer: Explainer, documents: DocumentStore) -> None:
        self.settings = settings
        self.bus = bus
        self.explainer = explainer
        self.documents = documents
        self._pending: dict[str, float] = {}  # observation id → when its hand-off began
        self._tasks: set[asyncio.Task[None]] = set()

    @property
    def pending(self) -> int:
        return len(self._pending)

    def oldest_pending_s(self) -> float:
        return time.monotonic() - min(self._pending.values()) if self._pending else 0.0

    def check_capacity(self) -> None:
        if len(self._pending) >= self.settings.edge_pending_max:
            raise Overloaded(
                f"{len(self._pending)} observations are still waiting for perception to acknowledge them "
                f"(limit SAYSO_EDGE_PENDING_MAX={self.settings.edge_pending_max}); retry shortly."
            )

    async def accept(self, frame: Frame, capture: Capture) -> Entry:
        self.check_capacity()
        explanation = None
        try:
            explanation = await self.explainer.explain(frame.image)
        except Exception:  # a Grad-CAM failure costs the heatmap, never the observation
            log.exception("Grad-CAM failed for a frame from %s", capture.robot_id)
        image = await asyncio.to_thread(encode_jpeg, frame.image)
        latency = Latency(
            camera_s=round(capture.camera_s, 6),
            heatmap_s=round(explanation.seconds, 6) if explanation else None,
        )
        obs = Observation(
            robot_id=capture.robot_id,
            context=capture.context,
            captured_at=capture.captured_at or utcnow(),
            image=image,
            image_format="jpeg",
            width=frame.size[0],
            height=frame.size[1],
            caption=capture.caption,
            heatmap_summary=explanation.summary if explanation else None,
            overlay_jpeg=explanation.overlay_jpeg if explanation else None,
            latency=latency,
        )
        warning = unrecognised_warning(capture.context.location_type)
        entry = self.documents.add(obs, warnings=[warning] if warning else [])
        metrics.observe_stages(latency)
        metrics.OBSERVATIONS.labels(status="accepted").inc()
        self._pending[obs.observation_id] = time.monotonic()
        metrics.QUEUE_DEPTH.labels(queue="edge_handoff").set(len(self._pending))
        task = asyncio.get_running_loop().create_task(self._hand_off(obs))
        self._tasks.add(task)
        task.add_done_callback(self._tasks.discard)
        return entry

    async def _hand_off(self, obs: Observation) -> None:
        bus_key = key(obs.robot_id, Topic.OBSERVATION)
        started = time.monotonic()
        put_done = False
        attempt = 0
        try:
            while True:
                attempt += 1
                if not put_done and self.bus.connected:
                    try:  # observers (the dispatcher's T_max clock) see it once
                        self.bus.publish(bus_key, obs, Urgency.DATA)
                        put_done = True
                    except Exception as exc:
                        log.debug("put of %s failed: %s", obs.observation_id, exc)
                remaining = self.settings.edge_handoff_s - (time.monotonic() - started)
                window = max(0.05, min(_ATTEMPT_MAX_S, 3 * self.settings.ack_timeout_s, remaining))
                try:
                    await self.bus.publish_acked(bus_key, obs, urgency=Urgency.DATA, deadline_s=window)
                except MessageRefused as exc:  # perception gave up on it for good: sending again cannot help
                    self.documents.mark_failed(obs.observation_id, f"perception could not process this observation "
                                                                   f"({exc}); the dispatcher's T_max fallback decides")
                    metrics.OBSERVATIONS.labels(status="failed").inc()
                    return
                except NotAcknowledged:
                    waited = time.monotonic() - started
                    if waited >= self.settings.edge_handoff_s:
                        self.documents.mark_failed(
                            obs.observation_id,
                            f"perception did not acknowledge this observation within "
                            f"{self.settings.edge_handoff_s:.0f} s (SAYSO_EDGE_HANDOFF_S); it was not processed",
                        )
                        metrics.OBSERVATIONS.labels(status="failed").inc()
                        return
                    where = "" if self.bus.connected else " (the bus is not connected)"
                    self.documents.note_pending(
                        obs.observation_id,
                        f"not yet acknowledged by perception after {waited:.0f} s{where}; still retrying "
                        f"(attempt {attempt})",
                    )
                    if obs.observation_id not in self.documents:
                        return  # evicted: nobody can see it any more
                    continue
                self.documents.note_acked(obs.observation_id)
                metrics.OBSERVATIONS.labels(status="published").inc()
                return
        finally:
            self._pending.pop(obs.observation_id, None)
            metrics.QUEUE_DEPTH.labels(queue="edge_handoff").set(len(self._pending))

    async def stop(self) -> None:
        for task in list(self._tasks):
            task.cancel()
        if self._tasks:
            await asyncio.gather(*self._tasks, return_exceptions=True)
