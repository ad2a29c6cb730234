"""Sending, one attempt at a time, in the scheduler's workers (Alertmanager's retry stage around an
integration's `Notify`):

    retry  →  attempt  →  notify (the channel)

- notify renders what the channel needs from the stored decision and incident, then calls it;
- attempt runs it once and says how it went (delivered, or failed and whether trying again can help);
- retry finishes a delivery (delivered, refused for good, or its window over) or stores when it is to
  be tried next and returns that time. The worker never sleeps through a backoff: the scheduler brings
  the delivery back when it is due, so a dead receiver never holds up another's deliveries, and a
  restarted process continues the stored schedule instead of spending attempts in a burst.

`give_up` is the one way a delivery becomes a dead letter (here, and for shed, retired and
unroutable deliveries in the engine): status, error, metrics and the log line, always the same.
"""

from __future__ import annotations

import asyncio
import logging
from collections import OrderedDict
from collections.abc import Awaitable, Callable
from dataclasses import dataclass
from datetime import datetime

from services.dispatcher.cap import build_cap
from services.dispatcher.channels.base import Notifier, NotifyContext, NotifyError
from services.dispatcher.clock import Clock
from services.dispatcher.records import UNFINISHED, DeliveryRow
from services.dispatcher.retry import GiveUp, RetryPolicy
from services.dispatcher.store import Store
from shared import metrics
from shared.contracts import Channel, Decision, DeliveryStatus

log = logging.getLogger("sayso.dispatcher.sending")

OnChange = Callable[[DeliveryRow], None]
Notify = Callable[[DeliveryRow], Awaitable[None]]
# One attempt at a delivery: when it is to be tried again, or None when it is finished.
Send = Callable[[DeliveryRow], Awaitable[datetime | None]]

CAP_CHANNELS = frozenset({Channel.CAP, Channel.CAP_EMAIL})
HIGH_RANK = 2


@dataclass(frozen=True)
class Outcome:
    error: str | None = None  # None: delivered
    recoverable: bool = False


def notify_stage(store: Store, notifiers: dict[Channel, Notifier], cap_sender: str) -> Notify:
    decisions = _Decisions(store)

    async def notify(row: DeliveryRow) -> None:
        found = decisions.get(row.decision_id)
        if found is None:
            raise NotifyError(f"decision {row.decision_id} is missing from the outbox", recoverable=False)
        decision, overlay = found
        inc_row = store.incident(row.delivery.incident_id) if row.delivery.incident_id else None
        incident = inc_row.incident if inc_row else None
        ctx = NotifyContext(incident=incident, overlay_jpeg=overlay, note=row.note, reminder=row.reminder)
        if incident is not None and row.delivery.channel in CAP_CHANNELS:
            index = min(row.event_no, len(incident.history) - 1)
            ctx.cap_xml = build_cap(incident, decision, sender=cap_sender, index=index)
        notifier = notifiers.get(row.delivery.channel)
        if notifier is None:
            raise NotifyError(f"channel {row.delivery.channel.value} is not configured", recoverable=False)
        await notifier.notify(row.delivery, decision, ctx)

    return notify


class _Decisions:
    """Stored decisions, parsed once for the deliveries they made (five or more for a High): a decision
    is written once under its id and never changed, so a copy read before is the stored one."""

    SIZE = 256

    def __init__(self, store: Store) -> None:
        self.store = store
        self._parsed: OrderedDict[str, tuple[Decision, bytes | None]] = OrderedDict()

    def get(self, decision_id: str) -> tuple[Decision, bytes | None] | None:
        found = self._parsed.get(decision_id)
        if found is not None:
            self._parsed.move_to_end(decision_id)
            return found
        found = self.store.decision(decision_id)
        if found is not None:
            self._parsed[decision_id] = found
            if len(self._parsed) > self.SIZE:
                self._parsed.popitem(last=False)
        return found


def attempt_stage(notify: Notify) -> Callable[[DeliveryRow], Awaitable[Outcome]]:
    async def attempt(row: DeliveryRow) -> Outcome:
        try:
            await notify(row)
        except NotifyError as exc:
            return Outcome(str(exc)[:1000], exc.recoverable)
        except asyncio.CancelledError:
            raise
        except Exception as exc:  # a bug must not stall the delivery: it is retried, then dead-lettered
            if row.delivery.attempts <= 1:
                log.exception("delivery %s on %s failed unexpectedly", row.delivery.delivery_id,
                              row.delivery.channel.value)
            return Outcome(f"unexpected error: {type(exc).__name__}: {exc}"[:1000], True)
        return Outcome()

    return attempt


