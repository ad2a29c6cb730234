"""The ask stage: where someone may be hurt or the robot is unsure, its spoken message is a question it
listens for ("Are you all right? Say yes or help."). The announcement's history entry says it asked, so a
reply (`POST /v1/incidents/{id}/reply`, `sayso/<robot>/reply`) and the silence after it
(`SAYSO_REPLY_TIMEOUT_S`) can change the incident (`replies.py`)."""

from __future__ import annotations

from services.dispatcher.locale import words
from services.dispatcher.stages.plan import Admission, Plan, PlanKind
from shared.contracts import Channel, Decision, Hazard
from shared.policy import Level

PERSON_HAZARDS = frozenset({Hazard.PERSON_DOWN.value, Hazard.DISTRESS.value})


def asks(d: Decision) -> bool:
    """A Low inquiry, or a possible (Medium) person down or in distress. A High is an instruction: what a
    reply says can never lower it."""
    return d.criticality is Level.LOW or (d.criticality is Level.MEDIUM and d.hazard in PERSON_HAZARDS)


def ask_stage(plan: Plan, ctx: Admission) -> Plan:
    d = plan.decision
    if plan.kind is PlanKind.RESOLVED or not plan.announce or plan.entry is None or not asks(d):
        return plan
    if not any(ch is Channel.SPEECH for ch, _ in plan.routes):
        return plan  # the loudspeaker is muted (silenced, inhibited): nobody was asked
    if "?" not in d.message and "¿" not in d.message:
        d.message = f"{d.message} {words(d.language).question}"[:600]
        plan.entry.message = d.message[:600]
    plan.entry.asked = True
    return plan
