"""Errors every route speaks: one JSON body (`ErrorBody`), the right status, a sentence that says
what to fix — and the same body documented for every route in the OpenAPI document.

Status codes (INTERFACES.md): a value that breaks a field's rule (a pattern, a range, a length, an
unknown choice) is a bad field, 400; a body that does not have the request's shape (not JSON, a
missing required field, an unknown field, a number sent as text, JSON nested past what a parser
follows) is a schema error, 422.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel, Field
from starlette.exceptions import HTTPException as StarletteHTTPException

from shared import metrics


class ApiError(Exception):
    """An error a client can fix: a status, a sentence that says what to do, and the field."""

    def __init__(self, status: int, message: str, *, field: str | None = None,
                 headers: dict[str, str] | None = None) -> None:
        super().__init__(message)
        self.status = status
        self.message = message
        self.field = field
        self.headers = headers or {}


ERROR_CODES = {
    400: "bad_request", 401: "unauthorized", 404: "not_found", 405: "method_not_allowed",
    409: "conflict", 413: "too_large", 415: "unsupported_media_type", 422: "invalid",
    429: "rate_limited", 500: "internal", 503: "unavailable", 504: "timeout",
}


class ErrorBody(BaseModel):
    """Every error response: what kind of error, a sentence saying what was wrong and how to fix it,
    and the request field it is about (when there is one)."""

    error: str = Field(description="machine-readable kind: " + ", ".join(sorted(set(ERROR_CODES.values()))),
                       examples=["bad_request"])
    detail: str = Field(description="what was wrong and how to fix it, in one or two sentences")
    field: str | None = Field(None, description="the request field the error is about")


def error_body(status: int, message: str, field: str | None = None) -> dict[str, Any]:
    body: dict[str, Any] = {"error": ERROR_CODES.get(status, "error"), "detail": message}
    if field:
        body["field"] = field
    return body


_WHEN = {
    400: "A field breaks its rule (pattern, range, length, choice); nothing was recorded",
    401: "The bearer token is missing or wrong (when SAYSO_API_TOKEN is set)",
    404: "No such resource (or route)",
    409: "The resource is not in a state that allows this",
    413: "The request body is larger than this route takes",
    415: "The upload is not one of the accepted media types",
    422: "The body does not have the request's shape (not JSON, missing or unknown field, wrong type)",
    429: "Too many requests (or failed authentications) from this client address; see Retry-After",
    503: "Overloaded or not ready; see Retry-After",
}
COMMON_ERRORS = (400, 401, 404, 413, 415, 422, 429, 503)


def error_responses(*statuses: int) -> dict[int | str, dict[str, Any]]:
    """OpenAPI `responses` for these statuses (default: the ones every route may answer), all one model."""
    return {status: {"model": ErrorBody, "description": _WHEN.get(status, "Error")}
            for status in (statuses or COMMON_ERRORS)}


# pydantic error types that mean "the body does not have the request's shape" (422); every other
# type is a value that breaks its field's rule (400).
_SCHEMA_ERRORS = frozenset({
    "missing", "extra_forbidden", "json_invalid", "json_type", "int_parsing", "float_parsing",
    "bool_parsing", "int_from_float", "none_required", "is_instance_of", "union_tag_invalid",
    "union_tag_not_found", "missing_argument", "unexpected_keyword_argument", "no_such_attribute",
    "recursion_loop",
})


def is_schema_error(error_type: str) -> bool:
    """True for a malformed body / wrong JSON type / missing or unknown field (422), False for a
    value that fails its field's rule (400)."""
    return error_type in _SCHEMA_ERRORS or error_type.endswith("_type")


_WHOLE_BODY_WRONG = frozenset({"model_attributes_type", "dict_type", "model_type"})


def validation_error(exc: RequestValidationError, content_type: str = "") -> tuple[int, str, str | None]:
    """(status, sentence, first field) for a request FastAPI could not validate."""
    parts = []
    first_field = None
    schema = False
    sent = exc.body if isinstance(exc.body, Mapping) else {}
    for err in exc.errors():
        loc = [str(x) for x in err.get("loc", ()) if x not in ("body", "query", "path", "form", "header")]
        name = ".".join(loc) or "request"
        first_field = first_field or name
        kind = str(err.get("type", ""))
        msg = err.get("msg", "invalid")
        if kind == "missing" and len(loc) == 1 and sent.get(loc[0]) == "":
            # FastAPI reports an empty form field as missing; it was sent, with a value that breaks
            # the field's rule (like "" in a JSON body): a bad field.
            kind, msg = "string_too_short", "is empty; send a value"
        elif kind == "value_error" and "Expected UploadFile" in str(msg):
            # Text where a file part belongs is the wrong type for the field, not a bad value.
            kind, msg = "is_instance_of", "must be a file part (with a filename), not a text field"
        schema = schema or is_schema_error(kind)
        if kind == "missing":
            msg = "this required field is missing; add it"
        elif kind == "extra_forbidden":
            msg = "this field is not part of the request; remove it"
        elif kind in _WHOLE_BODY_WRONG and not loc:
            # FastAPI parses JSON only when the request says it is JSON; otherwise the raw text fails here.
            sent_as = content_type.split(";")[0].strip() or "no Content-Type"
            name = first_field = "body"
            msg = ("is not a JSON object" + ("" if sent_as == "application/json" else f" (it was sent as {sent_as})")
                   + "; send a JSON object with Content-Type: application/json")
        elif kind == "json_invalid":
            where = f" at character {loc[0]}" if loc else ""
            name = first_field = "body"
            reason = (err.get("ctx") or {}).get("error", "decode error")
            msg = f"is not valid JSON ({reason}{where}); send a JSON object"
        elif kind == "recursion_loop":
            name = first_field = "body"
            msg = "is nested too deeply to read; send the flat JSON object the route documents"
        parts.append(f"{name}: {msg}")
    status = 422 if schema else 400
    return status, "Fix these fields and send again — " + "; ".join(parts), first_field


