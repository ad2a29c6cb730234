"""Bus glue: observations in, scenes out.

Hand-off contract (docs/perception.md, "Delivery guarantees"): the observation handler only checks
the observation and queues it, then returns, so the edge gets its acknowledgement at once
(a BLIP-base caption takes seconds on a CPU, far longer than the bus's ack timeout). The work queue
is bounded (SAYSO_CAPTION_QUEUE_MAX): when it is full the handler refuses, the observation is not
acknowledged and the edge keeps it and retries — back-pressure without loss. What this trades away:
observations acknowledged but not yet published live in memory only, so a crash of perception
loses at most that many; the dispatcher saw each observation when it was published and its T_max
fallback decides for them.

Per observation (a `Job`):
- a client `caption` passes straight through (no model needed);
- with no captioner loaded (missing, failed, or still loading past SAYSO_CAPTION_GRACE_S), or when the
  image will not decode or captioning fails, the scene goes out at once with an empty caption and
  `caption_error` saying why: the reasoner decides on the object hints and the context, never a blind
  wait for T_max;
- otherwise BLIP captions the frame first (`Priority.FIRST`) and that scene goes out; the salient crop
  ψ(H, X) is captioned after it (`Priority.LATER`) and sent as revision 1 only when its caption names
  something the frame's did not (it can change the decision). SAYSO_CAPTION_REGION=with_frame restores
  one scene with both captions.
- **Supersede.** While a frame from a robot and zone still waits for the captioner, a newer frame from
  the same robot and zone takes its place: the older one is not captioned, and once the newer frame's
  scene exists the older observation gets that scene too, under its own id, with `superseded_by` naming
  the newer frame (so its T_max clock is answered by the newer frame's reading, and the dispatcher folds
  the repeat into the same incident). A frame whose object hints name a dangerous object is never
  superseded by one whose hints do not. A queued crop caption of the older frame is dropped too.
- **Images for a multimodal model** (`vision`, SAYSO_LLM_VISION): the frame and the salient crop are
  re-encoded once, here where the pixels are, as bounded JPEGs with no metadata (`shared.images`), and
  attached to the scene's acknowledged hand-off to the reasoner as raw bytes; the put that observers
  get (the edge's documents, on the robot's side of the link) carries neither, nor does revision 1.
  With `skip_caption` (SAYSO_CAPTION_SKIP_FOR_VLM; by default only in `vlm` mode) BLIP is not run for
  such a frame at all: the scene goes out as soon as the images are encoded (the paper's 5 s path).
"""

from __future__ import annotations

import asyncio
import contextlib
import io
import logging
import re
import time
from collections import OrderedDict
from collections.abc import Coroutine, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

from PIL import Image, UnidentifiedImageError

from services.perception.batcher import DynamicBatcher, Overloaded, Priority, Ticket, Withdrawn
from services.perception.captioner import Captioner
from services.perception.crop import adds_content, salient_crop
from shared import metrics
from shared.bus import Bus
from shared.contracts import Observation, Scene
from shared.images import EncodedImage, ImageRefused, bounded_jpeg
from shared.keys import PREFIX, Topic, all_robots, key, robot_of
from shared.objects import dangerous

log = logging.getLogger("sayso.perception.worker")

# A robot id, where `$*` may stand for any run of id characters: zenoh's sub-chunk wildcard, so
# `ward3-$*` serves every robot whose id starts with `ward3-` and never crosses a `/`.
_ROBOT_PATTERN = re.compile(r"^(?:[A-Za-z0-9_-]|\$\*){1,64}$")
_ERROR_MAX = 500  # Scene.caption_error's length limit
CaptionSource = Literal["model", "client", "none"]
SKIPPED = "BLIP is skipped for frames a multimodal model reads (SAYSO_CAPTION_SKIP_FOR_VLM)"


@dataclass(frozen=True)
class VisionImages:
    """How the scene's images for a multimodal model are made (SAYSO_LLM_IMAGE_MAX_SIDE / _BYTES)."""

    max_side: int = 768
    max_bytes: int = 256 * 1024
    skip_caption: bool = False  # no BLIP for a frame whose images go to the model

    def encode(self, image: Image.Image, crop: Image.Image | None) -> tuple[bytes | None, bytes | None]:
        """(frame JPEG, crop JPEG), each None when it cannot be made within the bound."""
        return self._one(image), self._one(crop) if crop is not None else None

    def _one(self, image: Image.Image) -> bytes | None:
        try:
            encoded: EncodedImage = bounded_jpeg(image, self.max_side, self.max_bytes)
        except ImageRefused as exc:
            log.warning("an image for the multimodal model is left out: %s", exc)
            return None
        return encoded.data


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
    superseded: int = 0
    region_updates: int = 0
    no_caption: dict[str, int] = field(default_factory=dict)
    dropped: dict[str, int] = field(default_factory=dict)


