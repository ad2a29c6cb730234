"""Done-when criteria: a High reaches SMTP, webhook, coordination and speech; a Low reaches only nearby."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import xmlschema

from services.dispatcher.clock import settle
from shared.contracts import Channel, DeliveryStatus
from tests.dispatcher.conftest import DATA, Running, assessment, low
from tests.dispatcher.harness import Receiver, Robot, SmtpServer, until

JPEG = b"\xff\xd8\xff\xe0" + b"overlay" * 20 + b"\xff\xd9"


async def test_high_reaches_every_recipient_and_speaks(
    running: Running, robot: Robot, smtp: SmtpServer, webhook: Receiver, coordination: Receiver
) -> None:
    decision = await running.dispatcher.accept(assessment(overlay=JPEG, clock=running.clock))
    assert decision is not None and decision.criticality.value == "High" and decision.incident_id

    await until(lambda: len(smtp.messages) == 2 and len(webhook.processed) == 1
                and len(coordination.processed) == 2 and robot.total() == 4, what="every channel")

    # Email: the subject carries criticality and hazard; the overlay is attached; coordination gets CAP.
    remote = next(m for m in smtp.messages if m["To"] == "oncall@example.org")
    assert remote["Subject"] == "[High] sharp_object in corridor-2f — Sayso"
    attachments = {a.get_filename(): a.get_content() for a in remote.iter_attachments()}
    assert attachments["heatmap-overlay.jpg"] == JPEG
    coord_mail = next(m for m in smtp.messages if m["To"] == "security@example.org")
    cap_parts = [a for a in coord_mail.iter_attachments() if a.get_content_type() == "application/cap+xml"]
    assert len(cap_parts) == 1

    # Webhook: JSON with the decision and the incident, keyed for idempotency.
    (hook,) = webhook.processed.values()
    doc = hook.json()
    assert doc["decision"]["criticality"] == "High" and doc["incident"]["incident_id"] == decision.incident_id
    assert hook.key.endswith(":webhook") and decision.incident_id in hook.key

    # Coordination: a JSON API call and the CAP document, each with its own Idempotency-Key.
    (api,) = coordination.by_type("application/json")
    assert api.json()["request"] == "dispatch_help"
    (cap,) = coordination.by_type("application/cap+xml")
    schema = xmlschema.XMLSchema(str(DATA / "CAP-v1.2.xsd"))
    schema.validate(cap.body.decode())
    assert api.key != cap.key

    # Nearby: real espeak-ng speech, urgent, loud and fast; alarm on; navigation avoids the zone.
    (speech,) = robot.speech
    assert speech.wav.startswith(b"RIFF") and b"WAVE" in speech.wav[:16] and len(speech.wav) > 10_000
    assert speech.character.value == "urgent" and speech.rate_wpm >= 210 and speech.volume >= 160
    assert speech.text == decision.message
    # Every recipient is configured and routed here: the message says so, in the dispatcher's words.
    assert decision.message.endswith("Staff and responders are being notified.") and not decision.suppressed
    assert robot.alarm[0].on is True
    assert robot.visual[0].color == "red" and robot.visual[0].active
    assert robot.nav[0].active and robot.nav[0].avoid_until > running.clock.now()

    await until(lambda: all(r.delivery.status is DeliveryStatus.DELIVERED
                            for r in running.dispatcher.store.deliveries(incident_id=decision.incident_id)),
                what="statuses stored")
    channels = {r.delivery.channel for r in running.dispatcher.store.deliveries(incident_id=decision.incident_id)}
    assert channels == {Channel.SPEECH, Channel.VISUAL, Channel.ALARM, Channel.NAV, Channel.EMAIL,
                        Channel.WEBHOOK, Channel.API, Channel.CAP, Channel.CAP_EMAIL}


async def test_low_reaches_only_nearby_without_alarm(
    running: Running, robot: Robot, smtp: SmtpServer, webhook: Receiver, coordination: Receiver
) -> None:
    from prometheus_client import REGISTRY

    comm_before = REGISTRY.get_sample_value("sayso_stage_seconds_count", {"stage": "comm"}) or 0
    decision = await running.dispatcher.accept(low(clock=running.clock))
    assert decision is not None and decision.criticality.value == "Low" and decision.alarm is False
    await until(lambda: bool(robot.speech and robot.visual and robot.nav), what="nearby deliveries")
    # T_comm (Eq. 14) observed once, at the decision's first confirmed delivery.
    assert REGISTRY.get_sample_value("sayso_stage_seconds_count", {"stage": "comm"}) == comm_before + 1
    await settle()
    rows = running.dispatcher.store.deliveries(observation_id=decision.observation_id)
    assert {r.delivery.channel for r in rows} == {Channel.SPEECH, Channel.VISUAL, Channel.NAV}
    assert {r.delivery.recipient.value for r in rows} == {"nearby"}
    assert robot.alarm == [] and smtp.messages == [] and not webhook.requests and not coordination.requests
    speech = robot.speech[0]
    assert speech.character.value == "inquiry" and speech.rate_wpm < 190 and speech.volume < 130
    assert robot.visual[0].color == "amber"


async def test_decision_published_on_the_bus(running: Running, robot: Robot) -> None:
    from shared.contracts import Decision
    from shared.keys import Topic, all_robots

    seen: list[Decision] = []

    async def on_decision(d: Decision, _key: str) -> None:
        seen.append(d)

    running.bus.subscribe(all_robots(Topic.DECISION), Decision, on_decision)
    decision = await running.dispatcher.accept(low(clock=running.clock))
    assert decision is not None
    await until(lambda: bool(seen), what="decision on the bus")
    assert seen[0].observation_id == decision.observation_id and seen[0].incident_id == decision.incident_id


def test_cap_schema_copy_keeps_its_header() -> None:
    head = (Path(DATA) / "CAP-v1.2.xsd").read_text().splitlines()[1]
    assert "Copyright OASIS Open" in head


async def test_nearby_alerts_reach_plain_subscribers_on_the_documented_keys(running: Running, robot: Robot) -> None:
    """INTERFACES lists `sayso/<robot_id>/alert/speech`, `.../alert/visual`, `.../alarm`, `.../nav/hazard`:
    a Zenoh subscriber there (not only the edge's acknowledging queryable) gets each alert."""
    from shared.contracts import AlarmState, NavHazard, SpeechAlert, VisualAlert
    from shared.keys import Topic, all_robots

    seen: dict[str, list[str]] = {}

    def watch(topic: Topic, model: type) -> None:
        async def on(_msg: object, key: str) -> None:
            seen.setdefault(topic.value, []).append(key)
        running.bus.subscribe(all_robots(topic), model, on)

    watch(Topic.SPEECH, SpeechAlert)
    watch(Topic.VISUAL, VisualAlert)
    watch(Topic.ALARM, AlarmState)
    watch(Topic.NAV_HAZARD, NavHazard)
    decision = await running.dispatcher.accept(assessment(clock=running.clock))
    assert decision is not None and decision.alarm
    await until(lambda: len(seen) == 4, what="a put on every nearby key")
    assert seen["alert/speech"] == [f"sayso/{decision.robot_id}/alert/speech"]
    assert seen["alarm"] == [f"sayso/{decision.robot_id}/alarm"]
    # The put reaches subscribers before the acknowledged send is answered: wait for the acks (the
    # deliveries confirmed), then the robot side must have held each alert exactly once.
    def rows_now() -> list[Any]:
        return running.dispatcher.store.deliveries(observation_id=decision.observation_id)

    await until(lambda: all(r.delivery.status is DeliveryStatus.DELIVERED for r in rows_now()),
                what="every nearby delivery acknowledged")
    assert robot.total() == 4  # the acknowledged sends still reach the robot side, once each
    rows = rows_now()
    targets = {r.delivery.channel: r.delivery.target for r in rows}
    assert targets[Channel.SPEECH] == f"sayso/{decision.robot_id}/alert/speech"  # the key, not a template
    assert targets[Channel.NAV] == f"sayso/{decision.robot_id}/nav/hazard"
