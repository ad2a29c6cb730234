"""The edge's HTTP routes (INTERFACES.md): POST /v1/observations, GET /v1/observations/{id},
and GET /v1/robots/{robot_id}/alerts (the robot's current nearby-channel state; an addition).

Every check that can reject a request runs before anything is recorded or published, so a
rejected request changes nothing: ids and context first, then the image (bytes, format, pixels
from the header, decoding), then capacity.
"""

from __future__ import annotations

import asyncio
import contextlib
import time
from dataclasses import replace
from datetime import datetime
from typing import TYPE_CHECKING, Annotated

from fastapi import APIRouter, File, Form, Query, Request, UploadFile
from fastapi.responses import JSONResponse
from pydantic import ValidationError
from starlette.datastructures import FormData

from services.edge_capture.intake import IntakeError, decode_image
from services.edge_capture.pipeline import Capture, Overloaded
from shared import metrics
from shared.contracts import LOCATION_TYPE_PATTERN, Context, ObservationDocument
from shared.http import GUARDED, ApiError, BodyLimit, check_captured_at, limited_route
from shared.http.deps import ObservationId, RobotId
from shared.ids import ID_PATTERN, InvalidId, check_id

if TYPE_CHECKING:
    from services.edge_capture.service import EdgeComponent


def wait_timeout_s(t_max_s: float) -> float:
    """T_max plus a margin (10 %, at most 2 s): the dispatcher's fallback decision is due at T_max."""
    return t_max_s + min(2.0, 0.1 * t_max_s)

SCENE_GRACE_S = 0.25
# The multipart fields POST /v1/observations reads; any other is refused, as JSON routes refuse one.
OBSERVATION_FIELDS = ("image", "robot_id", "zone", "location_type", "people_count", "vulnerable_present",
                      "caption", "captured_at")
# Fields with a default: FastAPI reads an empty one as absent, so `people_count=` would silently be 0.
_NOT_EMPTY = ("people_count", "vulnerable_present")
_FORM_SLACK = 256 * 1024  # room for the text fields and multipart framing beside the image


def make_router(edge: EdgeComponent) -> APIRouter:
    # The upload is counted as it streams in (shared.http.BodyLimitMiddleware), so a chunked body
    # without a Content-Length is refused with 413 at the same size as one that announces it.
    limit = BodyLimit(
        edge.settings.max_image_bytes + _FORM_SLACK,
        f"Images are limited to {edge.settings.max_image_bytes} bytes (SAYSO_MAX_IMAGE_BYTES); "
        "send a smaller or more compressed image.",
        field="image",
    )
    router = APIRouter(tags=["edge"], route_class=limited_route(limit))

    @router.post(
        "/v1/observations",
        status_code=202,
        dependencies=GUARDED,
        summary="Submit a frame: Grad-CAM at the edge, then perception, reasoning and delivery",
        responses={200: {"description": "with ?wait=true: the observation document"}},
    )
    async def post_observation(
        request: Request,
        image: Annotated[UploadFile, File(description="JPEG or PNG; the format is read from the content")],
        robot_id: Annotated[str, Form(json_schema_extra={"pattern": ID_PATTERN})],
        zone: Annotated[str, Form(json_schema_extra={"pattern": ID_PATTERN})],
        location_type: Annotated[str, Form(json_schema_extra={"pattern": LOCATION_TYPE_PATTERN})],
        people_count: Annotated[int, Form()] = 0,
        vulnerable_present: Annotated[bool, Form()] = False,
        caption: Annotated[str | None, Form(description="skips captioning")] = None,
        captured_at: Annotated[datetime | None, Form(description="RFC 3339, with offset")] = None,
        wait: Annotated[bool, Query(description="wait for the decision (up to T_max + 10 %, at most + 2 s), then "
                                                "for its deliveries (up to SAYSO_EDGE_WAIT_DELIVERIES_S)")] = False,
    ) -> JSONResponse:
        _check_form_fields(await request.form())  # parsed already: FastAPI read the fields from it
        check_captured_at(captured_at, edge.settings)
        capture = _capture_from_fields(
            robot_id, zone, location_type, people_count, vulnerable_present, caption, captured_at
        )
        data = await image.read(edge.settings.max_image_bytes + 1)
        try:
            async with edge.intake_slots:
                started = time.perf_counter()
                frame = await asyncio.to_thread(decode_image, data, edge.limits)
        except IntakeError as exc:
            metrics.OBSERVATIONS.labels(status="rejected").inc()
            raise ApiError(exc.status, exc.message, field=exc.field) from exc
        capture = replace(capture, camera_s=time.perf_counter() - started)
        try:
            entry = await edge.pipeline.accept(frame, capture)
        except Overloaded as exc:
            raise ApiError(503, str(exc), headers={"Retry-After": "2"}) from exc
        location = f"/v1/observations/{entry.observation_id}"
        if not wait:
            return JSONResponse(
                {"observation_id": entry.observation_id, "status": entry.status.value},
                202,
                headers={"Location": location},
            )
        try:
            await asyncio.wait_for(entry.settled.wait(), timeout=wait_timeout_s(edge.settings.t_max_s))
            outcome = entry.status.value
        except TimeoutError:
            outcome = "timeout"
        headers = {"Location": location, "X-Sayso-Wait": outcome}
        if outcome == "decided":
            # The decision names its deliveries; wait (bounded) until each is delivered, dead-lettered
            # or has a failed attempt recorded, so the document carries them and T_comm.
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(entry.deliveries_settled.wait(), timeout=edge.settings.edge_wait_deliveries_s)
            headers["X-Sayso-Deliveries"] = "settled" if entry.deliveries_settled.is_set() else "pending"
        if outcome == "decided" and not entry.scene_seen.is_set():
            # Scene and decision come on separate subscriptions; the scene may trail by a moment.
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(entry.scene_seen.wait(), timeout=SCENE_GRACE_S)
        return JSONResponse(entry.document().model_dump(mode="json"), 200, headers=headers)

    @router.get("/v1/observations/{observation_id}", dependencies=GUARDED, summary="An observation document",
                response_model=None, responses={200: {"model": ObservationDocument}})
    async def get_observation(observation_id: ObservationId) -> JSONResponse:
        entry = edge.documents.get(observation_id)
        if entry is None:
            raise ApiError(
                404,
                f"No observation {observation_id!r} here. This edge keeps the last "
                f"{edge.documents.capacity} observations in memory (SAYSO_EDGE_DOCUMENTS_MAX); use the id "
                "that POST /v1/observations returned.",
                field="observation_id",
            )
        return JSONResponse(entry.document().model_dump(mode="json"))

    @router.get(
        "/v1/robots/{robot_id}/alerts",
        dependencies=GUARDED,
        summary="The robot's current speech, visual, alarm and navigation state (nearby channels)",
    )
    async def robot_alerts(robot_id: RobotId) -> JSONResponse:
        return JSONResponse(edge.robot_side.view(robot_id))

    return router


