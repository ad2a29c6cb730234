"""Real parts for the dispatcher tests: an HTTP receiver (uvicorn in a thread) that deduplicates by
Idempotency-Key like a well-behaved webhook consumer, an aiosmtpd SMTP server, and a robot that
serves the nearby channels on the bus and acknowledges them, as the edge does."""

from __future__ import annotations

import asyncio
import hashlib
import hmac
import json
import threading
import time
from collections.abc import AsyncIterator, Callable
from contextlib import asynccontextmanager
from dataclasses import dataclass, field
from email import message_from_bytes, policy
from email.message import EmailMessage
from typing import Any

import uvicorn
from aiosmtpd.controller import Controller
from pydantic import BaseModel
from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import JSONResponse, Response
from starlette.routing import Route

from shared.bus import Bus
from shared.contracts import AlarmState, NavHazard, SpeechAlert, VisualAlert
from shared.keys import Topic, all_robots
from shared.procs import free_port


@dataclass
class Received:
    path: str
    key: str
    content_type: str
    body: bytes
    signature: str = ""
    timestamp: str = ""

    def json(self) -> Any:
        return json.loads(self.body)


def message_ids(messages: list[EmailMessage]) -> list[str]:
    return [str(m["Message-ID"]) for m in messages]


class Receiver:
    """POST anywhere: records every request; processes each Idempotency-Key once.

    `fail_next` answers that many requests with `fail_status` first; `delay_s` makes it slow.
    With `secret`, it verifies X-Sayso-Signature as docs/dispatcher.md tells a receiver to (its own
    HMAC code, not the dispatcher's) and answers 401 to a request that fails."""

    def __init__(self, delay_s: float = 0.0, secret: str | None = None) -> None:
        self.delay_s = delay_s
        self.secret = secret
        self.rejected: list[Received] = []
        self.fail_next = 0
        self.fail_status = 503
        self.requests: list[Received] = []
        self.processed: dict[str, Received] = {}
        self.processed_twice: list[str] = []
        self.lock = threading.Lock()
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        app = Starlette(routes=[Route("/{path:path}", self._handle, methods=["POST"])])
        # A request the dispatcher abandoned when it stopped (cancelled mid-send) must not hold the
        # receiver's shutdown for uvicorn's keep-alive wait.
        self.server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=self.port, log_level="error",
                                                    lifespan="off", timeout_graceful_shutdown=1))
        self.thread = threading.Thread(target=self.server.run, daemon=True)

    async def _handle(self, request: Request) -> Response:
        body = await request.body()
        rec = Received(request.url.path, request.headers.get("idempotency-key", ""),
                       request.headers.get("content-type", ""), body,
                       request.headers.get("x-sayso-signature", ""), request.headers.get("x-sayso-timestamp", ""))
        if self.secret is not None and not self._signed(rec):
            with self.lock:
                self.rejected.append(rec)
            return JSONResponse({"error": "bad signature"}, 401)
        with self.lock:
            self.requests.append(rec)
            if self.fail_next > 0:
                self.fail_next -= 1
                return JSONResponse({"error": "try later"}, self.fail_status)
        if self.delay_s:
            await asyncio.sleep(self.delay_s)
        with self.lock:
            if rec.key in self.processed:  # a retry of something already done: acknowledge, do nothing
                return JSONResponse({"duplicate": True})
            self.processed[rec.key] = rec
        return JSONResponse({"ok": True})

    def _signed(self, rec: Received) -> bool:
        """sha256=HMAC-SHA256(secret, "<timestamp>." + body), timestamp within 5 minutes of now."""
        assert self.secret is not None
        if not rec.timestamp.isdigit() or abs(time.time() - int(rec.timestamp)) > 300:
            return False
        mac = hmac.new(self.secret.encode(), rec.timestamp.encode() + b"." + rec.body, hashlib.sha256)
        return hmac.compare_digest("sha256=" + mac.hexdigest(), rec.signature)

    def start(self) -> Receiver:
        self.thread.start()
        deadline = time.monotonic() + 10
        while not self.server.started:
            if time.monotonic() > deadline:
                raise RuntimeError("receiver did not start")
            time.sleep(0.01)
        return self

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(5)

    def by_type(self, content_type: str) -> list[Received]:
        with self.lock:
            return [r for r in self.processed.values() if r.content_type.startswith(content_type)]


