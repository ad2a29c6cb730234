"""What the T_max fallback says when no assessment came in time (the paper's "conservative
pre-formulated alert"): the held triage if there is one; else the last known k for the robot and
zone; else a Medium "could not assess in time". Fixed wording in each language (`data/locale.yaml`),
so its speech is rendered once at start-up, in every form the honesty stage can give it and in every
language a zone speaks, and the fallback never waits for synthesis."""

from __future__ import annotations

from services.dispatcher.locale import words
from services.dispatcher.records import Watch
from services.dispatcher.stages.honesty import honest_message
from services.dispatcher.store import Store
from shared.contracts import UNKNOWN_HAZARD, Assessment, AssessmentEvent, Language, Source
from shared.languages import INFO
from shared.policy import Feasibility, Level, TimeSensitivity

# ρ used for a fallback built from "the last known k" (inside that k's band of Eq. 8).
RISK_FOR_LEVEL = {Level.LOW: 4.0, Level.MEDIUM: 6.0, Level.HIGH: 8.0}
UNKNOWN_MESSAGE = words("en").fallback_unknown
LAST_KNOWN_MESSAGE = words("en").fallback_last_known


def last_known_message(level: Level, language: Language = "en") -> str:
    w = words(language)
    return w.fallback_last_known.format(level=w.level(level))


def fallback_phrases(languages: list[Language] | None = None) -> list[tuple[str, float]]:
    """(text, tone) of every pre-formulated fallback alert as it can be spoken: each base phrase with
    each sentence the honesty stage may add; tone = γ of its decision (Eq. 10)."""
    return [(text, tone) for text, tone, _ in spoken_phrases(languages or ["en"])]


def spoken_phrases(languages: list[Language]) -> list[tuple[str, float, str | None]]:
    """(text, tone, espeak-ng voice) of the fallback's phrases in each language (None: the configured voice)."""
    phrases: list[tuple[str, float, str | None]] = []
    for language in languages:
        voice = None if language == "en" else INFO[language].voice
        bases = [(words(language).fallback_unknown, Level.MEDIUM)] + \
            [(last_known_message(k, language), k) for k in Level]
        for text, level in bases:
            for remote in (False, True):
                for coordination in (False, True):
                    spoken = honest_message(text, remote=remote, coordination=coordination, level=level,
                                            language=language)
                    if (spoken, RISK_FOR_LEVEL[level], voice) not in phrases:
                        phrases.append((spoken, RISK_FOR_LEVEL[level], voice))
    return phrases


def fallback_event(watch: Watch, store: Store, language: Language = "en") -> tuple[AssessmentEvent, str]:
    """The assessment the fallback decision is made from, and the reason label of its metric."""
    if watch.triage is not None:
        return watch.triage, "triage"
    last = store.last_hazard_decision(watch.robot_id, watch.zone)
    if last is not None:
        level, reason = last.criticality, "last_known"
        message = last_known_message(level, language)
        rationale = (f"T_max fallback: no assessment in time; last known k in zone {watch.zone} was "
                     f"{last.criticality.value} ({last.hazard})")
    else:
        level, reason = Level.MEDIUM, "unknown"
        message = words(language).fallback_unknown
        rationale = "T_max fallback: no assessment in time and nothing known about this zone"
    event = AssessmentEvent(
        observation_id=watch.observation_id, robot_id=watch.robot_id, context=watch.context,
        captured_at=watch.captured_at,
        assessment=Assessment(hazard=UNKNOWN_HAZARD, criticality_level=level, time_sensitivity=TimeSensitivity.SOON,
                              feasibility=Feasibility.POC, risk_score=RISK_FOR_LEVEL[level], message=message,
                              rationale=rationale),
        source=Source.FALLBACK, caption=watch.caption, latency=watch.latency, language=language,
    )
    return event, reason
