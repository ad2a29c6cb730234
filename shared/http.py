"""HTTP plumbing every service shares: JSON errors, the bearer token, rate and in-flight limits,
health, readiness and metrics routes, and the app factory that mounts services' routers.

A service is a `Component`: a name, an APIRouter, start/stop, and what it reports as degraded.
`build_app` turns one component (`sayso serve X`) or all four (`sayso up`) into one FastAPI app.

Status codes (INTERFACES.md): a value that breaks a field's rule (a pattern, a range, a length, an
unknown choice) is a bad field, 400; a body that does not have the request's shape (not JSON, a
missing required field, an unknown field, a number sent as text) is a schema error, 422. Request
bodies are limited as they stream in (`BodyLimitMiddleware`), so a chunked upload without a
Content-Length is held to the same limit as one that announces its size.
"""

from __future__ import annotations

import asyncio
import logging
import math
import secrets
import time
from collections.abc import AsyncIterator, Awaitable, Callable, Coroutine, Mapping, Sequence
from contextlib import asynccontextmanager
from dataclasses import dataclass
from typing import Annotated, Any, Protocol

from fastapi import APIRouter, Depends, FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from fastapi.routing import APIRoute
from prometheus_client import CONTENT_TYPE_LATEST, generate_latest
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from shared import metrics
from shared.settings import Settings

log = logging.getLogger("sayso.http")


class ApiError(Exception):
    """An error a client can fix: a status, a sentence that says what to do, and the field."""

    def __init__(self, status: int, message: str, *, field: str | None = None,
                 headers: dict[str, str] | None = None) -> None:
        super().__init__(message)
        self.status = status
        self.message = message
        self.field = field
        self.headers = headers or {}


_ERROR_CODES = {
    400: "bad_request", 401: "unauthorized", 404: "not_found", 405: "method_not_allowed",
    409: "conflict", 413: "too_large", 415: "unsupported_media_type", 422: "invalid",
    429: "rate_limited", 503: "unavailable", 504: "timeout",
}


def error_body(status: int, message: str, field: str | None = None) -> dict[str, Any]:
    body: dict[str, Any] = {"error": _ERROR_CODES.get(status, "error"), "detail": message}
    if field:
        body["field"] = field
    return body


# pydantic error types that mean "the body does not have the request's shape" (422); every other
# type is a value that breaks its field's rule (400).
_SCHEMA_ERRORS = frozenset({
    "missing", "extra_forbidden", "json_invalid", "json_type", "int_parsing", "float_parsing",
    "bool_parsing", "int_from_float", "none_required", "is_instance_of", "union_tag_invalid",
    "union_tag_not_found", "missing_argument", "unexpected_keyword_argument", "no_such_attribute",
})


def is_schema_error(error_type: str) -> bool:
    """True for a malformed body / wrong JSON type / missing or unknown field (422), False for a
    value that fails its field's rule (400)."""
    return error_type in _SCHEMA_ERRORS or error_type.endswith("_type")


_WHOLE_BODY_WRONG = frozenset({"model_attributes_type", "dict_type", "model_type"})


def _validation_error(exc: RequestValidationError, content_type: str = "") -> tuple[int, str, str | None]:
    """(status, sentence, first field) for a request FastAPI could not validate."""
    parts = []
    first_field = None
    schema = False
    sent = exc.body if isinstance(exc.body, Mapping) else {}
    for err in exc.errors():
        loc = [str(x) for x in err.get("loc", ()) if x not in ("body", "query", "path", "form")]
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
        parts.append(f"{name}: {msg}")
    status = 422 if schema else 400
    return status, "Fix these fields and send again — " + "; ".join(parts), first_field


# Starlette's multipart parser's own words (starlette/formparsers.py), which do not say how to fix them.
_MULTIPART_ERRORS = frozenset({"Missing boundary in multipart.", "Invalid multipart data.",
                               "There was an error parsing the body"})


