"""Incidents on virtual time: cooldown, escalation, inhibition, silences, ack, re-notify, reset."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from services.dispatcher.clock import settle
from shared.contracts import AssessmentEvent, Channel, IncidentState, SuppressionReason
from shared.policy import Feasibility, Level, TimeSensitivity
from shared.settings import Settings
from tests.dispatcher.conftest import Running, assessment, medium
from tests.dispatcher.harness import Receiver, Robot, SmtpServer, until


def _channels(running: Running, incident_id: str) -> list[str]:
    return sorted(r.delivery.channel.value for r in running.dispatcher.store.deliveries(incident_id=incident_id))


async def test_repeats_inside_cooldown_fold_and_escalation_is_delivered(
    running: Running, robot: Robot, webhook: Receiver, smtp: SmtpServer
) -> None:
    d1 = await running.dispatcher.accept(medium(clock=running.clock))
    assert d1 is not None and d1.incident_id
    await running.advance(30)
    d2 = await running.dispatcher.accept(medium(clock=running.clock))
    await running.advance(30)
    d3 = await running.dispatcher.accept(medium(clock=running.clock, rho=7.0))
    assert d2 is not None and d3 is not None and d1.incident_id == d2.incident_id == d3.incident_id
    await until(lambda: len(webhook.processed) == 1 and len(robot.speech) == 1, what="first set")
    row = running.dispatcher.store.incident(d1.incident_id)
    assert row is not None
    inc = row.incident
    assert [e.kind for e in inc.history] == ["new", "update", "update"]
    assert [e.announced for e in inc.history] == [True, False, False]
    assert [s.reason for s in inc.suppressed] == [SuppressionReason.COOLDOWN] * 2
    one_set = _channels(running, d1.incident_id)
    assert one_set == ["alarm", "email", "nav", "speech", "visual", "webhook"]

    # An escalation inside the cooldown is never suppressed.
    await running.advance(10)
    d4 = await running.dispatcher.accept(assessment(hazard="spill", clock=running.clock))
    assert d4 is not None and d4.incident_id == d1.incident_id and d4.criticality is Level.HIGH
    await until(lambda: len(webhook.processed) == 2 and len(robot.speech) == 2, what="escalation")
    row = running.dispatcher.store.incident(d1.incident_id)
    assert row is not None and row.incident.criticality is Level.HIGH
    assert row.incident.history[-1].announced is True
    assert _channels(running, d1.incident_id).count("api") == 1  # coordination joins at High

    # A lower repeat of a High incident after the cooldown is announced again (Medium channels).
    await running.advance(121)
    d5 = await running.dispatcher.accept(medium(clock=running.clock))
    assert d5 is not None and d5.incident_id == d1.incident_id
    await until(lambda: len(webhook.processed) == 3, what="repeat after cooldown")


async def test_high_inhibits_lower_in_same_zone_but_not_elsewhere(running: Running, robot: Robot,
                                                                   webhook: Receiver) -> None:
    high = await running.dispatcher.accept(assessment(hazard="fire_smoke", clock=running.clock))
    spill = await running.dispatcher.accept(medium(clock=running.clock))
    other = await running.dispatcher.accept(medium(clock=running.clock, zone="lobby"))
    assert high and spill and other and spill.incident_id
    row = running.dispatcher.store.incident(spill.incident_id)
    assert row is not None
    reasons = {(s.reason, s.channel) for s in row.incident.suppressed}
    assert (SuppressionReason.INHIBITED, Channel.WEBHOOK) in reasons
    assert (SuppressionReason.INHIBITED, Channel.SPEECH) in reasons
    assert high.incident_id and all(high.incident_id in s.detail for s in row.incident.suppressed)
    assert _channels(running, spill.incident_id) == ["nav"]  # navigation still avoids the spill
    assert other.incident_id
    assert "webhook" in _channels(running, other.incident_id)


async def test_hazard_none_resets_alarm_and_resolves(running: Running, robot: Robot) -> None:
    d = await running.dispatcher.accept(assessment(clock=running.clock))
    assert d is not None and d.incident_id
    await until(lambda: bool(robot.alarm and robot.speech and robot.nav and robot.visual), what="alarm on")
    clear = await running.dispatcher.accept(assessment(hazard="none", rho=1.0, d=Level.LOW,
                                                       tau=TimeSensitivity.NEAR_FUTURE, phi=Feasibility.ROBOT,
                                                       clock=running.clock, message="All clear."))
    assert clear is not None and clear.hazard_detected is False
    await until(lambda: len(robot.alarm) == 2 and len(robot.nav) == 2, what="alarm reset")
    assert robot.alarm[-1].on is False and robot.nav[-1].active is False
    assert robot.visual[-1].active is False
    assert len(robot.speech) == 1  # no message for "none"
    row = running.dispatcher.store.incident(d.incident_id)
    assert row is not None and row.incident.state is IncidentState.RESOLVED
    assert row.incident.history[-1].kind == "resolved"
    # A later sighting opens a new incident.
    again = await running.dispatcher.accept(assessment(clock=running.clock))
    assert again is not None and again.incident_id != d.incident_id


async def test_reset_is_filed_under_the_incident_it_resolves(running: Running, robot: Robot) -> None:
    """Algorithm 1's else branch: the "no hazard" decision, its resolution and its reset deliveries
    (alarm off, light cleared, navigation may return) all belong to the incident that was open."""
    from shared.contracts import DeliveryStatus

    high = await running.dispatcher.accept(assessment(clock=running.clock))
    assert high is not None and high.incident_id
    await running.advance(5)
    spill = await running.dispatcher.accept(medium(clock=running.clock))  # a second, lower one in the zone
    assert spill is not None and spill.incident_id and spill.incident_id != high.incident_id
    before = set(_channels(running, high.incident_id))
    clear = await running.dispatcher.accept(assessment(hazard="none", rho=0.5, d=Level.LOW,
                                                       tau=TimeSensitivity.NEAR_FUTURE, phi=Feasibility.ROBOT,
                                                       clock=running.clock, message="All clear."))
    assert clear is not None and clear.incident_id == high.incident_id  # the most critical one it closes
    store = running.dispatcher.store
    resets = store.deliveries(observation_id=clear.observation_id)
    assert {r.delivery.channel for r in resets} == {Channel.ALARM, Channel.VISUAL, Channel.NAV}
    assert all(r.delivery.incident_id == high.incident_id for r in resets)
    assert all(r.delivery.idempotency_key.startswith(f"{high.incident_id}:") for r in resets)
    assert sorted(clear.delivery_ids) == sorted(r.delivery.delivery_id for r in resets)
    doc = running.dispatcher.incident_document(store.incident(high.incident_id))  # type: ignore[arg-type]
    assert doc["state"] == "resolved" and doc["history"][-1]["kind"] == "resolved"
    assert doc["history"][-1]["observation_id"] == clear.observation_id
    reset_docs = [d for d in doc["deliveries"] if d["observation_id"] == clear.observation_id]
    assert {d["channel"] for d in reset_docs} == {"alarm", "visual", "nav"} and before <= set(
        d["channel"] for d in doc["deliveries"])
    other = store.incident(spill.incident_id)
    assert other is not None and other.incident.state is IncidentState.RESOLVED
    assert other.incident.history[-1].kind == "resolved"
    await until(lambda: all(r.delivery.status is DeliveryStatus.DELIVERED
                            for r in store.deliveries(observation_id=clear.observation_id)), what="reset sent")
    assert robot.alarm[-1].on is False and robot.alarm[-1].observation_id == clear.observation_id
    latest = store.latest_decision(high.incident_id)
    assert latest is not None and latest[1].hazard == "none"  # the CAP route then says "all clear"


async def test_unacknowledged_high_renotifies_until_acknowledged(
    running: Running, robot: Robot, smtp: SmtpServer, webhook: Receiver
) -> None:
    d = await running.dispatcher.accept(assessment(clock=running.clock))
    assert d is not None and d.incident_id
    await until(lambda: len(webhook.processed) == 1, what="first notification")
    await running.advance(299)
    await settle()
    assert len(webhook.processed) == 1  # not before renotify_s
    await running.advance(10)
    await until(lambda: len(webhook.processed) == 2, what="reminder 1")
    await until(lambda: len([m for m in smtp.messages if "[reminder 1]" in m["Subject"]]) == 2, what="mail")
    assert {m["To"] for m in smtp.messages if "[reminder 1]" in m["Subject"]} == {
        "oncall@example.org", "security@example.org"}
    doc = list(webhook.processed.values())[-1].json()
    assert doc["reminder"] == 1 and doc["message"].startswith("Reminder 1")
    assert len(robot.speech) == 1  # reminders go to remote and coordination, not the loudspeaker

    row = running.dispatcher.store.incident(d.incident_id)
    assert row is not None
    running.dispatcher.acknowledge(row)
    await running.advance(1000)
    await settle()
    assert len(webhook.processed) == 2
    row = running.dispatcher.store.incident(d.incident_id)
    assert row is not None and row.incident.state is IncidentState.ACKNOWLEDGED and row.renotified == 1


async def test_acknowledged_repeats_are_recorded_but_escalation_reopens(
    running: Running, robot: Robot, webhook: Receiver
) -> None:
    d = await running.dispatcher.accept(medium(clock=running.clock))
    assert d is not None and d.incident_id
    row = running.dispatcher.store.incident(d.incident_id)
    assert row is not None
    running.dispatcher.acknowledge(row)
    await running.advance(500)
    again = await running.dispatcher.accept(medium(clock=running.clock))
    assert again is not None and again.incident_id == d.incident_id
    await until(lambda: len(webhook.processed) == 1, what="first")
    row = running.dispatcher.store.incident(d.incident_id)
    assert row is not None and row.incident.history[-1].announced is False
    up = await running.dispatcher.accept(assessment(hazard="spill", clock=running.clock))
    assert up is not None and up.incident_id == d.incident_id
    await until(lambda: len(webhook.processed) == 2, what="escalation after ack")
    row = running.dispatcher.store.incident(d.incident_id)
    assert row is not None and row.incident.state is IncidentState.OPEN


async def test_stale_incident_resolves_after_resolve_after(
    make_dispatcher: Callable[..., Any], settings: Settings, robot: Robot
) -> None:
    settings.resolve_after_s = 60
    running = await make_dispatcher(settings)
    d = await running.dispatcher.accept(medium(clock=running.clock))
    await running.advance(70)
    row = running.dispatcher.store.incident(d.incident_id)
    assert row.incident.state is IncidentState.RESOLVED
    assert "not seen" in row.incident.history[-1].message


async def test_clear_zone_resets_the_alarm_once_not_every_frame(running: Running, robot: Robot) -> None:
    def clear() -> AssessmentEvent:
        return assessment(hazard="none", rho=0.0, d=Level.LOW, tau=TimeSensitivity.NEAR_FUTURE,
                          phi=Feasibility.ROBOT, zone="hall", clock=running.clock, message="All clear.")

    await running.dispatcher.accept(clear())  # state unknown to this process: reset it
    await until(lambda: len(robot.alarm) == 1, what="alarm reset")
    assert robot.alarm[0].on is False and robot.alarm[0].zone == "hall"
    await running.dispatcher.accept(clear())  # known off: nothing to send
    await settle()
    assert len(robot.alarm) == 1 and robot.speech == []
    await running.dispatcher.accept(medium(zone="hall", clock=running.clock))
    await until(lambda: len(robot.alarm) == 2 and robot.alarm[-1].on, what="alarm on")
    await running.dispatcher.accept(clear())
    await until(lambda: len(robot.alarm) == 3, what="alarm off again")
    assert robot.alarm[-1].on is False


async def test_only_the_current_zone_state_reaches_a_robot_that_was_away(
    make_dispatcher: Callable[..., Any], settings: Settings, robot: Robot
) -> None:
    """With retries that last hours, old alerts must not arrive out of order when a robot comes back:
    a "no hazard" report retires what was pending for the incidents it resolves (their speech is
    about a hazard that is gone), and a newer alarm / light / navigation state for the zone
    supersedes an older one still waiting (or a late retry could switch the alarm off under a High)."""
    from shared.contracts import DeliveryStatus

    running: Running = await make_dispatcher(settings.model_copy(update={"delivery_timeout_s": 0.2}))
    robot.offline = True
    first = await running.dispatcher.accept(assessment(clock=running.clock))
    await running.sent()
    clear = await running.dispatcher.accept(assessment(hazard="none", rho=1.0, d=Level.LOW,
                                                       tau=TimeSensitivity.NEAR_FUTURE, phi=Feasibility.ROBOT,
                                                       clock=running.clock, message="All clear."))
    await running.sent()
    again = await running.dispatcher.accept(assessment(hazard="fire_smoke", clock=running.clock))
    await running.sent()
    assert first and clear and again
    store = running.dispatcher.store

    def status(observation_id: str) -> dict[Channel, tuple[DeliveryStatus, str]]:
        return {r.delivery.channel: (r.delivery.status, r.delivery.last_error or "")
                for r in store.deliveries(observation_id=observation_id)}

    old = status(first.observation_id)
    assert old[Channel.SPEECH][0] is DeliveryStatus.DEAD_LETTER and "resolved:" in old[Channel.SPEECH][1]
    assert "reports no hazard" in old[Channel.SPEECH][1]
    assert old[Channel.WEBHOOK][0] is DeliveryStatus.DELIVERED  # it had gone out before the clear report
    reset = status(clear.observation_id)
    assert {reset[ch][0] for ch in (Channel.ALARM, Channel.VISUAL, Channel.NAV)} == {DeliveryStatus.DEAD_LETTER}
    assert all("superseded:" in reset[ch][1] for ch in (Channel.ALARM, Channel.VISUAL, Channel.NAV))
    robot.offline = False
    await running.drive(10, lambda: all(s is DeliveryStatus.DELIVERED
                                        for s, _ in status(again.observation_id).values()),
                        what="the current alerts after the robot is back")
    assert [a.on for a in robot.alarm] == [True] and robot.alarm[0].observation_id == again.observation_id
    assert [v.observation_id for v in robot.visual] == [again.observation_id]
    assert [s.observation_id for s in robot.speech] == [again.observation_id]


async def test_reminders_during_an_outage_do_not_pile_up_or_outlive_the_ack(
    running: Running, robot: Robot, smtp: SmtpServer, webhook: Receiver
) -> None:
    """Mail down for two re-notification periods: the second reminder replaces the first one still
    waiting, and the acknowledgement retires the second ("not yet acknowledged" is no longer true)."""
    from shared.contracts import DeliveryStatus

    d = await running.dispatcher.accept(assessment(clock=running.clock))
    assert d is not None and d.incident_id
    await until(lambda: len(smtp.messages) == 2, what="the first announcement")
    smtp.down()
    await running.drive(610, step_s=10)  # reminders 1 and 2 while the mail server is down
    store = running.dispatcher.store

    def reminders(n: int) -> list[tuple[Channel, DeliveryStatus, str]]:
        return [(r.delivery.channel, r.delivery.status, r.delivery.last_error or "")
                for r in store.deliveries(incident_id=d.incident_id) if r.reminder == n]

    assert {(ch, st) for ch, st, _ in reminders(1) if ch is Channel.EMAIL} == {(Channel.EMAIL,
                                                                                DeliveryStatus.DEAD_LETTER)}
    assert all("superseded by reminder 2" in err for ch, _, err in reminders(1)
               if ch in (Channel.EMAIL, Channel.CAP_EMAIL))
    assert {st for ch, st, _ in reminders(2) if ch is Channel.EMAIL} == {DeliveryStatus.RETRYING}
    row = store.incident(d.incident_id)
    assert row is not None
    running.dispatcher.acknowledge(row)
    assert all(st is DeliveryStatus.DEAD_LETTER and "acknowledged" in err
               for ch, st, err in reminders(2) if ch in (Channel.EMAIL, Channel.CAP_EMAIL))
    smtp.up()
    await running.drive(120, step_s=10)
    assert len(smtp.messages) == 2 and not any("reminder" in m["Subject"] for m in smtp.messages)
    assert len(webhook.processed) == 3  # the webhook was up: the announcement and both reminders
