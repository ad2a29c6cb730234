"""Server-Sent Events fan-out: decisions, deliveries and incident changes as they happen.

Each stream is a subscriber slot, taken when the request is accepted and given back when the
response ends however it ends (client gone, server stopping), so a capped hub cannot leak slots.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
from collections.abc import AsyncIterator, Callable
from typing import Any

from starlette.responses import StreamingResponse
from starlette.types import Receive, Scope, Send

Subscriber = asyncio.Queue[tuple[str, dict[str, Any]]]


class EventHub:
    def __init__(self, per_client: int = 1000, keepalive_s: float = 15.0, max_clients: int | None = None) -> None:
        self._clients: set[Subscriber] = set()
        self.per_client = per_client
        self.keepalive_s = keepalive_s
        self.max_clients = max_clients

    @property
    def clients(self) -> int:
        return len(self._clients)

    def publish(self, kind: str, data: dict[str, Any] | Callable[[], dict[str, Any]]) -> None:
        """Send an event to every open stream. `data` may be a function that makes it: with no stream
        open (the usual case) nothing is serialised (a model dump per delivery change was a measurable
        share of the dispatch path)."""
        if not self._clients:
            return
        if callable(data):
            data = data()
        for q in self._clients:
            if q.full():  # a slow client loses its oldest events, never blocks the dispatcher
                with contextlib.suppress(asyncio.QueueEmpty):
                    q.get_nowait()
            q.put_nowait((kind, data))

    def subscribe(self) -> Subscriber | None:
        """A subscriber slot, or None when `max_clients` streams are already open."""
        if self.max_clients is not None and len(self._clients) >= self.max_clients:
            return None
        q: Subscriber = asyncio.Queue(self.per_client)
        self._clients.add(q)
        return q

    def unsubscribe(self, q: Subscriber) -> None:
        self._clients.discard(q)

    async def stream(self, q: Subscriber | None = None) -> AsyncIterator[str]:
        """The SSE text of one subscriber (a new one unless given), until the consumer stops."""
        q = q if q is not None else self.subscribe()
        if q is None:
            return
        try:
            yield ": connected\n\n"
            while True:
                try:
                    kind, data = await asyncio.wait_for(q.get(), self.keepalive_s)
                except TimeoutError:
                    yield ": keepalive\n\n"
                    continue
                yield f"event: {kind}\ndata: {json.dumps(data, separators=(',', ':'))}\n\n"
        finally:
            self.unsubscribe(q)

    def response(self, q: Subscriber) -> StreamingResponse:
        return EventStreamResponse(self, q)


class EventStreamResponse(StreamingResponse):
    """The stream of one subscriber; its slot is given back when the response ends, even when the
    client left before the first byte (the generator would then never run its `finally`)."""

    def __init__(self, hub: EventHub, q: Subscriber) -> None:
        super().__init__(hub.stream(q), media_type="text/event-stream",
                         headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"})
        self._hub, self._q = hub, q

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        try:
            await super().__call__(scope, receive, send)
        finally:
            self._hub.unsubscribe(self._q)
