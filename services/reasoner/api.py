"""`POST /v1/assessments`: a client brings its own caption and gets the decision document.

The decision is built by `shared.decide.make_decision`, the same function the dispatcher uses, so
the two never disagree. With `dispatch: true` each verdict is also handed to the dispatcher on the
bus (hybrid: the triage, then the final answer; after a High triage, which goes out at once, the
dispatcher files the final answer as that same announcement, naming the triage's deliveries in
`delivery_ids`); without it nothing is sent. The dispatcher stores
the decision and publishes it (with the incident it was filed under) before it acknowledges the
hand-off, so the route waits a moment for that answer and returns the filed decision. The broadcast
is a plain put, which zenoh drops while a link is down or a router restart's subscriptions settle;
so when it has not come within `BROADCAST_WAIT_S`, the route asks the dispatcher's store for it
(`services/dispatcher/lookup.py`) until `DISPATCHER_ANSWER_S`. Only if neither answers does the
route return the decision as the reasoner made it, `incident_id` null, with
`X-Sayso-Dispatch: unconfirmed`, instead of hanging.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import time
from collections import OrderedDict
from datetime import UTC, datetime
from typing import TYPE_CHECKING, Any

from fastapi import APIRouter, Request, Response

from services.reasoner.llm.guard import k_of
from services.reasoner.rules import RulesReasoner
from services.reasoner.scene import SceneInput
from services.reasoner.worker import deliver, event_for, llm_budget_s
from shared import metrics
from shared.bus import Bus, BusNotConnected, MessageRefused, NotAcknowledged
from shared.contracts import AssessmentRequest, Decision, DecisionRecord, Latency, Scene
from shared.decide import make_decision
from shared.http import AUTHENTICATED, ApiError, BodyLimit, admitted, check_captured_at, limited_route
from shared.ids import new_id
from shared.keys import Topic, decision_lookup
from shared.policy import Level
from shared.topology import Subscription, Wire

if TYPE_CHECKING:
    from services.reasoner.service import ReasonerComponent

# How long, after the dispatcher acknowledged the assessment, to wait for the decision it filed.
# It publishes that decision before acknowledging, so the broadcast normally arrives within
# milliseconds; past BROADCAST_WAIT_S the route asks the dispatcher's store, every LOOKUP_EVERY_S.
BROADCAST_WAIT_S = 0.15
LOOKUP_EVERY_S = 0.2
DISPATCHER_ANSWER_S = 5.0

log = logging.getLogger("sayso.reasoner.api")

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
        if files(expected, decision) and not future.done():
            future.set_result(decision)

    async def confirm(self, bus: Bus, expected: Decision, future: asyncio.Future[Decision]) -> Decision | None:
        """The decision the dispatcher filed: from the broadcast, else from its store (lookup)."""
        with contextlib.suppress(TimeoutError):
            return await asyncio.wait_for(asyncio.shield(future), BROADCAST_WAIT_S)
        deadline = time.monotonic() + DISPATCHER_ANSWER_S - BROADCAST_WAIT_S
        selector = decision_lookup([expected.observation_id], expected.robot_id)
        while not future.done() and time.monotonic() < deadline:
            try:
                records = await bus.query(selector, DecisionRecord, timeout_s=min(1.0, DISPATCHER_ANSWER_S))
            except BusNotConnected:
                records = []
            for _, record in records:
                if files(expected, record.decision) and not future.done():
                    log.info("decision for %s confirmed from the dispatcher's store (the broadcast did not "
                             "arrive)", expected.observation_id)
                    future.set_result(record.decision)
            if not future.done():
                with contextlib.suppress(TimeoutError):
                    await asyncio.wait_for(asyncio.shield(future), LOOKUP_EVERY_S)
        if future.done():
            return future.result()
        log.warning("the dispatcher acknowledged assessment %s but its filed decision could not be confirmed "
                    "within %.0f s", expected.observation_id, DISPATCHER_ANSWER_S)
        return None


def files(expected: Decision, decision: Decision) -> bool:
    """A hybrid High triage is dispatched too, and its decision may arrive late: only the decision made
    from the final verdict (same hazard, k and source) answers the request. Not the message: the
    dispatcher rewrites it to say only what its routing does (no "staff have been notified" without a
    configured channel), so it differs from the reasoner's text."""
    return (decision.hazard, decision.criticality, decision.source) == (
        expected.hazard, expected.criticality, expected.source)


