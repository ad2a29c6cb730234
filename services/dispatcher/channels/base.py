"""The Notifier interface every channel implements (Alertmanager's `Notify(ctx, alerts) ->
(recoverable, err)` shape): `notify` returns on success and raises `NotifyError` saying whether
trying again can help."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

from services.dispatcher.records import Note
from shared.contracts import Decision, Delivery, Incident


class NotifyError(Exception):
    """A failed attempt. `recoverable` False (a 4xx, a refused address) stops the retries at once."""

    def __init__(self, message: str, *, recoverable: bool) -> None:
        super().__init__(message)
        self.recoverable = recoverable


@dataclass
class NotifyContext:
    """What a channel needs beside the delivery and the decision."""

    incident: Incident | None = None
    overlay_jpeg: bytes | None = None
    note: Note = Note.ANNOUNCE
    reminder: int = 0  # the re-notification number (0 for a first announcement)
    cap_xml: str | None = None
    extra: dict[str, str] = field(default_factory=dict)


class Notifier(Protocol):
    """One integration. `target()` is what a delivery records (an address or URL, never a secret)."""

    def target(self) -> str: ...

    async def notify(self, delivery: Delivery, decision: Decision, ctx: NotifyContext) -> None: ...


def subject_line(decision: Decision, ctx: NotifyContext) -> str:
    """`[High] sharp_object in corridor-2f — Sayso`, with the reminder number when re-notifying."""
    reminder = f"[reminder {ctx.reminder}] " if ctx.reminder else ""
    return f"[{decision.criticality.value}] {reminder}{decision.hazard} in {decision.zone} — Sayso"


def message_text(decision: Decision, ctx: NotifyContext) -> str:
    if ctx.reminder:
        return f"Reminder {ctx.reminder}, not yet acknowledged: {decision.message}"
    return decision.message
