"""Muting (Alertmanager's mute.go): inhibition — an open High incident mutes lower-criticality
announcements in its zone — and silences. Navigation is never muted: it is not a message, and the
robot must keep avoiding the hazard."""

from __future__ import annotations

from services.dispatcher.stages.plan import Admission, Plan, PlanKind
from shared.contracts import Channel, SuppressionReason
from shared.policy import Level

NOT_MUTABLE = frozenset({Channel.NAV})


def inhibit_stage(plan: Plan, ctx: Admission) -> Plan:
    d = plan.decision
    if not plan.routes or plan.kind is PlanKind.RESOLVED or d.criticality >= Level.HIGH:
        return plan
    own = plan.incident.incident.incident_id if plan.incident else None
    highs = [r for r in ctx.store.active_incidents(zone=d.zone, criticality=Level.HIGH)
             if r.incident.incident_id != own]
    if highs:
        h = highs[0].incident
        for channel, _ in plan.routes:
            if channel not in NOT_MUTABLE:
                plan.suppress(SuppressionReason.INHIBITED,
                              f"High incident {h.incident_id} ({h.hazard}) is open in zone {d.zone}", channel)
        plan.routes = [r for r in plan.routes if r[0] in NOT_MUTABLE]
    return plan


def silence_stage(plan: Plan, ctx: Admission) -> Plan:
    d = plan.decision
    if not plan.routes or plan.kind is PlanKind.RESOLVED:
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