def give_up(store: Store, row: DeliveryRow, reason: GiveUp, detail: str, at: datetime) -> bool:
    """Dead-letter a delivery that is still pending or retrying (False when it no longer was)."""
    d = row.delivery
    d.status, d.updated_at = DeliveryStatus.DEAD_LETTER, at
    d.last_error = f"dead letter after {d.attempts} attempt(s), {reason.value}: {detail}"[:1000]
    row.next_attempt_at = None
    if not store.update_unfinished(row):
        return False
    metrics.DELIVERIES.labels(channel=d.channel.value, status="dead_letter").inc()
    metrics.DEAD_LETTERS.labels(channel=d.channel.value, reason=reason.value).inc()
    level = logging.ERROR if row.priority >= HIGH_RANK else logging.WARNING
    log.log(level, "delivery %s (%s) on %s dead-lettered: %s", d.delivery_id, d.idempotency_key,
            d.channel.value, d.last_error)
    return True


def retry_stage(attempt: Callable[[DeliveryRow], Awaitable[Outcome]], store: Store, clock: Clock,
                policy: RetryPolicy, on_change: OnChange) -> Send:
    failing: set[tuple[Channel, str]] = set()  # receivers whose last attempt failed: logged once per outage

    def health(row: DeliveryRow, error: str | None) -> None:
        receiver = (row.delivery.channel, row.delivery.target)
        if error is not None and receiver not in failing:
            failing.add(receiver)
            log.warning("%s deliveries to %s are failing, retried with backoff until they pass or their "
                        "window ends: %s", receiver[0].value, receiver[1], error)
        elif error is None and receiver in failing:
            failing.discard(receiver)
            log.info("%s deliveries to %s pass again", receiver[0].value, receiver[1])

    async def send(queued: DeliveryRow) -> datetime | None:
        # The stored row, not the queued copy: it may have been delivered, dead-lettered, superseded
        # or re-driven since it was queued.
        row = store.delivery(queued.delivery.delivery_id)
        if row is None or row.delivery.status not in UNFINISHED:
            return None
        d = row.delivery
        d.attempts += 1
        outcome = await attempt(row)
        now = clock.now()
        d.updated_at = now
        health(row, outcome.error)
        if outcome.error is None:
            d.status, d.last_error, row.next_attempt_at = DeliveryStatus.DELIVERED, None, None
            with store.transaction():
                store.record_attempt(d.delivery_id, d.attempts, now, None)
                store.update_delivery(row)  # delivered is the truth, whatever was decided meanwhile
            metrics.DELIVERIES.labels(channel=d.channel.value, status="delivered").inc()
            on_change(row)
            return None
        metrics.DELIVERIES.labels(channel=d.channel.value, status="failed").inc()
        verdict = policy.next_attempt(row, now) if outcome.recoverable else GiveUp.REFUSED
        with store.transaction():
            store.record_attempt(d.delivery_id, d.attempts, now, outcome.error)
            if isinstance(verdict, GiveUp):
                changed = give_up(store, row, verdict, _why(verdict, policy, row, outcome.error), now)
            else:
                d.status, d.last_error, row.next_attempt_at = DeliveryStatus.RETRYING, outcome.error, verdict
                changed = store.update_unfinished(row)
        if not changed:
            return None  # finished by someone else meanwhile (retired, re-driven): nothing to schedule
        if not isinstance(verdict, GiveUp):
            log.debug("delivery %s on %s failed (attempt %d), next at %s: %s", d.delivery_id, d.channel.value,
                      d.attempts, verdict.isoformat(timespec="seconds"), outcome.error)
        on_change(row)
        return None if isinstance(verdict, GiveUp) else verdict

    return send


def _why(reason: GiveUp, policy: RetryPolicy, row: DeliveryRow, error: str) -> str:
    if reason is GiveUp.WINDOW:
        return f"its retry window ({policy.window_s(row):g} s) ended; last error: {error}"
    if reason is GiveUp.ATTEMPTS:
        return f"SAYSO_DELIVERY_ATTEMPTS ({policy.max_attempts}) reached; last error: {error}"
    return f"the receiver refused it: {error}"
