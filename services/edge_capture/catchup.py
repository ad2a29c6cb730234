"""Catch-up: the edge asks the dispatcher for decisions and delivery outcomes it did not hear.

Decisions and delivery updates reach the edge as plain puts on `sayso/<robot>/decision` and
`.../delivery`; zenoh drops a put while a link is down, and for a moment after a router restart
while subscriptions propagate again. So each observation document that is still waiting — no
decision yet, or deliveries not yet delivered or dead-lettered — is looked up in the dispatcher's
store (`get sayso/*/decision?observation_id=ID|ID...`, answered by `services/dispatcher/lookup.py`):
first `FIRST_S` after it was accepted, then with doubling intervals up to `MAX_INTERVAL_S`, at once
(after `RECONNECT_GRACE_S`) whenever the bus reconnects, and for at most SAYSO_EDGE_CATCHUP_S.
The normal path never needs it (the broadcast arrives in milliseconds); a lookup costs one small get
for up to `BATCH` documents.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

from services.edge_capture.documents import DocumentStore, Entry
from shared.bus import Bus, BusNotConnected
from shared.contracts import DecisionRecord, DeliveryStatus
from shared.keys import decision_lookup
from shared.periodic import Periodic

log = logging.getLogger("sayso.edge.catchup")

FIRST_S = 1.0
MAX_INTERVAL_S = 10.0
RECONNECT_GRACE_S = 0.3  # let the dispatcher's queryable propagate to the restarted router first
TICK_S = 0.25
BATCH = 64
FINAL = (DeliveryStatus.DELIVERED, DeliveryStatus.DEAD_LETTER)


@dataclass
class _Due:
    next_at: float
    interval: float
    since: float


def settled(entry: Entry) -> bool:
    """Nothing left to hear: decided, and each delivery the decision names delivered or dead-lettered."""
    decision = entry.decision
    if decision is None:
        return False
    known = entry.deliveries
    return all(i in known for i in decision.delivery_ids) and all(d.status in FINAL for d in known.values())


class CatchUp:
    def __init__(self, bus: Bus, documents: DocumentStore, window_s: float) -> None:
        self.bus = bus
        self.documents = documents
        self.window_s = window_s
        self.recovered = 0  # decisions this edge learnt from a lookup, not the broadcast
        self._due: dict[str, _Due] = {}
        self._rounds = Periodic(self.tick, TICK_S, what="decision catch-up", log=log)
        documents.added.append(self.track)

    def track(self, entry: Entry) -> None:
        now = time.monotonic()
        self._due[entry.observation_id] = _Due(now + FIRST_S, FIRST_S, now)

    def start(self) -> None:
        self.bus.on_reconnect(self.ask_all_soon)
        self._rounds.start()

    async def stop(self) -> None:
        await self._rounds.stop()

    def ask_all_soon(self) -> None:
        """The bus came back: whatever was published meanwhile may be lost; ask for all of it."""
        soon = time.monotonic() + RECONNECT_GRACE_S
        for due in self._due.values():
            due.next_at, due.interval = min(due.next_at, soon), FIRST_S

    async def tick(self) -> None:
        now = time.monotonic()
        asking: list[str] = []
        for observation_id, due in list(self._due.items()):
            entry = self.documents.get(observation_id)
            if entry is None or settled(entry) or now - due.since > self.window_s:
                del self._due[observation_id]
            elif due.next_at <= now:
                asking.append(observation_id)
        for start in range(0, len(asking), BATCH):
            batch = asking[start:start + BATCH]
            try:
                records = await self.bus.query(decision_lookup(batch), DecisionRecord)
            except BusNotConnected:
                return
            for _, record in records:
                await self.apply(record)
            later = time.monotonic()
            for observation_id in batch:
                if (again := self._due.get(observation_id)) is not None:
                    again.interval = min(again.interval * 2, MAX_INTERVAL_S)
                    again.next_at = later + again.interval

    async def apply(self, record: DecisionRecord) -> None:
        entry = self.documents.get(record.decision.observation_id)
        if entry is None:
            return
        known = entry.decision
        if known is None or record.decision.decided_at > known.decided_at:
            if known is None:
                self.recovered += 1
                log.info("decision for %s recovered from the dispatcher (the broadcast did not arrive)",
                         entry.observation_id)
            await self.documents.on_decision(record.decision)
        for delivery in record.deliveries:
            await self.documents.on_delivery(delivery)
