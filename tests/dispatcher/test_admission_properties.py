"""Properties of the admission stages over random sequences of assessments (hypothesis), on a real
SQLite store: the alarm constraint and recipients hold, escalations always go out, every
announcement that does not go out says why, and one incident stays open per (robot, zone, hazard)."""

from __future__ import annotations

import tempfile
from datetime import UTC, datetime, timedelta
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from services.dispatcher.pipeline import admit
from services.dispatcher.stages.plan import Admission, Plan
from services.dispatcher.store import Store
from shared.contracts import CHANNELS_BY_RECIPIENT, Channel, Recipient
from shared.decide import make_decision
from shared.policy import Feasibility, Level, TimeSensitivity
from tests.dispatcher.conftest import assessment

ALL = frozenset(Channel)
REMOTE_OR_COORD = frozenset(CHANNELS_BY_RECIPIENT[Recipient.REMOTE] + CHANNELS_BY_RECIPIENT[Recipient.COORDINATION])

step = st.tuples(
    st.sampled_from(["spill", "weapon", "none"]),
    st.sampled_from(["z1", "z2"]),
    st.floats(min_value=0, max_value=10, allow_nan=False),
    st.sampled_from(list(Level)),
    st.sampled_from(list(TimeSensitivity)),
    st.floats(min_value=0, max_value=300, allow_nan=False),
)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(step, min_size=1, max_size=12))
def test_admission_invariants(steps: list[tuple[str, str, float, Level, TimeSensitivity, float]]) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        store = Store(Path(tmp) / "p.db")
        ctx = Admission(store, cooldown_s=120, enabled=ALL, silences=list)
        now = datetime(2026, 1, 1, tzinfo=UTC)
        for hazard, zone, rho, d, tau, dt in steps:
            now += timedelta(seconds=dt)
            if hazard == "none":
                rho, d = min(rho, 4.0), Level.LOW if d is Level.HIGH else d
            event = assessment(hazard=hazard, zone=zone, rho=rho, d=d, tau=tau, phi=Feasibility.POC)
            decision = make_decision(event)
            before = store.active_incident("r1", zone, hazard)
            plan = admit(Plan(decision, now), ctx)
            channels = {c for c, _ in plan.routes}
            if hazard == "none":
                assert channels <= {Channel.ALARM, Channel.VISUAL, Channel.NAV}
                # Every incident open in the zone is closed; the reset is filed under one of them.
                open_before = {r.incident.incident_id for r in store.active_incidents(robot_id="r1", zone=zone)}
                closed = {r.incident.incident_id for r in ([plan.incident] if plan.incident else []) + plan.resolved}
                assert closed == open_before
                assert (plan.incident is not None) == bool(open_before)
            else:
                assert plan.incident is not None
                if decision.criticality is Level.LOW:  # Eq. 12 and 13: no alarm, nearby only
                    assert Channel.ALARM not in channels and not channels & REMOTE_OR_COORD
                if before is not None and decision.criticality > before.incident.criticality:
                    assert plan.announce  # an escalation is never suppressed by the cooldown
                if plan.announce and not channels - {Channel.NAV}:
                    assert plan.suppressed  # muted: the reason is recorded
                if not plan.announce:
                    assert plan.suppressed
            with store.transaction():
                for row in ([plan.incident] if plan.incident else []) + plan.resolved:
                    store.save_incident(row)
            for h in ("spill", "weapon"):
                for z in ("z1", "z2"):
                    open_ = [r for r in store.active_incidents(robot_id="r1", zone=z) if r.incident.hazard == h]
                    assert len(open_) <= 1
        store.close()
