"""Dynamic batching: requests from many robots share one model forward pass.

Callers `await submit(item)`. One collector task takes the first waiting item, then gathers more
until `max_batch` items or `max_wait_s` have passed, runs the batch function once in a dedicated
worker thread (the model never runs on the event loop and never concurrently with itself) and
resolves each caller's future with its own result. While a batch runs, new requests queue up, so
under load batches fill by themselves and the wait only costs anything when the service is idle.
The queue is bounded: `submit` raises `Overloaded` instead of growing without limit.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Generic, TypeVar

from shared import metrics

log = logging.getLogger("sayso.perception.batcher")

T = TypeVar("T")
R = TypeVar("R")


class Overloaded(RuntimeError):
    """The batcher's queue is full; the caller should retry later."""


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
        self.name = name
        self._observe = observe or metrics.CAPTION_BATCH.observe
        self._thread_init = thread_init  # runs once in the worker thread (e.g. its torch threads)
        self._queue: asyncio.Queue[tuple[T, asyncio.Future[R]]] = asyncio.Queue(max_queue)
        self._pool: ThreadPoolExecutor | None = None
        self._collector: asyncio.Task[None] | None = None
        self._inflight: list[tuple[T, asyncio.Future[R]]] = []
        self.stats = BatchStats()

    @property
    def depth(self) -> int:
        return self._queue.qsize()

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
        pending = self._inflight + [self._queue.get_nowait() for _ in range(self._queue.qsize())]
        for _, fut in pending:
            if not fut.done():
                fut.cancel()
        self._inflight = []
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)
            self._pool = None

    async def submit(self, item: T) -> R:
        """The result of `run_batch` for this item, computed together with whatever else waits."""
        if self._collector is None:
            raise RuntimeError(f"{self.name} batcher is not running")
        fut: asyncio.Future[R] = asyncio.get_running_loop().create_future()
        try:
            self._queue.put_nowait((item, fut))
        except asyncio.QueueFull:
            raise Overloaded(f"{self.name} queue is full ({self._queue.maxsize} waiting)") from None
        metrics.QUEUE_DEPTH.labels(queue=self.name).set(self._queue.qsize())
        return await fut

    async def _gather(self) -> list[tuple[T, asyncio.Future[R]]]:
        batch = [await self._queue.get()]
        loop = asyncio.get_running_loop()
        deadline = loop.time() + self.max_wait_s
        while len(batch) < self.max_batch:
            try:
                batch.append(self._queue.get_nowait())
                continue
            except asyncio.QueueEmpty:
                pass
            remaining = deadline - loop.time()
            if remaining <= 0:
                break
            try:
                batch.append(await asyncio.wait_for(self._queue.get(), remaining))
            except TimeoutError:
                break
        metrics.QUEUE_DEPTH.labels(queue=self.name).set(self._queue.qsize())
        return [(item, fut) for item, fut in batch if not fut.done()]  # callers that gave up

    async def _collect_forever(self) -> None:
        loop = asyncio.get_running_loop()
        while True:
            batch = await self._gather()
            if not batch:
                continue
            items = [item for item, _ in batch]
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
                for _, fut in batch:
                    if not fut.done():
                        fut.set_exception(exc)
                continue
            for (_, fut), result in zip(batch, results, strict=True):
                if not fut.done():
                    fut.set_result(result)