def _check_form_fields(form: FormData) -> None:
    """422 for a field the route does not read or one sent twice (which one would count is a guess)."""
    unknown = sorted({k for k in form if k not in OBSERVATION_FIELDS})
    if unknown:
        raise ApiError(422, f"Fix these fields and send again — {unknown[0]}: this field is not part of the "
                            f"request; remove it (the fields are {', '.join(OBSERVATION_FIELDS)}).",
                       field=unknown[0])
    empty = [k for k in _NOT_EMPTY if isinstance(form.get(k), str) and not str(form.get(k)).strip()]
    if empty:  # 400 like every other empty field: it was sent, with a value that is no value
        raise ApiError(400, f"Fix these fields and send again — {empty[0]}: is empty; send a value or leave the "
                            "field out for its default.", field=empty[0])
    repeated = sorted({k for k in form if len(form.getlist(k)) > 1})
    if repeated:
        raise ApiError(422, f"Fix these fields and send again — {repeated[0]}: sent more than once; send it "
                            "once.", field=repeated[0])


def _safe(value: str, field: str) -> str:
    try:
        return check_id(value, field)
    except InvalidId as exc:
        raise ApiError(400, f"{exc}. Nothing was recorded.", field=field) from exc


def _capture_from_fields(
    robot_id: str,
    zone: str,
    location_type: str,
    people_count: int,
    vulnerable_present: bool,
    caption: str | None,
    captured_at: datetime | None,
) -> Capture:
    _safe(robot_id, "robot_id")
    _safe(zone, "zone")
    try:
        context = Context(
            location_type=location_type,
            zone=zone,
            people_count=people_count,
            vulnerable_present=vulnerable_present,
        )
    except ValidationError as exc:
        err = exc.errors()[0]
        field = str(err["loc"][0]) if err.get("loc") else "context"
        raise ApiError(400, f"{field}: {err['msg']}; fix it and send again.", field=field) from exc
    if caption is not None:
        caption = caption.strip() or None
        if caption is not None and len(caption) > 2000:
            raise ApiError(400, f"caption has {len(caption)} characters; the limit is 2000.", field="caption")
    if captured_at is not None and captured_at.tzinfo is None:
        raise ApiError(
            400,
            "captured_at has no time-zone offset; send RFC 3339 such as 2026-05-01T12:00:00Z.",
            field="captured_at",
        )
    return Capture(robot_id=robot_id, context=context, caption=caption, captured_at=captured_at)