class _Mailbox:
    def __init__(self) -> None:
        self.messages: list[EmailMessage] = []
        self.refuse: set[str] = set()
        self.refuse_reply = "550 no such user here"

    async def handle_RCPT(self, server: Any, session: Any, envelope: Any, address: str,
                          rcpt_options: Any) -> str:
        if address in self.refuse:
            return self.refuse_reply
        envelope.rcpt_tos.append(address)
        return "250 OK"

    async def handle_DATA(self, server: Any, session: Any, envelope: Any) -> str:
        msg = message_from_bytes(envelope.content, policy=policy.default)
        assert isinstance(msg, EmailMessage)
        self.messages.append(msg)
        return "250 Message accepted for delivery"


class SmtpServer:
    def __init__(self) -> None:
        self.mailbox = _Mailbox()
        self.port = free_port()
        self.controller = Controller(self.mailbox, hostname="127.0.0.1", port=self.port)
        self.running = False

    @property
    def messages(self) -> list[EmailMessage]:
        return self.mailbox.messages

    def start(self) -> SmtpServer:
        self.controller.start()
        self.running = True
        return self

    def stop(self) -> None:
        if self.running:
            self.controller.stop()
            self.running = False

    def down(self) -> None:
        """The mail server goes away: connections to its port are refused."""
        self.stop()

    def up(self) -> None:
        """...and comes back on the same port, with the mailbox it had."""
        self.controller = Controller(self.mailbox, hostname="127.0.0.1", port=self.port)
        self.start()


@dataclass
class Robot:
    """The edge side of the nearby channels: serves and acknowledges them, records what arrived."""

    bus: Bus
    speech: list[SpeechAlert] = field(default_factory=list)
    visual: list[VisualAlert] = field(default_factory=list)
    alarm: list[AlarmState] = field(default_factory=list)
    nav: list[NavHazard] = field(default_factory=list)
    delay_s: float = 0.0
    offline: bool = False
    offline_robots: set[str] = field(default_factory=set)  # these robots do not acknowledge
    offline_topics: set[Topic] = field(default_factory=set)  # nor these keys (e.g. a broken loudspeaker)

    def serve(self) -> Robot:
        def handler(store: list[Any], topic: Topic) -> Callable[[Any, str], Any]:
            async def handle(msg: BaseModel, _key: str) -> None:
                if (self.offline or getattr(msg, "robot_id", None) in self.offline_robots
                        or topic in self.offline_topics):
                    raise RuntimeError("robot offline")
                if self.delay_s:
                    await asyncio.sleep(self.delay_s)
                store.append(msg)

            return handle

        self.bus.serve(all_robots(Topic.SPEECH), SpeechAlert, handler(self.speech, Topic.SPEECH))
        self.bus.serve(all_robots(Topic.VISUAL), VisualAlert, handler(self.visual, Topic.VISUAL))
        self.bus.serve(all_robots(Topic.ALARM), AlarmState, handler(self.alarm, Topic.ALARM))
        self.bus.serve(all_robots(Topic.NAV_HAZARD), NavHazard, handler(self.nav, Topic.NAV_HAZARD))
        return self

    def total(self) -> int:
        return len(self.speech) + len(self.visual) + len(self.alarm) + len(self.nav)


async def until(condition: Callable[[], bool], timeout: float = 10.0, what: str = "condition") -> None:
    """Wait (on the real clock) until `condition()` holds: deliveries are real I/O."""
    deadline = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout}s waiting for {what}")
        await asyncio.sleep(0.01)


@asynccontextmanager
async def served(app: Any) -> AsyncIterator[str]:
    """An ASGI app on a real uvicorn server on loopback, in this event loop (the dispatcher's)."""
    port = free_port()
    server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning", lifespan="off"))
    task = asyncio.create_task(server.serve())
    await until(lambda: server.started, what="server started")
    try:
        yield f"http://127.0.0.1:{port}"
    finally:
        server.should_exit = True
        await asyncio.wait_for(task, 10)
