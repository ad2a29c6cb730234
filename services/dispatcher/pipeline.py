"""The dispatcher's stages, Alertmanager-style, each a small function over a `Plan`.

Admission (runs inside the bus handler, before the upstream acknowledgement):
    incident (new / update / resolved, cooldown, escalation) → routing by recipients
    → inhibition (a High mutes lower ones in its zone) → silences
Sending (runs in the scheduler's workers):
    retry with backoff (tenacity) → record every attempt → notify (the channel)
Both chains are composed in `admit` and `build_sender` below.
"""

from __future__ import annotations

import logging
from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field
from datetime import datetime, timedelta
from typing import Literal

from tenacity import AsyncRetrying, retry_if_exception, stop_after_attempt, wait_exponential

from services.dispatcher.cap import build_cap
from services.dispatcher.channels.base import Notifier, NotifyContext, NotifyError
from services.dispatcher.clock import Clock
from services.dispatcher.store import DeliveryRow, IncidentRow, Store
from shared import metrics
from shared.contracts import (
    CHANNELS_BY_RECIPIENT,
    Channel,
    Decision,
    Delivery,
    DeliveryStatus,
    Hazard,
    Incident,
    IncidentEvent,
    IncidentState,
    Recipient,
    Silence,
    Suppression,
    SuppressionReason,
)
from shared.ids import new_id
from shared.policy import Level

log = logging.getLogger("sayso.dispatcher.pipeline")

# Navigation is not a message: silences and inhibition never stop the robot avoiding a hazard.
NOT_MUTABLE = frozenset({Channel.NAV})


@dataclass
class Plan:
    """What one decision will do: which incident it touches and which deliveries it makes."""

    decision: Decision
    now: datetime
    incident: IncidentRow | None = None
    kind: str = "new"  # new | update | resolved
    announce: bool = True
    late_after: Level | None = None  # the fallback's k when this assessment arrived after T_max
    # The incident this observation's High triage already announced (hybrid): its final answer
    # confirms that announcement rather than repeating it, so no cooldown is filed against itself.
    announced_by_triage: str | None = None
    confirms_triage: bool = False
    routes: list[tuple[Channel, Recipient]] = field(default_factory=list)
    suppressed: list[Suppression] = field(default_factory=list)
    resolved: list[IncidentRow] = field(default_factory=list)
    note: str = "announce"

    def suppress(self, reason: SuppressionReason, detail: str, channel: Channel | None = None) -> None:
        self.suppressed.append(Suppression(at=self.now, reason=reason, observation_id=self.decision.observation_id,
                                           channel=channel, detail=detail[:500]))
        metrics.SUPPRESSIONS.labels(reason=reason.value).inc()


@dataclass
class Admission:
    store: Store
    cooldown_s: float
    enabled: frozenset[Channel]
    silences: Callable[[], list[Silence]]


Stage = Callable[[Plan, Admission], Plan]


EventKind = Literal["new", "update", "resolved"]


def event_of(plan: Plan, kind: EventKind, announced: bool, message: str | None = None) -> IncidentEvent:
    d = plan.decision
    return IncidentEvent(at=plan.now, kind=kind, observation_id=d.observation_id,
                         source=d.source, criticality=d.criticality, risk_score=d.risk_score,
                         message=(message if message is not None else d.message)[:600], announced=announced)


