"""Coordination recipients: a JSON API call (with an Idempotency-Key) and the CAP 1.2 document POSTed
to the coordination endpoint. The CAP document mailed to the coordination address is a delivery of
its own (`cap_email`, an `EmailNotifier` with the document attached), with its own key and status:
a mail server that is down never makes the POST go again."""

from __future__ import annotations

import json

import httpx

from services.dispatcher.channels.base import NotifyContext, NotifyError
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
    """The CAP document as `application/cap+xml`, POSTed with the delivery's Idempotency-Key."""

    def __init__(self, client: httpx.AsyncClient, url: str, timeout_s: float) -> None:
        self.client = client
        self.url = url
        self.timeout_s = timeout_s

    def target(self) -> str:
        return safe_url(self.url)

    async def notify(self, delivery: Delivery, decision: Decision, ctx: NotifyContext) -> None:
        if ctx.cap_xml is None:
            raise NotifyError("no CAP document for this delivery", recoverable=False)
        await post(self.client, self.url, key=delivery.idempotency_key, content=ctx.cap_xml.encode(),
                   content_type=CAP_CONTENT_TYPE, timeout_s=self.timeout_s)
