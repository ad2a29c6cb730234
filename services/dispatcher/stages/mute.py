"""Muting (Alertmanager's mute.go): inhibition — an open High incident mutes lower-criticality
announcements in its zone — and silences. Navigation is never muted: it is not a message, and the
robot must keep avoiding the hazard. `mute` is the one way a stage takes deliveries out of a plan
(quiet hours and disarm, in `quiet.py`, use it too)."""

from __future__ import annotations

from collections.abc import Callable

from services.dispatcher.records import Note
from services.dispatcher.stages.plan import Admission, Plan, PlanKind
from shared.contracts import Channel, SuppressionReason
from shared.policy import Level

NOT_MUTABLE = frozenset({Channel.NAV})


def mute(plan: Plan, reason: SuppressionReason, detail: str, which: Callable[[Channel], bool]) -> None:
    """Take the plan's routes and targeted deliveries on the channels `which` picks (never navigation)
    out of it, recording one suppression each with the reason."""
    hit = [r for r in plan.routes if r[0] not in NOT_MUTABLE and which(r[0])]
    for channel, _ in hit:
        plan.suppress(reason, detail, channel)
    plan.routes = [r for r in plan.routes if r not in hit]
    aimed = [t for t in plan.targeted if t.channel not in NOT_MUTABLE and which(t.channel)]
    for t in aimed:
        plan.suppress(reason, f"{detail} (to {t.target})", t.channel)
    plan.targeted = [t for t in plan.targeted if t not in aimed]


def mutable(plan: Plan) -> bool:
    """Something in the plan could be muted: a message, not the zone's reset (alarm off, light cleared,
    navigation back), which goes whatever mutes the zone."""
    return bool(plan.routes or plan.targeted) and plan.note is not Note.RESET


def inhibit_stage(plan: Plan, ctx: Admission) -> Plan:
    d = plan.decision
    if not plan.routes or plan.kind is PlanKind.RESOLVED or d.criticality >= Level.HIGH:
        return plan
    own = plan.incident.incident.incident_id if plan.incident else None
    highs = [r for r in ctx.store.active_incidents(zone=d.zone, criticality=Level.HIGH)
             if r.incident.incident_id != own]
    if highs:
        h = highs[0].incident
        mute(plan, SuppressionReason.INHIBITED, f"High incident {h.incident_id} ({h.hazard}) is open in zone {d.zone}",
             lambda _channel: True)
    return plan


def silence_stage(plan: Plan, ctx: Admission) -> Plan:
    d = plan.decision
    if not mutable(plan):
        return plan
    hits = [s for s in ctx.silences()
            if s.starts_at <= plan.now < s.ends_at and s.matches(d.robot_id, d.zone, d.hazard)]
    if hits:
        s = hits[0]
        detail = f"silence {s.silence_id} until {s.ends_at.isoformat()} {s.comment}".strip()
        mute(plan, SuppressionReason.SILENCED, detail, lambda _channel: True)
    return plan
