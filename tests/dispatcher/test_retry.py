"""Retries that outlast outages (issue #10, finding 1): capped exponential backoff with jitter inside
a retry window, picked up by time (no worker sleeps through a backoff), every attempt recorded, a
dead letter only when the window ends or the receiver refuses for good. Waiting runs on the virtual
clock, so a 60 s outage takes well under a second; the receivers are real."""

from __future__ import annotations

import logging
import random
from collections.abc import Callable
from typing import Any

import pytest
from prometheus_client import REGISTRY

from services.dispatcher.records import DeliveryRow
from services.dispatcher.retry import RetryPolicy
from services.dispatcher.timing import seconds_between
from shared.contracts import Channel, DeliveryStatus
from shared.keys import Topic
from shared.settings import Settings
from tests.dispatcher.conftest import Running, assessment, medium
from tests.dispatcher.harness import Receiver, Robot, SmtpServer, message_ids, until


def _row(running: Running, observation_id: str, channel: Channel) -> DeliveryRow:
    return next(r for r in running.dispatcher.store.deliveries(observation_id=observation_id)
                if r.delivery.channel is channel)


def _dead_letters(channel: str, reason: str) -> float:
    return REGISTRY.get_sample_value("sayso_dead_letters_total", {"channel": channel, "reason": reason}) or 0.0


@pytest.fixture
def timed(settings: Settings) -> Settings:
    """Backoff of whole seconds (1 s doubling to 60 s), so the schedule is visible on virtual time."""
    return settings.model_copy(update={"delivery_backoff_s": 1.0, "delivery_backoff_max_s": 60.0})


def test_backoff_doubles_with_jitter_up_to_its_cap() -> None:
    policy = RetryPolicy(0.5, 60.0, Settings(), rng=random.Random(7))
    for failures, base in [(1, 0.5), (2, 1.0), (3, 2.0), (4, 4.0), (8, 60.0), (500, 60.0), (10**9, 60.0)]:
        delays = [policy.delay_s(failures) for _ in range(200)]
        assert base / 2 <= min(delays) and max(delays) <= base  # "equal jitter": [half, all] of it
        assert max(delays) - min(delays) > base / 4  # and it is spread, not a constant


async def test_temporary_failures_are_retried_by_time_then_delivered(
        make_dispatcher: Callable[..., Any], timed: Settings, robot: Robot, webhook: Receiver) -> None:
    webhook.fail_next = 2
    running: Running = await make_dispatcher(timed)
    d = await running.dispatcher.accept(medium(clock=running.clock))
    assert d is not None
    await running.sent()
    first = _row(running, d.observation_id, Channel.WEBHOOK)
    assert first.delivery.status is DeliveryStatus.RETRYING and first.delivery.attempts == 1
    assert first.next_attempt_at is not None
    wait = seconds_between(running.clock.now(), first.next_attempt_at)
    assert 0.5 <= wait <= 1.0  # the first backoff, 1 s with jitter
    assert running.dispatcher.scheduler is not None and running.dispatcher.scheduler.waiting() == 1
    await running.advance(wait - 0.1)  # not before it is due
    await running.sent()
    assert _row(running, d.observation_id, Channel.WEBHOOK).delivery.attempts == 1
    took = await running.drive(10, lambda: _row(running, d.observation_id, Channel.WEBHOOK).delivery.status
                               is DeliveryStatus.DELIVERED, step_s=0.1, what="delivered after retries")
    assert took <= 3.0  # 1 s, then 2 s at most
    r = _row(running, d.observation_id, Channel.WEBHOOK)
    assert r.delivery.attempts == 3 and r.next_attempt_at is None
    attempts = running.dispatcher.store.attempts(r.delivery.delivery_id)
    assert [a["ok"] for a in attempts] == [0, 0, 1] and "503" in attempts[0]["error"]
    assert len(webhook.requests) == 3 and len(webhook.processed) == 1
    assert len({x.key for x in webhook.requests}) == 1  # the same key on every attempt


