"""The sweeper: every few seconds, resolve incidents not seen for their hazard's window (the persistence
file; `SAYSO_RESOLVE_AFTER_S` for the rest), take the on-call steps that have come due, remind remote and
coordination of unacknowledged High incidents every `SAYSO_RENOTIFY_S`, and escalate a question of the
robot nobody answered within `SAYSO_REPLY_TIMEOUT_S` (person down, distress). It chooses; the dispatcher
acts (`resolve_stale`, `oncall_steps`, `renotify`, `reply_timeout`)."""

from __future__ import annotations

import logging
from datetime import datetime
from typing import Protocol

from services.dispatcher.clock import Clock
from services.dispatcher.persistence import TimeRules
from services.dispatcher.records import IncidentRow
from services.dispatcher.replies import silent_too_long
from services.dispatcher.store import Store
from services.dispatcher.timing import plus_seconds, seconds_between
from shared.contracts import IncidentState
from shared.periodic import Periodic
from shared.policy import Level
from shared.settings import Settings

log = logging.getLogger("sayso.dispatcher.sweeper")


class Actions(Protocol):
    @property
    def store(self) -> Store: ...

    @property
    def rules(self) -> TimeRules: ...

    async def resolve_stale(self, row: IncidentRow, now: datetime) -> None: ...

    async def oncall_steps(self, row: IncidentRow, now: datetime) -> None: ...

    async def renotify(self, row: IncidentRow, now: datetime) -> None: ...

    async def reply_timeout(self, row: IncidentRow, now: datetime) -> None: ...


class Sweeper:
    def __init__(self, actions: Actions, clock: Clock, settings: Settings) -> None:
        self.actions = actions
        self.clock = clock
        self.settings = settings
        self._rounds = Periodic(self.sweep, lambda: self.interval_s, what="incident sweep", log=log, sleep=clock.sleep)

    @property
    def interval_s(self) -> float:
        s = self.settings
        shortest = min(s.renotify_s, s.resolve_after_s, s.reply_timeout_s, self.actions.rules.shortest_s(), 30.0)
        return min(max(shortest / 4, 0.05), 30.0)

    def start(self) -> None:
        self._rounds.start()

    async def stop(self) -> None:
        await self._rounds.stop()

    async def sweep(self) -> None:
        now, s, store = self.clock.now(), self.settings, self.actions.store
        # A late answer more than resolve_after_s after its deadline is treated as a fresh one.
        store.forget_watches(plus_seconds(now, -s.resolve_after_s))
        for row in store.active_incidents():
            inc = row.incident
            if seconds_between(row.last_seen_at, now) >= self.actions.rules.window(inc.hazard).resolve_after_s:
                await self.actions.resolve_stale(row, now)
                continue
            if any(p.next_step_at is not None and p.next_step_at <= now for p in inc.oncall):
                await self.actions.oncall_steps(row, now)
            if (inc.criticality is Level.HIGH and inc.state is IncidentState.OPEN
                  and seconds_between(row.announced_at, now) >= s.renotify_s):
                await self.actions.renotify(row, now)
            elif silent_too_long(row, now, s.reply_timeout_s, s.silence_hazards):
                await self.actions.reply_timeout(row, now)