def install_error_handlers(app: FastAPI) -> None:
    @app.exception_handler(ApiError)
    async def _api_error(_: Request, exc: ApiError) -> JSONResponse:
        metrics.REJECTED.labels(status=str(exc.status)).inc()
        return JSONResponse(error_body(exc.status, exc.message, exc.field), exc.status, headers=exc.headers)

    @app.exception_handler(RequestValidationError)
    async def _invalid(request: Request, exc: RequestValidationError) -> JSONResponse:
        status, message, field = _validation_error(exc, request.headers.get("content-type", ""))
        metrics.REJECTED.labels(status=str(status)).inc()
        return JSONResponse(error_body(status, message, field), status)

    @app.exception_handler(BodyTooLarge)
    async def _too_large(_: Request, exc: BodyTooLarge) -> JSONResponse:
        metrics.REJECTED.labels(status="413").inc()
        return JSONResponse(error_body(413, exc.detail, exc.field), 413)

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        detail = exc.detail if isinstance(exc.detail, str) else str(exc.detail)
        # Starlette's own words ("Not Found") say neither what was wrong nor how to fix it.
        where = f"{request.method} {request.url.path}"
        if exc.status_code == 400 and detail in _MULTIPART_ERRORS:
            detail = (f"The multipart body could not be read ({detail.rstrip('.')}). Send multipart/form-data "
                      "and let the client write the Content-Type with its boundary, e.g. curl -F image=@frame.jpg "
                      "-F robot_id=r1 ... (do not set the Content-Type header by hand).")
        elif exc.status_code == 404 and detail == "Not Found":
            settings = getattr(request.app.state, "settings", None)
            listed = ("GET /openapi.json (with the bearer token)"
                      if isinstance(settings, Settings) and token_required(settings) else "GET /docs")
            detail = f"There is no route {where}; the routes are listed at {listed} on this server."
        elif exc.status_code == 405 and detail == "Method Not Allowed":
            headers = {k.lower(): v for k, v in (getattr(exc, "headers", None) or {}).items()}
            allowed = headers.get("allow", "")
            detail = f"{where} is not allowed" + (f"; use {allowed}." if allowed else ".")
        return JSONResponse(error_body(exc.status_code, detail), exc.status_code,
                            headers=getattr(exc, "headers", None))


# ---------------------------------------------------------------------------------------------
# Body limits, counted on the streamed body
# ---------------------------------------------------------------------------------------------

BODY_LIMIT_SCOPE_KEY = "sayso.body_limit"


@dataclass(frozen=True)
class BodyLimit:
    """The most bytes a route reads, and the sentence that tells a client what to send instead."""

    max_bytes: int
    advice: str = "Send a smaller request."
    field: str | None = None


class BodyTooLarge(StarletteHTTPException):
    """Raised from `receive` once a body passes its limit. An HTTPException, so FastAPI's body
    parsing lets it through unchanged and the app's handler answers 413 with the sentence."""

    def __init__(self, limit: BodyLimit, size: int, *, declared: bool) -> None:
        what = (f"The request body is {size} bytes" if declared
                else f"The request body passed {limit.max_bytes} bytes while it was streamed in")
        super().__init__(413, f"{what}; this route takes at most {limit.max_bytes} bytes. {limit.advice}")
        self.field = limit.field


class _BodyCounter:
    """Per request: the limit in force (a route may set its own before reading) and the bytes seen."""

    def __init__(self, limit: BodyLimit, declared: int | None, receive: Receive) -> None:
        self.limit = limit
        self.declared = declared
        self.seen = 0
        self._receive = receive

    async def receive(self) -> Message:
        if self.declared is not None and self.declared > self.limit.max_bytes:
            raise BodyTooLarge(self.limit, self.declared, declared=True)  # refused before a byte is read
        message = await self._receive()
        if message["type"] == "http.request":
            self.seen += len(message.get("body", b""))
            if self.seen > self.limit.max_bytes:
                raise BodyTooLarge(self.limit, self.seen, declared=False)
        return message


class BodyLimitMiddleware:
    """ASGI middleware: every request body is counted as it streams in, whatever Content-Length says
    (or whether it says anything: chunked uploads have none). Past the limit, reading raises
    `BodyTooLarge` → 413 with a sentence. Routes with larger bodies (image uploads) raise their own
    limit through `limited_route` before they read."""

    def __init__(self, app: ASGIApp, default: BodyLimit) -> None:
        self.app = app
        self.default = default

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        declared: int | None = None
        for name, value in scope.get("headers", ()):
            if name == b"content-length":
                declared = int(value) if value.isdigit() else None
        counter = _BodyCounter(self.default, declared, receive)
        scope[BODY_LIMIT_SCOPE_KEY] = counter
        started = False

        async def tracked_send(message: Message) -> None:
            nonlocal started
            started = started or message["type"] == "http.response.start"
            await send(message)

        try:
            await self.app(scope, counter.receive, tracked_send)
        except BodyTooLarge as exc:  # read outside a route (a middleware, a raw endpoint)
            if started:
                raise
            metrics.REJECTED.labels(status="413").inc()
            await JSONResponse(error_body(413, exc.detail, exc.field), 413)(scope, receive, send)


