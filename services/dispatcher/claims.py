"""Leases: which dispatcher sends which delivery, when several share one database.

A delivery is sent by the dispatcher that holds its lease (`claimed_by`, `claim_until` in the store).
The dispatcher that decides a delivery holds it from the start; every `lease_s / 3` it renews the leases
of what it holds, lets go of any it no longer holds (another dispatcher took it over), and claims the
unfinished deliveries nobody holds any more — those of a dispatcher that was killed, once its lease has run
out — with `FOR UPDATE SKIP LOCKED`, so two dispatchers never claim the same one. A dispatcher that stops
releases its leases, so the others take over at once. On SQLite there is one dispatcher per file: at start
it takes over every lease (its predecessor's included) and the rest is bookkeeping.

Pure scheduling of leases: `adopt` (the engine) decides what to do with what it claims.
"""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Awaitable, Callable
from datetime import datetime

from services.dispatcher.clock import Clock
from services.dispatcher.records import DeliveryRow
from services.dispatcher.store import Store
from services.dispatcher.timing import plus_seconds
from shared import metrics
from shared.periodic import Periodic

log = logging.getLogger("sayso.dispatcher.claims")

Adopt = Callable[[list[DeliveryRow]], Awaitable[None]]


class Claims:
    def __init__(self, store: Store, clock: Clock, replica: str, lease_s: float, adopt: Adopt,
                 held: Callable[[], set[str]], drop: Callable[[set[str]], None]) -> None:
        self.store = store
        self.clock = clock
        self.replica = replica
        self.lease_s = lease_s
        self.adopt = adopt
        self.held = held  # the ids this dispatcher has queued, waiting or being sent
        self.drop = drop
        self.taken_over = 0
        self._rounds = Periodic(self._round, lease_s / 3, what="renewing or claiming delivery leases", log=log,
                                sleep=clock.sleep)

    def until(self, now: datetime | None = None) -> datetime:
        return plus_seconds(now or self.clock.now(), self.lease_s)

    async def take(self, *, steal: bool = False) -> int:
        """Claim what nobody holds and hand it to `adopt`; the number claimed."""
        now = self.clock.now()
        rows = self.store.claim_unfinished(self.replica, now, self.until(now), steal=steal)
        if rows:
            await self.adopt(rows)
        return len(rows)

    async def renew(self) -> None:
        kept = self.store.renew_claims(self.replica, self.until())
        lost = {i for i in self.held() if i not in kept}
        if lost:
            self.drop(lost)  # finished meanwhile, or taken over by another dispatcher: not ours to send

    def start(self) -> None:
        self._rounds.start()

    async def stop(self) -> None:
        await self._rounds.stop()
        with contextlib.suppress(Exception):  # a store already gone: the leases run out by themselves
            self.store.release_claims(self.replica)

    async def _round(self) -> None:
        """Every lease_s / 3: renew what this dispatcher holds, then take over what nobody holds."""
        await self.renew()
        taken = await self.take()
        if taken:
            self.taken_over += taken
            metrics.DELIVERY_TAKEOVERS.inc(taken)
            log.warning("took over %d deliveries whose dispatcher's lease ran out", taken)
