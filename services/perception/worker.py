"""Bus glue: observations in, scenes out.

Hand-off contract (docs/perception.md, "Delivery guarantees"): the observation handler only checks
the observation and queues it, then returns, so the edge gets its acknowledgement at once
(a BLIP-base caption takes seconds on a CPU, far longer than the bus's ack timeout). The work queue
is bounded (SAYSO_CAPTION_QUEUE_MAX): when it is full the handler refuses, the observation is not
acknowledged and the edge keeps it and retries — back-pressure without loss. Observations
acknowledged but not yet published live in memory only; the edge holds each in custody until its
scene appears and hands it to the robot's new owner if this replica dies (shared/replicas.py), and
the dispatcher's T_max fallback decides for any that no replica finishes in time.

Per observation: a client `caption` passes straight through (no model needed); otherwise BLIP
captions the whole frame and, when the heatmap gives a salient box, the crop ψ(H, X), both in the
shared dynamic batch. Then the scene is delivered (acknowledged) to the reasoner.
"""

from __future__ import annotations

import asyncio
import io
import logging
import re
import time
from collections import OrderedDict
from collections.abc import Coroutine, Sequence
from dataclasses import dataclass, field
from typing import Any

from PIL import Image, UnidentifiedImageError

from services.perception.batcher import DynamicBatcher, Overloaded
from services.perception.captioner import Captioner
from services.perception.crop import salient_crop
from shared import metrics
from shared.bus import Bus
from shared.contracts import Observation, Scene
from shared.keys import PREFIX, Topic, all_robots, key, robot_of
from shared.topology import HandOff, Wire

log = logging.getLogger("sayso.perception.worker")

# A robot id, where `$*` may stand for any run of id characters: zenoh's sub-chunk wildcard, so
# `ward3-$*` serves every robot whose id starts with `ward3-` and never crosses a `/`.
_ROBOT_PATTERN = re.compile(r"^(?:[A-Za-z0-9_-]|\$\*){1,64}$")


def observation_patterns(robots: Sequence[str] = ()) -> list[str]:
    """The observation keys to serve: every robot, or the given ids / id patterns (replicas that
    split the robots between them). Raises ValueError with a sentence for anything else."""
    chosen = [r.strip() for r in robots if r.strip()]
    if not chosen:
        return [all_robots(Topic.OBSERVATION)]
    for robot in chosen:
        if not _ROBOT_PATTERN.fullmatch(robot) or "$*$*" in robot:
            raise ValueError(
                f"SAYSO_PERCEPTION_ROBOTS: {robot!r} is neither a robot id nor an id pattern; use "
                "A-Z a-z 0-9 _ - and $* for 'any id characters', e.g. ward3-$*"
            )
    return [f"{PREFIX}/{robot}/{Topic.OBSERVATION.value}" for robot in dict.fromkeys(chosen)]


class Dropped(Exception):
    """An acknowledged observation that yields no scene; retrying would not help."""

    def __init__(self, reason: str, detail: str) -> None:
        super().__init__(detail)
        self.reason = reason


@dataclass
class WorkerStats:
    received: int = 0
    published: int = 0
    duplicates: int = 0
    refused: int = 0
    dropped: dict[str, int] = field(default_factory=dict)