def limited_route(limit: BodyLimit | Callable[[], BodyLimit]) -> type[APIRoute]:
    """An APIRoute class whose routes read at most `limit` (a value, or a function read per request)."""

    class LimitedRoute(APIRoute):
        def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
            handler = super().get_route_handler()

            async def limited(request: Request) -> Response:
                counter = request.scope.get(BODY_LIMIT_SCOPE_KEY)
                if isinstance(counter, _BodyCounter):
                    counter.limit = limit() if callable(limit) else limit
                return await handler(request)

            return limited

    return LimitedRoute


# ---------------------------------------------------------------------------------------------
# Access: bearer token, per-client rate limit, bounded in-flight work
# ---------------------------------------------------------------------------------------------


def settings_of(request: Request) -> Settings:
    settings: Settings = request.app.state.settings
    return settings


SettingsDep = Annotated[Settings, Depends(settings_of)]


def token_required(settings: Settings) -> bool:
    return settings.api_token is not None and bool(settings.api_token.get_secret_value())


def require_token(request: Request, settings: SettingsDep) -> str | None:
    """When SAYSO_API_TOKEN is set, every guarded route needs `Authorization: Bearer <token>`."""
    expected = settings.api_token
    if expected is None or not token_required(settings):
        return None
    header = request.headers.get("authorization", "")
    scheme, _, given = header.partition(" ")
    if scheme.lower() != "bearer" or not given:
        raise ApiError(401, "This server needs a bearer token: send 'Authorization: Bearer <SAYSO_API_TOKEN>'.",
                       headers={"WWW-Authenticate": "Bearer"})
    if not secrets.compare_digest(given.strip().encode(), expected.get_secret_value().encode()):
        raise ApiError(401, "The bearer token is wrong; use the value of SAYSO_API_TOKEN.",
                       headers={"WWW-Authenticate": "Bearer"})
    return given


class RateLimiter:
    """A token bucket per client (its address)."""

    def __init__(self, rate_per_s: float, burst: int) -> None:
        self.rate = rate_per_s
        self.burst = float(burst)
        self._buckets: dict[str, tuple[float, float]] = {}

    def allow(self, client: str, now: float | None = None) -> float:
        """0.0 when allowed; otherwise seconds until the next request would be."""
        now = time.monotonic() if now is None else now
        tokens, last = self._buckets.get(client, (self.burst, now))
        tokens = min(self.burst, tokens + (now - last) * self.rate)
        if tokens >= 1.0:
            self._buckets[client] = (tokens - 1.0, now)
            return 0.0
        self._buckets[client] = (tokens, now)
        if len(self._buckets) > 10_000:  # forget idle clients
            self._buckets = dict(list(self._buckets.items())[-5_000:])
        return (1.0 - tokens) / self.rate


def rate_limit(request: Request, _token: Annotated[str | None, Depends(require_token)]) -> None:
    """Per client address: every client shares the one SAYSO_API_TOKEN, so the token names no client."""
    limiter: RateLimiter = request.app.state.rate_limiter
    client = request.client.host if request.client else "unknown"
    wait = limiter.allow(client)
    if wait > 0:
        retry_after = max(1, math.ceil(wait))  # Retry-After takes whole seconds; the sentence says the same
        raise ApiError(429, f"Too many requests from this client (SAYSO_RATE_LIMIT_PER_S per second, bursts "
                            f"of SAYSO_RATE_LIMIT_BURST); retry in {retry_after} s.",
                       headers={"Retry-After": str(retry_after)})


async def bounded(request: Request) -> AsyncIterator[None]:
    """At most SAYSO_MAX_INFLIGHT guarded requests at once: 503 instead of an endless queue."""
    sem: asyncio.Semaphore = request.app.state.inflight
    if sem.locked():
        raise ApiError(503, "The server is at its limit of requests in progress; retry shortly.",
                       headers={"Retry-After": "1"})
    await sem.acquire()
    try:
        yield
    finally:
        sem.release()


