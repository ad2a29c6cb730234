"""The Notifier interface every channel implements (Alertmanager's `Notify(ctx, alerts) ->
(recoverable, err)` shape): `notify` returns on success and raises `NotifyError` saying whether
trying again can help."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

from services.dispatcher.locale import words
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
    """`[High] sharp_object in corridor-2f — Sayso` (`[Alto] fuego o humo en lobby — Sayso`), with the
    reminder number when re-notifying, the step of an on-call chain, or `[Resolved]`; in the decision's
    language."""
    w = words(decision.language)
    hazard = w.hazard(decision.hazard)
    if ctx.note is Note.RESOLVED:
        return w.resolved_subject.format(hazard=hazard, zone=decision.zone)
    if ctx.note is Note.ONCALL:
        tag = w.oncall_tag.format(n=ctx.reminder)
    else:
        tag = w.reminder_tag.format(n=ctx.reminder) if ctx.reminder else ""
    return w.subject.format(level=w.level(decision.criticality), reminder=tag, hazard=hazard, zone=decision.zone)


def message_text(decision: Decision, ctx: NotifyContext) -> str:
    w = words(decision.language)
    if ctx.note is Note.RESOLVED:
        entry = ctx.incident.history[-1] if ctx.incident and ctx.incident.history else None
        why = entry.message if entry is not None and entry.kind == "resolved" else w.no_longer_seen
        return w.resolved.format(hazard=w.hazard(decision.hazard).replace("_", " "), zone=decision.zone, why=why)
    if ctx.note is Note.ONCALL:
        return w.oncall.format(n=ctx.reminder, message=decision.message)
    if ctx.reminder:
        return w.reminder.format(n=ctx.reminder, message=decision.message)
    return decision.message