async def test_an_smtp_outage_of_60_s_loses_no_mail(make_dispatcher: Callable[..., Any], timed: Settings,
                                                    robot: Robot, smtp: SmtpServer, webhook: Receiver) -> None:
    """Finding 1: with the mail server down for 10 s, 2 of 10 High mails were dead-lettered for good,
    and the others waited behind the retries. Now: down for 60 s, all 20 mails (remote and CAP) go
    out once it is back, each once; meanwhile nothing else waits for them."""
    running: Running = await make_dispatcher(timed)
    smtp.down()
    dead_before = _dead_letters("email", "window") + _dead_letters("email", "attempts")
    highs = [await running.dispatcher.accept(assessment(zone=f"z{n}", clock=running.clock)) for n in range(10)]
    ids = [h.observation_id for h in highs if h is not None]
    # The webhook of the same decisions does not wait for the mail server: delivered with no time passing.
    await until(lambda: len(webhook.processed) == 10, what="webhooks while SMTP is down")
    await running.drive(60)
    mail = [_row(running, o, ch) for o in ids for ch in (Channel.EMAIL, Channel.CAP_EMAIL)]
    assert {r.delivery.status for r in mail} == {DeliveryStatus.RETRYING}  # none given up
    # Backoff, not a busy loop: 1 + 1 + 2 + 4 + 8 + 16 + 32 s leaves at most 8 attempts in 60 s.
    assert all(2 <= r.delivery.attempts <= 8 for r in mail)
    smtp.up()
    took = await running.drive(70, lambda: len(smtp.messages) == 20, what="every mail after the outage")
    assert took <= 61  # the next attempt comes within one capped backoff
    await running.sent()
    assert len(set(message_ids(smtp.messages))) == 20  # each mail once
    mail = [_row(running, o, ch) for o in ids for ch in (Channel.EMAIL, Channel.CAP_EMAIL)]
    assert {r.delivery.status for r in mail} == {DeliveryStatus.DELIVERED}
    assert _dead_letters("email", "window") + _dead_letters("email", "attempts") == dead_before


async def test_one_dead_robot_does_not_delay_another(make_dispatcher: Callable[..., Any], settings: Settings,
                                                     robot: Robot) -> None:
    """Each receiver has its own lane: while robot r1 does not acknowledge (each attempt lasts the
    5 s delivery timeout), robot r2's speech goes at once, before any of r1's attempts has ended."""
    robot.offline_robots.add("r1")
    running: Running = await make_dispatcher(settings.model_copy(update={"delivery_timeout_s": 5.0}))
    stuck = [await running.dispatcher.accept(assessment(robot="r1", zone=f"z{n}", clock=running.clock))
             for n in range(4)]
    other = await running.dispatcher.accept(assessment(robot="r2", zone="hall", clock=running.clock))
    assert other is not None and all(stuck)
    await until(lambda: any(s.observation_id == other.observation_id for s in robot.speech), timeout=4,
                what="r2's speech")
    speech = [_row(running, s.observation_id, Channel.SPEECH) for s in stuck if s is not None]
    assert all(r.delivery.attempts == 0 for r in speech)  # r1's first attempts are still under way


async def test_client_error_is_not_retried(running: Running, robot: Robot, webhook: Receiver) -> None:
    webhook.fail_next, webhook.fail_status = 100, 400
    before = _dead_letters("webhook", "refused")
    d = await running.dispatcher.accept(medium(clock=running.clock))
    assert d is not None
    await until(lambda: _row(running, d.observation_id, Channel.WEBHOOK).delivery.status
                is DeliveryStatus.DEAD_LETTER, what="dead letter")
    r = _row(running, d.observation_id, Channel.WEBHOOK)
    assert r.delivery.attempts == 1 and "refused" in (r.delivery.last_error or "")
    assert "400" in (r.delivery.last_error or "")
    assert _dead_letters("webhook", "refused") == before + 1


