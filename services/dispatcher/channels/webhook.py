"""A JSON webhook for remote recipients (Alertmanager's webhook shape: one document per notification)."""

from __future__ import annotations

import json
from typing import Any

import httpx

from services.dispatcher.channels.base import NotifyContext, message_text, subject_line
from services.dispatcher.channels.http import post, safe_url
from shared.contracts import Decision, Delivery


def document(delivery: Delivery, decision: Decision, ctx: NotifyContext) -> dict[str, Any]:
    return {
        "version": "1",
        "kind": ctx.note.split(":")[0],
        "reminder": ctx.reminder,
        "idempotency_key": delivery.idempotency_key,
        "title": subject_line(decision, ctx),
        "message": message_text(decision, ctx),
        "incident": ctx.incident.model_dump(mode="json", exclude={"deliveries"}) if ctx.incident else None,
        "decision": decision.model_dump(mode="json"),
    }


class WebhookNotifier:
    def __init__(self, client: httpx.AsyncClient, url: str, timeout_s: float) -> None:
        self.client = client
        self.url = url
        self.timeout_s = timeout_s

    def target(self) -> str:
        return safe_url(self.url)  # credentials and a token in the query string are secrets

    async def notify(self, delivery: Delivery, decision: Decision, ctx: NotifyContext) -> None:
        body = json.dumps(document(delivery, decision, ctx)).encode()
        await post(self.client, self.url, key=delivery.idempotency_key, content=body,
                   content_type="application/json", timeout_s=self.timeout_s)
