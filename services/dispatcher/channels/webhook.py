"""A JSON webhook for remote recipients (Alertmanager's webhook shape: one document per notification).

With SAYSO_WEBHOOK_SECRET set, every request is signed (the scheme Stripe and GitHub use):
`X-Sayso-Timestamp: <unix seconds>` and `X-Sayso-Signature: sha256=<hex>`, where the hex is
HMAC-SHA256(secret, "<timestamp>." + body) over the exact body bytes. A receiver recomputes it,
compares in constant time and refuses timestamps far from its clock (replays); `verify` below is
that check. Each attempt is signed afresh, so a retry never carries a stale timestamp.
"""

from __future__ import annotations

import hashlib
import hmac
import json
import time
from typing import Any

import httpx
from pydantic import SecretStr

from services.dispatcher.channels.base import NotifyContext, message_text, subject_line
from services.dispatcher.channels.http import post, safe_url
from services.dispatcher.records import Note
from shared.contracts import Decision, Delivery

SIGNATURE_HEADER = "X-Sayso-Signature"
TIMESTAMP_HEADER = "X-Sayso-Timestamp"
TOLERANCE_S = 300  # how far a receiver should accept the timestamp from its own clock


def document(delivery: Delivery, decision: Decision, ctx: NotifyContext) -> dict[str, Any]:
    return {
        "version": "1",
        "kind": ctx.note.value,  # announce | renotify | reset | fallback | oncall | resolved
        "reminder": ctx.reminder if ctx.note is not Note.ONCALL else 0,
        "step": ctx.reminder if ctx.note is Note.ONCALL else None,  # the on-call step

        "idempotency_key": delivery.idempotency_key,
        "title": subject_line(decision, ctx),
        "message": message_text(decision, ctx),
        "incident": ctx.incident.model_dump(mode="json", exclude={"deliveries"}) if ctx.incident else None,
        "decision": decision.model_dump(mode="json"),
    }


def signature(secret: str, timestamp: int, body: bytes) -> str:
    """`sha256=<hex>` of HMAC-SHA256(secret, "<timestamp>." + body)."""
    mac = hmac.new(secret.encode(), f"{timestamp}.".encode() + body, hashlib.sha256)
    return "sha256=" + mac.hexdigest()


def signed_headers(secret: str, body: bytes, now: float | None = None) -> dict[str, str]:
    timestamp = int(time.time() if now is None else now)
    return {TIMESTAMP_HEADER: str(timestamp), SIGNATURE_HEADER: signature(secret, timestamp, body)}


def verify(secret: str, body: bytes, timestamp: str, given: str, *, now: float | None = None,
           tolerance_s: float = TOLERANCE_S) -> bool:
    """What a receiver does: the timestamp is recent and the signature matches the exact body."""
    if not timestamp.isdigit():
        return False
    current = time.time() if now is None else now
    if abs(current - int(timestamp)) > tolerance_s:
        return False
    return hmac.compare_digest(signature(secret, int(timestamp), body), given)


class WebhookNotifier:
    def __init__(self, client: httpx.AsyncClient, url: str, timeout_s: float,
                 secret: SecretStr | None = None) -> None:
        self.client = client
        self.url = url
        self.timeout_s = timeout_s
        self.secret = secret.get_secret_value() if secret is not None and secret.get_secret_value() else None

    def target(self) -> str:
        return safe_url(self.url)  # credentials and a token in the query string are secrets

    async def notify(self, delivery: Delivery, decision: Decision, ctx: NotifyContext) -> None:
        body = json.dumps(document(delivery, decision, ctx)).encode()
        headers = signed_headers(self.secret, body) if self.secret else None
        await post(self.client, self.url, key=delivery.idempotency_key, content=body,
                   content_type="application/json", timeout_s=self.timeout_s, headers=headers)
