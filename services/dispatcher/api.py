"""The dispatcher's HTTP routes: incidents, acknowledgement, CAP, silences, the event stream, and
(in `routes_deliveries.py`) re-driving a dead letter."""

# No `from __future__ import annotations` here: FastAPI reads these dependencies' annotations at run time,
# and they name values local to the functions that build them.


from collections.abc import Callable
from datetime import datetime
from typing import Annotated, Any

from fastapi import APIRouter, Depends, Query, Request, Response
from fastapi.responses import StreamingResponse
from pydantic import BaseModel

from services.dispatcher import operator
from services.dispatcher.cap import build_cap
from services.dispatcher.engine import Dispatcher
from services.dispatcher.records import IncidentRow
from services.dispatcher.routes_deliveries import build_deliveries_router
from services.dispatcher.routes_operator import build_operator_router
from shared.contracts import Incident, IncidentState, Silence, SilenceRequest
from shared.http import GUARDED, STREAMING, ApiError
from shared.http.deps import IncidentId, OptionalRobotId, OptionalZone, SilenceId
from shared.policy import Level

CAP_MEDIA_TYPE = "application/cap+xml"


class IncidentList(BaseModel):
    incidents: list[Incident]


class SilenceList(BaseModel):
    silences: list[Silence]


def _moment(value: str | None, name: str) -> datetime | None:
    """An RFC 3339 time from a query (text, never a number read as a Unix time), with its offset."""
    if value is None:
        return None
    try:
        moment = datetime.fromisoformat(value.replace("Z", "+00:00").replace("z", "+00:00"))
    except ValueError:
        raise ApiError(400, f"{name} {value[:40]!r} is not an RFC 3339 time such as 2026-01-01T12:00:00Z.",
                       field=name) from None
    if moment.tzinfo is None:
        raise ApiError(400, f"{name} needs a time-zone offset, e.g. 2026-01-01T12:00:00Z.", field=name)
    return moment


def readiness(get: Callable[[], Dispatcher]) -> Callable[[], Dispatcher]:
    """The dependency every dispatcher route (the console's too) takes: the dispatcher, once its outbox is open."""

    def ready() -> Dispatcher:
        d = get()
        if not d.started:
            raise ApiError(503, "The dispatcher is still starting (opening its outbox); retry shortly.",
                           headers={"Retry-After": "1"})
        return d

    return ready


def build_router(get: Callable[[], Dispatcher]) -> APIRouter:
    router = APIRouter(prefix="/v1", tags=["dispatcher"], dependencies=GUARDED)
    # The event stream lives as long as its client: token and rate limit, but not one of the
    # SAYSO_MAX_INFLIGHT request slots (a dashboard must not starve the robots); its own cap instead.
    streams = APIRouter(prefix="/v1", tags=["dispatcher"], dependencies=STREAMING)

    ready = readiness(get)
    DispatcherDep = Annotated[Dispatcher, Depends(ready)]

    def incident_or_404(d: Dispatcher, incident_id: str) -> IncidentRow:
        row = d.store.incident(incident_id)
        if row is None:
            raise ApiError(404, f"No incident {incident_id!r}; list them with GET /v1/incidents.",
                           field="incident_id")
        return row

    @router.get("/incidents", response_model=None, responses={200: {"model": IncidentList}})
    async def list_incidents(
        d: DispatcherDep, robot_id: OptionalRobotId = None, zone: OptionalZone = None,
        state: IncidentState | None = None, limit: Annotated[int, Query(ge=1, le=1000)] = 100,
        criticality: Annotated[Level | None, Query(description="only incidents whose highest level is this")] = None,
        since: Annotated[str | None, Query(description="last activity at or after (RFC 3339 with an offset)",
                                           json_schema_extra={"format": "date-time"})] = None,
        until: Annotated[str | None, Query(description="last activity at or before (RFC 3339 with an offset)",
                                           json_schema_extra={"format": "date-time"})] = None,
    ) -> dict[str, Any]:
        rows = d.store.list_incidents(robot_id=robot_id, zone=zone, state=state.value if state else None,
                                      limit=limit, criticality=criticality.value if criticality else None,
                                      since=_moment(since, "since"), until=_moment(until, "until"))
        return {"incidents": [d.incident_document(r) for r in rows]}

    @router.get("/incidents/{incident_id}", response_model=None, responses={200: {"model": Incident}})
    async def get_incident(d: DispatcherDep, incident_id: IncidentId) -> dict[str, Any]:
        return d.incident_document(incident_or_404(d, incident_id))

    @router.get("/incidents/{incident_id}/cap", response_class=Response,
                responses={200: {"content": {CAP_MEDIA_TYPE: {"schema": {"type": "string"}}},
                                 "description": "the incident as a CAP 1.2 alert (XML)"}})
    async def incident_cap(d: DispatcherDep, incident_id: IncidentId) -> Response:
        row = incident_or_404(d, incident_id)
        found = d.store.latest_decision(incident_id)
        if found is None:
            raise ApiError(404, f"Incident {incident_id} has no decision to describe yet.")
        xml = build_cap(row.incident, found[1], sender=d.settings.cap_sender)
        return Response(xml, media_type=CAP_MEDIA_TYPE)

    @streams.get("/events", response_class=StreamingResponse,
                 responses={200: {"content": {"text/event-stream": {"schema": {"type": "string"}}},
                                  "description": "Server-Sent Events: `decision`, `delivery` and `incident` events "
                                                 "with JSON data and an `id`, `resync` after a `Last-Event-ID` "
                                                 "the server cannot continue from, and `: keepalive` comments"}})
    async def events(d: DispatcherDep, request: Request) -> StreamingResponse:
        """Each event has an id; a client that reconnects with `Last-Event-ID` gets what it missed, or a
        `resync` event first when the server cannot continue from that id (restarted, or too far behind)."""
        subscriber = d.events.subscribe(request.headers.get("last-event-id"))
        if subscriber is None:
            raise ApiError(503, f"This server already has {d.events.clients} event streams open, its limit "
                                "(SAYSO_MAX_EVENT_STREAMS); close one or raise the limit, then retry.",
                           headers={"Retry-After": "5"})
        return d.events.response(subscriber)

    @router.post("/silences", status_code=201, response_model=None, responses={201: {"model": Silence}})
    async def add_silence(d: DispatcherDep, body: SilenceRequest) -> dict[str, Any]:
        try:
            return operator.add_silence(d, body).model_dump(mode="json")
        except operator.Refused as exc:
            raise ApiError(exc.status, exc.message, field=exc.field) from exc

    @router.get("/silences", response_model=None, responses={200: {"model": SilenceList}})
    async def list_silences(d: DispatcherDep) -> dict[str, Any]:
        return {"silences": [s.model_dump(mode="json") for s in d.active_silences()]}

    @router.delete("/silences/{silence_id}", status_code=204, response_class=Response)
    async def delete_silence(d: DispatcherDep, silence_id: SilenceId) -> Response:
        if not d.remove_silence(silence_id):
            raise ApiError(404, f"No silence {silence_id!r}; list them with GET /v1/silences.", field="silence_id")
        return Response(status_code=204)

    outer = APIRouter()
    outer.include_router(router)
    outer.include_router(streams)
    outer.include_router(build_deliveries_router(ready))
    outer.include_router(build_operator_router(ready))
    return outer
