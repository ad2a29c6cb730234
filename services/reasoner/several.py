"""Several hazards in one scene: the findings, worst first, as one Assessment.

The top-level fields are the worst finding's (so every reader of a single answer keeps working),
`findings` lists each hazard with its own factors, ρ and message (the dispatcher opens an incident and
applies the policy per finding), and `message` is the one the robot speaks for all of them, led by the
worst ("Warning: fire and a person on the floor in corridor 2. Leave corridor 2 now ..."). A scene with
one hazard stays a single answer with no findings.
"""

from __future__ import annotations

from collections.abc import Sequence

from services.reasoner.messages import combined_message, message_for
from shared import policy
from shared.contracts import MAX_FINDINGS, Assessment, Finding, Hazard, Language
from shared.policy import Level


def _k(f: Finding | Assessment) -> Level:
    return policy.criticality(f.risk_score, f.criticality_level, f.time_sensitivity, f.feasibility)


def worst_first(findings: Sequence[Finding]) -> list[Finding]:
    """One finding per hazard (the more critical one of two), most critical first, then by ρ."""
    best: dict[str, Finding] = {}
    for f in findings:
        if f.hazard == Hazard.NONE:
            continue
        kept = best.get(f.hazard)
        if kept is None or (_k(f).rank, f.risk_score) > (_k(kept).rank, kept.risk_score):
            best[f.hazard] = f
    return sorted(best.values(), key=lambda f: (_k(f).rank, f.risk_score), reverse=True)[:MAX_FINDINGS]


# What the rules' words name twice for one thing, measured on the regression captions: a man lying
# unconscious is a person down *and* a bodily emergency; a knife waved at people shouting is a weapon, a
# sharp object *and* distress; people fleeing smoke are the fire's. Of such a pair the rules keep the
# worse one. And an obstruction beside another hazard is that hazard's debris (water across a floor, a
# bag in the corridor, glass on the path): never a finding of its own there. An LLM that lists both means
# both, so these apply to the rules only.
SAME_THING: tuple[frozenset[str], ...] = tuple(frozenset(pair) for pair in (
    ("person_down", "distress"), ("weapon", "sharp_object"), ("weapon", "distress"), ("sharp_object", "distress"),
    ("fire_smoke", "distress")))
SIDE_READINGS = frozenset({"obstruction"})


def distinct(findings: Sequence[Finding]) -> list[Finding]:
    """Worst first, without a finding that only renames a worse one or is its side reading."""
    kept: list[Finding] = []
    for f in worst_first(findings):
        if kept and (f.hazard in SIDE_READINGS or any(frozenset({f.hazard, k.hazard}) in SAME_THING for k in kept)):
            continue
        kept.append(f)
    return kept


def combine(findings: Sequence[Finding], zone: str, language: Language = "en",
            otherwise: Assessment | None = None) -> Assessment:
    """The findings as one Assessment: a single answer for one hazard, the combined one for several.
    `otherwise` is the answer when no finding names a hazard (a `none`)."""
    ordered = worst_first(findings)
    if not ordered:
        if otherwise is None:
            raise ValueError("no finding names a hazard, and no answer was given for that case")
        return otherwise.model_copy(update={"findings": []})
    worst = ordered[0]
    single = Assessment(**worst.model_dump())
    if len(ordered) == 1:
        return single
    message = combined_message([f.hazard for f in ordered], _k(worst), worst.message, zone, language)
    why = "; ".join(f"{f.hazard}: {f.rationale}" if f.rationale else f.hazard for f in ordered)
    return single.model_copy(update={"message": message[:600], "rationale": f"several hazards: {why}"[:1000],
                                     "findings": ordered})


def normalise_answer(answer: Assessment, zone: str, language: Language = "en") -> Assessment:
    """A model's answer with findings made coherent: the top-level answer counted as a finding too, one
    per hazard, worst first, the top level set to the worst and the message combined. An answer without
    findings (every older answer) comes back unchanged."""
    if not answer.findings:
        return answer
    candidates = [*answer.findings, *([answer.as_finding()] if answer.hazard != Hazard.NONE else [])]
    return combine(candidates, zone, language, otherwise=answer)


def localised(answer: Assessment, zone: str, language: Language) -> Assessment:
    """A local reasoner's answer in another language: each finding's template in that language (by its
    hazard and level), and the combined message made again from them."""
    if not answer.findings:
        return answer.model_copy(update={"message": message_for(answer.hazard, answer.criticality_level, zone,
                                                                language)})
    findings = [f.model_copy(update={"message": message_for(f.hazard, f.criticality_level, zone, language)})
                for f in answer.findings]
    combined = combine(findings, zone, language)
    return combined.model_copy(update={"rationale": answer.rationale})
