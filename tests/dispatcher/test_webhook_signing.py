"""Webhooks signed with SAYSO_WEBHOOK_SECRET (HMAC-SHA256), checked by a real loopback receiver that
verifies them with its own code, as docs/dispatcher.md tells a receiver to."""

from __future__ import annotations

import hashlib
import hmac
from collections.abc import Callable, Iterator
from typing import Any

import pytest
from pydantic import SecretStr

from services.dispatcher.channels.webhook import signature, verify
from shared.contracts import Channel, DeliveryStatus
from shared.settings import Settings
from tests.dispatcher.conftest import assessment
from tests.dispatcher.harness import Receiver, Robot, until

SECRET = "whsec-test-9f2c"


@pytest.fixture
def verifying() -> Iterator[Receiver]:
    r = Receiver(secret=SECRET).start()
    yield r
    r.stop()


def _webhook_settings(settings: Settings, receiver: Receiver, secret: str | None) -> Settings:
    return settings.model_copy(update={"webhook_remote_url": f"{receiver.url}/hook",
                                       "webhook_secret": SecretStr(secret) if secret else None})


async def test_signed_webhook_is_verified_by_the_receiver(
    make_dispatcher: Callable[..., Any], settings: Settings, robot: Robot, verifying: Receiver
) -> None:
    running = await make_dispatcher(_webhook_settings(settings, verifying, SECRET))
    d = await running.dispatcher.accept(assessment(clock=running.clock))
    assert d is not None
    await until(lambda: len(verifying.processed) == 1, what="signed webhook accepted")
    (hook,) = verifying.processed.values()
    assert verifying.rejected == []
    assert hook.signature.startswith("sha256=") and len(hook.signature) == len("sha256=") + 64
    # The signature covers the exact body: one byte changed and it no longer verifies.
    assert verify(SECRET, hook.body, hook.timestamp, hook.signature)
    assert not verify(SECRET, hook.body + b" ", hook.timestamp, hook.signature)
    assert not verify("another-secret", hook.body, hook.timestamp, hook.signature)
    assert not verify(SECRET, hook.body, str(int(hook.timestamp) - 3600), hook.signature)  # a replay
    assert SECRET not in hook.body.decode()  # the secret itself never travels


async def test_wrong_secret_is_refused_and_dead_lettered(
    make_dispatcher: Callable[..., Any], settings: Settings, robot: Robot, verifying: Receiver
) -> None:
    running = await make_dispatcher(_webhook_settings(settings, verifying, "not-the-receivers-secret"))
    d = await running.dispatcher.accept(assessment(clock=running.clock))
    assert d is not None

    def webhook_row() -> Any:
        rows = [r for r in running.dispatcher.store.deliveries(incident_id=d.incident_id)
                if r.delivery.channel is Channel.WEBHOOK]
        return rows[0] if rows and rows[0].delivery.status is DeliveryStatus.DEAD_LETTER else None

    await until(lambda: webhook_row() is not None, what="webhook dead-lettered")
    assert len(verifying.rejected) == 1 and verifying.processed == {}  # a 401 is not retried
    assert "401" in (webhook_row().delivery.last_error or "")
    assert "not-the-receivers-secret" not in (webhook_row().delivery.last_error or "")


async def test_without_a_secret_nothing_is_signed(
    make_dispatcher: Callable[..., Any], settings: Settings, robot: Robot, webhook: Receiver
) -> None:
    running = await make_dispatcher(_webhook_settings(settings, webhook, None))
    await running.dispatcher.accept(assessment(clock=running.clock))
    await until(lambda: len(webhook.processed) == 1, what="webhook")
    (hook,) = webhook.processed.values()
    assert hook.signature == "" and hook.timestamp == ""


def test_signature_is_the_documented_hmac() -> None:
    body = b'{"version":"1"}'
    expected = "sha256=" + hmac.new(b"k", b"1700000000." + body, hashlib.sha256).hexdigest()
    assert signature("k", 1700000000, body) == expected
    assert verify("k", body, "1700000000", expected, now=1700000100)
    assert not verify("k", body, "1700000000", expected, now=1700000000 + 301)
    assert not verify("k", body, "17e8", expected, now=1700000000)
