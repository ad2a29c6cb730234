"""Decisions and alerts → ROS 2 messages with the right fields (encoded and decoded again, as a ROS 2
node would receive them)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from services.edge_capture.ros2 import hazards
from services.edge_capture.ros2.messages import Codec
from services.edge_capture.ros2.site import SiteMap
from shared.contracts import Assessment, AssessmentEvent, Context, Decision, Feasibility, Level, Source
from shared.contracts import TimeSensitivity as Tau
from shared.decide import make_decision


def decision(hazard: str = "sharp_object", level: Level = Level.HIGH, risk: float = 8.5, zone: str = "kitchen-1",
             tau: Tau = Tau.IMMEDIATE) -> Decision:
    message = "A knife is on the floor. Keep clear." if hazard != "none" else "All clear."
    event = AssessmentEvent(
        observation_id="obs-1", robot_id="r1", context=Context(location_type="kitchen", zone=zone),
        captured_at="2026-01-01T00:00:00Z", source=Source.RULES, caption="a knife",
        assessment=Assessment(hazard=hazard, criticality_level=level, time_sensitivity=tau,
                              feasibility=Feasibility.HELP_NEEDED, risk_score=risk, message=message))
    return make_decision(event).model_copy(update={"incident_id": "inc-7"})


def round_trip(codec: Codec, message: Any) -> Any:
    return codec.decode(codec.encode(message), message.__msgtype__)


@pytest.mark.parametrize(("hazard", "level", "risk", "tau", "expected"), [
    ("trash", Level.LOW, 2.0, Tau.NEAR_FUTURE, hazards.OK),
    ("spill", Level.MEDIUM, 6.0, Tau.SOON, hazards.WARN),
    ("sharp_object", Level.HIGH, 8.5, Tau.IMMEDIATE, hazards.ERROR),
    ("none", Level.LOW, 0.0, Tau.NEAR_FUTURE, hazards.OK),
])
def test_status_level_follows_k_and_carries_the_decision(codec: Codec, hazard: str, level: Level, risk: float,
                                                          tau: Tau, expected: int) -> None:
    d = decision(hazard, level, risk, tau=tau)
    array = round_trip(codec, hazards.status(codec, d))
    assert array.__msgtype__ == "diagnostic_msgs/msg/DiagnosticArray" and len(array.status) == 1
    entry = array.status[0]
    assert entry.level == expected and entry.name == "sayso/r1/kitchen-1" and entry.hardware_id == "r1"
    values = {kv.key: kv.value for kv in entry.values}
    assert values["hazard"] == hazard and values["criticality"] == d.criticality.value
    assert values["time_sensitivity"] == tau.value and values["feasibility"] == "Help Needed"
    assert float(values["risk_score"]) == risk and values["incident_id"] == "inc-7"
    assert values["message"] == d.message and values["alarm"] == str(d.alarm).lower()
    assert entry.message == ("no hazard" if hazard == "none" else d.message)


def test_markers_for_a_zone_with_a_polygon_and_a_pose(codec: Codec, site: dict[str, Any]) -> None:
    grid = SiteMap.model_validate(site)
    array = round_trip(codec, hazards.markers(codec, grid, decision(), lifetime_s=300))
    cylinder, text, outline = array.markers
    assert {m.ns for m in array.markers} == {"sayso/kitchen-1"} and [m.id for m in array.markers] == [0, 1, 2]
    assert (cylinder.type, cylinder.action, cylinder.header.frame_id) == (hazards.CYLINDER, hazards.ADD, "map")
    assert (cylinder.pose.position.x, cylinder.pose.position.y) == (2.0, 1.0)
    assert cylinder.color.r == 1.0 and cylinder.color.g == 0.0  # High is red
    assert cylinder.lifetime.sec == 300
    assert text.type == hazards.TEXT_VIEW_FACING and text.text.startswith("HIGH sharp_object: A knife")
    assert outline.type == hazards.LINE_STRIP and [(p.x, p.y) for p in outline.points] == [
        (0.0, 0.0), (3.0, 0.0), (3.0, 2.0), (0.0, 2.0), (0.0, 0.0)]
    cleared = round_trip(codec, hazards.markers(codec, grid, decision("none", Level.LOW, 0.0), lifetime_s=300))
    assert [(m.id, m.action, m.ns) for m in cleared.markers] == [(i, hazards.DELETE, "sayso/kitchen-1")
                                                                 for i in (0, 1, 2)]
    hall = round_trip(codec, hazards.markers(codec, grid, decision(zone="hall"), lifetime_s=10))
    assert len(hall.markers) == 2  # a pose, no polygon: no outline
    assert hazards.markers(codec, grid, decision(zone="unmapped"), lifetime_s=10) is None


def test_speech_is_the_alert_text(codec: Codec) -> None:
    from shared.contracts import Character, SpeechAlert

    alert = SpeechAlert(observation_id="o", robot_id="r1", zone="z", text="Keep clear.", character=Character.URGENT,
                        tone=9, rate_wpm=200, volume=150)
    assert round_trip(codec, hazards.speech(codec, alert)).data == "Keep clear."


def test_keepout_mask_and_filter_info(codec: Codec, site: dict[str, Any]) -> None:
    grid = SiteMap.model_validate(site)
    mask = round_trip(codec, hazards.keepout_mask(codec, grid, frozenset({"kitchen-1"})))
    assert mask.__msgtype__ == "nav_msgs/msg/OccupancyGrid" and mask.header.frame_id == "map"
    assert (mask.info.width, mask.info.height, mask.info.resolution) == (20, 10, 0.5)
    assert (mask.info.origin.position.x, mask.info.origin.position.y) == (-2.0, -1.0)
    assert np.array_equal(mask.data.reshape(10, 20), grid.mask({"kitchen-1"}))
    info = round_trip(codec, hazards.filter_info(codec, grid, "/keepout_filter_mask"))
    assert (info.type, info.filter_mask_topic, info.base, info.multiplier) == (0, "/keepout_filter_mask", 0.0, 1.0)
