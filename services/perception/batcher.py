"""Dynamic batching: requests from many robots share one model forward pass.

Callers `await submit(item)`, or `enqueue(item)` for a `Ticket` they can `withdraw()` while it still
waits. One collector task takes the first waiting item, then gathers more until `max_batch` items or
`max_wait_s` have passed, runs the batch function once in a dedicated worker thread (the model never
runs on the event loop and never concurrently with itself) and resolves each caller's future with
its own result. While a batch runs, new requests queue up, so under load batches fill by themselves
and the wait only costs anything when the service is idle.

Two classes of work: `FIRST` (a frame whose caption decides) before `LATER` (a salient crop, an
update). A batch holds one class only, so a frame never waits for crops in its own pass (a second
image costs a CPU ≈ 15-50 % more per pass, docs/perception.md) and crops run when no frame waits.
The queue is bounded: `enqueue` raises `Overloaded` instead of growing without limit.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from collections import deque
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from enum import IntEnum
from typing import Generic, TypeVar

from shared import metrics

log = logging.getLogger("sayso.perception.batcher")

T = TypeVar("T")
R = TypeVar("R")


class Overloaded(RuntimeError):
    """The batcher's queue is full; the caller should retry later."""


class Withdrawn(Exception):
    """Set on a ticket's future when it was taken out of the queue before it ran."""


class Priority(IntEnum):
    FIRST = 0  # the frame: the first decision waits for it
    LATER = 1  # the salient crop: an update that may follow


@dataclass(eq=False)
class Ticket(Generic[T, R]):
    """One waiting request. `withdraw()` takes it out of the queue while it has not been taken into a
    batch (True; its future then raises `Withdrawn`); once taken it runs to completion (False)."""

    item: T
    priority: Priority
    future: asyncio.Future[R]
    _queue: deque[Ticket[T, R]] | None = field(default=None, repr=False)

    @property
    def waiting(self) -> bool:
        return self._queue is not None

    def withdraw(self) -> bool:
        if self._queue is None:
            return False
        self._queue.remove(self)
        self._queue = None
        if not self.future.done():
            self.future.set_exception(Withdrawn())
            self.future.exception()  # retrieved here, so an unawaited ticket logs nothing
        return True


@dataclass
class BatchStats:
    requests: int = 0
    batches: int = 0
    largest: int = 0
    failed_batches: int = 0

    @property
    def mean(self) -> float:
        return self.requests / self.batches if self.batches else 0.0


class DynamicBatcher(Generic[T, R]):
    def __init__(
        self,
        run_batch: Callable[[list[T]], list[R]],
        *,
        max_batch: int,
        max_wait_s: float,
        max_queue: int,
        name: str = "caption",
        observe: Callable[[int], None] | None = None,
        thread_init: Callable[[], None] | None = None,
    ) -> None:
        if max_batch < 1 or max_queue < 1 or max_wait_s < 0:
            raise ValueError("max_batch and max_queue must be >= 1 and max_wait_s >= 0")
        self._run_batch = run_batch
        self.max_batch = max_batch
        self.max_wait_s = max_wait_s
        self.max_queue = max_queue
        self.name = name
        self._observe = observe or metrics.CAPTION_BATCH.observe
        self._thread_init = thread_init  # runs once in the worker thread (e.g. its torch threads)
        self._queues: dict[Priority, deque[Ticket[T, R]]] = {p: deque() for p in Priority}
        self._arrived = asyncio.Event()
        self._pool: ThreadPoolExecutor | None = None
        self._collector: asyncio.Task[None] | None = None
        self._inflight: list[Ticket[T, R]] = []
        self.stats = BatchStats()

    @property
    def depth(self) -> int:
        return sum(len(q) for q in self._queues.values())

    def start(self) -> None:
        if self._collector is None:
            self._pool = ThreadPoolExecutor(
                max_workers=1, thread_name_prefix=f"sayso-{self.name}", initializer=self._thread_init
            )
            self._collector = asyncio.get_running_loop().create_task(self._collect_forever())

    async def stop(self) -> None:
        task, self._collector = self._collector, None
        if task is not None:
            task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await task
        for ticket in self._inflight + [t for q in self._queues.values() for t in q]:
            ticket._queue = None
            if not ticket.future.done():
                ticket.future.cancel()
        for q in self._queues.values():
            q.clear()
        self._inflight = []
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None

    def enqueue(self, item: T, priority: Priority = Priority.FIRST) -> Ticket[T, R]:
        """Queue one request; its result arrives on `ticket.future`. Raises Overloaded when full."""
        if self._collector is None:
            raise RuntimeError(f"{self.name} batcher is not running")
        if self.depth >= self.max_queue:
            raise Overloaded(f"{self.name} queue is full ({self.max_queue} waiting)")
        queue = self._queues[priority]
        ticket: Ticket[T, R] = Ticket(item, priority, asyncio.get_running_loop().create_future(), queue)
        queue.append(ticket)
        self._arrived.set()
        metrics.QUEUE_DEPTH.labels(queue=self.name).set(self.depth)
        return ticket

    async def submit(self, item: T, priority: Priority = Priority.FIRST) -> R:
        """The result of `run_batch` for this item, computed together with whatever else waits."""
        ticket = self.enqueue(item, priority)
        try:
            return await ticket.future
        except asyncio.CancelledError:
            ticket.withdraw()  # a caller that gives up frees its place
            raise

    def _take(self, limit: int, only: Priority | None) -> list[Ticket[T, R]]:
        """Up to `limit` waiting tickets of the first class that has any (or of `only`)."""
        for priority in Priority:
            queue = self._queues[priority]
            if (only is None or priority is only) and queue:
                taken = [queue.popleft() for _ in range(min(limit, len(queue)))]
                for ticket in taken:
                    ticket._queue = None
                return taken
        return []

    async def _gather(self) -> list[Ticket[T, R]]:
        while not self.depth:
            self._arrived.clear()
            await self._arrived.wait()
        batch = self._take(self.max_batch, None)
        priority = batch[0].priority
        loop = asyncio.get_running_loop()
        deadline = loop.time() + self.max_wait_s
        while len(batch) < self.max_batch:
            more = self._take(self.max_batch - len(batch), priority)
            if more:
                batch += more
                continue
            remaining = deadline - loop.time()
            if remaining <= 0 or (priority is Priority.LATER and self._queues[Priority.FIRST]):
                break  # a frame arrived: crops do not hold it up by waiting for company
            self._arrived.clear()
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(self._arrived.wait(), remaining)
        metrics.QUEUE_DEPTH.labels(queue=self.name).set(self.depth)
        return [t for t in batch if not t.future.done()]  # callers that gave up

    async def _collect_forever(self) -> None:
        loop = asyncio.get_running_loop()
        while True:
            batch = await self._gather()
            if not batch:
                continue
            items = [t.item for t in batch]
            self.stats.requests += len(items)
            self.stats.batches += 1
            self.stats.largest = max(self.stats.largest, len(items))
            self._observe(len(items))
            self._inflight = batch
            try:
                results = await loop.run_in_executor(self._pool, self._run_batch, items)
                if len(results) != len(items):
                    raise RuntimeError(f"batch of {len(items)} returned {len(results)} results")
            except Exception as exc:
                self.stats.failed_batches += 1
                log.exception("%s batch of %d failed", self.name, len(items))
                for ticket in batch:
                    if not ticket.future.done():
                        ticket.future.set_exception(exc)
                self._inflight = []
                continue
            self._inflight = []
            for ticket, result in zip(batch, results, strict=True):
                if not ticket.future.done():
                    ticket.future.set_result(result)
