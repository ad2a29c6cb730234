"""Coordination recipients: a JSON API call (with an Idempotency-Key) and the CAP 1.2 document,
POSTed to the coordination endpoint and/or mailed to the coordination address."""

from __future__ import annotations

import json

import httpx

from services.dispatcher.channels.base import NotifyContext, NotifyError
from services.dispatcher.channels.email import EmailNotifier
from services.dispatcher.channels.http import post, safe_url
from services.dispatcher.channels.webhook import document
from shared.contracts import Decision, Delivery

CAP_CONTENT_TYPE = "application/cap+xml"


class ApiNotifier:
    def __init__(self, client: httpx.AsyncClient, url: str, timeout_s: float) -> None:
        self.client = client
        self.url = url
        self.timeout_s = timeout_s

    def target(self) -> str:
        return safe_url(self.url)

    async def notify(self, delivery: Delivery, decision: Decision, ctx: NotifyContext) -> None:
        body = document(delivery, decision, ctx)
        body["request"] = "dispatch_help" if decision.feasibility.value == "Help Needed" else "inform"
        await post(self.client, self.url, key=delivery.idempotency_key, content=json.dumps(body).encode(),
                   content_type="application/json", timeout_s=self.timeout_s)


class CapNotifier:
    def __init__(
        self, client: httpx.AsyncClient, url: str | None, email: EmailNotifier | None, timeout_s: float
    ) -> None:
        self.client = client
        self.url = url
        self.email = email
        self.timeout_s = timeout_s

    def target(self) -> str:
        parts = [safe_url(self.url)] if self.url else []
        return ", ".join(parts + ([self.email.target()] if self.email else []))

    async def notify(self, delivery: Delivery, decision: Decision, ctx: NotifyContext) -> None:
        if ctx.cap_xml is None:
            raise NotifyError("no CAP document for this delivery", recoverable=False)
        # Both targets see the same idempotency key, so a retry after one of them failed is harmless.
        if self.url:
            await post(self.client, self.url, key=delivery.idempotency_key, content=ctx.cap_xml.encode(),
                       content_type=CAP_CONTENT_TYPE, timeout_s=self.timeout_s)
        if self.email:
            await self.email.notify(delivery, decision, ctx)
