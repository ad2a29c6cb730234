"""The dispatcher's HTTP routes: incidents, acknowledgement, CAP, silences, the event stream, and
(in `routes_deliveries.py`) re-driving a dead letter."""

from __future__ import annotations

from collections.abc import Callable
from datetime import timedelta
from typing import Annotated, Any

from fastapi import APIRouter, Query, Response
from fastapi.responses import StreamingResponse

from services.dispatcher.cap import build_cap
from services.dispatcher.engine import Dispatcher
from services.dispatcher.records import IncidentRow
from services.dispatcher.routes_deliveries import build_deliveries_router
from shared.contracts import IncidentState, Silence, SilenceRequest
from shared.http import GUARDED, STREAMING, ApiError
from shared.ids import InvalidId, check_id, new_id

CAP_MEDIA_TYPE = "application/cap+xml"


def build_router(get: Callable[[], Dispatcher]) -> APIRouter:
    router = APIRouter(prefix="/v1", tags=["dispatcher"], dependencies=GUARDED)
    # The event stream lives as long as its client: token and rate limit, but not one of the
    # SAYSO_MAX_INFLIGHT request slots (a dashboard must not starve the robots); its own cap instead.
    streams = APIRouter(prefix="/v1", tags=["dispatcher"], dependencies=STREAMING)

    def ready() -> Dispatcher:
        d = get()
        if not d.started:
            raise ApiError(503, "The dispatcher is still starting (opening its outbox); retry shortly.",
                           headers={"Retry-After": "1"})
        return d

    def incident_or_404(d: Dispatcher, incident_id: str) -> IncidentRow:
        try:
            check_id(incident_id, "incident_id")
        except InvalidId as exc:
            raise ApiError(400, str(exc), field="incident_id") from exc
        row = d.store.incident(incident_id)
        if row is None:
            raise ApiError(404, f"No incident {incident_id!r}; list them with GET /v1/incidents.",
                           field="incident_id")
        return row

    @router.get("/incidents")
    async def list_incidents(
        robot_id: str | None = None, zone: str | None = None, state: IncidentState | None = None,
        limit: Annotated[int, Query(ge=1, le=1000)] = 100,
    ) -> dict[str, Any]:
        d = ready()
        for name, value in (("robot_id", robot_id), ("zone", zone)):
            if value is not None:
                try:
                    check_id(value, name)
                except InvalidId as exc:
                    raise ApiError(400, str(exc), field=name) from exc
        rows = d.store.list_incidents(robot_id=robot_id, zone=zone, state=state.value if state else None,
                                      limit=limit)
        return {"incidents": [d.incident_document(r) for r in rows]}

    @router.get("/incidents/{incident_id}")
    async def get_incident(incident_id: str) -> dict[str, Any]:
        d = ready()
        return d.incident_document(incident_or_404(d, incident_id))

    @router.post("/incidents/{incident_id}/ack")
    async def ack_incident(incident_id: str) -> dict[str, Any]:
        d = ready()
        row = incident_or_404(d, incident_id)
        if row.incident.state is IncidentState.RESOLVED:
            raise ApiError(409, f"Incident {incident_id} is already resolved; there is nothing to acknowledge.")
        if row.incident.state is IncidentState.ACKNOWLEDGED:
            return d.incident_document(row)  # a repeat ack changes nothing and announces nothing
        return d.incident_document(d.acknowledge(row))

    @router.get("/incidents/{incident_id}/cap")
    async def incident_cap(incident_id: str) -> Response:
        d = ready()
        row = incident_or_404(d, incident_id)
        found = d.store.latest_decision(incident_id)
        if found is None:
            raise ApiError(404, f"Incident {incident_id} has no decision to describe yet.")
        xml = build_cap(row.incident, found[1], sender=d.settings.cap_sender)
        return Response(xml, media_type=CAP_MEDIA_TYPE)

    @streams.get("/events")
    async def events() -> StreamingResponse:
        d = ready()
        subscriber = d.events.subscribe()
        if subscriber is None:
            raise ApiError(503, f"This server already has {d.events.clients} event streams open, its limit "
                                "(SAYSO_MAX_EVENT_STREAMS); close one or raise the limit, then retry.",
                           headers={"Retry-After": "5"})
        return d.events.response(subscriber)

    @router.post("/silences", status_code=201)
    async def add_silence(body: SilenceRequest) -> dict[str, Any]:
        d = ready()
        if body.robot_id is None and body.zone is None and body.hazard is None:
            raise ApiError(400, "A silence needs at least one matcher: robot_id, zone or hazard.")
        if (body.ends_at is None) == (body.duration_s is None):
            raise ApiError(400, "Give exactly one of ends_at (RFC 3339) or duration_s (seconds).",
                           field="ends_at")
        now = d.clock.now()
        if body.ends_at is not None:
            if body.ends_at.tzinfo is None:
                raise ApiError(400, "ends_at needs a time zone offset, e.g. 2026-01-01T12:00:00Z.", field="ends_at")
            ends_at = body.ends_at
        else:
            assert body.duration_s is not None
            ends_at = now + timedelta(seconds=body.duration_s)
        if ends_at <= now:
            raise ApiError(400, "ends_at is in the past; a silence must end in the future.", field="ends_at")
        silence = Silence(silence_id=new_id(), robot_id=body.robot_id, zone=body.zone, hazard=body.hazard,
                          starts_at=now, ends_at=ends_at, comment=body.comment)
        d.add_silence(silence)
        return silence.model_dump(mode="json")

    @router.get("/silences")
    async def list_silences() -> dict[str, Any]:
        d = ready()
        return {"silences": [s.model_dump(mode="json") for s in d.active_silences()]}

    @router.delete("/silences/{silence_id}", status_code=204)
    async def delete_silence(silence_id: str) -> Response:
        d = ready()
        if not d.remove_silence(silence_id):
            raise ApiError(404, f"No silence {silence_id!r}; list them with GET /v1/silences.", field="silence_id")
        return Response(status_code=204)

    outer = APIRouter()
    outer.include_router(router)
    outer.include_router(streams)
    outer.include_router(build_deliveries_router(ready))
    return outer
