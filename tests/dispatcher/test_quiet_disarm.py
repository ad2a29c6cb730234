"""Quiet hours and disarm on the virtual clock with real receivers: a schedule mutes a Low's speech and
a Medium's mail but never a High's speech nor navigation; a config that tries is refused; a disarmed
zone records decisions and incidents and sends nothing but navigation, says so in `suppressed` and
/readyz, survives a restart, and is re-armed over HTTP."""

from __future__ import annotations

from collections.abc import AsyncIterator, Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import httpx
import pytest

from services.dispatcher.config_files import ConfigError
from services.dispatcher.engine import Dispatcher
from services.dispatcher.quiet import load_quiet_hours
from shared.bus import Bus
from shared.contracts import Channel, Level, SuppressionReason
from shared.http import build_app
from shared.settings import Settings
from tests.dispatcher.conftest import Running, assessment, low, medium
from tests.dispatcher.harness import Receiver, Robot, SmtpServer

NIGHTS = """
timezone: Europe/Madrid
schedules:
  - name: nights
    zones: [corridor-2f]
    days: [thu]
    from: "22:00"
    to: "06:00"
    mute: {channels: [speech, remote], levels: [Low, Medium]}
  - name: no-mail-for-anything
    zones: [corridor-2f]
    from: "00:00"
    to: "24:00"
    mute: {channels: [email], levels: [High]}
"""


