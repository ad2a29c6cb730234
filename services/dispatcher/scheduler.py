"""Deliveries queue by criticality, then deadline (Section III-D), one lane per receiver.

A lane is one channel to one receiver (the channel and its target: one robot's loudspeaker, the
webhook URL, the mail recipients), with its own workers, so a slow or dead receiver never holds up
another's deliveries. Within a lane a High that arrives behind a backlog of Low goes next. Lanes of
state channels (alarm, light, navigation) have one worker, so a robot gets its states in order.

A delivery whose next attempt is in the future waits in a timer heap, not in a worker: the timer
moves it into its lane when it is due (a due High still goes before a due Low). The lanes' due items
share one bound: under overload the lowest-criticality, latest-deadline due item is shed first (Low,
then Medium); a High is never shed. `discipline="fifo"` exists for the benchmark's comparison.

Lanes share one event loop, so priority within a lane is not enough under a flood: a High's webhook
waited 0.3-0.4 s behind the robot lanes' Low deliveries (three per Low) in `sayso bench faults`'
burst. So a Low gives way while any High is due or being sent, in any lane: its lane's workers leave
it queued until the Highs are out or it has been due for `low_yield_s` (1 s), whichever is first. The
bound keeps a flood of Highs, or a High hung on a dead receiver, from starving the Lows.
"""

from __future__ import annotations

import asyncio
import contextlib
import heapq
import itertools
import logging
import time
from collections import Counter
from collections.abc import Awaitable, Callable
from datetime import datetime
from typing import Any, Literal

from services.dispatcher.clock import Clock
from services.dispatcher.records import DeliveryRow
from shared import metrics
from shared.contracts import Channel

log = logging.getLogger("sayso.dispatcher.scheduler")

Discipline = Literal["priority", "fifo"]
# One attempt; returns when to try again (None: finished).
Send = Callable[[DeliveryRow], Awaitable[datetime | None]]
Shed = Callable[[DeliveryRow], None]
LaneKey = tuple[Channel, str]
HIGH_RANK = 2
LOW_RANK = 0
LOW_YIELD_S = 1.0


class Lane:
    def __init__(self, key: LaneKey) -> None:
        self.key = key
        self.heap: list[tuple[tuple[float, ...], DeliveryRow]] = []
        self.ready = asyncio.Condition()

    @property
    def channel(self) -> Channel:
        return self.key[0]


