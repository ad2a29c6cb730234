"""Bus glue: scenes in, assessments out.

`bus.serve` hands each scene to `_on_scene`, which only schedules the work and returns, so the
acknowledgement goes back at once. A scene's revision 1 (perception's salient-crop caption, sent after
the frame's) is assessed once revision 0 is, and its verdict is delivered only when it changes the
decision (another hazard or level): the first decision never waits for the crop. It is not assessed
at all when a multimodal model decided revision 0: that model saw the crop itself. Each scene is
assessed in its own task; every verdict becomes an `AssessmentEvent` delivered (acknowledged,
retried) to the dispatcher, with the scene's overlay and latency passed through and `llm_s` set to
this stage's duration. The LLM's budget is T_max minus what the edge and perception already spent,
minus a margin for delivery (docs/developing.md, "The T_max clock").
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from collections import OrderedDict
from typing import Any

from services.reasoner.engine import Engine, Verdict
from services.reasoner.llm.guard import k_of
from services.reasoner.scene import SceneInput
from shared import metrics
from shared.bus import Bus, Urgency
from shared.contracts import AssessmentEvent, Latency, Scene, Source
from shared.keys import Topic, all_robots, key
from shared.settings import Settings

log = logging.getLogger("sayso.reasoner.worker")

MAX_PENDING = 1000


def delivery_margin_s(t_max_s: float) -> float:
    """Time kept back for the dispatcher to deliver after the reasoner answers."""
    return min(1.0, 0.1 * t_max_s)


def llm_budget_s(t_max_s: float, latency: Latency) -> float:
    spent = sum(x for x in (latency.camera_s, latency.heatmap_s, latency.caption_s) if x is not None)
    return t_max_s - spent - delivery_margin_s(t_max_s)


def event_for(scene: Scene, verdict: Verdict, *, dispatch: bool = True) -> AssessmentEvent:
    return AssessmentEvent(
        observation_id=scene.observation_id,
        robot_id=scene.robot_id,
        context=scene.context,
        captured_at=scene.captured_at,
        assessment=verdict.assessment,
        source=verdict.source,
        caption=scene.caption,
        region_caption=scene.region_caption,
        dispatch=dispatch,
        final=verdict.final,
        overlay_jpeg=scene.overlay_jpeg,
        latency=scene.latency.model_copy(update={"llm_s": round(verdict.elapsed_s, 6)}),
        images_sent=list(verdict.images_sent),
    )


async def deliver(bus: Bus, event: AssessmentEvent, deadline_s: float | None = None) -> None:
    urgency = Urgency.for_level(k_of(event.assessment))
    await bus.deliver(key(event.robot_id, Topic.ASSESSMENT), event, urgency=urgency, deadline_s=deadline_s)


class SceneWorker:
    def __init__(self, bus: Bus, engine: Engine, settings: Settings) -> None:
        self.bus = bus
        self.engine = engine
        self.settings = settings
        self._tasks: set[asyncio.Task[Any]] = set()
        self._seen: OrderedDict[tuple[str, int], None] = OrderedDict()
        # Revision 0 of each recent observation: its task, then its final verdict (for a revision 1).
        self._first: OrderedDict[str, asyncio.Task[Verdict | None]] = OrderedDict()

    def register(self) -> None:
        self.bus.serve(all_robots(Topic.SCENE), Scene, self._on_scene)

    async def _on_scene(self, scene: Scene, _key: str) -> None:
        seen = (scene.observation_id, scene.revision)
        if seen in self._seen:
            return  # a re-sent scene: already being assessed
        if len(self._tasks) >= MAX_PENDING:
            raise RuntimeError("reasoner overloaded; not acknowledged so the sender retries later")
        self._seen[seen] = None
        if len(self._seen) > 10_000:
            self._seen.popitem(last=False)
        loop = asyncio.get_running_loop()
        if scene.revision == 0:
            first = loop.create_task(self.process(scene))
            self._first[scene.observation_id] = first
            if len(self._first) > 10_000:
                self._first.popitem(last=False)
            task: asyncio.Task[Any] = first
        else:
            task = loop.create_task(self.process_update(scene, self._first.get(scene.observation_id)))
        self._tasks.add(task)
        metrics.QUEUE_DEPTH.labels(queue="reasoner").set(len(self._tasks))
        task.add_done_callback(self._done)

    def _done(self, task: asyncio.Task[Any]) -> None:
        self._tasks.discard(task)
        metrics.QUEUE_DEPTH.labels(queue="reasoner").set(len(self._tasks))
        if not task.cancelled() and task.exception() is not None:
            log.error("assessing a scene failed", exc_info=task.exception())

    async def process(self, scene: Scene) -> Verdict | None:
        """Assess one scene and deliver every verdict (triage first, then the final one)."""
        try:
            inp = SceneInput.from_scene(scene)
        except Exception:
            log.exception("scene %s unusable", scene.observation_id)
            raise
        budget = llm_budget_s(self.settings.t_max_s, scene.latency)
        final: Verdict | None = None
        async for verdict in self.engine.run(inp, budget):
            if verdict.final:  # T_llm of Eq. 14: the reasoning stage, whichever reasoner answered
                metrics.STAGE_SECONDS.labels(stage="llm").observe(verdict.elapsed_s)
                final = verdict
            await deliver(self.bus, event_for(scene, verdict))
        return final

    async def process_update(self, scene: Scene, first: asyncio.Task[Verdict | None] | None) -> None:
        """Revision 1: reassess with the crop's caption; deliver only a verdict that changes the decision."""
        before: Verdict | None = None
        if first is not None:
            with contextlib.suppress(Exception):  # a failed first assessment: the update stands alone
                before = await asyncio.shield(first)
        if before is not None and before.source is Source.VLM:
            return  # the multimodal model saw the crop's pixels: a caption of them adds nothing it did not see
        inp = SceneInput.from_scene(scene)
        verdict = await self.engine.final(inp, llm_budget_s(self.settings.t_max_s, scene.latency))
        if before is not None and (verdict.assessment.hazard, verdict.assessment.criticality_level) == \
                (before.assessment.hazard, before.assessment.criticality_level):
            return  # the crop's caption changes nothing: no second decision
        metrics.STAGE_SECONDS.labels(stage="llm").observe(verdict.elapsed_s)
        await deliver(self.bus, event_for(scene, verdict))

    async def stop(self) -> None:
        for task in list(self._tasks):
            task.cancel()
        if self._tasks:
            await asyncio.gather(*self._tasks, return_exceptions=True)

    async def drain(self) -> None:
        """Wait until every scheduled scene has been assessed and delivered (tests, shutdown)."""
        while self._tasks:
            await asyncio.gather(*list(self._tasks), return_exceptions=True)
