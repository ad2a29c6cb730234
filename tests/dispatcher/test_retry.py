"""Retries with backoff, every attempt recorded, dead letter after the budget, non-recoverable stops."""

from __future__ import annotations

import logging
from pathlib import Path

import pytest

from services.dispatcher.clock import RealClock
from services.dispatcher.service import DispatcherComponent
from services.dispatcher.store import DeliveryRow
from shared.bus import Bus
from shared.contracts import Channel, DeliveryStatus
from shared.settings import Settings
from tests.dispatcher.conftest import medium
from tests.dispatcher.harness import Receiver, Robot, SmtpServer, until


async def _start(settings: Settings, bus: Bus) -> DispatcherComponent:
    c = DispatcherComponent(settings, bus, clock=RealClock())  # real time: backoff is 10 ms here
    await c.start()
    return c


def _webhook_row(c: DispatcherComponent, observation_id: str) -> DeliveryRow:
    return next(r for r in c.dispatcher.store.deliveries(observation_id=observation_id)
                if r.delivery.channel is Channel.WEBHOOK)


async def test_temporary_failures_are_retried_then_delivered(settings: Settings, bus: Bus, robot: Robot,
                                                             webhook: Receiver) -> None:
    webhook.fail_next = 2
    c = await _start(settings, bus)
    try:
        d = await c.dispatcher.accept(medium())
        assert d is not None
        await until(lambda: _webhook_row(c, d.observation_id).delivery.status is DeliveryStatus.DELIVERED,
                    what="delivered after retries")
        r = _webhook_row(c, d.observation_id)
        assert r.delivery.attempts == 3
        attempts = c.dispatcher.store.attempts(r.delivery.delivery_id)
        assert [a["ok"] for a in attempts] == [0, 0, 1] and "503" in attempts[0]["error"]
        assert len(webhook.requests) == 3 and len(webhook.processed) == 1
        assert len({x.key for x in webhook.requests}) == 1  # the same key on every attempt
    finally:
        await c.stop()


async def test_budget_exhausted_dead_letters(settings: Settings, bus: Bus, robot: Robot,
                                             webhook: Receiver) -> None:
    webhook.fail_next = 100
    c = await _start(settings, bus)
    try:
        d = await c.dispatcher.accept(medium())
        assert d is not None
        await until(lambda: _webhook_row(c, d.observation_id).delivery.status is DeliveryStatus.DEAD_LETTER,
                    what="dead letter")
        r = _webhook_row(c, d.observation_id)
        assert r.delivery.attempts == settings.delivery_attempts == 3
        assert "dead letter after 3" in (r.delivery.last_error or "")
        assert len(c.dispatcher.store.attempts(r.delivery.delivery_id)) == 3
    finally:
        await c.stop()


async def test_client_error_is_not_retried(settings: Settings, bus: Bus, robot: Robot, webhook: Receiver) -> None:
    webhook.fail_next, webhook.fail_status = 100, 400
    c = await _start(settings, bus)
    try:
        d = await c.dispatcher.accept(medium())
        assert d is not None
        await until(lambda: _webhook_row(c, d.observation_id).delivery.status is DeliveryStatus.DEAD_LETTER,
                    what="dead letter")
        assert _webhook_row(c, d.observation_id).delivery.attempts == 1
    finally:
        await c.stop()


async def test_refused_mail_address_dead_letters_at_once(settings: Settings, bus: Bus, robot: Robot,
                                                          smtp: SmtpServer) -> None:
    smtp.mailbox.refuse.add("oncall@example.org")
    c = await _start(settings, bus)
    try:
        d = await c.dispatcher.accept(medium())
        assert d is not None

        def email_row() -> DeliveryRow:
            return next(r for r in c.dispatcher.store.deliveries(observation_id=d.observation_id)
                        if r.delivery.channel is Channel.EMAIL)

        await until(lambda: email_row().delivery.status is DeliveryStatus.DEAD_LETTER, what="refused")
        assert email_row().delivery.attempts == 1 and "refused" in (email_row().delivery.last_error or "")
    finally:
        await c.stop()


async def test_unacknowledged_robot_channel_retries_then_dead_letters(settings: Settings, bus: Bus,
                                                                       robot: Robot) -> None:
    robot.offline = True
    settings.delivery_timeout_s = 0.3
    c = await _start(settings, bus)
    try:
        d = await c.dispatcher.accept(medium())
        assert d is not None

        def speech_row() -> DeliveryRow:
            return next(r for r in c.dispatcher.store.deliveries(observation_id=d.observation_id)
                        if r.delivery.channel is Channel.SPEECH)

        await until(lambda: speech_row().delivery.status is DeliveryStatus.DEAD_LETTER, timeout=15,
                    what="speech dead letter")
        assert speech_row().delivery.attempts == 3 and "acknowledge" in (speech_row().delivery.last_error or "")
    finally:
        await c.stop()


async def test_unset_channels_are_skipped_and_reported(tmp_path: Path, bus: Bus, robot: Robot) -> None:
    s = Settings(db_path=tmp_path / "d.db", tts="none")
    c = await _start(s, bus)
    try:
        details = [p.detail for p in c.problems()]
        assert "email: SAYSO_SMTP_HOST not set" in details
        assert "webhook: SAYSO_WEBHOOK_REMOTE_URL not set" in details
        assert any(x.startswith("api:") for x in details) and any(x.startswith("cap:") for x in details)
        d = await c.dispatcher.accept(medium())
        assert d is not None
        channels = {r.delivery.channel for r in c.dispatcher.store.deliveries(observation_id=d.observation_id)}
        assert channels == {Channel.SPEECH, Channel.VISUAL, Channel.ALARM, Channel.NAV}
        await until(lambda: bool(robot.speech), what="speech without TTS")
        assert robot.speech[0].wav == b"" and robot.speech[0].text == d.message
    finally:
        await c.stop()


async def test_url_secrets_stay_out_of_targets_errors_and_logs(settings: Settings, bus: Bus, robot: Robot,
                                                                webhook: Receiver,
                                                                caplog: pytest.LogCaptureFixture) -> None:
    """INTERFACES: secrets never appear in logs or responses. A webhook URL may carry user:password and a
    `?token=`; a failing delivery's target, last_error, attempts and log lines show neither."""
    secret_url = webhook.url.replace("http://", "http://bob:hunter2PW@") + "/hook?token=tokQS"
    webhook.fail_next = 100
    c = await _start(settings.model_copy(update={"webhook_remote_url": secret_url}), bus)
    try:
        with caplog.at_level(logging.DEBUG, logger="sayso"):
            d = await c.dispatcher.accept(medium())
            assert d is not None
            await until(lambda: _webhook_row(c, d.observation_id).delivery.status is DeliveryStatus.DEAD_LETTER,
                        what="dead letter")
        r = _webhook_row(c, d.observation_id)
        assert r.delivery.target == f"{webhook.url}/hook"
        ours = "\n".join(rec.getMessage() for rec in caplog.records if rec.name.startswith("sayso"))
        # (httpx's own per-request line is held at WARNING by `sayso`'s logging setup in services/cli.py)
        assert "dead-lettered" in ours
        shown = [r.delivery.model_dump_json(), ours,
                 *(str(a["error"]) for a in c.dispatcher.store.attempts(r.delivery.delivery_id))]
        assert "503" in (r.delivery.last_error or "")  # the error still says what went wrong
        for text in shown:
            assert "hunter2PW" not in text and "tokQS" not in text
        assert webhook.requests and webhook.requests[0].path == "/hook"  # the real URL was still used
    finally:
        await c.stop()
