"""HTTP plumbing every service shares: JSON errors, the bearer token, rate and in-flight limits,
health, readiness and metrics routes, and the app factory that mounts services' routers.

A service is a `Component`: a name, an APIRouter, start/stop, and what it reports as degraded.
`build_app` turns one component (`sayso serve X`) or all four (`sayso up`) into one FastAPI app.
"""

from __future__ import annotations

import asyncio
import logging
import secrets
import time
from collections.abc import AsyncIterator, Awaitable, Callable, Sequence
from contextlib import asynccontextmanager
from dataclasses import dataclass
from typing import Annotated, Any, Protocol

from fastapi import APIRouter, Depends, FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse, Response
from prometheus_client import CONTENT_TYPE_LATEST, generate_latest
from starlette.exceptions import HTTPException as StarletteHTTPException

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


def _validation_sentence(exc: RequestValidationError) -> tuple[str, str | None]:
    parts = []
    first_field = None
    for err in exc.errors():
        loc = [str(x) for x in err.get("loc", ()) if x not in ("body", "query", "path", "form")]
        name = ".".join(loc) or "request"
        first_field = first_field or name
        parts.append(f"{name}: {err.get('msg', 'invalid')}")
    return "Fix these fields and send again — " + "; ".join(parts), first_field


def install_error_handlers(app: FastAPI) -> None:
    @app.exception_handler(ApiError)
    async def _api_error(_: Request, exc: ApiError) -> JSONResponse:
        metrics.REJECTED.labels(status=str(exc.status)).inc()
        return JSONResponse(error_body(exc.status, exc.message, exc.field), exc.status, headers=exc.headers)

    @app.exception_handler(RequestValidationError)
    async def _invalid(_: Request, exc: RequestValidationError) -> JSONResponse:
        metrics.REJECTED.labels(status="422").inc()
        message, field = _validation_sentence(exc)
        return JSONResponse(error_body(422, message, field), 422)

    @app.exception_handler(StarletteHTTPException)
    async def _http(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        detail = exc.detail if isinstance(exc.detail, str) else str(exc.detail)
        # Starlette's own words ("Not Found") say neither what was wrong nor how to fix it.
        where = f"{request.method} {request.url.path}"
        if exc.status_code == 404 and detail == "Not Found":
            detail = f"There is no route {where}; the routes are listed at GET /docs on this server."
        elif exc.status_code == 405 and detail == "Method Not Allowed":
            headers = {k.lower(): v for k, v in (getattr(exc, "headers", None) or {}).items()}
            allowed = headers.get("allow", "")
            detail = f"{where} is not allowed" + (f"; use {allowed}." if allowed else ".")
        return JSONResponse(error_body(exc.status_code, detail), exc.status_code,
                            headers=getattr(exc, "headers", None))


# ---------------------------------------------------------------------------------------------
# Access: bearer token, per-client rate limit, bounded in-flight work
# ---------------------------------------------------------------------------------------------


def settings_of(request: Request) -> Settings:
    settings: Settings = request.app.state.settings
    return settings


SettingsDep = Annotated[Settings, Depends(settings_of)]


def require_token(request: Request, settings: SettingsDep) -> str | None:
    """When SAYSO_API_TOKEN is set, every guarded route needs `Authorization: Bearer <token>`."""
    expected = settings.api_token
    if expected is None or not expected.get_secret_value():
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
    """A token bucket per client (its token, else its address)."""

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


def rate_limit(request: Request, token: Annotated[str | None, Depends(require_token)]) -> None:
    limiter: RateLimiter = request.app.state.rate_limiter
    client = token or (request.client.host if request.client else "unknown")
    wait = limiter.allow(client)
    if wait > 0:
        raise ApiError(429, f"Too many requests from this client; retry in {wait:.1f} s.",
                       headers={"Retry-After": str(max(1, round(wait)))})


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
"""Dependencies for every route but /healthz, /readyz and /metrics."""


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

    app = FastAPI(title=title, version="1", lifespan=lifespan, redirect_slashes=False)  # /metrics never redirects
    app.state.settings = settings
    app.state.rate_limiter = RateLimiter(settings.rate_limit_per_s, settings.rate_limit_burst)
    app.state.inflight = asyncio.Semaphore(settings.max_inflight)
    install_error_handlers(app)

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

    for c in components:
        app.include_router(c.router())
    return app