@pytest.mark.parametrize("status", [408, 429, 500, 503])
async def test_retryable_http_statuses_are_retried(running: Running, robot: Robot, webhook: Receiver,
                                                   status: int) -> None:
    webhook.fail_next, webhook.fail_status = 1, status
    d = await running.dispatcher.accept(medium(clock=running.clock))
    assert d is not None
    await running.drive(5, lambda: _row(running, d.observation_id, Channel.WEBHOOK).delivery.status
                        is DeliveryStatus.DELIVERED, what="delivered on the second attempt")
    assert _row(running, d.observation_id, Channel.WEBHOOK).delivery.attempts == 2


async def test_refused_mail_address_dead_letters_at_once(running: Running, robot: Robot, smtp: SmtpServer) -> None:
    smtp.mailbox.refuse.add("oncall@example.org")
    d = await running.dispatcher.accept(medium(clock=running.clock))
    assert d is not None
    await until(lambda: _row(running, d.observation_id, Channel.EMAIL).delivery.status
                is DeliveryStatus.DEAD_LETTER, what="refused")
    r = _row(running, d.observation_id, Channel.EMAIL)
    assert r.delivery.attempts == 1 and "550" in (r.delivery.last_error or "")


async def test_a_busy_mailbox_is_retried(running: Running, robot: Robot, smtp: SmtpServer) -> None:
    """An SMTP 4xx for the recipient (mailbox busy, greylisting) is temporary: retried, then delivered."""
    smtp.mailbox.refuse.add("oncall@example.org")
    smtp.mailbox.refuse_reply = "450 mailbox busy, try later"
    d = await running.dispatcher.accept(medium(clock=running.clock))
    assert d is not None
    await running.sent()
    assert _row(running, d.observation_id, Channel.EMAIL).delivery.status is DeliveryStatus.RETRYING
    smtp.mailbox.refuse.clear()
    await running.drive(5, lambda: _row(running, d.observation_id, Channel.EMAIL).delivery.status
                        is DeliveryStatus.DELIVERED, what="delivered once the mailbox is free")


async def test_a_channel_dead_letters_when_its_window_ends(make_dispatcher: Callable[..., Any], timed: Settings,
                                                           robot: Robot, webhook: Receiver) -> None:
    """SAYSO_DELIVERY_RETRY_WINDOWS: speech to a robot that never acknowledges is given up after its
    own 30 s window, the last attempt at the window's end; the webhook keeps the default window."""
    robot.offline_topics.add(Topic.SPEECH)
    webhook.fail_next = 10**6
    s = timed.model_copy(update={"delivery_timeout_s": 0.1, "delivery_retry_windows": "speech=30"})
    running: Running = await make_dispatcher(s)
    before = _dead_letters("speech", "window")
    d = await running.dispatcher.accept(medium(clock=running.clock))
    assert d is not None
    await running.drive(29)
    assert _row(running, d.observation_id, Channel.SPEECH).delivery.status is DeliveryStatus.RETRYING
    await running.drive(5, lambda: _row(running, d.observation_id, Channel.SPEECH).delivery.status
                        is DeliveryStatus.DEAD_LETTER, what="speech dead letter")
    speech = _row(running, d.observation_id, Channel.SPEECH)
    times = [a["at"] for a in running.dispatcher.store.attempts(speech.delivery.delivery_id)]
    assert 4 <= len(times) <= 7  # 0, ~1, ~3, ~7, ~15, then the window's end
    assert seconds_between(speech.delivery.created_at, speech.delivery.updated_at) == pytest.approx(30, abs=0.6)
    assert "retry window (30 s) ended" in (speech.delivery.last_error or "")
    assert "acknowledge" in (speech.delivery.last_error or "")
    assert _dead_letters("speech", "window") == before + 1
    assert _row(running, d.observation_id, Channel.WEBHOOK).delivery.status is DeliveryStatus.RETRYING


