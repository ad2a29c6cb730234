"""Invariants of the policy (Eq. 8, 10-13 and the safety floor), property-based."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from shared import policy
from shared.policy import Character, Feasibility, InvalidRiskScore, Level, Recipient, TimeSensitivity

rho = st.floats(min_value=0.0, max_value=10.0, allow_nan=False, allow_infinity=False)
levels = st.sampled_from(list(Level))
taus = st.sampled_from(list(TimeSensitivity))
phis = st.sampled_from(list(Feasibility))


@pytest.mark.parametrize(
    ("score", "band"),
    [(0.0, Level.LOW), (4.0, Level.LOW), (4.999, Level.LOW), (5.0, Level.MEDIUM), (7.0, Level.MEDIUM),
     (7.999, Level.MEDIUM), (8.0, Level.HIGH), (10.0, Level.HIGH)],
)
def test_bands_are_closed_at_their_lower_edge(score: float, band: Level) -> None:
    assert policy.criticality_from_risk(score) is band


@given(r=rho, d=levels, tau=taus, phi=phis)
def test_alarm_iff_medium_or_high(r: float, d: Level, tau: TimeSensitivity, phi: Feasibility) -> None:
    out = policy.decide(r, d, tau, phi)
    assert out.alarm == (out.criticality in (Level.MEDIUM, Level.HIGH))


@given(r=rho, d=levels, tau=taus, phi=phis)
def test_recipients_and_character_follow_k(r: float, d: Level, tau: TimeSensitivity, phi: Feasibility) -> None:
    out = policy.decide(r, d, tau, phi)
    expected = {
        Level.LOW: ([Recipient.NEARBY], Character.INQUIRY),
        Level.MEDIUM: ([Recipient.NEARBY, Recipient.REMOTE], Character.ALERT),
        Level.HIGH: ([Recipient.NEARBY, Recipient.REMOTE, Recipient.COORDINATION], Character.URGENT),
    }[out.criticality]
    assert (out.recipients, out.character) == expected


@given(r=rho, d=levels, tau=taus, phi=phis)
def test_tone_lies_in_the_band_of_k(r: float, d: Level, tau: TimeSensitivity, phi: Feasibility) -> None:
    out = policy.decide(r, d, tau, phi)
    low, high = policy.TONE_BANDS[out.criticality]
    assert low <= out.tone <= high
    if low <= r <= high:
        assert out.tone == r  # γ = ρ whenever ρ already sits in the band


@given(a=rho, b=rho)
def test_k_is_monotonic_in_rho(a: float, b: float) -> None:
    lo, hi = sorted((a, b))
    assert policy.criticality_from_risk(lo) <= policy.criticality_from_risk(hi)


@given(r=rho, d=levels, tau=taus, phi=phis)
def test_floor_never_lowers_k(r: float, d: Level, tau: TimeSensitivity, phi: Feasibility) -> None:
    assert policy.criticality(r, d, tau, phi) >= policy.criticality_from_risk(r)


@given(r=rho, phi=phis)
def test_required_floor_rows(r: float, phi: Feasibility) -> None:
    assert policy.criticality(r, Level.HIGH, TimeSensitivity.IMMEDIATE, phi) is Level.HIGH
    for tau in TimeSensitivity:
        assert policy.criticality(r, Level.HIGH, tau, phi) >= Level.MEDIUM


@given(
    bad=st.one_of(
        st.floats(max_value=-1e-9, allow_nan=False, allow_infinity=False),
        st.floats(min_value=10.000001, allow_nan=False, allow_infinity=False),
        st.sampled_from([math.nan, math.inf, -math.inf]),
    )
)
def test_invalid_rho_is_rejected_never_clamped(bad: float) -> None:
    with pytest.raises(InvalidRiskScore):
        policy.criticality_from_risk(bad)
    with pytest.raises(InvalidRiskScore):
        policy.tone(bad, Level.LOW)


def test_non_numbers_are_rejected() -> None:
    for bad in (True, "7", None):
        with pytest.raises(InvalidRiskScore):
            policy.check_risk(bad)  # type: ignore[arg-type]


def test_levels_order_by_severity_not_alphabet() -> None:
    assert Level.LOW < Level.MEDIUM < Level.HIGH
    assert max(Level.HIGH, Level.LOW) is Level.HIGH
    assert sorted([Level.HIGH, Level.LOW, Level.MEDIUM]) == [Level.LOW, Level.MEDIUM, Level.HIGH]


def test_kitchen_knife_and_corridor_knife_of_the_paper() -> None:
    kitchen = policy.decide(2.0, Level.LOW, TimeSensitivity.NEAR_FUTURE, Feasibility.ROBOT)
    corridor = policy.decide(9.0, Level.HIGH, TimeSensitivity.IMMEDIATE, Feasibility.HELP_NEEDED)
    assert (kitchen.criticality, kitchen.alarm, kitchen.character) == (Level.LOW, False, Character.INQUIRY)
    assert (corridor.criticality, corridor.alarm, corridor.character) == (Level.HIGH, True, Character.URGENT)
