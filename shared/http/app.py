"""Components and the app factory: `build_app` turns one component (`sayso serve X`) or all four
(`sayso up`) into one FastAPI app with health, readiness and metrics, the guards, and every error
documented as one model.

A service is a `Component`: a name, an APIRouter, start/stop, and what it reports as degraded.
"""

from __future__ import annotations

import logging
from collections.abc import AsyncIterator, Awaitable, Callable, Sequence
from contextlib import asynccontextmanager
from dataclasses import dataclass
from typing import Any, Literal, Protocol

from fastapi import APIRouter, Depends, FastAPI, Request
from fastapi.responses import JSONResponse, Response
from prometheus_client import CONTENT_TYPE_LATEST, generate_latest
from pydantic import BaseModel

from shared.http.auth import require_token, token_required
from shared.http.bodies import BodyLimit, BodyLimitMiddleware
from shared.http.errors import error_responses, install_error_handlers
from shared.http.limits import Admission, TokenBuckets, bounded, rate_limit
from shared.settings import Settings

log = logging.getLogger("sayso.http")

GUARDED = [Depends(require_token), Depends(rate_limit), Depends(bounded)]
"""Dependencies for every route but /healthz, /readyz, /metrics and streams (below)."""

STREAMING = [Depends(require_token), Depends(rate_limit)]
"""Dependencies for a long-lived stream (SSE): token and rate limit, not the in-flight cap. A stream
holds its connection for its whole life, so counting it would let a few dashboards starve the
robots' requests; a stream route caps its subscribers itself (SAYSO_MAX_EVENT_STREAMS)."""

AUTHENTICATED = [Depends(require_token)]
"""Only the token: for a route that admits each request itself by its criticality (`admitted`)."""


@dataclass(frozen=True)
class Problem:
    """Something degraded, in words an operator can act on."""

    component: str
    detail: str
    fatal: bool = False  # True: the component cannot do its job at all


class Component(Protocol):
    name: str

    def router(self) -> APIRouter: ...

    async def start(self) -> None: ...

    async def stop(self) -> None: ...

    def problems(self) -> list[Problem]: ...

    def wiring(self) -> Sequence[Any]: ...  # its bus receivers (shared/topology.py), registered by the root


Hook = Callable[[], Awaitable[None]]


class DegradedItem(BaseModel):
    component: str
    detail: str
    fatal: bool


class Readiness(BaseModel):
    status: Literal["ready", "degraded", "unavailable"]
    components: list[str]
    degraded: list[DegradedItem]


def build_app(
    components: Sequence[Component],
    settings: Settings,
    *,
    on_startup: Sequence[Hook] = (),
    on_shutdown: Sequence[Hook] = (),
    on_started: Callable[[Component], None] | None = None,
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
            if on_started is not None:  # e.g. the composition root registers its bus wiring
                on_started(c)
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
    app.state.rate_limiter = TokenBuckets(settings.rate_limit_per_s, settings.rate_limit_burst)
    app.state.auth_failures = TokenBuckets(settings.auth_failures_per_s, settings.auth_failures_burst)
    app.state.admission = Admission(settings.max_inflight + settings.inflight_reserved, settings.inflight_reserved)
    install_error_handlers(app, routes_listed_at=lambda _request: (
        "GET /openapi.json (with the bearer token)" if protected else "GET /docs"))
    app.add_middleware(BodyLimitMiddleware, default=BodyLimit(
        settings.max_body_bytes, "Send less (SAYSO_MAX_BODY_BYTES sets this limit for JSON routes)."))

    @app.get("/healthz", tags=["health"], summary="Liveness")
    async def healthz() -> dict[str, str]:
        return {"status": "ok"}

    @app.get("/readyz", tags=["health"], summary="Readiness: what is degraded, in words", response_model=Readiness,
             responses={503: {"model": Readiness, "description": "A component cannot do its job at all"}})
    async def readyz() -> JSONResponse:
        problems = [p for c in components for p in c.problems()]
        if extra_problems is not None:
            problems += extra_problems()
        body = Readiness(
            status="ready" if not problems else ("unavailable" if any(p.fatal for p in problems) else "degraded"),
            components=[c.name for c in components],
            degraded=[DegradedItem(component=p.component, detail=p.detail, fatal=p.fatal) for p in problems],
        )
        return JSONResponse(body.model_dump(mode="json"), 503 if any(p.fatal for p in problems) else 200)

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
        app.include_router(c.router(), responses=error_responses())
    _document_closed_forms(app)
    return app


def _document_closed_forms(app: FastAPI) -> None:
    """Multipart routes refuse fields they do not read (422), as JSON bodies do: say so in their schema."""
    build = app.openapi

    def openapi() -> dict[str, Any]:
        if app.openapi_schema is not None:
            return app.openapi_schema
        schema = build()
        components = schema.get("components", {}).get("schemas", {})
        for operations in schema.get("paths", {}).values():
            for operation in operations.values():
                content = (operation.get("requestBody") or {}).get("content", {})
                ref = content.get("multipart/form-data", {}).get("schema", {}).get("$ref", "")
                if ref.rsplit("/", 1)[-1] in components:
                    components[ref.rsplit("/", 1)[-1]]["additionalProperties"] = False
        return schema

    app.openapi = openapi  # type: ignore[method-assign]


def state_of(request: Request, name: str) -> Any:
    """A value the composition root put on the app (`app.state.<name>`), for a dependency."""
    return getattr(request.app.state, name)