async def test_an_attempt_cap_still_works_when_set(make_dispatcher: Callable[..., Any], settings: Settings,
                                                   robot: Robot, webhook: Receiver) -> None:
    webhook.fail_next = 100
    running: Running = await make_dispatcher(settings.model_copy(update={"delivery_attempts": 3}))
    d = await running.dispatcher.accept(medium(clock=running.clock))
    assert d is not None
    await running.drive(5, lambda: _row(running, d.observation_id, Channel.WEBHOOK).delivery.status
                        is DeliveryStatus.DEAD_LETTER, step_s=0.05, what="dead letter after the cap")
    r = _row(running, d.observation_id, Channel.WEBHOOK)
    assert r.delivery.attempts == 3 and "SAYSO_DELIVERY_ATTEMPTS (3)" in (r.delivery.last_error or "")


async def test_unset_channels_are_skipped_and_reported(make_dispatcher: Callable[..., Any], settings: Settings,
                                                       robot: Robot) -> None:
    s = Settings(db_path=settings.db_path, tts="none")
    running: Running = await make_dispatcher(s)
    details = [p.detail for p in running.component.problems()]
    assert "email: SAYSO_SMTP_HOST not set" in details
    assert "webhook: SAYSO_WEBHOOK_REMOTE_URL not set" in details
    assert "cap_email: SAYSO_SMTP_HOST not set" in details
    assert any(x.startswith("api:") for x in details) and any(x.startswith("cap:") for x in details)
    d = await running.dispatcher.accept(medium(clock=running.clock))
    assert d is not None
    channels = {r.delivery.channel for r in running.dispatcher.store.deliveries(observation_id=d.observation_id)}
    assert channels == {Channel.SPEECH, Channel.VISUAL, Channel.ALARM, Channel.NAV}
    await until(lambda: bool(robot.speech), what="speech without TTS")
    assert robot.speech[0].wav == b"" and robot.speech[0].text == d.message


async def test_url_secrets_stay_out_of_targets_errors_and_logs(make_dispatcher: Callable[..., Any],
                                                                settings: Settings, robot: Robot,
                                                                webhook: Receiver,
                                                                caplog: pytest.LogCaptureFixture) -> None:
    """INTERFACES: secrets never appear in logs or responses. A webhook URL may carry user:password and a
    `?token=`; a failing delivery's target, last_error, attempts and log lines show neither."""
    secret_url = webhook.url.replace("http://", "http://bob:hunter2PW@") + "/hook?token=tokQS"
    webhook.fail_next, webhook.fail_status = 100, 503
    running: Running = await make_dispatcher(settings.model_copy(update={"webhook_remote_url": secret_url}))
    with caplog.at_level(logging.DEBUG, logger="sayso"):
        d = await running.dispatcher.accept(medium(clock=running.clock))
        assert d is not None
        await running.drive(1)  # a few failed attempts (the first one is logged)
        webhook.fail_status = 403  # then a refusal: dead-lettered, logged
        await running.drive(5, lambda: _row(running, d.observation_id, Channel.WEBHOOK).delivery.status
                            is DeliveryStatus.DEAD_LETTER, what="dead letter")
    r = _row(running, d.observation_id, Channel.WEBHOOK)
    assert r.delivery.target == f"{webhook.url}/hook"
    ours = "\n".join(rec.getMessage() for rec in caplog.records if rec.name.startswith("sayso"))
    # (httpx's own per-request line is held at WARNING by `sayso`'s logging setup in services/cli.py)
    assert "dead-lettered" in ours and "are failing" in ours
    attempts = running.dispatcher.store.attempts(r.delivery.delivery_id)
    shown = [r.delivery.model_dump_json(), ours, *(str(a["error"]) for a in attempts)]
    assert "403" in (r.delivery.last_error or "") and "503" in str(attempts[0]["error"])  # still says what
    for text in shown:
        assert "hunter2PW" not in text and "tokQS" not in text
    assert webhook.requests and webhook.requests[0].path == "/hook"  # the real URL was still used
