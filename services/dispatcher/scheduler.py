"""Deliveries queue by criticality, then deadline (Section III-D), one lane per channel.

Each channel has its own lane and workers, so a slow mail server never holds up speech to the
people nearby. Within a lane a High that arrives behind a backlog of Low goes next. The lanes share
one bound: under overload the lowest-criticality, latest-deadline item is shed first (Low, then
Medium); a High is never shed. `discipline="fifo"` exists for the benchmark's comparison.
"""

from __future__ import annotations

import asyncio
import heapq
import itertools
import logging
from collections.abc import Awaitable, Callable
from typing import Literal

from services.dispatcher.store import DeliveryRow
from shared import metrics
from shared.contracts import Channel

log = logging.getLogger("sayso.dispatcher.scheduler")

Discipline = Literal["priority", "fifo"]
Send = Callable[[DeliveryRow], Awaitable[None]]
Shed = Callable[[DeliveryRow], None]
HIGH_RANK = 2


class Lane:
    def __init__(self, channel: Channel) -> None:
        self.channel = channel
        self.heap: list[tuple[tuple[float, ...], DeliveryRow]] = []
        self.ready = asyncio.Condition()


class Scheduler:
    def __init__(
        self, send: Send, shed: Shed, *, max_queued: int, workers: int, discipline: Discipline = "priority"
    ) -> None:
        self.send = send
        self.shed = shed
        self.max_queued = max_queued
        self.workers = workers
        self.discipline = discipline
        self.lanes: dict[Channel, Lane] = {}
        self.queued_ids: set[str] = set()
        self._seq = itertools.count()
        self._tasks: list[asyncio.Task[None]] = []
        self._running = False

    def _key(self, row: DeliveryRow) -> tuple[float, ...]:
        seq = float(next(self._seq))
        if self.discipline == "fifo":
            return (seq,)
        return (-row.priority, row.deadline.timestamp(), seq)

    def depth(self) -> int:
        return sum(len(lane.heap) for lane in self.lanes.values())

    def _lane(self, channel: Channel) -> Lane:
        lane = self.lanes.get(channel)
        if lane is None:
            lane = self.lanes[channel] = Lane(channel)
            if self._running:
                self._spawn(lane)
        return lane

    async def push(self, row: DeliveryRow) -> None:
        """Queue a delivery; when the bound is reached, shed the least urgent item (maybe this one)."""
        if row.delivery.delivery_id in self.queued_ids:
            return
        if self.depth() >= self.max_queued:
            victim = self._least_urgent()
            if victim is not None and victim[2].priority < row.priority:
                self._remove(victim[0], victim[1])
                self.shed(victim[2])
            elif row.priority < HIGH_RANK:
                self.shed(row)
                return
            # else: everything queued is High as well; a High is never shed, the bound gives way.
        lane = self._lane(row.delivery.channel)
        heapq.heappush(lane.heap, (self._key(row), row))
        self.queued_ids.add(row.delivery.delivery_id)
        metrics.QUEUE_DEPTH.labels(queue=lane.channel.value).set(len(lane.heap))
        async with lane.ready:
            lane.ready.notify()

    def _least_urgent(self) -> tuple[Lane, int, DeliveryRow] | None:
        """The lowest-criticality, latest-deadline queued item that is not High."""
        worst: tuple[tuple[int, float], Lane, int, DeliveryRow] | None = None
        for lane in self.lanes.values():
            for i, (_, row) in enumerate(lane.heap):
                if row.priority >= HIGH_RANK:
                    continue
                rank = (row.priority, -row.deadline.timestamp())
                if worst is None or rank < worst[0]:
                    worst = (rank, lane, i, row)
        return (worst[1], worst[2], worst[3]) if worst else None

    def _remove(self, lane: Lane, index: int) -> None:
        _, row = lane.heap.pop(index)
        heapq.heapify(lane.heap)
        self.queued_ids.discard(row.delivery.delivery_id)
        metrics.QUEUE_DEPTH.labels(queue=lane.channel.value).set(len(lane.heap))

    def start(self) -> None:
        self._running = True
        for lane in self.lanes.values():
            self._spawn(lane)

    def _spawn(self, lane: Lane) -> None:
        loop = asyncio.get_running_loop()
        self._tasks += [loop.create_task(self._work(lane)) for _ in range(self.workers)]

    async def stop(self) -> None:
        self._running = False
        # Cancel until done: Python 3.11's wait_for can swallow a cancellation that races a result.
        while pending := [t for t in self._tasks if not t.done()]:
            for task in pending:
                task.cancel()
            await asyncio.wait(pending, timeout=0.1)
        self._tasks.clear()

    async def _work(self, lane: Lane) -> None:
        while self._running:
            async with lane.ready:
                await lane.ready.wait_for(lambda: bool(lane.heap))
                _, row = heapq.heappop(lane.heap)
            metrics.QUEUE_DEPTH.labels(queue=lane.channel.value).set(len(lane.heap))
            try:
                await self.send(row)
            except asyncio.CancelledError:
                raise
            except Exception:
                log.exception("sending delivery %s failed unexpectedly", row.delivery.delivery_id)
            finally:
                self.queued_ids.discard(row.delivery.delivery_id)