GUARDED = [Depends(require_token), Depends(rate_limit), Depends(bounded)]
"""Dependencies for every route but /healthz, /readyz, /metrics and streams (below)."""

STREAMING = [Depends(require_token), Depends(rate_limit)]
"""Dependencies for a long-lived stream (SSE): token and rate limit, not the in-flight cap. A stream
holds its connection for its whole life, so counting it would let a few dashboards starve the
robots' requests; a stream route caps its subscribers itself (SAYSO_MAX_EVENT_STREAMS)."""


# ---------------------------------------------------------------------------------------------
# Components and the app factory
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Problem:
    """Something degraded, in words a operator can act on."""

    component: str
    detail: str
    fatal: bool = False  # True: the component cannot do its job at all


class Component(Protocol):
    name: str

    def router(self) -> APIRouter: ...

    async def start(self) -> None: ...

    async def stop(self) -> None: ...

    def problems(self) -> list[Problem]: ...


Hook = Callable[[], Awaitable[None]]


def build_app(
    components: Sequence[Component],
    settings: Settings,
    *,
    on_startup: Sequence[Hook] = (),
    on_shutdown: Sequence[Hook] = (),
    extra_problems: Callable[[], list[Problem]] | None = None,
    title: str = "Sayso",
) -> FastAPI:
    """One FastAPI app serving the given components' routes plus health, readiness and metrics."""

    @asynccontextmanager
    async def lifespan(_: FastAPI) -> AsyncIterator[None]:
        for hook in on_startup:
            await hook()
        for c in components:
            await c.start()
        try:
            yield
        finally:
            for c in reversed(components):
                try:
                    await c.stop()
                except Exception:
                    log.exception("stopping %s failed", c.name)
            for hook in on_shutdown:
                await hook()

    # With SAYSO_API_TOKEN set, the schema is a guarded route like the rest and the browser pages
    # (/docs, /redoc), which cannot send the token when they fetch it, are off.
    protected = token_required(settings)
    pages: dict[str, str | None] = {"docs_url": None, "redoc_url": None, "openapi_url": None} if protected else {
        "docs_url": "/docs", "redoc_url": "/redoc", "openapi_url": "/openapi.json"}
    app = FastAPI(title=title, version="1", lifespan=lifespan, redirect_slashes=False,  # /metrics never redirects
                  docs_url=pages["docs_url"], redoc_url=pages["redoc_url"], openapi_url=pages["openapi_url"])
    app.state.settings = settings
    app.state.rate_limiter = RateLimiter(settings.rate_limit_per_s, settings.rate_limit_burst)
    app.state.inflight = asyncio.Semaphore(settings.max_inflight)
    install_error_handlers(app)
    app.add_middleware(BodyLimitMiddleware, default=BodyLimit(
        settings.max_body_bytes, "Send less (SAYSO_MAX_BODY_BYTES sets this limit for JSON routes)."))

    @app.get("/healthz", tags=["health"])
    async def healthz() -> dict[str, str]:
        return {"status": "ok"}

    @app.get("/readyz", tags=["health"])
    async def readyz() -> JSONResponse:
        problems = [p for c in components for p in c.problems()]
        if extra_problems is not None:
            problems += extra_problems()
        body = {
            "status": "ready" if not problems else ("unavailable" if any(p.fatal for p in problems) else "degraded"),
            "components": [c.name for c in components],
            "degraded": [{"component": p.component, "detail": p.detail, "fatal": p.fatal} for p in problems],
        }
        return JSONResponse(body, 503 if any(p.fatal for p in problems) else 200)

    @app.get("/metrics", tags=["health"], include_in_schema=False)
    async def prometheus_metrics() -> Response:
        return Response(generate_latest(), media_type=CONTENT_TYPE_LATEST)

    # HEAD too (load balancers and uptime checkers probe with it); the server sends no body for HEAD.
    for path, probe in (("/healthz", healthz), ("/readyz", readyz), ("/metrics", prometheus_metrics)):
        app.add_api_route(path, probe, methods=["HEAD"], include_in_schema=False)

    if protected:
        @app.get("/openapi.json", include_in_schema=False, dependencies=GUARDED)
        async def openapi_schema() -> JSONResponse:
            return JSONResponse(app.openapi())

    for c in components:
        app.include_router(c.router())
    return app
