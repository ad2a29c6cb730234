"""shared/periodic.py: a background round repeated until stopped, a failing round logged and not fatal."""

from __future__ import annotations

import asyncio
import logging

import pytest

from shared.periodic import Periodic

log = logging.getLogger("sayso.test.periodic")


class Sleeps:
    """An injected sleep that records what it was asked for and yields to the loop once."""

    def __init__(self) -> None:
        self.asked: list[float] = []
        self.tasks: set[asyncio.Task[object] | None] = set()

    async def __call__(self, seconds: float) -> None:
        self.asked.append(seconds)
        self.tasks.add(asyncio.current_task())
        await asyncio.sleep(0)


async def test_a_failing_round_is_logged_and_the_next_one_comes(caplog: pytest.LogCaptureFixture) -> None:
    sleeps, rounds, fourth = Sleeps(), [], asyncio.Event()

    async def work() -> None:
        rounds.append(len(rounds) + 1)
        if len(rounds) == 2:
            raise RuntimeError("the store went away")
        if len(rounds) == 4:
            fourth.set()

    periodic = Periodic(work, 0.5, what="the test round", log=log, sleep=sleeps)
    with caplog.at_level(logging.ERROR, logger=log.name):
        periodic.start()
        assert periodic.running
        await asyncio.wait_for(fourth.wait(), 5)
        await periodic.stop()
    assert not periodic.running
    assert rounds[:4] == [1, 2, 3, 4]
    assert sleeps.asked[:4] == [0.5] * 4  # a sleep before every round, the failed one's included
    failed = [r for r in caplog.records if r.name == log.name]
    assert len(failed) == 1 and failed[0].getMessage() == "the test round failed; trying again in 0.5 s"
    assert failed[0].exc_info is not None and "the store went away" in str(failed[0].exc_info[1])


async def test_stop_cuts_a_round_short_and_no_round_follows() -> None:
    started, cancelled, rounds = asyncio.Event(), asyncio.Event(), [0]

    async def work() -> None:
        rounds[0] += 1
        started.set()
        try:
            await asyncio.Event().wait()  # a round that would never end by itself
        except asyncio.CancelledError:
            cancelled.set()
            raise

    periodic = Periodic(work, 0.0, what="the endless round", log=log, sleep=Sleeps())
    periodic.start()
    await asyncio.wait_for(started.wait(), 5)
    await asyncio.wait_for(periodic.stop(), 5)
    assert cancelled.is_set() and not periodic.running
    for _ in range(10):
        await asyncio.sleep(0)
    assert rounds == [1]
    await periodic.stop()  # stopping again (or before any start) does nothing


async def test_the_interval_is_read_before_each_sleep_and_start_twice_runs_one_task() -> None:
    sleeps, intervals, done = Sleeps(), iter([3.0, 2.0, 1.0]), asyncio.Event()
    rounds = 0

    async def work() -> None:
        nonlocal rounds
        rounds += 1
        if rounds == 3:
            done.set()

    periodic = Periodic(work, lambda: next(intervals, 1.0), what="the shrinking round", log=log, sleep=sleeps)
    periodic.start()
    periodic.start()
    await asyncio.wait_for(done.wait(), 5)
    await periodic.stop()
    assert sleeps.asked[:3] == [3.0, 2.0, 1.0]
    assert len(sleeps.tasks) == 1  # started twice, one task
