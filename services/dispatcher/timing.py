"""Date arithmetic that cannot raise, for every value a contract accepts.

A message may carry `captured_at=9999-12-31T23:59:59+00:00`, a time without an offset, or stage
durations of 1e308 s: valid to pydantic, but `captured_at + timedelta(...)` overflows and a naive
time cannot be compared with an aware one. A handler that raised on them would have its hand-off
retried for ever (a poison message), so every date the dispatcher computes goes through here.
"""

from __future__ import annotations

import math
from datetime import UTC, datetime, timedelta

LATEST = datetime.max.replace(tzinfo=UTC)
EARLIEST = datetime.min.replace(tzinfo=UTC)


def aware(value: datetime) -> datetime:
    """A time without an offset is read as UTC (the contracts ask for RFC 3339 with one)."""
    return value if value.tzinfo is not None else value.replace(tzinfo=UTC)


def plus_seconds(value: datetime, seconds: float) -> datetime:
    """`value + seconds`, saturating at the ends of the calendar instead of raising."""
    if math.isnan(seconds):
        return aware(value)
    try:
        return aware(value) + timedelta(seconds=seconds)
    except OverflowError:
        return LATEST if seconds > 0 else EARLIEST


def seconds_between(earlier: datetime, later: datetime) -> float:
    """`later - earlier` in seconds, for any two times (naive ones read as UTC)."""
    return (aware(later) - aware(earlier)).total_seconds()  # the span of the calendar fits a timedelta


def clock_deadline(received_at: datetime, t_max_s: float, spent_s: float | None) -> datetime:
    """An observation's T_max deadline: capture + T_max, where capture = receipt minus the durations the
    edge measured before publishing (never a difference of two hosts' clocks). A duration outside
    [0, T_max] is clamped: more than T_max spent means the budget is gone, so the fallback is due now."""
    spent = spent_s if spent_s is not None and not math.isnan(spent_s) else 0.0
    spent = min(max(spent, 0.0), t_max_s)
    return plus_seconds(received_at, t_max_s - spent)


def delivery_deadline(captured_at: datetime, now: datetime, t_max_s: float) -> datetime:
    """The T_max deadline that orders deliveries of equal criticality: capture + T_max, or, when the
    capture time is in the future or older than T_max (a robot's clock is off, or the message is
    replayed or made up), T_max counted from now, when the dispatcher received it."""
    age = seconds_between(captured_at, now)
    if 0.0 <= age <= t_max_s:
        return plus_seconds(captured_at, t_max_s)
    return plus_seconds(now, t_max_s)
