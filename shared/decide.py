"""Assessment → Decision: the policy applied to what a reasoner proposed. Pure.

Both the reasoner (to answer `POST /v1/assessments` synchronously) and the dispatcher (which owns
delivery) build decisions here, so the two can never disagree. A scene with several hazards gets the
policy once per finding (each its own k, γ, χ, alarm and recipients); the decision's top-level fields
are the worst finding's.
"""

from __future__ import annotations

from shared import policy
from shared.contracts import AssessmentEvent, DecidedFinding, Decision, Finding, Hazard, Latency, Source, utcnow
from shared.policy import Level


def decide_finding(f: Finding) -> DecidedFinding:
    """Eq. 8-13 for one finding of a scene."""
    outcome = policy.decide(f.risk_score, f.criticality_level, f.time_sensitivity, f.feasibility)
    return DecidedFinding(
        hazard=f.hazard, criticality_level=f.criticality_level, time_sensitivity=f.time_sensitivity,
        feasibility=f.feasibility, risk_score=f.risk_score, criticality=outcome.criticality, tone=outcome.tone,
        character=outcome.character, alarm=outcome.alarm, recipients=outcome.recipients, message=f.message,
        rationale=f.rationale,
    )


def make_decision(
    event: AssessmentEvent,
    *,
    source: Source | None = None,
    latency: Latency | None = None,
    incident_id: str | None = None,
) -> Decision:
    """The decision document for an assessment. `source` overrides (e.g. `fallback`)."""
    a = event.assessment
    outcome = policy.decide(a.risk_score, a.criticality_level, a.time_sensitivity, a.feasibility)
    return Decision(
        observation_id=event.observation_id,
        robot_id=event.robot_id,
        zone=event.context.zone,
        location_type=event.context.location_type,
        people_count=event.context.people_count,
        vulnerable_present=event.context.vulnerable_present,
        hazard=a.hazard,
        hazard_detected=a.hazard != Hazard.NONE,
        criticality_level=a.criticality_level,
        time_sensitivity=a.time_sensitivity,
        feasibility=a.feasibility,
        risk_score=a.risk_score,
        criticality=outcome.criticality,
        tone=outcome.tone,
        character=outcome.character,
        alarm=outcome.alarm,
        recipients=outcome.recipients,
        message=a.message,
        rationale=a.rationale,
        source=source or event.source,
        latency=(latency or event.latency).with_total(),
        captured_at=event.captured_at,
        decided_at=utcnow(),
        incident_id=incident_id,
        images_sent=list(event.images_sent),
        findings=[decide_finding(f) for f in a.findings] if len(a.findings) > 1 else [],
        language=event.language,
    )


def finding_decision(decision: Decision, finding: DecidedFinding) -> Decision:
    """One finding of a decision as a decision of its own (for its incident, its mail, its CAP): the
    finding's hazard, factors, policy and message, everything else as the decision's."""
    return decision.model_copy(update={
        "hazard": finding.hazard, "hazard_detected": True, "criticality_level": finding.criticality_level,
        "time_sensitivity": finding.time_sensitivity, "feasibility": finding.feasibility,
        "risk_score": finding.risk_score, "criticality": finding.criticality, "tone": finding.tone,
        "character": finding.character, "alarm": finding.alarm, "recipients": list(finding.recipients),
        "message": finding.message, "rationale": finding.rationale, "incident_id": finding.incident_id,
        "findings": [], "delivery_ids": [], "suppressed": [],
    }, deep=True)


def escalated_decision(decision: Decision, base: Level, why: str) -> Decision:
    """The decision raised one level above `base` (an incident that stays or worsens), its tone,
    character, alarm and recipients from the policy for the new level (Eq. 10-13), and `why` leading
    the rationale. Validated again, so the result cannot break the policy."""
    k = policy.one_level_up(max(base, decision.criticality))
    outcome = policy.outcome_for(k, decision.risk_score)
    rationale = f"{why}; {decision.rationale}" if decision.rationale else why
    return Decision.model_validate({
        **decision.model_dump(), "criticality": outcome.criticality, "tone": outcome.tone,
        "character": outcome.character, "alarm": outcome.alarm, "recipients": outcome.recipients,
        "rationale": rationale[:1000]})
