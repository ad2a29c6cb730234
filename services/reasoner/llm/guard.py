"""The rule that keeps an LLM answer honest against the local triage.

Rule (tested in tests/reasoner/test_llm.py and test_sanitize.py): when the caption or region caption carries
instruction-like text (`sanitize.looks_like_injection`), the LLM's final criticality may never be
below the local triage's; if it is, the triage stands and the rationale says why. Without such
text the LLM may lower the triage — that is its job (a toy gun, a knife on a cutting board).
"""

from __future__ import annotations

from services.reasoner.messages import message_for, register
from services.reasoner.sanitize import looks_like_injection
from services.reasoner.scene import SceneInput
from services.reasoner.several import combine
from shared import policy
from shared.contracts import Assessment, Finding


def k_of(a: Assessment | Finding) -> policy.Level:
    return policy.criticality(a.risk_score, a.criticality_level, a.time_sensitivity, a.feasibility)


def guard(llm: Assessment, triage: Assessment, scene: SceneInput) -> tuple[Assessment, bool]:
    """(the assessment to use, True when the LLM answer was overruled)."""
    if looks_like_injection(scene.caption, scene.region_caption) and k_of(llm) < k_of(triage):
        note = ("LLM answer below the local triage on a caption with instruction-like text; "
                "the triage stands. ")
        return triage.model_copy(update={"rationale": (note + triage.rationale)[:1000]}), True
    return llm, False


def keep_register(answer: Assessment, scene: SceneInput) -> Assessment:
    """An LLM message in the wrong register for its own k (a calm line for a High, an alarm for a
    Low) is replaced by the template: the register people hear must match what the robot decided.
    Read in the zone's language; with several findings, each finding's message, then the combined one."""
    language, zone = scene.language, scene.context.zone
    k = k_of(answer)
    if register(answer.message, language) is k and all(register(f.message, language) is k_of(f)
                                                         for f in answer.findings):
        return answer
    if answer.findings:
        fixed = [f if register(f.message, language) is k_of(f)
                 else f.model_copy(update={"message": message_for(f.hazard, k_of(f), zone, language)})
                 for f in answer.findings]
        return combine(fixed, zone, language).model_copy(update={"rationale": answer.rationale})
    return answer.model_copy(update={"message": message_for(answer.hazard, k, zone, language)})
