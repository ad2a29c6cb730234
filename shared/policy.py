"""The policy: the paper's Eq. 8, 10, 11, 12, 13 and the safety floor. Pure, deterministic, no I/O.

Never delegated to a model. A reasoner proposes ρ and θ = (d, τ, φ); everything that decides how
loudly and to whom the robot speaks is computed here.

    k  = band(ρ)                      Eq. 8   ρ < 5 Low, 5 ≤ ρ < 8 Medium, ρ ≥ 8 High
    k' = max(k, floor(d, τ, φ))       safety floor: factors raise k, never lower it
    γ  = clamp(ρ, band of k')         Eq. 10
    χ  = inquiry | alert | urgent     Eq. 11
    alarm ⇔ k' ∈ {Medium, High}       Eq. 12
    r  = nearby (+remote (+coordination))   Eq. 13

An incident that stays or worsens (docs/incidents.md) is raised one level by `one_level_up`, and the
escalated decision's γ, χ, alarm and r come from `outcome_for` like any other: Eq. 10-13 hold for it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum
from functools import total_ordering


@total_ordering
class Level(StrEnum):
    """Criticality: used both for d_t (criticality level) and k_t (criticality). Ordered."""

    LOW = "Low"
    MEDIUM = "Medium"
    HIGH = "High"

    @property
    def rank(self) -> int:
        return _RANK[self]

    def __lt__(self, other: object) -> bool:
        if not isinstance(other, Level):
            return NotImplemented
        return self.rank < other.rank

    # StrEnum inherits str's comparisons; make <=, >, >= follow rank too.
    def __le__(self, other: object) -> bool:
        if not isinstance(other, Level):
            return NotImplemented
        return self.rank <= other.rank

    def __gt__(self, other: object) -> bool:
        if not isinstance(other, Level):
            return NotImplemented
        return self.rank > other.rank

    def __ge__(self, other: object) -> bool:
        if not isinstance(other, Level):
            return NotImplemented
        return self.rank >= other.rank

    __hash__ = StrEnum.__hash__


_RANK = {Level.LOW: 0, Level.MEDIUM: 1, Level.HIGH: 2}


class TimeSensitivity(StrEnum):
    IMMEDIATE = "Immediate"
    SOON = "Soon"
    NEAR_FUTURE = "Near Future"


class Feasibility(StrEnum):
    ROBOT = "Robot"
    POC = "PoC"
    HELP_NEEDED = "Help Needed"


class Character(StrEnum):
    INQUIRY = "inquiry"
    ALERT = "alert"
    URGENT = "urgent"


class Recipient(StrEnum):
    NEARBY = "nearby"
    REMOTE = "remote"
    COORDINATION = "coordination"


class InvalidRiskScore(ValueError):
    """ρ outside [0, 10], NaN or infinite: invalid model output, never clamped silently."""


# Band edges of Eq. 8 (closed at the lower edge) and the tone bands of Eq. 10.
MEDIUM_FROM = 5.0
HIGH_FROM = 8.0
TONE_BANDS: dict[Level, tuple[float, float]] = {
    Level.LOW: (0.0, 4.0),
    Level.MEDIUM: (5.0, 7.0),
    Level.HIGH: (8.0, 10.0),
}
CHARACTER: dict[Level, Character] = {
    Level.LOW: Character.INQUIRY,
    Level.MEDIUM: Character.ALERT,
    Level.HIGH: Character.URGENT,
}
RECIPIENTS: dict[Level, tuple[Recipient, ...]] = {
    Level.LOW: (Recipient.NEARBY,),
    Level.MEDIUM: (Recipient.NEARBY, Recipient.REMOTE),
    Level.HIGH: (Recipient.NEARBY, Recipient.REMOTE, Recipient.COORDINATION),
}

# The safety floor, in one table: (d, τ) → the least k these factors allow. None is a wildcard.
# Rows are checked in order and the highest matching floor wins. Factors only ever raise k.
SAFETY_FLOOR: tuple[tuple[Level | None, TimeSensitivity | None, Feasibility | None, Level], ...] = (
    (Level.HIGH, TimeSensitivity.IMMEDIATE, None, Level.HIGH),  # severe and happening now
    (Level.HIGH, None, None, Level.MEDIUM),  # severe: never a silent Low
    (Level.MEDIUM, TimeSensitivity.IMMEDIATE, Feasibility.HELP_NEEDED, Level.MEDIUM),
)


def check_risk(rho: float) -> float:
    """Return ρ if it is a valid score, else raise InvalidRiskScore saying why."""
    if isinstance(rho, bool) or not isinstance(rho, int | float):
        raise InvalidRiskScore(f"risk_score must be a number, got {type(rho).__name__}")
    if math.isnan(rho) or math.isinf(rho):
        raise InvalidRiskScore(f"risk_score must be finite, got {rho}")
    if not 0.0 <= rho <= 10.0:
        raise InvalidRiskScore(f"risk_score must lie in [0, 10], got {rho}")
    return float(rho)


def criticality_from_risk(rho: float) -> Level:
    """Eq. 8, bands closed at their lower edge."""
    rho = check_risk(rho)
    if rho >= HIGH_FROM:
        return Level.HIGH
    if rho >= MEDIUM_FROM:
        return Level.MEDIUM
    return Level.LOW


def floor_for(d: Level, tau: TimeSensitivity, phi: Feasibility) -> Level:
    """The least criticality the factors θ = (d, τ, φ) allow (the safety floor table)."""
    floor = Level.LOW
    for row_d, row_tau, row_phi, least in SAFETY_FLOOR:
        if (
            (row_d is None or row_d == d)
            and (row_tau is None or row_tau == tau)
            and (row_phi is None or row_phi == phi)
        ):
            floor = max(floor, least)
    return floor


def criticality(rho: float, d: Level, tau: TimeSensitivity, phi: Feasibility) -> Level:
    """k: the band of ρ, raised (never lowered) by the safety floor."""
    return max(criticality_from_risk(rho), floor_for(d, tau, phi))


def tone(rho: float, k: Level) -> float:
    """Eq. 10: γ = ρ clamped into the band of the final k."""
    low, high = TONE_BANDS[k]
    return min(max(check_risk(rho), low), high)


def tone_in_band(gamma: float, k: Level) -> bool:
    low, high = TONE_BANDS[k]
    return low <= gamma <= high


def character(k: Level) -> Character:
    """Eq. 11."""
    return CHARACTER[k]


def alarm(k: Level) -> bool:
    """Eq. 12: true exactly when k ∈ {Medium, High}."""
    return k >= Level.MEDIUM


def recipients(k: Level) -> list[Recipient]:
    """Eq. 13, in the order nearby, remote, coordination."""
    return list(RECIPIENTS[k])


@dataclass(frozen=True)
class Outcome:
    """Everything the policy derives from an assessment."""

    criticality: Level
    tone: float
    character: Character
    alarm: bool
    recipients: list[Recipient]


def one_level_up(k: Level) -> Level:
    """The next level (an incident that stays or worsens); High stays High."""
    return {Level.LOW: Level.MEDIUM, Level.MEDIUM: Level.HIGH, Level.HIGH: Level.HIGH}[k]


def outcome_for(k: Level, rho: float) -> Outcome:
    """The communication tuple for a final criticality k and score ρ."""
    return Outcome(
        criticality=k,
        tone=tone(rho, k),
        character=character(k),
        alarm=alarm(k),
        recipients=recipients(k),
    )


def decide(rho: float, d: Level, tau: TimeSensitivity, phi: Feasibility) -> Outcome:
    """ρ and θ → k, γ, χ, alarm, r. The one entry point services use."""
    return outcome_for(criticality(rho, d, tau, phi), rho)
