"""`POST /v1/deliveries/{id}/retry` re-drives a dead letter: the same idempotency key, a new retry
window; 404 for an unknown delivery and 409 for one that is not dead-lettered, each with a sentence."""

from __future__ import annotations

from collections.abc import AsyncIterator, Callable
from typing import Any

import httpx
import pytest
from prometheus_client import REGISTRY

from services.dispatcher.records import DeliveryRow
from shared.contracts import Channel, DeliveryStatus
from shared.http import build_app
from shared.settings import Settings
from tests.dispatcher.conftest import Running, medium
from tests.dispatcher.harness import Receiver, Robot, until


@pytest.fixture
async def client(running: Running) -> AsyncIterator[httpx.AsyncClient]:
    app = build_app([running.component], running.dispatcher.settings)
    async with httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://t") as c:
        yield c


def _webhook(running: Running, observation_id: str) -> DeliveryRow:
    return next(r for r in running.dispatcher.store.deliveries(observation_id=observation_id)
                if r.delivery.channel is Channel.WEBHOOK)


async def _dead_webhook(running: Running, webhook: Receiver) -> DeliveryRow:
    webhook.fail_next, webhook.fail_status = 1, 410  # the receiver refuses (a misconfigured endpoint)
    d = await running.dispatcher.accept(medium(clock=running.clock))
    assert d is not None
    await until(lambda: _webhook(running, d.observation_id).delivery.status is DeliveryStatus.DEAD_LETTER,
                what="dead letter")
    return _webhook(running, d.observation_id)


async def test_a_dead_letter_is_re_driven_with_the_same_key(running: Running, robot: Robot, webhook: Receiver,
                                                            client: httpx.AsyncClient) -> None:
    dead = await _dead_webhook(running, webhook)
    assert dead.delivery.attempts == 1 and not webhook.processed
    before = REGISTRY.get_sample_value("sayso_delivery_redrives_total", {"channel": "webhook"}) or 0
    r = await client.post(f"/v1/deliveries/{dead.delivery.delivery_id}/retry")  # the endpoint is fixed now
    assert r.status_code == 202, r.text
    assert r.json()["status"] == "pending" and r.json()["idempotency_key"] == dead.delivery.idempotency_key
    await until(lambda: _webhook(running, dead.delivery.observation_id).delivery.status
                is DeliveryStatus.DELIVERED, what="re-driven delivery")
    again = _webhook(running, dead.delivery.observation_id)
    assert again.delivery.attempts == 2 and again.base_attempts == 1
    assert list(webhook.processed) == [dead.delivery.idempotency_key]
    assert [a["ok"] for a in running.dispatcher.store.attempts(dead.delivery.delivery_id)] == [0, 1]
    assert REGISTRY.get_sample_value("sayso_delivery_redrives_total", {"channel": "webhook"}) == before + 1
    # Delivered now: a second re-drive is a conflict, said in a sentence.
    r = await client.post(f"/v1/deliveries/{dead.delivery.delivery_id}/retry")
    assert r.status_code == 409 and "delivered, not dead_letter" in r.json()["detail"]


async def test_a_re_driven_delivery_gets_a_new_window(make_dispatcher: Callable[..., Any], settings: Settings,
                                                      robot: Robot, webhook: Receiver) -> None:
    """A dead letter whose window ended: re-driven, it is retried again for a whole window, from now."""
    s = settings.model_copy(update={"delivery_retry_windows": "webhook=10", "delivery_backoff_s": 1.0})
    running: Running = await make_dispatcher(s)
    webhook.fail_next = 10**6
    d = await running.dispatcher.accept(medium(clock=running.clock))
    assert d is not None
    await running.drive(15, lambda: _webhook(running, d.observation_id).delivery.status
                        is DeliveryStatus.DEAD_LETTER, what="window over")
    await running.dispatcher.redrive(_webhook(running, d.observation_id).delivery.delivery_id)
    row = _webhook(running, d.observation_id)
    assert row.retry_until is not None and (row.retry_until - running.clock.now()).total_seconds() == 10
    await running.drive(8)
    assert _webhook(running, d.observation_id).delivery.status is DeliveryStatus.RETRYING  # not given up at once
    webhook.fail_next = 0
    await running.drive(5, lambda: _webhook(running, d.observation_id).delivery.status
                        is DeliveryStatus.DELIVERED, what="delivered in its new window")


async def test_unknown_pending_and_bad_ids_are_refused_with_a_sentence(running: Running, robot: Robot,
                                                                        webhook: Receiver,
                                                                        client: httpx.AsyncClient) -> None:
    r = await client.post("/v1/deliveries/nope/retry")
    assert r.status_code == 404 and "GET /v1/incidents" in r.json()["detail"] and r.json()["field"] == "delivery_id"
    r = await client.post("/v1/deliveries/a*b/retry")
    assert r.status_code == 400 and r.json()["field"] == "delivery_id"
    webhook.fail_next = 10**6  # failing, so still retrying (not dead-lettered)
    d = await running.dispatcher.accept(medium(clock=running.clock))
    assert d is not None
    await running.sent()
    pending = _webhook(running, d.observation_id)
    assert pending.delivery.status is DeliveryStatus.RETRYING
    r = await client.post(f"/v1/deliveries/{pending.delivery.delivery_id}/retry")
    assert r.status_code == 409 and "retrying, not dead_letter" in r.json()["detail"]
    assert "retried by itself" in r.json()["detail"]
    assert _webhook(running, d.observation_id).delivery.attempts == pending.delivery.attempts  # nothing changed


async def test_a_dead_letter_for_a_channel_no_longer_configured_is_a_conflict(
        make_dispatcher: Callable[..., Any], settings: Settings, robot: Robot, webhook: Receiver) -> None:
    first: Running = await make_dispatcher(settings)
    dead = await _dead_webhook(first, webhook)
    await first.component.stop()
    second: Running = await make_dispatcher(settings.model_copy(update={"webhook_remote_url": None}))
    app = build_app([second.component], second.dispatcher.settings)
    async with httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://t") as c:
        r = await c.post(f"/v1/deliveries/{dead.delivery.delivery_id}/retry")
    assert r.status_code == 409 and "not configured now" in r.json()["detail"]
    row = second.dispatcher.store.delivery(dead.delivery.delivery_id)
    assert row is not None and row.delivery.status is DeliveryStatus.DEAD_LETTER
