"""From a local reasoner's finding (hazard, level, reasons) to an `Assessment`: factors θ and ρ.

Local reasoners decide a hazard and a level; this module turns that into the paper's factors
(d, τ, φ) and a risk score inside the level's band (Eq. 8), nudged up by what raises concern
(aggression, the vulnerable, crowds) but never across a band edge. The policy does the rest.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from services.reasoner.messages import message_for
from shared.contracts import Assessment
from shared.policy import Feasibility, Level, TimeSensitivity

# Base ρ per level, and the most the band allows (Eq. 8: Low < 5 ≤ Medium < 8 ≤ High).
_BASE = {Level.LOW: 2.0, Level.MEDIUM: 6.0, Level.HIGH: 8.5}
_TOP = {Level.LOW: 4.0, Level.MEDIUM: 7.0, Level.HIGH: 10.0}
_ROBOT_CAN = {"trash", "obstruction", "spill", "none", "unattended_item"}


@dataclass
class Finding:
    hazard: str
    level: Level
    reasons: list[str] = field(default_factory=list)
    concern: int = 0  # how many concern-raising cues (each adds 0.5 to ρ inside the band)
    cue: bool = True  # False when no rule cue decided it (nothing found, or only the semantic backstop)


def factors(hazard: str, level: Level) -> tuple[TimeSensitivity, Feasibility]:
    """τ and φ for a hazard at a level: the severe ones need help now, the mild ones the robot logs."""
    if level is Level.HIGH:
        return TimeSensitivity.IMMEDIATE, Feasibility.HELP_NEEDED
    if level is Level.MEDIUM:
        return TimeSensitivity.SOON, Feasibility.POC
    return TimeSensitivity.NEAR_FUTURE, (Feasibility.ROBOT if hazard in _ROBOT_CAN else Feasibility.POC)


def to_assessment(finding: Finding, zone: str, *, reasoner: str) -> Assessment:
    level = finding.level
    if finding.hazard == "none":
        rho = 0.5
    else:
        rho = min(_BASE[level] + 0.5 * finding.concern, _TOP[level])
    tau, phi = factors(finding.hazard, level)
    why = "; ".join(finding.reasons) or "no hazard cue in the caption"
    return Assessment(
        hazard=finding.hazard,
        criticality_level=level,
        time_sensitivity=tau,
        feasibility=phi,
        risk_score=round(rho, 2),
        message=message_for(finding.hazard, level, zone),
        rationale=f"{reasoner}: {why}"[:1000],
    )
