"""Assessment → Decision: the policy applied to what a reasoner proposed. Pure.

Both the reasoner (to answer `POST /v1/assessments` synchronously) and the dispatcher (which owns
delivery) build decisions here, so the two can never disagree.
"""

from __future__ import annotations

from shared import policy
from shared.contracts import AssessmentEvent, Decision, Hazard, Latency, Source, utcnow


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
    )