def answers_wiring(answers: DispatcherAnswers) -> list[Wire]:
    """The decision broadcast, for `dispatch: true` requests to find their filed decision."""
    return [Subscription(Topic.DECISION, answers.on_decision)]


def triage_level(inp: SceneInput) -> Level:
    """The criticality k the rules alone give a caption (< 1 ms, no model, no network): what admission
    ranks the request by before any work is done. The reasoner's answer may still raise it.

    Kept for the last TRIAGE_CACHE_SIZE (caption, context) pairs: a robot sends the same caption for
    frame after frame of one scene, and a flood repeats itself; the rules were ~45 % of the cost of
    shedding a Low (0.2 of 0.5 ms, in-process) and the shed path runs them for every request."""
    if inp.region_caption or inp.attention or inp.objects or inp.images:
        return k_of(_ADMISSION_RULES.assess(inp))  # more than a caption and its context: not cached
    key = (inp.caption, inp.context.model_dump_json())
    level = _TRIAGED.get(key)
    if level is None:
        level = _TRIAGED[key] = k_of(_ADMISSION_RULES.assess(inp))
        if len(_TRIAGED) > TRIAGE_CACHE_SIZE:
            _TRIAGED.popitem(last=False)
    else:
        _TRIAGED.move_to_end(key)
    return level


_ADMISSION_RULES = RulesReasoner()  # without the semantic backstop: admission must never run a model
TRIAGE_CACHE_SIZE = 1024
_TRIAGED: OrderedDict[tuple[str, str], Level] = OrderedDict()  # (caption, context JSON) → level, newest last


def build_router(component: ReasonerComponent) -> APIRouter:
    # A request is a caption (≤ 2000 characters) and a few context fields; the body is counted as it
    # streams in and refused with 413 past SAYSO_MAX_BODY_BYTES, Content-Length or not.
    limit = BodyLimit(component.settings.max_body_bytes,
                      "An assessment request is a caption of at most 2000 characters and a few context "
                      "fields; send less.")
    router = APIRouter(tags=["reasoner"], route_class=limited_route(limit))
    answers = component.answers

    # Admission is by criticality (shared.http.limits): only the token is checked before the body is
    # read, then the rules triage ranks the request, and a Medium or High is never refused.
    @router.post("/v1/assessments", dependencies=AUTHENTICATED, response_model=None,
                 summary="Assess a captioned scene; with dispatch: true, deliver it and answer with the incident",
                 responses={200: {"model": Decision, "description": "the decision document; X-Sayso-Dispatch says "
                                  "filed (with its incident), unconfirmed or off"}})
    async def create_assessment(request: Request, body: AssessmentRequest, response: Response) -> dict[str, Any]:
        check_captured_at(body.captured_at, component.settings)
        inp = SceneInput.build(body.caption, body.context(),
                               language=component.settings.languages.for_zone(body.zone))
        if not inp.caption:
            raise ApiError(400, "caption is empty once control characters are removed; send the words "
                                "that describe the scene.", field="caption")
        async with admitted(request, triage_level(inp)):
            return await assess(body, inp, response)

    async def assess(body: AssessmentRequest, inp: SceneInput, response: Response) -> dict[str, Any]:
        scene = Scene(observation_id=new_id(), robot_id=body.robot_id, context=body.context(),
                      captured_at=body.captured_at or datetime.now(UTC), caption=inp.caption,
                      caption_source="client", latency=Latency())
        settings = component.settings
        last = None
        filed: tuple[Decision, asyncio.Future[Decision]] | None = None
        try:
            async for verdict in component.engine.run(inp, llm_budget_s(settings.t_max_s, scene.latency)):
                event = event_for(scene, verdict, dispatch=body.dispatch)
                if verdict.final:
                    metrics.STAGE_SECONDS.labels(stage="llm").observe(verdict.elapsed_s)
                if body.dispatch:
                    if verdict.final:
                        expected = make_decision(event)
                        filed = (expected, answers.expect(expected))
                    try:
                        await deliver(component.bus, event, deadline_s=settings.t_max_s)
                    except MessageRefused as exc:
                        raise ApiError(503, f"The dispatcher could not file this assessment ({exc}); it is kept "
                                            "there as a dead bus message for the operator. Retry later.",
                                       headers={"Retry-After": "5"}) from exc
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
            confirmed = await answers.confirm(component.bus, *filed)
            response.headers[DISPATCH_HEADER] = "filed" if confirmed is not None else "unconfirmed"
            return (confirmed or decision).model_dump(mode="json")
        finally:
            answers.forget(scene.observation_id)

    return router
