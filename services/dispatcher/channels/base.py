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
    reminder: int = 0  # the re-notification number, or the on-call step (0 for a first announcement)
    cap_xml: str | None = None
    extra: dict[str, str] = field(default_factory=dict)


class Notifier(Protocol):
    """One integration. `target()` is what a delivery records (an address or URL, never a secret)."""

    def target(self) -> str: ...

    async def notify(self, delivery: Delivery, decision: Decision, ctx: NotifyContext) -> None: ...


def subject_line(decision: Decision, ctx: NotifyContext) -> str:
    """`[High] sharp_object in corridor-2f — Sayso`, with the reminder number when re-notifying, the step
    of an on-call chain, or `[Resolved]`."""
    if ctx.note is Note.RESOLVED:
        return f"[Resolved] {decision.hazard} in {decision.zone} — Sayso"
    if ctx.note is Note.ONCALL:
        tag = f"[on-call step {ctx.reminder}] "
    else:
        tag = f"[reminder {ctx.reminder}] " if ctx.reminder else ""
    return f"[{decision.criticality.value}] {tag}{decision.hazard} in {decision.zone} — Sayso"


def message_text(decision: Decision, ctx: NotifyContext) -> str:
    if ctx.note is Note.RESOLVED:
        entry = ctx.incident.history[-1] if ctx.incident and ctx.incident.history else None
        why = entry.message if entry is not None and entry.kind == "resolved" else "no longer seen"
        return f"Resolved: the {decision.hazard.replace('_', ' ')} in zone {decision.zone} — {why}."
    if ctx.note is Note.ONCALL:
        return f"On-call step {ctx.reminder}, not yet acknowledged: {decision.message}"
    if ctx.reminder:
        return f"Reminder {ctx.reminder}, not yet acknowledged: {decision.message}"
    return decision.message
