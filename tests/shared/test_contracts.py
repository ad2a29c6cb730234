"""The contracts reject what they must, name the field, and keep bytes out of JSON."""

from __future__ import annotations

import json
import math
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st
from pydantic import ValidationError

from shared import codec
from shared.contracts import (
    Assessment,
    AssessmentEvent,
    Context,
    Decision,
    HeatmapSummary,
    Observation,
    Source,
    known_hazards,
    utcnow,
)
from shared.decide import make_decision
from shared.ids import InvalidId, check_id

GOOD_ASSESSMENT: dict[str, Any] = {
    "hazard": "sharp_object",
    "criticality_level": "High",
    "time_sensitivity": "Immediate",
    "feasibility": "Help Needed",
    "risk_score": 9.0,
    "message": "A knife is near people in the corridor. Please step away; help is on the way.",
    "rationale": "blade near people in a public corridor",
}


def _event(**overrides: Any) -> AssessmentEvent:
    a = Assessment.model_validate({**GOOD_ASSESSMENT, **overrides})
    return AssessmentEvent(
        observation_id="obs1", robot_id="robot-1", context=Context(location_type="corridor", zone="c2"),
        captured_at=utcnow(), assessment=a, source=Source.RULES,
    )


def _error_fields(exc: ValidationError) -> set[str]:
    return {".".join(str(p) for p in e["loc"]) for e in exc.errors()}


@pytest.mark.parametrize(
    ("field", "value"),
    [("risk_score", math.nan), ("risk_score", math.inf), ("risk_score", 10.5), ("risk_score", -0.1),
     ("hazard", "laser_shark"), ("criticality_level", "Critical"), ("time_sensitivity", "Later"),
     ("feasibility", "Maybe"), ("message", ""), ("criticality_level", "low")],
)
def test_assessment_rejects_bad_values_naming_the_field(field: str, value: object) -> None:
    with pytest.raises(ValidationError) as info:
        Assessment.model_validate({**GOOD_ASSESSMENT, field: value})
    assert field in _error_fields(info.value)


def test_unknown_fields_are_errors() -> None:
    with pytest.raises(ValidationError) as info:
        Assessment.model_validate({**GOOD_ASSESSMENT, "severity": 3})
    assert "severity" in _error_fields(info.value)


def test_none_hazard_with_dangerous_score_is_a_contradiction() -> None:
    with pytest.raises(ValidationError, match="contradicts"):
        Assessment.model_validate({**GOOD_ASSESSMENT, "hazard": "none"})


def test_site_hazards_extend_the_set(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SAYSO_SITE_HAZARDS", "gas_leak, forklift")
    assert {"gas_leak", "forklift", "unknown"} <= known_hazards()
    Assessment.model_validate({**GOOD_ASSESSMENT, "hazard": "gas_leak"})


@pytest.mark.parametrize("bad", ["r/*", "$x", "a" * 65, "", "r 1", "r/1", "robot*", "**", "é"])
def test_bad_ids_never_validate(bad: str) -> None:
    with pytest.raises(InvalidId):
        check_id(bad, "robot_id")
    with pytest.raises(ValidationError) as info:
        Context(location_type="corridor", zone=bad)
    assert "zone" in _error_fields(info.value)


def test_decision_from_policy_and_policy_breaches_rejected() -> None:
    decision = make_decision(_event(risk_score=6.0))  # floor: d=High & τ=Immediate ⇒ High
    assert decision.criticality == "High" and decision.alarm and decision.tone == 8.0
    doc = decision.model_dump()
    for breach in ({"alarm": False}, {"recipients": ["nearby"]}, {"character": "inquiry"}, {"tone": 3.0},
                   {"criticality": "Low"}, {"hazard_detected": False}):
        with pytest.raises(ValidationError, match="breaks the policy"):
            Decision.model_validate({**doc, **breach})


def test_low_decision_has_no_alarm_and_only_nearby() -> None:
    d = make_decision(_event(hazard="trash", criticality_level="Low", time_sensitivity="Near Future",
                             feasibility="Robot", risk_score=2.0, message="Some trash here. Shall I report it?"))
    assert (d.criticality, d.alarm, [r.value for r in d.recipients]) == ("Low", False, ["nearby"])


def test_heatmap_box_must_be_ordered() -> None:
    with pytest.raises(ValidationError):
        HeatmapSummary(peak="center", salient_share=0.2, box={"x0": 0.6, "y0": 0.1, "x1": 0.4, "y1": 0.5})


@given(image=st.binary(min_size=0, max_size=4096), overlay=st.one_of(st.none(), st.binary(max_size=512)))
def test_codec_round_trips_blobs_byte_exact(image: bytes, overlay: bytes | None) -> None:
    obs = Observation(robot_id="r1", context=Context(location_type="lab", zone="z1"), image=image,
                      overlay_jpeg=overlay)
    payload, attachment = codec.encode(obs)
    doc = json.loads(payload)
    assert "image" not in doc and "overlay_jpeg" not in doc  # bytes never travel inside the JSON
    back = codec.decode(Observation, payload, attachment)
    assert back.image == image and back.overlay_jpeg == overlay
    assert back.observation_id == obs.observation_id


def test_codec_rejects_garbage_and_lying_blob_index() -> None:
    with pytest.raises(codec.DecodeError):
        codec.decode(Observation, b"\xff\xfe not json")
    obs = Observation(robot_id="r1", context=Context(location_type="lab", zone="z1"), image=b"abc")
    payload, attachment = codec.encode(obs)
    assert attachment is not None and attachment.endswith(b"abc")
    with pytest.raises(codec.DecodeError, match="outside"):
        codec.decode(Observation, payload, attachment[:-1])  # the header claims 3 bytes, 2 remain
    with pytest.raises(codec.DecodeError, match="malformed"):
        codec.decode(Observation, payload, b"a")
    header = b'[["robot_id",3]]'
    with pytest.raises(codec.DecodeError, match="not a binary field"):
        codec.decode(Observation, payload, len(header).to_bytes(4, "big") + header + b"abc")
    doc = json.loads(payload)
    doc["robot_id"] = "r/*"
    with pytest.raises(codec.DecodeError, match="robot_id"):
        codec.decode(Observation, json.dumps(doc).encode(), attachment)
