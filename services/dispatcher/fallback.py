"""What the T_max fallback says when no assessment came in time (the paper's "conservative
pre-formulated alert"): the held triage if there is one; else the last known k for the robot and
zone; else a Medium "could not assess in time". Fixed wording, so its speech is rendered once at
start-up, in every form the honesty stage can give it, and the fallback never waits for synthesis."""

from __future__ import annotations

from services.dispatcher.records import Watch
from services.dispatcher.stages.honesty import honest_message
from services.dispatcher.store import Store
from shared.contracts import UNKNOWN_HAZARD, Assessment, AssessmentEvent, Source
from shared.policy import Feasibility, Level, TimeSensitivity

# ρ used for a fallback built from "the last known k" (inside that k's band of Eq. 8).
RISK_FOR_LEVEL = {Level.LOW: 4.0, Level.MEDIUM: 6.0, Level.HIGH: 8.0}
UNKNOWN_MESSAGE = "Sayso could not assess in time what the robot sees here. Please check this area."
LAST_KNOWN_MESSAGE = (
    "Sayso could not assess this scene in time. The last alert here was {level}. Please check this area."
)


def fallback_phrases() -> list[tuple[str, float]]:
    """(text, tone) of every pre-formulated fallback alert as it can be spoken: each base phrase with
    each sentence the honesty stage may add; tone = γ of its decision (Eq. 10)."""
    bases = [(UNKNOWN_MESSAGE, Level.MEDIUM)] + [(LAST_KNOWN_MESSAGE.format(level=k.value), k) for k in Level]
    phrases: list[tuple[str, float]] = []
    for text, level in bases:
        for remote in (False, True):
            for coordination in (False, True):
                spoken = honest_message(text, remote=remote, coordination=coordination, level=level)
                if (spoken, RISK_FOR_LEVEL[level]) not in phrases:
                    phrases.append((spoken, RISK_FOR_LEVEL[level]))
    return phrases


def fallback_event(watch: Watch, store: Store) -> tuple[AssessmentEvent, str]:
    """The assessment the fallback decision is made from, and the reason label of its metric."""
    if watch.triage is not None:
        return watch.triage, "triage"
    last = store.last_hazard_decision(watch.robot_id, watch.zone)
    if last is not None:
        level, reason = last.criticality, "last_known"
        message = LAST_KNOWN_MESSAGE.format(level=level.value)
        rationale = (f"T_max fallback: no assessment in time; last known k in zone {watch.zone} was "
                     f"{last.criticality.value} ({last.hazard})")
    else:
        level, reason = Level.MEDIUM, "unknown"
        message = UNKNOWN_MESSAGE
        rationale = "T_max fallback: no assessment in time and nothing known about this zone"
    event = AssessmentEvent(
        observation_id=watch.observation_id, robot_id=watch.robot_id, context=watch.context,
        captured_at=watch.captured_at,
        assessment=Assessment(hazard=UNKNOWN_HAZARD, criticality_level=level, time_sensitivity=TimeSensitivity.SOON,
                              feasibility=Feasibility.POC, risk_score=RISK_FOR_LEVEL[level], message=message,
                              rationale=rationale),
        source=Source.FALLBACK, caption=watch.caption, latency=watch.latency,
    )
    return event, reason