@dataclass(eq=False)
class Job:
    """One observation on its way to a scene."""

    obs: Observation
    started: float = field(default_factory=time.perf_counter)
    ticket: Ticket[Image.Image, str] | None = None  # the frame's caption while it waits in the batcher
    crop_ticket: Ticket[Image.Image, str] | None = None
    superseded_by: Job | None = None
    first_scene: asyncio.Future[Scene] = field(default_factory=lambda: asyncio.get_running_loop().create_future())

    @property
    def place(self) -> tuple[str, str]:
        return self.obs.robot_id, self.obs.context.zone

    @property
    def client_caption(self) -> bool:
        return bool(self.obs.caption and self.obs.caption.strip())

    def still_waiting(self) -> bool:
        """Not yet taken up by the captioner: superseding it saves a caption."""
        if self.client_caption or self.first_scene.done() or self.superseded_by is not None:
            return False
        return self.ticket is None or self.ticket.waiting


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
        grace_s: float = 0.5,
        region: str = "update",
        vision: VisionImages | None = None,
    ) -> None:
        self.bus = bus
        self.captioner = captioner
        self.batcher = batcher
        self.max_pending = max_pending
        self.model_settled = model_settled  # set once loading has finished, either way
        self.grace_s = grace_s  # how long a frame waits for a captioner that is still loading
        self.region = region  # "update" (frame first, crop as revision 1) or "with_frame"
        self.vision = vision  # attach the frame and crop for a multimodal model (None: captions only)
        self.skip_caption = vision is not None and vision.skip_caption
        self.patterns = observation_patterns(robots)
        self.stats = WorkerStats()
        self._tasks: set[asyncio.Task[None]] = set()
        self._covered = 0  # superseded jobs: they wait for a newer frame, they need no caption
        self._latest: dict[tuple[str, str], Job] = {}  # the newest job per robot and zone
        self._seen: OrderedDict[str, None] = OrderedDict()

    @property
    def pending(self) -> int:
        return len(self._tasks)

    def register(self) -> None:
        for pattern in self.patterns:
            self.bus.serve(pattern, Observation, self.accept)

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
        job = Job(obs)
        older = self._latest.get(job.place)
        replaces = older is not None and self._may_supersede(older, job)
        needing_captions = len(self._tasks) - self._covered
        if (needing_captions >= self.max_pending and not replaces) or len(self._tasks) >= 2 * self.max_pending:
            self._seen.pop(obs.observation_id, None)  # so the edge's retry is considered afresh
            self.stats.refused += 1
            raise Overloaded(f"perception holds {self.max_pending} observations already; retry shortly")
        if older is not None and replaces:
            self._supersede(older, job)
        elif older is not None and older.crop_ticket is not None and older.crop_ticket.withdraw():
            metrics.PERCEPTION_SUPERSEDED.labels(what="region").inc()  # the newer frame brings its own crop
        self._latest[job.place] = job
        self.stats.received += 1
        self._spawn(self._process(job))

    def _may_supersede(self, older: Job, newer: Job) -> bool:
        if self.skip_caption or not older.still_waiting() or not (self.captioner.ready or newer.client_caption):
            return False  # (with BLIP skipped no frame waits for it: nothing to save)
        hints = older.obs.heatmap_summary.objects if older.obs.heatmap_summary else []
        newer_hints = newer.obs.heatmap_summary.objects if newer.obs.heatmap_summary else []
        return not dangerous(hints) or bool(dangerous(newer_hints))  # never trade a blade hint for nothing

    def _supersede(self, older: Job, newer: Job) -> None:
        older.superseded_by = newer
        if older.ticket is not None:
            older.ticket.withdraw()
        if older.crop_ticket is not None:
            older.crop_ticket.withdraw()
        self._covered += 1
        self.stats.superseded += 1
        metrics.PERCEPTION_SUPERSEDED.labels(what="frame").inc()
        log.info("frame %s from %s/%s superseded by the newer %s (perception is behind)",
                 older.obs.observation_id, *older.place, newer.obs.observation_id)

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
        log.log(logging.WARNING if first else logging.DEBUG, "no scene for an observation (%s): %s", reason, detail)

    # -- the work -----------------------------------------------------------------------------------

    async def _process(self, job: Job) -> None:
        try:
            try:
                scene = await self.perceive(job)
            finally:
                if job.superseded_by is not None:
                    self._covered -= 1
        except Dropped as exc:
            self._fail(job, exc)
            self._drop(exc.reason, str(exc))
            self._forget(job)
            return
        except Exception as exc:  # a bug must cost one observation, never the worker
            self._fail(job, exc)
            log.exception("perceiving %s failed", job.obs.observation_id)
            self._drop("error", f"{type(exc).__name__}: {exc}")
            self._forget(job)
            return
        job.first_scene.set_result(scene)  # superseded older frames take this scene
        if scene.latency.caption_s is not None:
            metrics.STAGE_SECONDS.labels(stage="caption").observe(scene.latency.caption_s)
        try:
            await self._send(scene)
            self.stats.published += 1
            if self.region == "update":
                await self._region_update(job, scene)
        finally:
            self._forget(job)

    async def _send(self, scene: Scene) -> None:
        """The scene to the reasoner (acknowledged, with its images) and to observers (a put, without)."""
        where = key(scene.robot_id, Topic.SCENE)
        light = scene.without_images()
        if light is scene:
            await self.bus.deliver(where, scene)
            return
        if self.bus.connected:
            try:
                self.bus.publish(where, light)
            except Exception as exc:  # observers are best effort; the acked send is what counts
                log.debug("put on %s failed: %s", where, exc)
        await self.bus.publish_acked(where, scene)

    def _forget(self, job: Job) -> None:
        if self._latest.get(job.place) is job:
            del self._latest[job.place]
        if job.crop_ticket is not None:
            job.crop_ticket.withdraw()  # e.g. a with_frame crop of a frame that failed

    def _fail(self, job: Job, exc: BaseException) -> None:
        if not job.first_scene.done():
            job.first_scene.set_exception(exc)
            job.first_scene.exception()  # retrieved: an older frame waiting on it handles it

    async def perceive(self, job: Job) -> Scene:
        """The first scene for one observation; raises Dropped when there can be none."""
        obs = job.obs
        if job.client_caption:
            attached = await self._client_images(job)
            return self._scene(job, (obs.caption or "").strip(), None, "client", caption_s=None, images=attached)
        if not obs.image:
            raise Dropped("no_image", f"observation {obs.observation_id} has neither an image nor a caption")
        missing = None if self.skip_caption else await self._captioner_missing()
        if job.superseded_by is not None:
            return await self._covered_by(job)
        if missing is not None and self.vision is None:
            return self._no_caption(job, *missing)
        try:
            image = await asyncio.to_thread(decode_image, obs)
        except Dropped as exc:
            return self._no_caption(job, "bad_image", f"the image did not decode ({exc})")
        crop = salient_crop(image, obs.heatmap_summary.box) if obs.heatmap_summary else None
        images: tuple[bytes | None, bytes | None] = (None, None)
        if self.vision is not None:
            images = await asyncio.to_thread(self.vision.encode, image, crop)
            if self.skip_caption and images[0] is not None:
                return self._no_caption(job, "skipped_for_vlm", SKIPPED, images=images, timed=False)
            if self.skip_caption:  # no frame for the model after all: BLIP, as without vision
                missing = await self._captioner_missing()
            if missing is not None:
                return self._no_caption(job, *missing, images=images)
        if job.superseded_by is not None:  # superseded while the image decoded
            return await self._covered_by(job)
        try:
            job.ticket = self.batcher.enqueue(image, Priority.FIRST)
            if crop is not None:  # with_frame: in the same pass; update: after the frame's scene
                job.crop_ticket = self.batcher.enqueue(crop, Priority.FIRST if self.region == "with_frame"
                                                       else Priority.LATER)
        except Overloaded as exc:
            raise Dropped("overloaded", str(exc)) from exc
        try:
            caption = await job.ticket.future
        except Withdrawn:
            return await self._covered_by(job)
        except Exception as exc:
            return self._no_caption(job, "caption_failed", f"captioning failed ({type(exc).__name__}: {exc})",
                                    images=images)
        if not caption:
            return self._no_caption(job, "empty_caption", "the captioner returned no words", images=images)
        region = None
        if self.region == "with_frame" and job.crop_ticket is not None:
            with contextlib.suppress(Exception):  # a failed crop caption costs the region caption only
                region = await job.crop_ticket.future
        return self._scene(job, caption, region or None, "model", caption_s=time.perf_counter() - job.started,
                           images=images)

    async def _client_images(self, job: Job) -> tuple[bytes | None, bytes | None]:
        """A client's caption skips BLIP, not the multimodal model: its images when vision is on."""
        if self.vision is None or not job.obs.image:
            return None, None
        try:
            image = await asyncio.to_thread(decode_image, job.obs)
        except Dropped:
            return None, None  # the caption still decides
        crop = salient_crop(image, job.obs.heatmap_summary.box) if job.obs.heatmap_summary else None
        return await asyncio.to_thread(self.vision.encode, image, crop)

    async def _captioner_missing(self) -> tuple[str, str] | None:
        """None when the captioner can caption; else (reason, sentence), after at most the grace."""
        if not self.model_settled.is_set():
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(self.model_settled.wait(), self.grace_s)
        c = self.captioner
        if c.ready:
            return None
        if c.loading_since is not None and not self.model_settled.is_set():
            waited = time.monotonic() - c.loading_since
            return "captioner_loading", f"the captioner {c.configured} is still loading ({waited:.0f} s so far)"
        if not self.model_settled.is_set():
            return "captioner_loading", f"the captioner {c.configured} is still loading"
        return "captioner_unavailable", f"no captioner is loaded: {c.problem() or 'it failed to load'}"

    async def _covered_by(self, job: Job) -> Scene:
        """A superseded frame's scene: the newer frame's, under this observation's id."""
        newer = job.superseded_by
        assert newer is not None
        try:
            basis = await asyncio.shield(newer.first_scene)
        except Exception:
            return self._no_caption(job, "superseded_failed", f"it was superseded by {newer.obs.observation_id}, "
                                                              "for which perception made no scene")
        caption_s = time.perf_counter() - job.started if basis.caption_source == "model" else None
        return basis.model_copy(update={
            "observation_id": job.obs.observation_id,
            "captured_at": job.obs.captured_at,
            "superseded_by": basis.superseded_by or newer.obs.observation_id,
            "latency": job.obs.latency.model_copy(update={"caption_s": caption_s}),
        })

    def _no_caption(self, job: Job, reason: str, why: str, images: tuple[bytes | None, bytes | None] = (None, None),
                    timed: bool = True) -> Scene:
        """A scene without a caption, saying why; `timed`: T_caption is the time spent finding that out
        (False: BLIP was skipped, so the stage did not run)."""
        first = reason not in self.stats.no_caption
        self.stats.no_caption[reason] = self.stats.no_caption.get(reason, 0) + 1
        metrics.PERCEPTION_NO_CAPTION.labels(reason=reason).inc()
        then = ("The reasoner decides on the images (a multimodal model), else on the object hints and the context."
                if images[0] is not None else "The reasoner decides on the object hints and the context.")
        sentence = f"No caption: {why}. {then}"
        # A missing model hits every frame of every robot: say so once, then only count (a skip is no fault).
        level = logging.WARNING if first and reason != "skipped_for_vlm" else logging.DEBUG
        log.log(level, "%s (observation %s)", sentence, job.obs.observation_id)
        if len(sentence) > _ERROR_MAX:
            sentence = sentence[: _ERROR_MAX - 1] + "…"
        caption_s = time.perf_counter() - job.started if timed else None
        return self._scene(job, "", None, "none", caption_s=caption_s, error=sentence, images=images)

    async def _region_update(self, job: Job, first: Scene) -> None:
        """Revision 1: the salient crop's caption, sent only when it names something the frame's did not."""
        ticket = job.crop_ticket
        if ticket is None or first.caption_source != "model" or first.superseded_by:
            return
        try:
            region = await ticket.future
        except Withdrawn:
            return  # a newer frame from the same place came: it brings its own crop
        except Exception as exc:
            log.warning("region caption for %s failed: %s", job.obs.observation_id, exc)
            return
        if not adds_content(first.caption, region):
            metrics.PERCEPTION_REGION.labels(outcome="same_as_frame").inc()
            return
        update = first.without_images().model_copy(update={  # the reasoner has the images from revision 0
            "region_caption": region,
            "revision": 1,
            "latency": first.latency.model_copy(update={"caption_s": time.perf_counter() - job.started}),
        })
        await self.bus.deliver(key(job.obs.robot_id, Topic.SCENE), update)
        self.stats.region_updates += 1
        metrics.PERCEPTION_REGION.labels(outcome="sent").inc()

    def _scene(
        self, job: Job, caption: str, region: str | None, source: CaptionSource, caption_s: float | None,
        error: str | None = None, images: tuple[bytes | None, bytes | None] = (None, None),
    ) -> Scene:
        obs = job.obs
        return Scene(
            observation_id=obs.observation_id,
            robot_id=obs.robot_id,
            context=obs.context,
            captured_at=obs.captured_at,
            caption=caption,
            region_caption=region,
            caption_source=source,
            caption_error=error,
            heatmap_summary=obs.heatmap_summary,
            overlay_jpeg=obs.overlay_jpeg,
            frame_jpeg=images[0],
            crop_jpeg=images[1] if images[0] is not None else None,  # a crop alone would misname what it is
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
