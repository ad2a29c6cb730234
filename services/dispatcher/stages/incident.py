"""The incident stage: one incident per (robot, zone, hazard) — new, update or resolved — with the
cooldown, escalation, acknowledgement and late-assessment rules that decide whether it is announced;
and the supersede stage, which closes the T_max fallback's placeholder when the real answer comes."""

from __future__ import annotations

from services.dispatcher.records import IncidentRow, Note
from services.dispatcher.stages.oncall import stop_chains
from services.dispatcher.stages.plan import Admission, Plan, PlanKind, event_of
from shared.contracts import UNKNOWN_HAZARD, Channel, Hazard, Incident, IncidentState, Recipient, SuppressionReason
from shared.ids import new_id


def incident_stage(plan: Plan, ctx: Admission) -> Plan:
    """One incident per (robot, zone, hazard); cooldown folds repeats; an escalation always goes out."""
    d = plan.decision
    if d.hazard == Hazard.NONE:
        return _zone_clear(plan, ctx)

    existing = ctx.store.active_incident(d.robot_id, d.zone, d.hazard)
    if existing is None:
        inc = Incident(incident_id=new_id(), robot_id=d.robot_id, zone=d.zone, hazard=d.hazard,
                       criticality=d.criticality, state=IncidentState.OPEN, opened_at=plan.now,
                       updated_at=plan.now)
        plan.incident = IncidentRow(inc, plan.now, plan.now, 0)
        plan.kind = PlanKind.NEW
        if plan.late_after is not None and d.criticality <= plan.late_after:
            plan.announce = False
            plan.suppress(SuppressionReason.COOLDOWN, f"late assessment after the T_max fallback "
                          f"({plan.late_after.value}); not an escalation, recorded only")
        plan.entry = event_of(plan, PlanKind.NEW, plan.announce)
        inc.history.append(plan.entry)
        return plan

    row = existing
    inc = row.incident
    plan.incident, plan.kind = row, PlanKind.UPDATE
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
    plan.entry = event_of(plan, PlanKind.UPDATE, plan.announce)
    inc.history.append(plan.entry)
    return plan


def _zone_clear(plan: Plan, ctx: Admission) -> Plan:
    """Algorithm 1's else branch: the zone is clear, close what is open there and reset its alarm."""
    d = plan.decision
    plan.kind, plan.announce, plan.note = PlanKind.RESOLVED, False, Note.RESET
    closed = ctx.store.active_incidents(robot_id=d.robot_id, zone=d.zone)
    for row in closed:
        row.incident.state = IncidentState.RESOLVED
        row.incident.updated_at = plan.now
        row.last_seen_at = plan.now
        row.incident.history.append(event_of(plan, PlanKind.RESOLVED, True, f"zone {d.zone} reports no hazard"))
        stop_chains(row.incident, "resolved")
    plan.cleared = [r.incident.incident_id for r in closed]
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


def supersede_stage(plan: Plan, ctx: Admission) -> Plan:
    """A late assessment replaces the T_max fallback's placeholder (`unknown`) incident: resolve it."""
    if plan.supersede is None or plan.incident is None or plan.supersede == plan.incident.incident.incident_id:
        return plan
    old = ctx.store.incident(plan.supersede)
    if old is None or old.incident.hazard != UNKNOWN_HAZARD or old.incident.state is IncidentState.RESOLVED:
        return plan
    old.incident.state, old.incident.updated_at = IncidentState.RESOLVED, plan.now
    old.incident.history.append(event_of(plan, PlanKind.RESOLVED, False,
                                         f"superseded by the late assessment: {plan.decision.hazard}"))
    plan.resolved.append(old)
    return plan
