"""Server-Sent Events fan-out: decisions, deliveries and incident changes as they happen.

Each stream is a subscriber slot, taken when the request is accepted and given back when the
response ends however it ends (client gone, server stopping), so a capped hub cannot leak slots.

Every event carries an id (`<hub epoch>-<sequence>`), and the hub keeps the last `replay` events, so
a client that reconnects with `Last-Event-ID` (a browser's EventSource does it by itself) gets what
it missed. When the id is not one this hub can continue from (the server restarted, or the client
was away longer than the replay holds), the stream opens with a `resync` event instead: the client
must reload what it shows, because events were lost for it.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import time
from collections import deque
from collections.abc import AsyncIterator
from typing import Any

from starlette.responses import StreamingResponse
from starlette.types import Receive, Scope, Send

Event = tuple[int, str, dict[str, Any]]  # (sequence, kind, data)
Subscriber = asyncio.Queue[Event]

RETRY_MS = 2000  # how soon a disconnected EventSource tries again (the browser's default is ~3 s)


class EventHub:
    def __init__(self, per_client: int = 1000, keepalive_s: float = 15.0, max_clients: int | None = None,
                 replay: int = 1024) -> None:
        self._clients: set[Subscriber] = set()
        self.per_client = per_client
        self.keepalive_s = keepalive_s
        self.max_clients = max_clients
        # Ids from an earlier process must never be read as ids of this one: they carry the epoch.
        self.epoch = format(time.time_ns() // 1_000_000, "x")
        self._seq = 0
        self._recent: deque[Event] = deque(maxlen=replay)

    @property
    def clients(self) -> int:
        return len(self._clients)

    @property
    def last_id(self) -> str:
        return self._event_id(self._seq)

    def _event_id(self, seq: int) -> str:
        return f"{self.epoch}-{seq}"

    def publish(self, kind: str, data: dict[str, Any]) -> None:
        self._seq += 1
        event = (self._seq, kind, data)
        self._recent.append(event)
        for q in self._clients:
            _put(q, event)

    def subscribe(self, last_event_id: str | None = None) -> Subscriber | None:
        """A subscriber slot, or None when `max_clients` streams are already open. With the id of the
        last event the client saw, the events after it are queued first (or a `resync` when they are
        no longer all here)."""
        if self.max_clients is not None and len(self._clients) >= self.max_clients:
            return None
        q: Subscriber = asyncio.Queue(self.per_client)
        if last_event_id:
            for event in self._missed(last_event_id.strip()):
                _put(q, event)
        self._clients.add(q)
        return q

    def _missed(self, last_event_id: str) -> list[Event]:
        epoch, _, seq_text = last_event_id.rpartition("-")
        seq = int(seq_text) if seq_text.isdigit() else -1
        oldest = self._recent[0][0] if self._recent else self._seq + 1
        if epoch != self.epoch or not 0 <= seq <= self._seq:
            return [(0, "resync", {"reason": "unknown event id (the server restarted?)", "last_event_id":
                                   last_event_id[:80], "now": self.last_id})]
        if seq + 1 < oldest:
            return [(0, "resync", {"reason": f"{oldest - seq - 1} events were dropped from the replay buffer",
                                   "last_event_id": last_event_id[:80], "now": self.last_id})]
        return [e for e in self._recent if e[0] > seq]

    def unsubscribe(self, q: Subscriber) -> None:
        self._clients.discard(q)

    async def stream(self, q: Subscriber | None = None, *, ping: bool = False) -> AsyncIterator[str]:
        """The SSE text of one subscriber (a new one unless given), until the consumer stops. `ping`
        sends the keepalive as an event (`ping`), which a browser script can see, instead of a comment,
        which it cannot: the console uses it to notice a connection that died without closing."""
        q = q if q is not None else self.subscribe()
        if q is None:
            return
        try:
            yield f": connected\nretry: {RETRY_MS}\n\n"
            while True:
                try:
                    seq, kind, data = await asyncio.wait_for(q.get(), self.keepalive_s)
                except TimeoutError:
                    yield "event: ping\ndata: {}\n\n" if ping else ": keepalive\n\n"
                    continue
                head = f"id: {self._event_id(seq)}\n" if seq else ""
                yield f"{head}event: {kind}\ndata: {json.dumps(data, separators=(',', ':'))}\n\n"
        finally:
            self.unsubscribe(q)

    def response(self, q: Subscriber, *, ping: bool = False) -> StreamingResponse:
        return EventStreamResponse(self, q, ping=ping)


def _put(q: Subscriber, event: Event) -> None:
    if q.full():  # a slow client loses its oldest events, never blocks the dispatcher
        with contextlib.suppress(asyncio.QueueEmpty):
            q.get_nowait()
    q.put_nowait(event)


class EventStreamResponse(StreamingResponse):
    """The stream of one subscriber; its slot is given back when the response ends, even when the
    client left before the first byte (the generator would then never run its `finally`)."""

    def __init__(self, hub: EventHub, q: Subscriber, *, ping: bool = False) -> None:
        super().__init__(hub.stream(q, ping=ping), media_type="text/event-stream",
                         headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"})
        self._hub, self._q = hub, q

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        try:
            await super().__call__(scope, receive, send)
        finally:
            self._hub.unsubscribe(self._q)
