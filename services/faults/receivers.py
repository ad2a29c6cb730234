"""Real receivers for alerts, each counting what it accepted per idempotency key, and each able to
fail and come back on the same address:

- `HttpReceiver`: uvicorn on loopback, in a thread of its own. POSTs to any path; the key is the
  `Idempotency-Key` header (webhook, coordination API, CAP). `fail_with(500)` answers that status
  until `recover()`; `down()` closes the port (connections refused) until `up()`.
- `SmtpReceiver`: aiosmtpd on loopback; the key is the mail's `Message-ID`, which the dispatcher
  derives from the delivery's key. `down()` / `up()` as above.
- `RobotReceiver`: a zenoh client in a thread of its own that serves and acknowledges the nearby
  channels (speech, visual, alarm, navigation), as the edge's robot side does. Those messages carry
  no idempotency key: the robot counts them by (observation, channel), which is what the dispatcher's
  key names for a nearby delivery.

A receiver processes each key once (as a well-behaved consumer does) but counts every accepted
request, so a re-send after a success shows as a duplicate. Times are `time.perf_counter()` at
arrival, so a driver in the same process can measure submit → received.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import threading
import time
from collections import Counter, defaultdict
from collections.abc import Callable
from dataclasses import dataclass, field
from email import message_from_bytes, policy
from typing import Any

import uvicorn
from pydantic import BaseModel
from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import JSONResponse, Response
from starlette.routing import Route

from shared.procs import free_port


@dataclass
class Tally:
    """What one receiver accepted and refused, by key; thread-safe."""

    accepted: dict[str, list[float]] = field(default_factory=lambda: defaultdict(list))
    refused: Counter[str] = field(default_factory=Counter)
    tags: dict[str, str] = field(default_factory=dict)  # key → the observation (or alert) it is about
    lock: threading.Lock = field(default_factory=threading.Lock)
    _waiters: list[tuple[Callable[[str, str], bool], asyncio.AbstractEventLoop, asyncio.Future[float]]] = field(
        default_factory=list)

    def accept(self, key: str, tag: str = "") -> None:
        at = time.perf_counter()
        with self.lock:
            self.accepted[key].append(at)
            if tag:
                self.tags.setdefault(key, tag)
            waiters, self._waiters = self._waiters, []
            for match, loop, future in waiters:
                if match(key, tag):
                    loop.call_soon_threadsafe(_resolve, future, at)
                else:
                    self._waiters.append((match, loop, future))

    def refuse(self, key: str) -> None:
        with self.lock:
            self.refused[key] += 1

    def keys(self) -> set[str]:
        with self.lock:
            return {k for k, times in self.accepted.items() if times}

    def count(self, key: str) -> int:
        with self.lock:
            return len(self.accepted.get(key, ()))

    def first_at(self, tag: str) -> float | None:
        """When the first request about `tag` (an observation id) was accepted."""
        with self.lock:
            times = [t[0] for k, t in self.accepted.items() if t and self.tags.get(k) == tag]
        return min(times) if times else None

    async def arrival(self, tag: str, timeout_s: float) -> float:
        """Wait until a request about `tag` is accepted; its perf_counter time. TimeoutError after."""
        loop = asyncio.get_running_loop()
        future: asyncio.Future[float] = loop.create_future()
        with self.lock:
            times = [t[0] for k, t in self.accepted.items() if t and self.tags.get(k) == tag]
            if times:
                return min(times)
            self._waiters.append((lambda _k, t: t == tag, loop, future))
        return await asyncio.wait_for(future, timeout_s)


def _resolve(future: asyncio.Future[float], at: float) -> None:
    if not future.done():
        future.set_result(at)


def tag_of(body: bytes) -> str:
    """The observation a Sayso document is about, or the `alert_id` label of an Alertmanager webhook."""
    try:
        doc = json.loads(body)
    except ValueError:
        return ""
    if not isinstance(doc, dict):
        return ""
    decision = doc.get("decision")
    if isinstance(decision, dict) and isinstance(decision.get("observation_id"), str):
        return decision["observation_id"]
    alerts = doc.get("alerts")
    if isinstance(alerts, list) and alerts and isinstance(alerts[0], dict):
        return str(alerts[0].get("labels", {}).get("alert_id", ""))
    return ""


class _ServerThread:
    """A uvicorn server in a thread, stoppable and startable again on the same port."""

    def __init__(self, app: Any, port: int) -> None:
        self.app = app
        self.port = port
        self._server: uvicorn.Server | None = None
        self._thread: threading.Thread | None = None

    def start(self) -> None:
        # timeout_graceful_shutdown: a request the dispatcher abandoned must not hold a restart.
        self._server = uvicorn.Server(uvicorn.Config(self.app, host="127.0.0.1", port=self.port, log_level="error",
                                                     lifespan="off", access_log=False, timeout_graceful_shutdown=1))
        self._thread = threading.Thread(target=self._server.run, daemon=True, name=f"receiver-{self.port}")
        self._thread.start()
        deadline = time.monotonic() + 15
        while not self._server.started:
            if not self._thread.is_alive() or time.monotonic() > deadline:
                raise RuntimeError(f"the receiver on port {self.port} did not start")
            time.sleep(0.01)

    def stop(self) -> None:
        if self._server is not None and self._thread is not None:
            self._server.should_exit = True
            self._thread.join(10)
        self._server = self._thread = None

    @property
    def running(self) -> bool:
        return self._server is not None


class HttpReceiver:
    """POST anywhere on http://127.0.0.1:<port>; counts each Idempotency-Key it accepts (2xx)."""

    def __init__(self, port: int | None = None) -> None:
        self.port = port or free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.tally = Tally()
        self.failing_status: int | None = None
        self.requests = 0
        app = Starlette(routes=[Route("/{path:path}", self._handle, methods=["POST"])])
        self._server = _ServerThread(app, self.port)

    async def _handle(self, request: Request) -> Response:
        body = await request.body()
        key = request.headers.get("idempotency-key", "")
        self.requests += 1
        status = self.failing_status
        if status is not None:
            self.tally.refuse(key)
            return JSONResponse({"error": "the receiver is failing on purpose"}, status)
        self.tally.accept(key or f"no-key-{self.requests}", tag_of(body))
        return JSONResponse({"ok": True, "duplicate": self.tally.count(key) > 1})

    def start(self) -> HttpReceiver:
        self._server.start()
        return self

    def stop(self) -> None:
        self._server.stop()

    def fail_with(self, status: int) -> None:
        """Answer every request with `status` (e.g. 500) until `recover()`."""
        self.failing_status = status

    def recover(self) -> None:
        self.failing_status = None

    def down(self) -> None:
        """Close the port: connections are refused."""
        self._server.stop()

    def up(self) -> None:
        if not self._server.running:
            self._server.start()


