"""When a failed delivery is tried again, and when it is given up: capped exponential backoff with
jitter inside a retry window (Alertmanager's retry stage, with the schedule kept in the store so a
restart continues it by time instead of starting over).

Pure: the clock's `now` and a random source come in; nothing here sleeps or does I/O.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field
from datetime import datetime
from enum import StrEnum

from services.dispatcher.records import DeliveryRow
from services.dispatcher.timing import plus_seconds
from shared.settings import Settings


class GiveUp(StrEnum):
    """Why a delivery is dead-lettered: the `reason` label of `sayso_dead_letters_total`."""

    REFUSED = "refused"  # the receiver refused for good (a 4xx other than 408/425/429, an SMTP 5xx)
    WINDOW = "window"  # its retry window ended while the receiver still failed
    ATTEMPTS = "attempts"  # SAYSO_DELIVERY_ATTEMPTS attempts made
    RESOLVED = "resolved"  # its incident was resolved by a no-hazard report first
    SUPERSEDED = "superseded"  # a newer alarm / light / navigation state for the zone, or reminder, replaced it
    ACKNOWLEDGED = "acknowledged"  # a reminder whose incident was acknowledged before it could be sent
    SHED = "shed"  # overload: the least urgent due item
    UNROUTABLE = "unroutable"  # its channel is no longer configured


MAX_DOUBLINGS = 40  # 2**40 × any backoff is far past any cap: keeps the arithmetic finite


@dataclass
class RetryPolicy:
    initial_s: float
    max_s: float
    settings: Settings
    max_attempts: int | None = None
    rng: random.Random = field(default_factory=random.Random)

    @classmethod
    def from_settings(cls, s: Settings, rng: random.Random | None = None) -> RetryPolicy:
        return cls(s.delivery_backoff_s, s.delivery_backoff_max_s, s, s.delivery_attempts,
                   rng or random.Random())

    def window_s(self, row: DeliveryRow) -> float:
        return self.settings.retry_window_s(row.delivery.channel.value)

    def window_end(self, row: DeliveryRow) -> datetime:
        """The stored end of its window, or (a delivery from before windows were stored) created + window."""
        if row.retry_until is not None:
            return row.retry_until
        return plus_seconds(row.delivery.created_at, self.window_s(row))

    def delay_s(self, failures: int) -> float:
        """Before attempt n+1 after n failures: initial × 2^(n-1), capped, then "equal jitter" (a uniform
        draw in [half, all] of it), so receivers coming back are not hit by every sender at once."""
        doublings = min(max(failures - 1, 0), MAX_DOUBLINGS)
        base = min(self.max_s, self.initial_s * 2.0**doublings)
        return base * (0.5 + 0.5 * self.rng.random())

    def next_attempt(self, row: DeliveryRow, now: datetime) -> datetime | GiveUp:
        """After a recoverable failure: when to try again, or why not. The last attempt is made at the
        window's end, so a delivery is never given up before its window has passed."""
        if self.max_attempts is not None and row.attempts_in_window >= self.max_attempts:
            return GiveUp.ATTEMPTS
        end = self.window_end(row)
        if now >= end:
            return GiveUp.WINDOW
        return min(plus_seconds(now, self.delay_s(row.attempts_in_window)), end)
