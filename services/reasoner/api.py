"""`POST /v1/assessments`: a client brings its own caption and gets the decision document.

The decision is built by `shared.decide.make_decision`, the same function the dispatcher uses, so
the two never disagree. With `dispatch: true` each verdict is also handed to the dispatcher on the
bus (hybrid: the triage, then the final answer); without it nothing is sent.
"""

from __future__ import annotations

from collections.abc import Callable, Coroutine
from datetime import UTC, datetime
from typing import TYPE_CHECKING, Any

from fastapi import APIRouter, Request, Response
from fastapi.routing import APIRoute

from services.reasoner.scene import SceneInput
from services.reasoner.worker import deliver, event_for, llm_budget_s
from shared import metrics
from shared.bus import BusNotConnected, NotAcknowledged
from shared.contracts import AssessmentRequest, Latency, Scene
from shared.decide import make_decision
from shared.http import GUARDED, ApiError
from shared.ids import new_id

if TYPE_CHECKING:
    from services.reasoner.service import ReasonerComponent


# A request is a caption (≤ 2000 characters) and a few context fields; anything far larger is refused
# from its Content-Length with 413 before a byte of it is read or parsed.
MAX_BODY_BYTES = 64 * 1024


class SizeLimitedRoute(APIRoute):
    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        handler = super().get_route_handler()

        async def limited(request: Request) -> Response:
            declared = request.headers.get("content-length")
            if declared is not None and declared.isdigit() and int(declared) > MAX_BODY_BYTES:
                raise ApiError(413, f"The request body is {declared} bytes; an assessment request is limited "
                                    f"to {MAX_BODY_BYTES} bytes (the caption to 2000 characters). Send less.")
            return await handler(request)

        return limited


def build_router(component: ReasonerComponent) -> APIRouter:
    router = APIRouter(tags=["reasoner"], route_class=SizeLimitedRoute)

    @router.post("/v1/assessments", dependencies=GUARDED)
    async def create_assessment(body: AssessmentRequest) -> dict[str, Any]:
        inp = SceneInput.build(body.caption, body.context())
        if not inp.caption:
            raise ApiError(400, "caption is empty once control characters are removed; send the words "
                                "that describe the scene.", field="caption")
        scene = Scene(observation_id=new_id(), robot_id=body.robot_id, context=body.context(),
                      captured_at=datetime.now(UTC), caption=inp.caption, caption_source="client",
                      latency=Latency())
        settings = component.settings
        last = None
        async for verdict in component.engine.run(inp, llm_budget_s(settings.t_max_s, scene.latency)):
            event = event_for(scene, verdict, dispatch=body.dispatch)
            if verdict.final:
                metrics.STAGE_SECONDS.labels(stage="llm").observe(verdict.elapsed_s)
            if body.dispatch:
                try:
                    await deliver(component.bus, event, deadline_s=settings.t_max_s)
                except (NotAcknowledged, BusNotConnected) as exc:
                    raise ApiError(503, "The dispatcher did not acknowledge the assessment in time, so it "
                                        "was not delivered; check /readyz (bus, dispatcher) and retry.",
                                   headers={"Retry-After": "1"}) from exc
            last = event
        assert last is not None
        return make_decision(last).model_dump(mode="json")

    return router
