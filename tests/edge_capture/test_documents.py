"""Observation documents from the decisions and deliveries the bus brings (real contracts, no bus)."""

from __future__ import annotations

from datetime import timedelta

import pytest

from services.edge_capture.documents import DocumentStore
from shared.contracts import (
    UNKNOWN_HAZARD,
    Assessment,
    AssessmentEvent,
    Channel,
    Context,
    Delivery,
    DeliveryStatus,
    Latency,
    Observation,
    Recipient,
    Source,
)
from shared.decide import make_decision
from shared.policy import Feasibility, Level, TimeSensitivity


def _fallback(obs: Observation) -> AssessmentEvent:
    return AssessmentEvent(
        observation_id=obs.observation_id, robot_id=obs.robot_id, context=obs.context,
        captured_at=obs.captured_at,
        assessment=Assessment(hazard=UNKNOWN_HAZARD, criticality_level=Level.MEDIUM,
                              time_sensitivity=TimeSensitivity.SOON, feasibility=Feasibility.POC, risk_score=6.0,
                              message="Sayso could not assess in time what the robot sees here.",
                              rationale="T_max fallback"),
        source=Source.FALLBACK, latency=obs.latency,
    )


async def test_fallback_document_total_is_the_wait_plus_comm() -> None:
    """A T_max fallback's decision total is the time since capture (≈ T_max), not its few stages; the
    document adds T_comm to that total instead of re-summing the stages."""
    store = DocumentStore()
    obs = Observation(robot_id="r1", context=Context(location_type="corridor", zone="z1"),
                      latency=Latency(camera_s=0.01, heatmap_s=0.005))
    store.add(obs)
    decision = make_decision(_fallback(obs), source=Source.FALLBACK)
    decision.latency = decision.latency.model_copy(update={"total_s": 3.0})  # what the dispatcher reports
    await store.on_decision(decision)
    entry = store.get(obs.observation_id)
    assert entry is not None
    assert entry.document().latency.total_s == 3.0
    stored = decision.decided_at
    await store.on_delivery(Delivery(observation_id=obs.observation_id, channel=Channel.SPEECH,
                                     recipient=Recipient.NEARBY, status=DeliveryStatus.DELIVERED, attempts=1,
                                     idempotency_key="k1", created_at=stored,
                                     updated_at=stored + timedelta(seconds=0.2)))
    latency = entry.document().latency
    assert latency.comm_s == pytest.approx(0.2)
    assert latency.total_s == pytest.approx(3.2)
    assert latency.camera_s == 0.01
