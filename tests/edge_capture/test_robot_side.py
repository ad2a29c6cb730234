"""The robot side: the edge serves and acknowledges the nearby channels and shows their state."""

from __future__ import annotations

from datetime import timedelta

import pytest

from shared.bus import NotAcknowledged
from shared.contracts import AlarmState, Character, Level, NavHazard, SpeechAlert, VisualAlert, utcnow
from shared.keys import Topic, key
from tests.edge_capture.conftest import EdgeFactory


async def test_nearby_deliveries_are_acknowledged_and_shown(make_edge: EdgeFactory) -> None:
    edge = await make_edge(wait_model=False)
    bus = edge.bus
    empty = (await edge.client.get("/v1/robots/r7/alerts")).json()
    assert empty["alarm_on"] is False and empty["speech"] is None and empty["received"] == 0

    speech = SpeechAlert(observation_id="o1", robot_id="r7", zone="hall", text="Please keep clear of the knife.",
                         character=Character.URGENT, tone=9, rate_wpm=190, volume=180, wav=b"RIFF" + b"\0" * 96)
    assert await bus.deliver(key("r7", Topic.SPEECH), speech, deadline_s=5) >= 1
    assert await bus.deliver(key("r7", Topic.ALARM),
                             AlarmState(robot_id="r7", zone="hall", on=True, criticality=Level.HIGH), deadline_s=5)
    assert await bus.deliver(key("r7", Topic.VISUAL),
                             VisualAlert(robot_id="r7", zone="hall", criticality=Level.HIGH,
                                         character=Character.URGENT, color="red", pattern="fast_blink"),
                             deadline_s=5)
    until = utcnow() + timedelta(minutes=5)
    assert await bus.deliver(key("r7", Topic.NAV_HAZARD),
                             NavHazard(robot_id="r7", zone="hall", hazard="sharp_object", criticality=Level.HIGH,
                                       avoid_until=until), deadline_s=5)

    state = (await edge.client.get("/v1/robots/r7/alerts")).json()
    assert state["alarm_on"] is True and state["received"] == 4
    assert state["speech"]["text"] == "Please keep clear of the knife." and state["speech"]["wav_bytes"] == 100
    assert state["visual"]["hall"]["color"] == "red"
    assert state["nav_hazard"]["hall"]["hazard"] == "sharp_object"

    # The zone reports no hazard: the alarm is reset and the state says so.
    await bus.deliver(key("r7", Topic.ALARM), AlarmState(robot_id="r7", zone="hall", on=False), deadline_s=5)
    assert (await edge.client.get("/v1/robots/r7/alerts")).json()["alarm_on"] is False
    assert (await edge.client.get("/v1/robots/r8/alerts")).json()["received"] == 0


async def test_an_edge_serves_only_the_robots_it_hosts(make_edge: EdgeFactory) -> None:
    edge = await make_edge(wait_model=False, edge_robots="r1", ack_timeout_s=0.1)
    alarm = AlarmState(robot_id="r1", zone="z", on=True, criticality=Level.MEDIUM)
    assert await edge.bus.deliver(key("r1", Topic.ALARM), alarm, deadline_s=5) >= 1
    other = alarm.model_copy(update={"robot_id": "r2"})
    with pytest.raises(NotAcknowledged):
        await edge.bus.publish_acked(key("r2", Topic.ALARM), other, deadline_s=0.5)
    assert (await edge.client.get("/v1/robots/r2/alerts")).json()["received"] == 0