def incident_stage(plan: Plan, ctx: Admission) -> Plan:
    """One incident per (robot, zone, hazard); cooldown folds repeats; an escalation always goes out."""
    d = plan.decision
    if d.hazard == Hazard.NONE:
        # Algorithm 1's else branch: the zone is clear, close what is open there and reset its alarm.
        plan.kind, plan.announce, plan.note = "resolved", False, "reset"
        closed = ctx.store.active_incidents(robot_id=d.robot_id, zone=d.zone)
        for row in closed:
            row.incident.state = IncidentState.RESOLVED
            row.incident.updated_at = plan.now
            row.last_seen_at = plan.now
            row.incident.history.append(event_of(plan, "resolved", True, f"zone {d.zone} reports no hazard"))
        if closed:
            # The reset (alarm off, light cleared, navigation may return) is one zone-wide set of
            # deliveries: file it, and the decision, under the most critical, newest incident it closes;
            # the others record the resolution in their history.
            primary = max(closed, key=lambda r: (r.incident.criticality.rank, r.incident.opened_at))
            plan.incident = primary
            plan.resolved = [r for r in closed if r is not primary]
            plan.routes = [(Channel.ALARM, Recipient.NEARBY), (Channel.VISUAL, Recipient.NEARBY),
                           (Channel.NAV, Recipient.NEARBY)]
        return plan

    existing = ctx.store.active_incident(d.robot_id, d.zone, d.hazard)
    if existing is None:
        inc = Incident(incident_id=new_id(), robot_id=d.robot_id, zone=d.zone, hazard=d.hazard,
                       criticality=d.criticality, state=IncidentState.OPEN, opened_at=plan.now,
                       updated_at=plan.now)
        plan.incident = IncidentRow(inc, plan.now, plan.now, 0)
        plan.kind = "new"
        if plan.late_after is not None and d.criticality <= plan.late_after:
            plan.announce = False
            plan.suppress(SuppressionReason.COOLDOWN, f"late assessment after the T_max fallback "
                          f"({plan.late_after.value}); not an escalation, recorded only")
        plan.incident.incident.history.append(event_of(plan, "new", plan.announce))
        return plan

    row = existing
    inc = row.incident
    plan.incident, plan.kind = row, "update"
    escalation = d.criticality > inc.criticality
    if plan.announced_by_triage == inc.incident_id and not escalation:
        # The final answer for an observation whose triage announced this incident a moment ago: the
        # same announcement, already delivered. Nothing to send, suppress or add to the history.
        plan.announce, plan.confirms_triage = False, True
        row.last_seen_at = plan.now
        return plan
    since = (plan.now - row.announced_at).total_seconds()
    if plan.late_after is not None:
        plan.announce = d.criticality > plan.late_after
        why = f"late assessment after the T_max fallback ({plan.late_after.value}); not an escalation"
    elif escalation:
        plan.announce, why = True, ""
    elif inc.state is IncidentState.ACKNOWLEDGED:
        plan.announce, why = False, "incident acknowledged; repeats are recorded, escalations still go out"
    elif since < ctx.cooldown_s:
        plan.announce, why = False, f"repeat {since:.0f}s after the last announcement (cooldown {ctx.cooldown_s:g}s)"
    else:
        plan.announce, why = True, ""
    if not plan.announce:
        plan.suppress(SuppressionReason.COOLDOWN, why)
    if escalation:
        inc.criticality = d.criticality
        if inc.state is IncidentState.ACKNOWLEDGED:
            inc.state = IncidentState.OPEN  # an escalation needs a fresh acknowledgement
    inc.updated_at = plan.now
    row.last_seen_at = plan.now
    if plan.announce:
        row.announced_at = plan.now
    inc.history.append(event_of(plan, "update", plan.announce))
    return plan


def route_stage(plan: Plan, ctx: Admission) -> Plan:
    """Eq. 13's recipients → channels; the alarm only when Eq. 12 says so; navigation for every hazard."""
    if plan.kind == "resolved" or not plan.announce:
        plan.routes = [r for r in plan.routes if r[0] in ctx.enabled]
        return plan
    d = plan.decision
    routes = [(ch, rcp) for rcp in d.recipients for ch in CHANNELS_BY_RECIPIENT[rcp]
              if ch is not Channel.ALARM or d.alarm]
    routes.append((Channel.NAV, Recipient.NEARBY))
    plan.routes = [r for r in routes if r[0] in ctx.enabled]
    return plan


def inhibit_stage(plan: Plan, ctx: Admission) -> Plan:
    """An open High incident in the zone mutes lower-criticality announcements there."""
    d = plan.decision
    if not plan.routes or plan.kind == "resolved" or d.criticality >= Level.HIGH:
        return plan
    own = plan.incident.incident.incident_id if plan.incident else None
    highs = [r for r in ctx.store.active_incidents(zone=d.zone, criticality=Level.HIGH)
             if r.incident.incident_id != own]
    if highs:
        h = highs[0].incident
        muted = [r for r in plan.routes if r[0] not in NOT_MUTABLE]
        for channel, _ in muted:
            plan.suppress(SuppressionReason.INHIBITED,
                          f"High incident {h.incident_id} ({h.hazard}) is open in zone {d.zone}", channel)
        plan.routes = [r for r in plan.routes if r[0] in NOT_MUTABLE]
    return plan


def silence_stage(plan: Plan, ctx: Admission) -> Plan:
    d = plan.decision
    if not plan.routes or plan.kind == "resolved":
        return plan
    hits = [s for s in ctx.silences()
            if s.starts_at <= plan.now < s.ends_at and s.matches(d.robot_id, d.zone, d.hazard)]
    if hits:
        s = hits[0]
        for channel, _ in plan.routes:
            if channel not in NOT_MUTABLE:
                plan.suppress(SuppressionReason.SILENCED,
                              f"silence {s.silence_id} until {s.ends_at.isoformat()} {s.comment}".strip(), channel)
        plan.routes = [r for r in plan.routes if r[0] in NOT_MUTABLE]
    return plan


ADMISSION: tuple[Stage, ...] = (incident_stage, route_stage, inhibit_stage, silence_stage)


def admit(plan: Plan, ctx: Admission) -> Plan:
    for stage in ADMISSION:
        plan = stage(plan, ctx)
    return plan


# ---------------------------------------------------------------------------------------------
# Sending
# ---------------------------------------------------------------------------------------------

OnChange = Callable[[DeliveryRow], None]
SendFn = Callable[[DeliveryRow], Awaitable[None]]


def event_index(row: DeliveryRow, incident: Incident) -> int:
    """The incident history entry a delivery announces: the `e<N>` part of its idempotency key."""
    for part in row.delivery.idempotency_key.split(":"):
        if part.startswith("e") and part[1:].isdigit():
            return min(int(part[1:]), len(incident.history) - 1)
    return len(incident.history) - 1