# Starlette's multipart parser's own words (starlette/formparsers.py) and FastAPI's for any body it
# could not parse, which do not say how to fix them.
_BODY_UNREADABLE = "There was an error parsing the body"
_MULTIPART_ERRORS = frozenset({"Missing boundary in multipart.", "Invalid multipart data.", _BODY_UNREADABLE})


def install_error_handlers(app: FastAPI, routes_listed_at: Any = None) -> None:
    """Every error as an `ErrorBody`. `routes_listed_at(request)` names where the routes are listed
    (for the 404 sentence)."""

    @app.exception_handler(ApiError)
    async def _api_error(_: Request, exc: ApiError) -> JSONResponse:
        metrics.REJECTED.labels(status=str(exc.status)).inc()
        return JSONResponse(error_body(exc.status, exc.message, exc.field), exc.status, headers=exc.headers)

    @app.exception_handler(RequestValidationError)
    async def _invalid(request: Request, exc: RequestValidationError) -> JSONResponse:
        status, message, field = validation_error(exc, request.headers.get("content-type", ""))
        metrics.REJECTED.labels(status=str(status)).inc()
        return JSONResponse(error_body(status, message, field), status)

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        detail = exc.detail if isinstance(exc.detail, str) else str(exc.detail)
        field = getattr(exc, "field", None)
        # Starlette's own words ("Not Found") say neither what was wrong nor how to fix it.
        where = f"{request.method} {request.url.path}"
        status = exc.status_code
        if status == 400 and detail == _BODY_UNREADABLE and isinstance(exc.__cause__, RecursionError):
            # FastAPI's own words for any parser failure; here the JSON nests deeper than a parser follows.
            status, field = 422, "body"
            detail = ("Fix these fields and send again — body: is nested too deeply to read; send the flat JSON "
                      "object the route documents.")
        elif status == 400 and detail == _BODY_UNREADABLE and "json" in request.headers.get("content-type", ""):
            status, field = 422, "body"
            detail = "Fix these fields and send again — body: could not be read as JSON; send a JSON object."
        elif status == 400 and detail in _MULTIPART_ERRORS:
            detail = (f"The multipart body could not be read ({detail.rstrip('.')}). Send multipart/form-data "
                      "and let the client write the Content-Type with its boundary, e.g. curl -F "
                      "image=@frame.jpg -F robot_id=r1 ... (do not set the Content-Type header by hand).")
        elif status == 404 and detail == "Not Found":
            listed = routes_listed_at(request) if routes_listed_at is not None else "GET /docs"
            detail = f"There is no route {where}; the routes are listed at {listed} on this server."
        headers = dict(getattr(exc, "headers", None) or {})
        if status == 405 and detail == "Method Not Allowed":
            # Starlette names the methods of the first route that matched the path; a path served by
            # several routes (GET and POST /v1/silences) allows all of theirs.
            allowed = ", ".join(allowed_methods(request)) or headers.get("allow", headers.get("Allow", ""))
            headers = {k: v for k, v in headers.items() if k.lower() != "allow"} | {"Allow": allowed}
            detail = f"{where} is not allowed" + (f"; use {allowed}." if allowed else ".")
        metrics.REJECTED.labels(status=str(status)).inc()
        return JSONResponse(error_body(status, detail, field), status, headers=headers or None)


def allowed_methods(request: Request) -> list[str]:
    """The methods the OpenAPI document lists for the path template the request's path matches."""
    methods: set[str] = set()
    for template, operations in request.app.openapi().get("paths", {}).items():
        if re.fullmatch(re.sub(r"\\\{[^/]+?\\\}", "[^/]+", re.escape(template)), request.url.path):
            methods |= {m.upper() for m in operations if m.upper() not in ("HEAD", "OPTIONS", "PARAMETERS")}
    return sorted(methods)