def _file(tmp_path: Path, text: str, name: str = "quiet.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_a_schedule_follows_its_time_zone_weekdays_and_midnight(tmp_path: Path, settings: Settings) -> None:
    settings.quiet_hours_file = _file(tmp_path, NIGHTS)
    nights = load_quiet_hours(settings).schedules[0]
    at = lambda *a: datetime(*a, tzinfo=UTC)  # noqa: E731  (2026-01-01 is a Thursday; Madrid is UTC+1)
    assert not nights.active("corridor-2f", at(2026, 1, 1, 20, 59))  # 21:59 in Madrid
    assert nights.active("corridor-2f", at(2026, 1, 1, 21, 0))  # 22:00 Thursday
    assert nights.active("corridor-2f", at(2026, 1, 2, 4, 59))  # 05:59 Friday: Thursday's night
    assert not nights.active("corridor-2f", at(2026, 1, 2, 5, 0))  # 06:00
    assert not nights.active("corridor-2f", at(2026, 1, 2, 21, 30))  # Friday night: not in days
    assert not nights.active("lobby", at(2026, 1, 1, 22, 0))  # another zone


async def test_quiet_hours_mute_a_low_speech_and_a_medium_mail_but_never_a_high_speech(
        make_dispatcher: Callable[..., Any], settings: Settings, tmp_path: Path, robot: Robot, smtp: SmtpServer,
        webhook: Receiver) -> None:
    settings.quiet_hours_file = _file(tmp_path, NIGHTS)
    running: Running = await make_dispatcher(settings)
    d = running.dispatcher
    await running.advance(9 * 3600 + 30 * 60)  # 21:30 UTC = 22:30 in Madrid, Thursday: quiet hours
    quiet_low = await d.accept(low(clock=running.clock))
    quiet_medium = await d.accept(medium(clock=running.clock))
    high = await d.accept(assessment(hazard="weapon", clock=running.clock))
    elsewhere = await d.accept(low(clock=running.clock, zone="lobby"))
    assert quiet_low and quiet_medium and high and elsewhere
    await running.drive(5, lambda: len(robot.speech) == 2, what="the High's and the lobby's speech")
    assert sorted(s.zone + ":" + s.character.value for s in robot.speech) == ["corridor-2f:urgent", "lobby:inquiry"]

    def muted(decision: Any) -> set[tuple[str, str]]:
        return {(s.reason.value, s.channel.value) for s in decision.suppressed if s.channel}

    assert muted(quiet_low) == {("quiet_hours", "speech")}
    assert {("quiet_hours", "email"), ("quiet_hours", "webhook"), ("quiet_hours", "speech")} <= muted(quiet_medium)
    assert muted(high) == {("quiet_hours", "email")}  # High mail muted by the second schedule; speech never
    assert all("nights" in s.detail and "Europe/Madrid" in s.detail for s in quiet_low.suppressed)
    # Navigation is never muted: the robot keeps avoiding the spill.
    assert {n.zone for n in robot.nav} >= {"corridor-2f", "lobby"}
    channels = {r.delivery.channel for r in d.store.deliveries(incident_id=quiet_medium.incident_id or "")}
    assert channels == {Channel.NAV, Channel.ALARM, Channel.VISUAL}
    to_staff = [m for m in smtp.messages if m["To"] == "oncall@example.org"]
    assert not to_staff  # the staff mail muted; the CAP mail to coordination (channel cap_email) is not
    assert [m["To"] for m in smtp.messages] == ["security@example.org"]
    assert [r.json()["decision"]["hazard"] for r in webhook.by_type("application/json")] == ["weapon"]
    assert any(line.startswith("quiet hours 'nights'") and "corridor-2f" in line for line in d.quiet_now())

    await running.advance(8 * 3600)  # 06:30 Friday in Madrid: the night is over
    assert not any("nights" in line for line in d.quiet_now())
    later = await d.accept(low(clock=running.clock, hazard="obstruction"))
    assert later is not None and not later.suppressed
    await running.drive(5, lambda: len(robot.speech) == 3, what="a Low spoken again")


@pytest.mark.parametrize(("text", "says"), [
    ("schedules:\n  - {name: loud, from: '22:00', to: '06:00', mute: {channels: [speech], levels: [High]}}\n",
     "High is never muted on nearby channels"),
    ("schedules:\n  - {name: lost, from: '22:00', to: '06:00', mute: {channels: [nearby], levels: [Low, High]}}\n",
     "take High out of its levels"),
    ("schedules:\n  - {name: blind, from: '22:00', to: '06:00', mute: {channels: [nav], levels: [Low]}}\n",
     "navigation is never muted"),
    ("schedules:\n  - {name: x, timezone: Mars/Olympus, from: '22:00', to: '06:00', "
     "mute: {channels: [email], levels: [Low]}}\n", "unknown time zone 'Mars/Olympus'"),
    ("schedules:\n  - {name: x, from: '25:00', to: '06:00', mute: {channels: [email], levels: [Low]}}\n",
     "is not a time of day"),
    ("schedules:\n  - {name: x, days: [someday], from: '22:00', to: '06:00', "
     "mute: {channels: [email], levels: [Low]}}\n", "is not a weekday"),
    ("schedules:\n  - {name: x, from: '22:00', to: '06:00', mute: {channels: [pager], levels: [Low]}}\n",
     "'pager' is neither a channel"),
    ("schedules:\n  - {name: x, from: '22:00', to: '22:00', mute: {channels: [email], levels: [Low]}}\n",
     'to: "24:00"'),
])
async def test_a_quiet_hours_file_that_would_mute_high_nearby_or_nav_is_refused(
        settings: Settings, bus: Bus, tmp_path: Path, text: str, says: str) -> None:
    settings.quiet_hours_file = _file(tmp_path, text)
    with pytest.raises(ConfigError) as caught:
        Dispatcher(settings, bus)
    assert says in str(caught.value) and "SAYSO_QUIET_HOURS_FILE" in str(caught.value)


@pytest.fixture
async def api(running: Running) -> AsyncIterator[httpx.AsyncClient]:
    app = build_app([running.component], running.dispatcher.settings)
    async with httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://t") as c:
        yield c


async def test_a_disarmed_zone_records_incidents_and_sends_nothing_until_rearmed(
        running: Running, api: httpx.AsyncClient, make_dispatcher: Callable[..., Any], settings: Settings,
        robot: Robot, smtp: SmtpServer, webhook: Receiver, coordination: Receiver) -> None:
    r = await api.post("/v1/disarms", json={"zone": "corridor-2f", "author": "Ana", "comment": "floor works"})
    assert r.status_code == 201, r.text
    disarm = r.json()
    assert disarm["zone"] == "corridor-2f" and disarm["author"] == "Ana"
    again = await api.post("/v1/disarms", json={"zone": "corridor-2f"})
    assert again.status_code == 201 and again.json()["disarm_id"] == disarm["disarm_id"]  # one switch per scope
    ready = (await api.get("/readyz")).json()
    assert ready["status"] == "degraded" and any(
        "notifications disarmed for zone corridor-2f" in p["detail"] and "by Ana" in p["detail"]
        for p in ready["degraded"])

    d = running.dispatcher
    high = await d.accept(assessment(clock=running.clock))
    assert high is not None and high.incident_id and high.criticality is Level.HIGH
    await running.drive(3, lambda: bool(robot.nav), what="navigation still told")
    reasons = {s.reason for s in high.suppressed}
    assert reasons == {SuppressionReason.DISARMED}
    assert {s.channel for s in high.suppressed} >= {Channel.SPEECH, Channel.ALARM, Channel.EMAIL, Channel.WEBHOOK,
                                                     Channel.API, Channel.CAP}
    assert all("floor works" in s.detail for s in high.suppressed)
    assert not robot.speech and not robot.alarm and not smtp.messages and not webhook.processed
    assert not coordination.processed
    doc = (await api.get(f"/v1/incidents/{high.incident_id}")).json()
    assert doc["state"] == "open" and doc["sighting_count"] == 1
    assert {s["reason"] for s in doc["suppressed"]} == {"disarmed"}
    assert [x["channel"] for x in doc["deliveries"]] == ["nav"]

    # Persisted: a restarted dispatcher keeps the zone disarmed.
    await running.component.stop()
    second: Running = await make_dispatcher(settings)
    assert [x.zone for x in second.dispatcher.store.disarms()] == ["corridor-2f"]
    other = await second.dispatcher.accept(assessment(hazard="weapon", clock=second.clock))
    assert other is not None and {s.reason for s in other.suppressed} == {SuppressionReason.DISARMED}

    app = build_app([second.component], settings)
    async with httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://t") as c2:
        assert (await c2.get("/v1/disarms")).json()["disarms"][0]["disarm_id"] == disarm["disarm_id"]
        gone = await c2.delete(f"/v1/disarms/{disarm['disarm_id']}")
        assert gone.status_code == 204
        assert (await c2.get("/v1/disarms")).json() == {"disarms": []}
        assert (await c2.delete(f"/v1/disarms/{disarm['disarm_id']}")).status_code == 404
    fresh = await second.dispatcher.accept(assessment(hazard="fire_smoke", clock=second.clock))
    assert fresh is not None and not [s for s in fresh.suppressed if s.reason is SuppressionReason.DISARMED]
    await second.drive(5, lambda: bool(robot.speech) and bool(webhook.processed), what="sent again once re-armed")


async def test_bad_disarm_requests_are_refused_and_change_nothing(running: Running, api: httpx.AsyncClient) -> None:
    both = await api.post("/v1/disarms", json={"zone": "a", "robot_id": "r1"})
    assert both.status_code == 400 and "exactly one of zone or robot_id" in both.json()["detail"]
    neither = await api.post("/v1/disarms", json={"author": "Ana"})
    assert neither.status_code == 400
    bad = await api.post("/v1/disarms", json={"zone": "a/b"})
    assert bad.status_code in (400, 422) and bad.json()["field"] == "zone"
    assert (await api.delete("/v1/disarms/no*such")).status_code == 400
    assert (await api.get("/v1/disarms")).json() == {"disarms": []}
    robot_scope = await api.post("/v1/disarms", json={"robot_id": "r9"})
    assert robot_scope.status_code == 201 and robot_scope.json()["robot_id"] == "r9"
    d = running.dispatcher
    muted = await d.accept(assessment(robot="r9", zone="anywhere", clock=running.clock))
    kept = await d.accept(assessment(robot="r1", zone="anywhere", clock=running.clock))
    assert muted and kept and {s.reason for s in muted.suppressed} == {SuppressionReason.DISARMED}
    assert SuppressionReason.DISARMED not in {s.reason for s in kept.suppressed}
