"""A round of background work, repeated: `start()`, then one round every interval, until `stop()`.

A round that raises is logged and the next one comes as usual: a background task that raised once
would otherwise end for good, silently (a task's exception is seen only by whoever awaits it). The
sleep is injectable, so a dispatcher's virtual clock drives its rounds in tests.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from collections.abc import Awaitable, Callable

Round = Callable[[], Awaitable[None]]
Sleep = Callable[[float], Awaitable[None]]


class Periodic:
    """`work` every `every_s` seconds (a number, or a function read before each sleep), in a task of its
    own. `what` names the work in the log line of a failed round."""

    def __init__(self, work: Round, every_s: float | Callable[[], float], *, what: str, log: logging.Logger,
                 sleep: Sleep = asyncio.sleep) -> None:
        self.work = work
        self._every = every_s if callable(every_s) else (lambda: every_s)
        self.what = what
        self.log = log
        self._sleep = sleep
        self._task: asyncio.Task[None] | None = None

    @property
    def running(self) -> bool:
        return self._task is not None and not self._task.done()

    def start(self) -> None:
        if self._task is None:
            self._task = asyncio.get_running_loop().create_task(self._forever())

    async def stop(self) -> None:
        """Cancel the task and wait for it to end (a round in progress is cut short)."""
        task, self._task = self._task, None
        if task is not None:
            task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await task

    async def _forever(self) -> None:
        while True:
            await self._sleep(self._every())
            try:
                await self.work()
            except Exception:
                self.log.exception("%s failed; trying again in %.1f s", self.what, self._every())