def notify_stage(store: Store, notifiers: dict[Channel, Notifier], cap_sender: str) -> SendFn:
    """Render what the channel needs from the stored decision and incident, then call the channel."""

    async def notify(row: DeliveryRow) -> None:
        found = store.decision(row.decision_id)
        if found is None:
            raise NotifyError(f"decision {row.decision_id} is missing from the outbox", recoverable=False)
        decision, overlay = found
        inc_row = store.incident(row.delivery.incident_id) if row.delivery.incident_id else None
        incident = inc_row.incident if inc_row else None
        ctx = NotifyContext(incident=incident, overlay_jpeg=overlay, note=row.note)
        if incident is not None and row.delivery.channel is Channel.CAP:
            ctx.cap_xml = build_cap(incident, decision, sender=cap_sender, index=event_index(row, incident))
        await notifiers[row.delivery.channel].notify(row.delivery, decision, ctx)

    return notify


def record_stage(inner: SendFn, store: Store, clock: Clock, on_change: OnChange) -> SendFn:
    """Count and store every attempt (success or the error), and publish the status change."""

    async def record(row: DeliveryRow) -> None:
        d = row.delivery
        d.attempts += 1
        try:
            await inner(row)
        except NotifyError as exc:
            d.last_error = str(exc)[:1000]
            d.status, d.updated_at = DeliveryStatus.RETRYING, clock.now()
            store.record_attempt(d.delivery_id, d.attempts, d.updated_at, d.last_error)
            store.update_delivery(d)
            metrics.DELIVERIES.labels(channel=d.channel.value, status="failed").inc()
            on_change(row)
            raise
        d.status, d.updated_at, d.last_error = DeliveryStatus.DELIVERED, clock.now(), None
        with store.transaction():
            store.record_attempt(d.delivery_id, d.attempts, d.updated_at, None)
            store.update_delivery(d)
        metrics.DELIVERIES.labels(channel=d.channel.value, status="delivered").inc()
        on_change(row)

    return record


def retry_stage(inner: SendFn, store: Store, clock: Clock, attempts: int, backoff_s: float,
                on_change: OnChange) -> SendFn:
    """Retry recoverable failures with exponential backoff; dead-letter after the budget."""

    def recoverable(exc: BaseException) -> bool:
        return isinstance(exc, NotifyError) and exc.recoverable

    async def retry(row: DeliveryRow) -> None:
        d = row.delivery
        left = max(1, attempts - d.attempts)  # attempts made before a restart count against the budget
        try:
            async for attempt in AsyncRetrying(
                stop=stop_after_attempt(left), wait=wait_exponential(multiplier=backoff_s, max=60),
                retry=retry_if_exception(recoverable), sleep=clock.sleep, reraise=True,
            ):
                with attempt:
                    await inner(row)
        except NotifyError as exc:
            d.status, d.updated_at = DeliveryStatus.DEAD_LETTER, clock.now()
            d.last_error = f"dead letter after {d.attempts} attempt(s): {exc}"[:1000]
            store.update_delivery(d)
            metrics.DELIVERIES.labels(channel=d.channel.value, status="dead_letter").inc()
            log.warning("delivery %s on %s dead-lettered: %s", d.delivery_id, d.channel.value, exc)
            on_change(row)

    return retry


def build_sender(store: Store, notifiers: dict[Channel, Notifier], clock: Clock, *, attempts: int,
                 backoff_s: float, cap_sender: str, on_change: OnChange) -> SendFn:
    notify = notify_stage(store, notifiers, cap_sender)
    return retry_stage(record_stage(notify, store, clock, on_change), store, clock, attempts, backoff_s, on_change)


def new_delivery(plan: Plan, channel: Channel, recipient: Recipient, target: str, event_no: int,
                 decision_id: str, deadline: datetime) -> DeliveryRow:
    """A pending delivery whose idempotency key is derived from (incident, decision, channel)."""
    d = plan.decision
    scope = plan.incident.incident.incident_id if plan.incident else f"zone-{d.robot_id}-{d.zone}"
    suffix = "" if plan.note in ("announce", "reset", "fallback") else f":{plan.note}"
    target = target.replace("<robot>", d.robot_id)  # a robot channel's key template → this robot's key
    delivery = Delivery(observation_id=d.observation_id, incident_id=plan.incident.incident.incident_id
                        if plan.incident else None, channel=channel, recipient=recipient, target=target[:500],
                        idempotency_key=f"{scope}:{d.observation_id}:e{event_no}:{channel.value}{suffix}",
                        created_at=plan.now, updated_at=plan.now)
    return DeliveryRow(delivery, decision_id, d.robot_id, d.criticality.rank, deadline, plan.note)


def deadline_for(decision: Decision, t_max_s: float, now: datetime) -> datetime:
    """The T_max deadline (capture + T_max), used to order deliveries of equal criticality."""
    captured = decision.captured_at
    return min(captured + timedelta(seconds=t_max_s), now + timedelta(seconds=t_max_s))