class PerceptionWorker:
    def __init__(
        self,
        bus: Bus,
        captioner: Captioner,
        batcher: DynamicBatcher[Image.Image, str],
        *,
        max_pending: int,
        model_settled: asyncio.Event,
        robots: Sequence[str] = (),
    ) -> None:
        self.bus = bus
        self.captioner = captioner
        self.batcher = batcher
        self.max_pending = max_pending
        self.model_settled = model_settled  # set once loading has finished, either way
        self.patterns = observation_patterns(robots)
        self.robots = tuple(r.strip() for r in robots if r.strip())
        self.stats = WorkerStats()
        self._tasks: set[asyncio.Task[None]] = set()
        self._seen: OrderedDict[str, None] = OrderedDict()

    @property
    def pending(self) -> int:
        return len(self._tasks)

    def wiring(self) -> list[Wire]:
        """Observations in: every robot as one of perception's replicas, or the robots of SAYSO_PERCEPTION_ROBOTS."""
        return [HandOff(Topic.OBSERVATION, self.accept, self.robots)]

    async def drain(self) -> None:
        """Wait until every acknowledged observation has been published or dropped."""
        while self._tasks:
            await asyncio.gather(*list(self._tasks), return_exceptions=True)

    async def stop(self) -> None:
        tasks = list(self._tasks)
        for task in tasks:
            task.cancel()
        await asyncio.gather(*tasks, return_exceptions=True)

    # -- the acknowledged hand-off ------------------------------------------------------------------

    async def accept(self, obs: Observation, key_expr: str) -> None:
        """The bus handler: returning acknowledges; raising makes the edge keep and retry it."""
        if not self._first_time(obs.observation_id):
            self.stats.duplicates += 1
            return
        if robot_of(key_expr) != obs.robot_id:
            # A message on one robot's key claiming to be another's: never republish it elsewhere.
            self._drop("robot_mismatch", f"observation {obs.observation_id} for {obs.robot_id} on {key_expr}")
            return
        if len(self._tasks) >= self.max_pending:
            self._seen.pop(obs.observation_id, None)  # so the edge's retry is considered afresh
            self.stats.refused += 1
            raise Overloaded(f"perception holds {self.max_pending} observations already; retry shortly")
        self.stats.received += 1
        self._spawn(self._process(obs))

    def _first_time(self, observation_id: str) -> bool:
        if observation_id in self._seen:
            return False
        self._seen[observation_id] = None
        if len(self._seen) > 10_000:
            self._seen.popitem(last=False)
        return True

    def _spawn(self, work: Coroutine[Any, Any, None]) -> None:
        task = asyncio.get_running_loop().create_task(work)
        self._tasks.add(task)
        metrics.QUEUE_DEPTH.labels(queue="perception").set(len(self._tasks))

        def done(t: asyncio.Task[None]) -> None:
            self._tasks.discard(t)
            metrics.QUEUE_DEPTH.labels(queue="perception").set(len(self._tasks))

        task.add_done_callback(done)

    def _drop(self, reason: str, detail: str) -> None:
        first = reason not in self.stats.dropped
        self.stats.dropped[reason] = self.stats.dropped.get(reason, 0) + 1
        metrics.PERCEPTION_DROPPED.labels(reason=reason).inc()
        # A missing model hits every frame of every robot: say so once, then only count.
        quiet = reason == "model_unavailable" and not first
        log.log(logging.DEBUG if quiet else logging.WARNING, "no scene for an observation (%s): %s", reason, detail)

    # -- the work -----------------------------------------------------------------------------------

    async def _process(self, obs: Observation) -> None:
        try:
            scene = await self.perceive(obs)
        except Dropped as exc:
            self._drop(exc.reason, str(exc))
            return
        except Exception as exc:  # a bug must cost one observation, never the worker
            log.exception("perceiving %s failed", obs.observation_id)
            self._drop("error", f"{type(exc).__name__}: {exc}")
            return
        if scene.latency.caption_s is not None:
            metrics.STAGE_SECONDS.labels(stage="caption").observe(scene.latency.caption_s)
        await self.bus.deliver(key(obs.robot_id, Topic.SCENE), scene)
        self.stats.published += 1

    async def perceive(self, obs: Observation) -> Scene:
        """The scene for one observation; raises Dropped when there can be none."""
        started = time.perf_counter()
        if obs.caption and obs.caption.strip():
            return self._scene(obs, obs.caption.strip(), None, "client", caption_s=None)
        await self.model_settled.wait()
        if not self.captioner.ready:
            raise Dropped(
                "model_unavailable",
                f"observation {obs.observation_id} has no client caption and {self.captioner.problem()}",
            )
        image = await asyncio.to_thread(decode_image, obs)
        crop = salient_crop(image, obs.heatmap_summary.box) if obs.heatmap_summary else None
        try:
            if crop is None:
                caption, region = await self.batcher.submit(image), None
            else:
                caption, region = await asyncio.gather(self.batcher.submit(image), self.batcher.submit(crop))
        except Overloaded as exc:
            raise Dropped("overloaded", str(exc)) from exc
        except Exception as exc:
            raise Dropped("caption_failed", f"captioning failed: {exc}") from exc
        if not caption:
            raise Dropped("empty_caption", f"the captioner returned no words for {obs.observation_id}")
        return self._scene(obs, caption, region or None, "model", caption_s=time.perf_counter() - started)

    def _scene(
        self, obs: Observation, caption: str, region: str | None, source: str, caption_s: float | None
    ) -> Scene:
        return Scene(
            observation_id=obs.observation_id,
            robot_id=obs.robot_id,
            context=obs.context,
            captured_at=obs.captured_at,
            caption=caption,
            region_caption=region,
            caption_source="client" if source == "client" else "model",
            heatmap_summary=obs.heatmap_summary,
            overlay_jpeg=obs.overlay_jpeg,
            latency=obs.latency.model_copy(update={"caption_s": caption_s}),
        )


def decode_image(obs: Observation) -> Image.Image:
    """The observation's JPEG/PNG as an RGB image; Dropped when it is missing or not an image."""
    if not obs.image:
        raise Dropped("no_image", f"observation {obs.observation_id} has neither an image nor a caption")
    try:
        with Image.open(io.BytesIO(obs.image)) as im:
            return im.convert("RGB")
    except (UnidentifiedImageError, OSError, ValueError, Image.DecompressionBombError) as exc:
        raise Dropped("bad_image", f"observation {obs.observation_id}: image does not decode ({exc})") from exc