class Scheduler:
    def __init__(
        self, send: Send, shed: Shed, *, clock: Clock, max_queued: int, workers: int,
        workers_for: Callable[[Channel], int] | None = None, discipline: Discipline = "priority",
        low_yield_s: float = LOW_YIELD_S,
    ) -> None:
        self.send = send
        self.shed = shed
        self.clock = clock
        self.max_queued = max_queued
        self.workers_for = workers_for or (lambda _channel: workers)
        self.discipline = discipline
        self.lanes: dict[LaneKey, Lane] = {}
        self.queued_ids: set[str] = set()  # due, waiting, or being sent
        self._waiting: list[tuple[float, int, datetime, DeliveryRow]] = []  # (due timestamp, seq, due, row)
        self._waiting_by_channel: Counter[Channel] = Counter()
        self._rearm = asyncio.Event()
        self._seq = itertools.count()
        self._tasks: list[asyncio.Task[None]] = []
        self._running = False
        self._sending = 0
        self.low_yield_s = low_yield_s
        self._highs = 0  # High deliveries due or being sent: while there are any, Lows give way
        self._due_since: dict[str, float] = {}  # delivery id → when it became due (monotonic)
        self._giving_way: Counter[Lane] = Counter()  # lanes → their workers waiting for the Highs

    # -- queueing ---------------------------------------------------------------------------------

    def _key(self, row: DeliveryRow) -> tuple[float, ...]:
        seq = float(next(self._seq))
        if self.discipline == "fifo":
            return (seq,)
        return (-row.priority, row.deadline.timestamp(), seq)

    def depth(self) -> int:
        """Due deliveries waiting for a worker (what the bound applies to)."""
        return sum(len(lane.heap) for lane in self.lanes.values())

    def waiting(self) -> int:
        """Deliveries waiting for their next attempt time."""
        return len(self._waiting)

    def busy(self) -> bool:
        """Something is due or being sent (what a test on virtual time waits out before moving on)."""
        return self._sending > 0 or self.depth() > 0

    def _lane(self, row: DeliveryRow) -> Lane:
        key = (row.delivery.channel, row.delivery.target)
        lane = self.lanes.get(key)
        if lane is None:
            lane = self.lanes[key] = Lane(key)
            if self._running:
                self._spawn(lane)
        return lane

    async def push(self, row: DeliveryRow, due: datetime | None = None) -> None:
        """Queue a delivery: now, or at `due` (a retry). A duplicate of one already queued is ignored."""
        if row.delivery.delivery_id in self.queued_ids:
            return
        self.queued_ids.add(row.delivery.delivery_id)
        if due is not None and due > self.clock.now():
            self._wait(row, due)
        else:
            await self._make_due(row)

    def _wait(self, row: DeliveryRow, due: datetime) -> None:
        first = self._waiting[0][0] if self._waiting else None
        heapq.heappush(self._waiting, (due.timestamp(), next(self._seq), due, row))
        self._count_waiting(row.delivery.channel, +1)
        if first is None or due.timestamp() < first:
            self._rearm.set()  # the timer sleeps until a later time: wake it

    async def _make_due(self, row: DeliveryRow) -> None:
        """Into its lane; when the due items fill the bound, shed the least urgent (maybe this one)."""
        if self.depth() >= self.max_queued:
            victim = self._least_urgent()
            if victim is not None and victim[2].priority < row.priority:
                self._remove(victim[0], victim[1])
                self.shed(victim[2])
            elif row.priority < HIGH_RANK:
                self.queued_ids.discard(row.delivery.delivery_id)
                self.shed(row)
                return
            # else: everything queued is High as well; a High is never shed, the bound gives way.
        lane = self._lane(row)
        heapq.heappush(lane.heap, (self._key(row), row))
        self._due_since[row.delivery.delivery_id] = time.monotonic()
        if row.priority >= HIGH_RANK:
            self._highs += 1
        self._gauge(lane.channel)
        async with lane.ready:
            lane.ready.notify()

    def discard(self, delivery_ids: set[str]) -> None:
        """Forget queued deliveries that were finished elsewhere (dead-lettered): they are not sent.
        One being sent right now finishes its attempt; its result is then not scheduled again."""
        removed: set[str] = set()
        for lane in self.lanes.values():
            kept = [item for item in lane.heap if item[1].delivery.delivery_id not in delivery_ids]
            if len(kept) != len(lane.heap):
                self._highs -= sum(1 for _, r in lane.heap if r.priority >= HIGH_RANK) - \
                    sum(1 for _, r in kept if r.priority >= HIGH_RANK)
                removed |= {r.delivery.delivery_id for _, r in lane.heap} - {r.delivery.delivery_id for _, r in kept}
                lane.heap = kept
                heapq.heapify(lane.heap)
                self._gauge(lane.channel)
        for item in [w for w in self._waiting if w[3].delivery.delivery_id in delivery_ids]:
            self._waiting.remove(item)
            self._count_waiting(item[3].delivery.channel, -1)
            removed.add(item[3].delivery.delivery_id)
        heapq.heapify(self._waiting)
        self.queued_ids -= removed
        for delivery_id in removed:
            self._due_since.pop(delivery_id, None)
        if removed and self._highs == 0 and self._running:
            asyncio.get_running_loop().create_task(self._wake_lanes())

    def _least_urgent(self) -> tuple[Lane, int, DeliveryRow] | None:
        """The lowest-criticality, latest-deadline due item that is not High."""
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
        self._due_since.pop(row.delivery.delivery_id, None)
        self._gauge(lane.channel)

    def _gauge(self, channel: Channel) -> None:
        depth = sum(len(lane.heap) for lane in self.lanes.values() if lane.channel is channel)
        metrics.QUEUE_DEPTH.labels(queue=channel.value).set(depth)

    def _count_waiting(self, channel: Channel, change: int) -> None:
        self._waiting_by_channel[channel] += change
        metrics.RETRY_WAITING.labels(channel=channel.value).set(self._waiting_by_channel[channel])

    # -- running ----------------------------------------------------------------------------------

    def start(self) -> None:
        self._running = True
        loop = asyncio.get_running_loop()
        self._tasks.append(loop.create_task(self._timer()))
        for lane in self.lanes.values():
            self._spawn(lane)

    def _spawn(self, lane: Lane) -> None:
        loop = asyncio.get_running_loop()
        self._tasks += [loop.create_task(self._work(lane)) for _ in range(self.workers_for(lane.channel))]

    async def stop(self) -> None:
        self._running = False
        # Cancel until done: Python 3.11's wait_for can swallow a cancellation that races a result.
        while pending := [t for t in self._tasks if not t.done()]:
            for task in pending:
                task.cancel()
            await asyncio.wait(pending, timeout=0.1)
        self._tasks.clear()

    async def _timer(self) -> None:
        """Move waiting deliveries into their lanes when they are due; sleep until the next one."""
        while self._running:
            now = self.clock.now().timestamp()
            while self._waiting and self._waiting[0][0] <= now:
                _, _, _, row = heapq.heappop(self._waiting)
                self._count_waiting(row.delivery.channel, -1)
                await self._make_due(row)
            self._rearm.clear()
            waits: list[asyncio.Future[Any]] = [asyncio.ensure_future(self._rearm.wait())]
            if self._waiting:
                waits.append(asyncio.ensure_future(self.clock.sleep_until(self._waiting[0][2])))
            try:
                await asyncio.wait(waits, return_when=asyncio.FIRST_COMPLETED)
            finally:
                for w in waits:
                    w.cancel()
                    with contextlib.suppress(asyncio.CancelledError):
                        await w

    def _give_way_s(self, lane: Lane) -> float:
        """How long the Low at the head of `lane` is still to wait for the Highs (0.0: send it now)."""
        if self._highs <= 0 or self.discipline == "fifo":
            return 0.0
        row = lane.heap[0][1]
        if row.priority > LOW_RANK:
            return 0.0
        due_for = time.monotonic() - self._due_since.get(row.delivery.delivery_id, 0.0)
        return max(0.0, self.low_yield_s - due_for)

    async def _wake_lanes(self) -> None:
        """The last High is out: the Lows that were giving way go now."""
        for lane in list(self._giving_way):  # only these: a fleet has thousands of lanes
            async with lane.ready:
                lane.ready.notify_all()

    async def _work(self, lane: Lane) -> None:
        while self._running:
            async with lane.ready:
                await lane.ready.wait_for(lambda: bool(lane.heap))
                if (wait_s := self._give_way_s(lane)) > 0:
                    # Woken by a new item here (a High goes at once), the last High out, or the bound.
                    self._giving_way[lane] += 1
                    try:
                        with contextlib.suppress(TimeoutError):
                            await asyncio.wait_for(lane.ready.wait(), wait_s)
                    finally:
                        self._giving_way[lane] -= 1
                        if not self._giving_way[lane]:
                            del self._giving_way[lane]
                    continue
                _, row = heapq.heappop(lane.heap)
                self._due_since.pop(row.delivery.delivery_id, None)
                self._sending += 1
            self._gauge(lane.channel)
            again: datetime | None = None
            try:
                again = await self.send(row)
            except asyncio.CancelledError:
                raise
            except Exception:
                log.exception("sending delivery %s failed unexpectedly", row.delivery.delivery_id)
            finally:
                self.queued_ids.discard(row.delivery.delivery_id)
                self._sending -= 1
                if row.priority >= HIGH_RANK:
                    self._highs -= 1
            if row.priority >= HIGH_RANK and self._highs == 0 and self._running:
                await self._wake_lanes()
            if again is not None and self._running:
                await self.push(row, due=again)
