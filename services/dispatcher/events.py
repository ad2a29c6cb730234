"""Server-Sent Events fan-out: decisions, deliveries and incident changes as they happen."""

from __future__ import annotations

import asyncio
import contextlib
import json
from collections.abc import AsyncIterator
from typing import Any


class EventHub:
    def __init__(self, per_client: int = 1000, keepalive_s: float = 15.0) -> None:
        self._clients: set[asyncio.Queue[tuple[str, dict[str, Any]]]] = set()
        self.per_client = per_client
        self.keepalive_s = keepalive_s

    @property
    def clients(self) -> int:
        return len(self._clients)

    def publish(self, kind: str, data: dict[str, Any]) -> None:
        for q in self._clients:
            if q.full():  # a slow client loses its oldest events, never blocks the dispatcher
                with contextlib.suppress(asyncio.QueueEmpty):
                    q.get_nowait()
            q.put_nowait((kind, data))

    async def stream(self) -> AsyncIterator[str]:
        q: asyncio.Queue[tuple[str, dict[str, Any]]] = asyncio.Queue(self.per_client)
        self._clients.add(q)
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
            self._clients.discard(q)
