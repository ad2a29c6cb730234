"""Dynamic batching: fewer forward passes than requests, each caller gets its own result, bounded."""

from __future__ import annotations

import asyncio
import threading
from collections.abc import AsyncIterator, Callable
from functools import partial

import pytest

from services.perception.batcher import DynamicBatcher, Overloaded


class Recorder:
    """A batch function that records each batch it was given (and can be held closed)."""

    def __init__(self, fn: Callable[[int], int] = lambda x: x * 2) -> None:
        self.fn = fn
        self.batches: list[list[int]] = []
        self.gate = threading.Event()
        self.gate.set()
        self.entered = threading.Event()

    def __call__(self, items: list[int]) -> list[int]:
        self.entered.set()
        self.gate.wait(10)
        self.batches.append(list(items))
        return [self.fn(x) for x in items]


@pytest.fixture
async def recorder() -> AsyncIterator[Recorder]:
    rec = Recorder()
    yield rec
    rec.gate.set()


def batcher(rec: Recorder, *, max_batch: int = 8, max_wait_s: float = 0.05, max_queue: int = 100,
            sizes: list[int] | None = None) -> DynamicBatcher[int, int]:
    return DynamicBatcher(rec, max_batch=max_batch, max_wait_s=max_wait_s, max_queue=max_queue,
                          name="test", observe=(sizes.append if sizes is not None else lambda _: None))


async def test_concurrent_requests_share_forward_passes(recorder: Recorder) -> None:
    sizes: list[int] = []
    b = batcher(recorder, sizes=sizes)
    b.start()
    try:
        results = await asyncio.gather(*(b.submit(i) for i in range(20)))
    finally:
        await b.stop()
    assert results == [i * 2 for i in range(20)]  # each caller got its own answer
    assert sizes == [8, 8, 4]  # 3 forward passes for 20 requests, none above max_batch
    assert sorted(x for batch in recorder.batches for x in batch) == list(range(20))
    assert (b.stats.requests, b.stats.batches, b.stats.largest) == (20, 3, 8)


async def test_a_lone_request_runs_after_the_wait(recorder: Recorder) -> None:
    sizes: list[int] = []
    b = batcher(recorder, max_wait_s=0.02, sizes=sizes)
    b.start()
    try:
        assert await asyncio.wait_for(b.submit(21), 5) == 42
    finally:
        await b.stop()
    assert sizes == [1]


async def test_a_request_arriving_during_the_wait_joins_the_batch(recorder: Recorder) -> None:
    sizes: list[int] = []
    b = batcher(recorder, max_batch=2, max_wait_s=30, sizes=sizes)
    b.start()
    try:
        first = asyncio.ensure_future(b.submit(1))
        for _ in range(5):  # let the collector take the first item and start waiting
            await asyncio.sleep(0)
        assert b.depth == 0 and not first.done()
        # The batch fills, so it runs at once instead of waiting out the 30 s.
        second = await asyncio.wait_for(b.submit(2), 5)
        assert (await first, second) == (2, 4)
    finally:
        await b.stop()
    assert sizes == [2]


async def test_requests_queue_while_a_batch_runs(recorder: Recorder) -> None:
    sizes: list[int] = []
    b = batcher(recorder, max_batch=8, max_wait_s=0, sizes=sizes)
    b.start()
    recorder.gate.clear()
    try:
        first = asyncio.ensure_future(b.submit(0))
        await asyncio.to_thread(recorder.entered.wait, 5)  # the model is busy with a batch of one
        rest = [asyncio.ensure_future(b.submit(i)) for i in range(1, 6)]
        await asyncio.sleep(0)
        recorder.gate.set()
        assert await asyncio.gather(first, *rest) == [0, 2, 4, 6, 8, 10]
    finally:
        await b.stop()
    assert sizes == [1, 5]  # the five that waited went in one pass


async def test_a_failed_batch_fails_its_callers_and_the_next_batch_works() -> None:
    def boom(x: int) -> int:
        if x == 3:
            raise ValueError("model exploded")
        return x

    rec = Recorder(boom)
    b = batcher(rec)
    b.start()
    try:
        results = await asyncio.gather(*(b.submit(i) for i in range(5)), return_exceptions=True)
        assert all(isinstance(r, ValueError) for r in results)
        assert await b.submit(7) == 7
    finally:
        await b.stop()
    assert b.stats.failed_batches == 1


async def test_a_full_queue_refuses_instead_of_growing(recorder: Recorder) -> None:
    b = batcher(recorder, max_batch=1, max_wait_s=0, max_queue=2)
    b.start()
    recorder.gate.clear()
    try:
        running = asyncio.ensure_future(b.submit(1))
        await asyncio.to_thread(recorder.entered.wait, 5)
        queued = [asyncio.ensure_future(b.submit(i)) for i in (2, 3)]
        await asyncio.sleep(0)
        with pytest.raises(Overloaded, match="full"):
            await b.submit(4)
        recorder.gate.set()
        assert await asyncio.gather(running, *queued) == [2, 4, 6]
    finally:
        await b.stop()


async def test_stop_cancels_waiting_callers(recorder: Recorder) -> None:
    b = batcher(recorder, max_batch=1, max_wait_s=0)
    b.start()
    recorder.gate.clear()
    running = asyncio.ensure_future(b.submit(1))
    await asyncio.to_thread(recorder.entered.wait, 5)
    waiting = asyncio.ensure_future(b.submit(2))
    await asyncio.sleep(0)
    await b.stop()
    for fut in (running, waiting):
        with pytest.raises(asyncio.CancelledError):
            await fut


async def test_wrong_number_of_results_is_an_error() -> None:
    b: DynamicBatcher[int, int] = DynamicBatcher(lambda xs: xs[:-1], max_batch=4, max_wait_s=0, max_queue=8)
    b.start()
    try:
        with pytest.raises(RuntimeError, match="returned"):
            await b.submit(1)
    finally:
        await b.stop()


async def test_submit_needs_a_running_batcher(recorder: Recorder) -> None:
    with pytest.raises(RuntimeError, match="not running"):
        await batcher(recorder).submit(1)
    with pytest.raises(ValueError):
        DynamicBatcher(recorder, max_batch=0, max_wait_s=0, max_queue=1)


async def test_the_worker_thread_gets_its_own_torch_threads() -> None:
    import torch

    from services.perception.captioner import set_torch_threads

    before = torch.get_num_threads()
    b: DynamicBatcher[int, int] = DynamicBatcher(
        lambda xs: [torch.get_num_threads() for _ in xs], max_batch=2, max_wait_s=0, max_queue=4,
        thread_init=partial(set_torch_threads, 1),
    )
    b.start()
    try:
        assert await b.submit(0) == 1  # BLIP's thread uses one core ...
    finally:
        await b.stop()
    assert torch.get_num_threads() == before  # ... and the rest of the process keeps its own
