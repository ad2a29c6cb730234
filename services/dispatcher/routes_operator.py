"""Routes for what a person on duty does (the console uses the same functions, `operator.py`):
acknowledge, resolve and annotate an incident, each with an author and a comment kept in its `notes`;
the frame and the Grad-CAM overlay of its observations; a test alert to a zone's robot."""

# No `from __future__ import annotations` here: FastAPI reads these dependencies' annotations at run time.

from collections.abc import Callable
from typing import Annotated, Any

from fastapi import APIRouter, Depends, Response

from services.dispatcher import operator
from services.dispatcher.drill import TestAlertResult
from services.dispatcher.engine import Dispatcher
from shared.contracts import Incident, NoteRequest, OperatorAction, TestAlertRequest
from shared.http import GUARDED, ApiError, error_responses
from shared.http.deps import IncidentId, OptionalObservationId

JPEG = "image/jpeg"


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

    return router