class _Mailbox:
    def __init__(self, tally: Tally) -> None:
        self.tally = tally

    async def handle_DATA(self, server: Any, session: Any, envelope: Any) -> str:
        msg = message_from_bytes(envelope.content, policy=policy.default)
        key = key_of_message_id(str(msg.get("Message-ID", "")).strip("<>"))
        parts = key.split(":")  # `<scope>:<observation>:e<n>:<channel>...`
        self.tally.accept(key, parts[1] if len(parts) > 1 else "")
        return "250 Message accepted for delivery"


def key_of_message_id(message_id: str) -> str:
    """The delivery's idempotency key from its mail's Message-ID (`<key with : as .>@sayso`): ids are
    `[A-Za-z0-9_-]`, so every '.' was a ':'."""
    local = message_id.rsplit("@", 1)[0]
    return local.replace(".", ":")


class SmtpReceiver:
    """A real SMTP server (aiosmtpd) on loopback that goes down and comes back on the same port."""

    def __init__(self, port: int | None = None) -> None:
        import logging

        from aiosmtpd.controller import Controller  # the dev extra; the bench says so if it is missing

        logging.getLogger("mail.log").setLevel(logging.WARNING)  # a line per connection otherwise

        self._controller_type = Controller
        self.port = port or free_port()
        self.tally = Tally()
        self._mailbox = _Mailbox(self.tally)
        self._controller: Any = None

    def start(self) -> SmtpReceiver:
        self._controller = self._controller_type(self._mailbox, hostname="127.0.0.1", port=self.port)
        self._controller.start()
        return self

    def stop(self) -> None:
        if self._controller is not None:
            self._controller.stop()
            self._controller = None

    def down(self) -> None:
        self.stop()

    def up(self) -> None:
        if self._controller is None:
            self.start()


NEARBY_TOPICS = {"speech": "alert/speech", "visual": "alert/visual", "alarm": "alarm", "nav": "nav/hazard"}


def nearby_key(observation_id: str, channel: str) -> str:
    """How a robot's receipt is counted: a nearby delivery has one (observation, channel)."""
    return f"{observation_id}|{channel}"


class RobotReceiver:
    """The robot side of the nearby channels, on its own zenoh session to the router (own thread and
    event loop), acknowledging every alert for every robot. `down()` closes the session."""

    def __init__(self, router_endpoint: str) -> None:
        self.endpoint = router_endpoint
        self.tally = Tally()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._thread: threading.Thread | None = None
        self._bus: Any = None

    def start(self) -> RobotReceiver:
        ready = threading.Event()

        def run() -> None:
            loop = asyncio.new_event_loop()
            self._loop = loop
            loop.call_soon(ready.set)
            loop.run_forever()
            loop.close()

        self._thread = threading.Thread(target=run, daemon=True, name="robot-receiver")
        self._thread.start()
        ready.wait(10)
        self.up()
        return self

    def _call(self, coro: Any, timeout_s: float = 30.0) -> Any:
        assert self._loop is not None
        return asyncio.run_coroutine_threadsafe(coro, self._loop).result(timeout_s)

    def up(self) -> None:
        if self._bus is None:
            self._call(self._open())

    def down(self) -> None:
        if self._bus is not None:
            self._call(self._close())

    def stop(self) -> None:
        self.down()
        if self._loop is not None and self._thread is not None:
            self._loop.call_soon_threadsafe(self._loop.stop)
            self._thread.join(10)
        self._loop = self._thread = None

    async def _open(self) -> None:
        from shared.bus import Bus, BusConfig
        from shared.contracts import AlarmState, NavHazard, SpeechAlert, VisualAlert

        bus = Bus(BusConfig(mode="client", connect=[self.endpoint], ack_timeout_s=1.0))
        models: dict[str, type[BaseModel]] = {"speech": SpeechAlert, "visual": VisualAlert, "alarm": AlarmState,
                                              "nav": NavHazard}
        for channel, model in models.items():
            bus.serve(f"sayso/*/{NEARBY_TOPICS[channel]}", model, self._handler(channel))
        await bus.connect()
        self._bus = bus

    async def _close(self) -> None:
        bus, self._bus = self._bus, None
        if bus is not None:
            with contextlib.suppress(Exception):
                await bus.close()

    def _handler(self, channel: str) -> Callable[[Any, str], Any]:
        async def handle(msg: Any, _key: str) -> None:
            observation_id = getattr(msg, "observation_id", None) or ""
            self.tally.accept(nearby_key(observation_id, channel), observation_id)

        return handle
