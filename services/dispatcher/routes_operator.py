"""Routes for what a person on duty does (the console uses the same functions, `operator.py`):
acknowledge, resolve and annotate an incident, each with an author and a comment kept in its `notes`;
the frame and the Grad-CAM overlay of its observations; a test alert to a zone's robot; disarm and
re-arm a zone's or a robot's notifications."""

# No `from __future__ import annotations` here: FastAPI reads these dependencies' annotations at run time.

from collections.abc import Callable
from typing import Annotated, Any

from fastapi import APIRouter, Depends, Response
from pydantic import BaseModel

from services.dispatcher import operator
from services.dispatcher.drill import TestAlertResult
from services.dispatcher.engine import Dispatcher
from shared.contracts import (
    Disarm,
    DisarmRequest,
    Incident,
    NoteRequest,
    OperatorAction,
    ReplyRequest,
    TestAlertRequest,
)
from shared.http import GUARDED, ApiError, error_responses
from shared.http.deps import DisarmId, IncidentId, OptionalObservationId

JPEG = "image/jpeg"
REPLY_HEADER = "X-Sayso-Reply"


class DisarmList(BaseModel):
    disarms: list[Disarm]


def refused(exc: operator.Refused) -> ApiError:
    return ApiError(exc.status, exc.message, field=exc.field)


def image_response(data: bytes, observation_id: str) -> Response:
    # Private: behind the same token as the rest; a stored picture never changes, so it may be cached.
    return Response(data, media_type=JPEG, headers={
        "Cache-Control": "private, max-age=86400", "X-Content-Type-Options": "nosniff",
        "X-Sayso-Observation": observation_id})


def build_operator_router(ready: Callable[[], Dispatcher]) -> APIRouter:
    router = APIRouter(prefix="/v1", tags=["dispatcher"], dependencies=GUARDED)
    DispatcherDep = Annotated[Dispatcher, Depends(ready)]

    @router.post("/incidents/{incident_id}/ack", response_model=None,
                 responses={200: {"model": Incident}, **error_responses(409)})
    async def ack_incident(d: DispatcherDep, incident_id: IncidentId,
                           body: OperatorAction | None = None) -> dict[str, Any]:
        """Acknowledge: stops re-notification. The body (optional) names who and why; a repeat changes nothing."""
        try:
            return d.incident_document(operator.acknowledge(d, incident_id, body or OperatorAction()))
        except operator.Refused as exc:
            raise refused(exc) from exc

    @router.post("/incidents/{incident_id}/resolve", response_model=None, responses={200: {"model": Incident}})
    async def resolve_incident(d: DispatcherDep, incident_id: IncidentId,
                               body: OperatorAction | None = None) -> dict[str, Any]:
        """Resolve: what is still waiting to be said about it is not sent; a repeat changes nothing."""
        try:
            return d.incident_document(operator.resolve(d, incident_id, body or OperatorAction()))
        except operator.Refused as exc:
            raise refused(exc) from exc

    @router.post("/incidents/{incident_id}/notes", status_code=201, response_model=None,
                 responses={201: {"model": Incident}})
    async def add_note(d: DispatcherDep, incident_id: IncidentId, body: NoteRequest) -> dict[str, Any]:
        try:
            return d.incident_document(operator.add_note(d, incident_id, body))
        except operator.Refused as exc:
            raise refused(exc) from exc

    @router.post("/incidents/{incident_id}/reply", response_model=None,
                 responses={200: {"model": Incident, "headers": {REPLY_HEADER: {
                     "description": "what the reply meant: help, fine or unclear", "schema": {"type": "string"}}}},
                     **error_responses(409)})
    async def reply(d: DispatcherDep, incident_id: IncidentId, body: ReplyRequest,
                    response: Response) -> dict[str, Any]:
        """What someone said back to the robot, as text (data, never instructions): "help" or "no" escalates one
        level, "yes" or "I'm fine" resolves (never a High), anything else is recorded only."""
        try:
            row, meaning = await operator.reply(d, incident_id, body)
        except operator.Refused as exc:
            raise refused(exc) from exc
        response.headers[REPLY_HEADER] = meaning
        return d.incident_document(row)

    def picture(kind: operator.ImageKind, what: str) -> None:
        async def incident_picture(d: DispatcherDep, incident_id: IncidentId,
                                   observation_id: OptionalObservationId = None) -> Response:
            try:
                return image_response(*operator.image(d, incident_id, kind, observation_id))
            except operator.Refused as exc:
                raise refused(exc) from exc

        router.add_api_route(
            f"/incidents/{{incident_id}}/{kind}", incident_picture, methods=["GET"], response_class=Response,
            name=f"incident_{kind}", summary=f"The {what} of an incident's observation (JPEG)",
            description=f"The {what}, by default of the newest observation of the incident that has a picture.",
            responses={200: {"content": {JPEG: {"schema": {"type": "string", "format": "binary"}}},
                             "description": f"the {what} (JPEG)"}})

    picture("frame", "frame the edge published")
    picture("overlay", "Grad-CAM overlay")

    @router.post("/test-alerts", response_model=TestAlertResult, responses=error_responses(409))
    async def test_alert(d: DispatcherDep, body: TestAlertRequest) -> TestAlertResult:
        """The robot serving a zone says a test sentence; `delivered` says whether it acknowledged it."""
        try:
            return await operator.send_test(d, body)
        except operator.Refused as exc:
            raise refused(exc) from exc

    @router.get("/disarms", response_model=DisarmList)
    async def list_disarms(d: DispatcherDep) -> DisarmList:
        """Zones and robots whose notifications are off (detection and incidents go on)."""
        return DisarmList(disarms=d.store.disarms())

    @router.post("/disarms", status_code=201, response_model=Disarm)
    async def add_disarm(d: DispatcherDep, body: DisarmRequest) -> Disarm:
        """Notifications off for one zone or one robot until re-armed; the same scope again answers the
        switch already on. Each muted channel is in the decision's and the incident's `suppressed`
        (`disarmed`), and `/readyz` names the scope."""
        try:
            return operator.disarm(d, body)
        except operator.Refused as exc:
            raise refused(exc) from exc

    @router.delete("/disarms/{disarm_id}", status_code=204, response_class=Response)
    async def delete_disarm(d: DispatcherDep, disarm_id: DisarmId) -> Response:
        """Re-arm: notifications go out again from the next decision on."""
        try:
            operator.rearm(d, disarm_id)
        except operator.Refused as exc:
            raise refused(exc) from exc
        return Response(status_code=204)

    return router
