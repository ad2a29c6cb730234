"""Several hazards in one frame (issue #16 item 2): each finding opens its own incident with its own
policy, the robot speaks one combined message led by the worst, and the alarm follows the worst."""

from __future__ import annotations

from shared.contracts import Assessment, Channel, Finding, Hazard
from shared.policy import Feasibility, Level, TimeSensitivity
from tests.dispatcher.conftest import Running, assessment
from tests.dispatcher.harness import Robot, SmtpServer, until

COMBINED = ("Warning: fire and a person on the floor in corridor 2f. Leave corridor 2f now by the nearest safe "
            "exit. Do not use the lifts.")
FIRE = Finding(hazard="fire_smoke", criticality_level=Level.HIGH, time_sensitivity=TimeSensitivity.IMMEDIATE,
               feasibility=Feasibility.HELP_NEEDED, risk_score=9.5,
               message="Leave corridor 2f now by the nearest safe exit. Do not use the lifts.", rationale="flames")
DOWN = Finding(hazard="person_down", criticality_level=Level.HIGH, time_sensitivity=TimeSensitivity.IMMEDIATE,
               feasibility=Feasibility.HELP_NEEDED, risk_score=9.0,
               message="Check on the person down in corridor 2f now. Stay with them and do not move them.",
               rationale="lying motionless")
SPILL = Finding(hazard="spill", criticality_level=Level.MEDIUM, time_sensitivity=TimeSensitivity.SOON,
                feasibility=Feasibility.POC, risk_score=6.0,
                message="Caution: a spill in corridor 2f. Please avoid the wet area and watch your step.")


def frame(running: Running, *findings: Finding, message: str = COMBINED):
    event = assessment(hazard=findings[0].hazard, rho=findings[0].risk_score, d=findings[0].criticality_level,
                       tau=findings[0].time_sensitivity, phi=findings[0].feasibility, clock=running.clock)
    event.assessment = Assessment(**{**findings[0].model_dump(), "message": message, "findings": list(findings)})
    return event


async def test_fire_and_a_person_down_open_two_incidents_and_speak_once(running: Running, robot: Robot,
                                                                        smtp: SmtpServer) -> None:
    d = await running.dispatcher.accept(frame(running, FIRE, DOWN))
    assert d is not None
    await running.sent()
    await until(lambda: len(robot.speech) >= 1 and len(smtp.messages) >= 2, what="speech and both mails")
    # two incidents, one per finding, each High with its own decision and policy
    incidents = {r.incident.hazard: r.incident for r in running.dispatcher.store.active_incidents()}
    assert set(incidents) == {"fire_smoke", "person_down"}
    assert d.incident_id == incidents["fire_smoke"].incident_id
    assert [(f.hazard, f.incident_id, f.criticality) for f in d.findings] == [
        ("fire_smoke", incidents["fire_smoke"].incident_id, Level.HIGH),
        ("person_down", incidents["person_down"].incident_id, Level.HIGH)]
    # the robot spoke once: the combined message, led by the worst; the light and the alarm once
    assert len(robot.speech) == 1 and robot.speech[0].text.startswith("Warning: fire and a person on the floor")
    assert robot.speech[0].wav.startswith(b"RIFF")
    assert len(robot.alarm) == 1 and robot.alarm[0].on and robot.alarm[0].criticality is Level.HIGH
    assert len(robot.visual) == 1 and robot.visual[0].color == "red"
    # each incident told its own remote recipients, in its own words
    subjects = sorted(str(m["Subject"]) for m in smtp.messages if "oncall" in str(m["To"]))
    assert subjects == ["[High] fire_smoke in corridor-2f — Sayso", "[High] person_down in corridor-2f — Sayso"]
    down = running.dispatcher.store.deliveries(incident_id=incidents["person_down"].incident_id)
    assert {x.delivery.channel for x in down} == {Channel.EMAIL, Channel.WEBHOOK, Channel.API, Channel.CAP,
                                                  Channel.CAP_EMAIL}
    # each timeline says what it was announced together with
    fire_entry, down_entry = incidents["fire_smoke"].history[-1], incidents["person_down"].history[-1]
    assert fire_entry.together_with == [incidents["person_down"].incident_id]
    assert down_entry.together_with == [incidents["fire_smoke"].incident_id]
    assert "Check on the person down" in down_entry.message and fire_entry.message.startswith("Warning: fire and")
    # a lookup of the observation answers the frame's decision, findings and all
    stored = running.dispatcher.store.latest_observation_decision(d.observation_id)
    assert stored is not None and stored.hazard == "fire_smoke" and len(stored.findings) == 2


async def test_the_alarm_follows_the_worst_and_the_lesser_keeps_its_own_policy(running: Running, robot: Robot,
                                                                                smtp: SmtpServer) -> None:
    message = "Warning: fire and a spill in corridor 2f. Leave corridor 2f now by the nearest safe exit."
    d = await running.dispatcher.accept(frame(running, FIRE, SPILL, message=message))
    assert d is not None
    await running.sent()
    await until(lambda: len(robot.alarm) >= 1 and len(smtp.messages) >= 2, what="alarm and mails")
    spill = running.dispatcher.store.active_incident("r1", "corridor-2f", "spill")
    assert spill is not None and spill.incident.criticality is Level.MEDIUM
    channels = {x.delivery.channel for x in running.dispatcher.store.deliveries(incident_id=spill.incident.incident_id)}
    assert channels == {Channel.EMAIL, Channel.WEBHOOK}  # Medium: nearby + remote, the nearby part spoken once
    assert [a.criticality for a in robot.alarm] == [Level.HIGH] and len(robot.speech) == 1
    assert [f.alarm for f in d.findings] == [True, True] and d.findings[1].recipients == d.recipients[:2]


async def test_a_single_finding_and_an_old_single_answer_are_the_same(running: Running, robot: Robot) -> None:
    one = frame(running, SPILL, message=SPILL.message)  # findings: [spill] only: one hazard
    d = await running.dispatcher.accept(one)
    assert d is not None and d.findings == []
    await running.sent()
    assert len(running.dispatcher.store.active_incidents()) == 1
    assert robot.speech[0].text.startswith("Caution: a spill in corridor 2f.")
    none = assessment(hazard=Hazard.NONE.value, rho=0.5, d=Level.LOW, tau=TimeSensitivity.NEAR_FUTURE,
                      phi=Feasibility.ROBOT, clock=running.clock)
    assert (await running.dispatcher.accept(none)) is not None
    assert running.dispatcher.store.active_incidents() == []
