"""Incidents in time: the escalate stage raises a decision one level when the incident it joins has
stayed past its hazard's window or is worsening (`TimeRules.why_escalate`), through the policy
(`shared.decide.escalated_decision`: Eq. 10-13 hold for the escalated decision), before the incident
stage — which then announces it like any escalation, cooldown or not. The sighting stage, after the
incident stage, remembers each observation folded into the incident (when, ρ, k, people)."""

from __future__ import annotations

from services.dispatcher.stages.plan import Admission, Plan, PlanKind
from shared.contracts import MAX_SIGHTINGS, UNKNOWN_HAZARD, Hazard, Sighting, Source
from shared.decide import escalated_decision
from shared.policy import Level


def escalate_stage(plan: Plan, ctx: Admission) -> Plan:
    d = plan.decision
    if (ctx.rules is None or d.hazard in (Hazard.NONE, UNKNOWN_HAZARD) or d.source is Source.FALLBACK
            or plan.late_after is not None):
        return plan
    row = ctx.store.active_incident(d.robot_id, d.zone, d.hazard)
    if row is None or plan.announced_by_triage == row.incident.incident_id:
        return plan
    inc = row.incident
    if inc.sightings and inc.sightings[-1].observation_id == d.observation_id:
        return plan  # the same observation again (a final answer after its triage): not a new sighting
    base = max(d.criticality, inc.criticality)
    if base >= Level.HIGH:
        return plan
    why = ctx.rules.why_escalate(inc, d, plan.now)
    if why is not None:
        plan.decision = escalated_decision(d, base, why)
        plan.escalated_by_time = True
    return plan


def sighting_stage(plan: Plan, ctx: Admission) -> Plan:
    if plan.incident is None or plan.kind is PlanKind.RESOLVED or plan.confirms_triage:
        return plan
    d, inc = plan.decision, plan.incident.incident
    if inc.sightings and inc.sightings[-1].observation_id == d.observation_id:
        return plan
    inc.sightings = [*inc.sightings, Sighting(
        at=plan.now, observation_id=d.observation_id, criticality=d.criticality, risk_score=d.risk_score,
        people_count=d.people_count, vulnerable_present=d.vulnerable_present)][-MAX_SIGHTINGS:]
    inc.sighting_count += 1
    if inc.first_seen_at is None:
        inc.first_seen_at = plan.now
    if plan.escalated_by_time:
        inc.escalated_at = plan.now
    return plan
