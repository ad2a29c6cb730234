"""Bus glue: scenes in, assessments out.

`bus.serve` hands each scene to `_on_scene`, which only schedules the work and returns, so the
acknowledgement goes back at once. Each scene is assessed in its own task; every verdict becomes an
`AssessmentEvent` delivered (acknowledged, retried) to the dispatcher, with the scene's overlay and
latency passed through and `llm_s` set to this stage's duration. The LLM's budget is T_max minus
what the edge and perception already spent, minus a margin for delivery (docs/developing.md,
"The T_max clock").
"""

from __future__ import annotations

import asyncio
import logging
from collections import OrderedDict

from services.reasoner.engine import Engine, Verdict
from services.reasoner.llm.guard import k_of
from services.reasoner.scene import SceneInput
from shared import metrics
from shared.bus import Bus, Urgency
from shared.contracts import AssessmentEvent, Latency, Scene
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
    )


async def deliver(bus: Bus, event: AssessmentEvent, deadline_s: float | None = None) -> None:
    urgency = Urgency.for_level(k_of(event.assessment))
    await bus.deliver(key(event.robot_id, Topic.ASSESSMENT), event, urgency=urgency, deadline_s=deadline_s)


class SceneWorker:
    def __init__(self, bus: Bus, engine: Engine, settings: Settings) -> None:
        self.bus = bus
        self.engine = engine
        self.settings = settings
        self._tasks: set[asyncio.Task[None]] = set()
        self._seen: OrderedDict[str, None] = OrderedDict()

    def register(self) -> None:
        self.bus.serve(all_robots(Topic.SCENE), Scene, self._on_scene)

    async def _on_scene(self, scene: Scene, _key: str) -> None:
        if scene.observation_id in self._seen:
            return  # a re-sent scene: already being assessed
        if len(self._tasks) >= MAX_PENDING:
            raise RuntimeError("reasoner overloaded; not acknowledged so the sender retries later")
        self._seen[scene.observation_id] = None
        if len(self._seen) > 10_000:
            self._seen.popitem(last=False)
        task = asyncio.get_running_loop().create_task(self.process(scene))
        self._tasks.add(task)
        metrics.QUEUE_DEPTH.labels(queue="reasoner").set(len(self._tasks))
        task.add_done_callback(self._done)

    def _done(self, task: asyncio.Task[None]) -> None:
        self._tasks.discard(task)
        metrics.QUEUE_DEPTH.labels(queue="reasoner").set(len(self._tasks))
        if not task.cancelled() and task.exception() is not None:
            log.error("assessing a scene failed", exc_info=task.exception())

    async def process(self, scene: Scene) -> None:
        """Assess one scene and deliver every verdict (triage first, then the final one)."""
        try:
            inp = SceneInput.from_scene(scene)
        except Exception:
            log.exception("scene %s unusable", scene.observation_id)
            raise
        budget = llm_budget_s(self.settings.t_max_s, scene.latency)
        async for verdict in self.engine.run(inp, budget):
            if verdict.final:  # T_llm of Eq. 14: the reasoning stage, whichever reasoner answered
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
