"""`POST /v1/assessments`: a client brings its own caption and gets the decision document.

The decision is built by `shared.decide.make_decision`, the same function the dispatcher uses, so
the two never disagree. With `dispatch: true` each verdict is also handed to the dispatcher on the
bus (hybrid: the triage, then the final answer; after a High triage, which goes out at once, the
dispatcher files the final answer as that same announcement, naming the triage's deliveries in
`delivery_ids`); without it nothing is sent. The dispatcher stores
the decision and publishes it (with the incident it was filed under) before it acknowledges the
hand-off, so the route waits a moment for that answer and returns the filed decision. Should it not
come within `DISPATCHER_ANSWER_S`, the route answers with the decision as the reasoner made it,
`incident_id` null, and says so in `X-Sayso-Dispatch: unconfirmed` instead of hanging.
"""

from __future__ import annotations

import asyncio
import contextlib
from datetime import UTC, datetime
from typing import TYPE_CHECKING, Any

from fastapi import APIRouter, Response

from services.reasoner.scene import SceneInput
from services.reasoner.worker import deliver, event_for, llm_budget_s
from shared import metrics
from shared.bus import Bus, BusNotConnected, NotAcknowledged
from shared.contracts import AssessmentRequest, Decision, Latency, Scene
from shared.decide import make_decision
from shared.http import GUARDED, ApiError, BodyLimit, limited_route
from shared.ids import new_id
from shared.keys import Topic, all_robots

if TYPE_CHECKING:
    from services.reasoner.service import ReasonerComponent

# How long, after the dispatcher acknowledged the assessment, to wait for the decision it filed.
# It publishes that decision before acknowledging, so the answer is normally there within
# milliseconds; the bound only matters when the decision key is not reaching this process.
DISPATCHER_ANSWER_S = 1.0

DISPATCH_HEADER = "X-Sayso-Dispatch"  # filed | unconfirmed | off


class DispatcherAnswers:
    """The dispatcher's decisions (the `decision` key), handed to the requests waiting for them."""

    def __init__(self) -> None:
        self._waiting: dict[str, tuple[Decision, asyncio.Future[Decision]]] = {}

    def expect(self, expected: Decision) -> asyncio.Future[Decision]:
        """Register before handing the assessment off: the dispatcher publishes before it acks."""
        future: asyncio.Future[Decision] = asyncio.get_running_loop().create_future()
        self._waiting[expected.observation_id] = (expected, future)
        return future

    def forget(self, observation_id: str) -> None:
        self._waiting.pop(observation_id, None)

    async def on_decision(self, decision: Decision, _key: str) -> None:
        waiting = self._waiting.get(decision.observation_id)
        if waiting is None:
            return
        expected, future = waiting
        # A hybrid High triage is dispatched too; its decision may arrive late. Take only the
        # decision made from the final verdict (same hazard, k and source). Not the message: the
        # dispatcher rewrites it to say only what its routing does (no "staff have been notified"
        # without a configured channel), so it differs from the reasoner's text.
        same = (decision.hazard, decision.criticality, decision.source) == (
            expected.hazard, expected.criticality, expected.source)
        if same and not future.done():
            future.set_result(decision)


def register_answers(bus: Bus) -> DispatcherAnswers:
    answers = DispatcherAnswers()
    bus.subscribe(all_robots(Topic.DECISION), Decision, answers.on_decision)
    return answers


def build_router(component: ReasonerComponent) -> APIRouter:
    # A request is a caption (≤ 2000 characters) and a few context fields; the body is counted as it
    # streams in and refused with 413 past SAYSO_MAX_BODY_BYTES, Content-Length or not.
    limit = BodyLimit(component.settings.max_body_bytes,
                      "An assessment request is a caption of at most 2000 characters and a few context "
                      "fields; send less.")
    router = APIRouter(tags=["reasoner"], route_class=limited_route(limit))
    # Declared now, so the subscription is in place before the first `dispatch: true` request.
    answers = register_answers(component.bus)

    @router.post("/v1/assessments", dependencies=GUARDED)
    async def create_assessment(body: AssessmentRequest, response: Response) -> dict[str, Any]:
        inp = SceneInput.build(body.caption, body.context())
        if not inp.caption:
            raise ApiError(400, "caption is empty once control characters are removed; send the words "
                                "that describe the scene.", field="caption")
        scene = Scene(observation_id=new_id(), robot_id=body.robot_id, context=body.context(),
                      captured_at=datetime.now(UTC), caption=inp.caption, caption_source="client",
                      latency=Latency())
        settings = component.settings
        last = None
        filed: asyncio.Future[Decision] | None = None
        try:
            async for verdict in component.engine.run(inp, llm_budget_s(settings.t_max_s, scene.latency)):
                event = event_for(scene, verdict, dispatch=body.dispatch)
                if verdict.final:
                    metrics.STAGE_SECONDS.labels(stage="llm").observe(verdict.elapsed_s)
                if body.dispatch:
                    if verdict.final:
                        filed = answers.expect(make_decision(event))
                    try:
                        await deliver(component.bus, event, deadline_s=settings.t_max_s)
                    except (NotAcknowledged, BusNotConnected) as exc:
                        raise ApiError(503, "The dispatcher did not acknowledge the assessment in time, so "
                                            "it was not delivered; check /readyz (bus, dispatcher) and retry.",
                                       headers={"Retry-After": "1"}) from exc
                last = event
            assert last is not None
            decision = make_decision(last)
            if filed is None:
                response.headers[DISPATCH_HEADER] = "off"
                return decision.model_dump(mode="json")
            with contextlib.suppress(TimeoutError):
                decision = await asyncio.wait_for(asyncio.shield(filed), DISPATCHER_ANSWER_S)
            response.headers[DISPATCH_HEADER] = "filed" if filed.done() else "unconfirmed"
            return decision.model_dump(mode="json")
        finally:
            answers.forget(scene.observation_id)

    return router
