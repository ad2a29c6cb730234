"""Request bodies limited as they stream in: a chunked upload without a Content-Length is held to
the same limit as one that announces its size. Routes with larger bodies (image uploads) raise
their own limit through `limited_route` before they read.
"""

from __future__ import annotations

from collections.abc import Callable, Coroutine
from dataclasses import dataclass
from typing import Any

from fastapi import Request
from fastapi.responses import JSONResponse, Response
from fastapi.routing import APIRoute
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from shared import metrics
from shared.http.errors import error_body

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
