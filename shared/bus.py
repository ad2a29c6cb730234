"""A thin, typed, asyncio-friendly layer over eclipse-zenoh.

- `BusConfig`: peer / client / router, endpoints, multicast scouting off unless asked, and a
  reconnect far quicker than zenoh's 4 s default.
- `Bus.publish`: a typed put (the contract's JSON as payload, its blobs as the attachment), with
  priorities: High criticality goes out on REAL_TIME with congestion control BLOCK.
- `Bus.subscribe`: typed callbacks bridged from zenoh's threads into the event loop (zenoh-python
  has no asyncio API) through one ordered queue per subscription.
- `Bus.publish_acked` / `Bus.serve`: for messages that must not be lost. Zenoh drops what is put
  while a link is down, silently; so the sender sends the message as a query and keeps retrying
  until a receiver has handled it and replied. Receivers deduplicate by message id, so a retry
  after a lost acknowledgement is harmless.

Nothing here knows what the messages mean; services do.
"""

from __future__ import annotations

import asyncio
import concurrent.futures
import contextlib
import json
import logging
import random
import threading
import time
from collections import OrderedDict
from collections.abc import Callable, Coroutine
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from enum import Enum
from typing import Any, TypeVar

import zenoh
from pydantic import BaseModel

from shared import metrics
from shared.codec import DecodeError, decode, encode
from shared.policy import Level
from shared.settings import Settings

log = logging.getLogger("sayso.bus")

M = TypeVar("M", bound=BaseModel)
Handler = Callable[[M, str], Coroutine[Any, Any, None]]

_ACK = b"ack"
_MSG_ID = "msg"


class Urgency(Enum):
    """How a message competes for the link. Maps onto zenoh priorities."""

    REAL_TIME = "real_time"  # High decisions and their alerts
    INTERACTIVE = "interactive"  # Medium
    DATA = "data"  # everything else

    @classmethod
    def for_level(cls, level: Level) -> Urgency:
        return {Level.HIGH: cls.REAL_TIME, Level.MEDIUM: cls.INTERACTIVE}.get(level, cls.DATA)


_PRIORITY = {
    Urgency.REAL_TIME: zenoh.Priority.REAL_TIME,
    Urgency.INTERACTIVE: zenoh.Priority.INTERACTIVE_HIGH,
    Urgency.DATA: zenoh.Priority.DATA,
}


class BusNotConnected(RuntimeError):
    """The session is not open yet (or any more)."""


class NotAcknowledged(TimeoutError):
    """No receiver acknowledged a message before its deadline."""


def split_endpoints(value: str | list[str] | None) -> list[str]:
    if value is None:
        return []
    items = value.split(",") if isinstance(value, str) else value
    return [x.strip() for x in items if x.strip()]


@dataclass
class BusConfig:
    mode: str = "peer"
    connect: list[str] = field(default_factory=list)
    listen: list[str] = field(default_factory=list)
    multicast_scouting: bool = False
    retry_ms: int = 100
    retry_max_ms: int = 500
    config_file: str | None = None
    ack_timeout_s: float = 1.0

    @classmethod
    def from_settings(cls, s: Settings) -> BusConfig:
        return cls(
            mode=s.zenoh_mode,
            connect=split_endpoints(s.zenoh_connect),
            listen=split_endpoints(s.zenoh_listen),
            multicast_scouting=s.zenoh_multicast_scouting,
            retry_ms=s.zenoh_retry_ms,
            retry_max_ms=s.zenoh_retry_max_ms,
            config_file=str(s.zenoh_config_file) if s.zenoh_config_file else None,
            ack_timeout_s=s.ack_timeout_s,
        )

    def to_zenoh(self) -> zenoh.Config:
        conf = zenoh.Config.from_file(self.config_file) if self.config_file else zenoh.Config()
        conf.insert_json5("mode", json.dumps(self.mode))
        if self.connect:
            conf.insert_json5("connect/endpoints", json.dumps(self.connect))
        if self.listen:
            conf.insert_json5("listen/endpoints", json.dumps(self.listen))
        conf.insert_json5("scouting/multicast/enabled", json.dumps(self.multicast_scouting))
        retry = {
            "period_init_ms": self.retry_ms,
            "period_max_ms": self.retry_max_ms,
            "period_increase_factor": 2,
        }
        conf.insert_json5("connect/retry", json.dumps(retry))
        conf.insert_json5("listen/retry", json.dumps(retry))
        # Never give up on a router that is down at start-up; keep retrying in the background.
        conf.insert_json5("connect/exit_on_failure", "false")
        if self.mode == "client":
            conf.insert_json5("connect/timeout_ms", "-1")
        return conf


def open_session(config: BusConfig) -> zenoh.Session:
    """Blocking open (a client waits for its router). Call it from a thread, not the event loop."""
    zenoh.init_log_from_env_or("error")
    return zenoh.open(config.to_zenoh())


class _Dedup:
    """Ids of recently handled acked messages, bounded, so retries run a handler only once."""

    def __init__(self, size: int = 10_000) -> None:
        self._seen: OrderedDict[str, None] = OrderedDict()
        self._size = size
        self._lock = threading.Lock()

    def first_time(self, msg_id: str) -> bool:
        with self._lock:
            if msg_id in self._seen:
                self._seen.move_to_end(msg_id)
                return False
            self._seen[msg_id] = None
            if len(self._seen) > self._size:
                self._seen.popitem(last=False)
            return True

    def forget(self, msg_id: str) -> None:
        with self._lock:
            self._seen.pop(msg_id, None)


@dataclass
class _Declaration:
    kind: str  # "subscriber" | "queryable"
    pattern: str
    model_type: type[BaseModel]
    handler: Handler[Any]
    entity: Any = None
    queue: asyncio.Queue[tuple[BaseModel, str]] | None = None
    worker: asyncio.Task[None] | None = None


class Bus:
    """One zenoh session, shared by every service in the process."""

    def __init__(self, config: BusConfig | None = None) -> None:
        self.config = config or BusConfig()
        self._session: zenoh.Session | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._declarations: list[_Declaration] = []
        self._dedup = _Dedup()
        self._pool = ThreadPoolExecutor(max_workers=32, thread_name_prefix="sayso-bus")
        self._connecting: asyncio.Task[None] | None = None
        self._publishers: dict[tuple[str, Urgency], tuple[zenoh.Session, zenoh.Publisher]] = {}
        self.last_error: str | None = None

    # -- lifecycle --------------------------------------------------------------------------------

    @property
    def connected(self) -> bool:
        return self._session is not None and not self._session.is_closed()

    def status(self) -> str | None:
        """None when healthy; otherwise a sentence for /readyz. Also refreshes sayso_bus_connected."""
        problem = None
        if not self.connected:
            where = ", ".join(self.config.connect) or "(no endpoints)"
            problem = f"zenoh session not open yet (mode {self.config.mode}, connect {where})"
        elif self.config.mode == "client" and self._session is not None:
            if not list(self._session.info.routers_zid()):
                problem = f"no zenoh router reachable at {', '.join(self.config.connect)}"
        metrics.BUS_CONNECTED.set(0 if problem else 1)
        return problem

    async def connect(self) -> None:
        """Open the session (off the event loop) and declare everything registered so far."""
        self._loop = asyncio.get_running_loop()
        if self.connected:
            return
        session = await self._loop.run_in_executor(self._pool, open_session, self.config)
        self._session = session
        for decl in self._declarations:
            self._declare(decl)
        metrics.BUS_CONNECTED.set(1)
        log.info("zenoh session open (mode=%s connect=%s)", self.config.mode, self.config.connect)

    def start_background(self) -> asyncio.Task[None]:
        """Connect in the background, retrying forever: a service is up (degraded) meanwhile."""

        async def run() -> None:
            delay = 0.2
            while not self.connected:
                try:
                    await self.connect()
                except Exception as exc:  # zenoh raises ZError with a sentence
                    self.last_error = str(exc)
                    log.warning("zenoh open failed (%s); retrying in %.1fs", exc, delay)
                    await asyncio.sleep(delay)
                    delay = min(delay * 2, 5.0)
            while True:  # keep sayso_bus_connected honest: a client whose router died is not connected
                self.status()
                await asyncio.sleep(2.0)

        self._connecting = asyncio.get_running_loop().create_task(run())
        return self._connecting

    async def close(self) -> None:
        if self._connecting is not None:
            self._connecting.cancel()
        for decl in self._declarations:
            if decl.worker is not None:
                decl.worker.cancel()
            if decl.entity is not None:
                with contextlib.suppress(Exception):
                    decl.entity.undeclare()
                decl.entity = None
        for _, publisher in self._publishers.values():
            with contextlib.suppress(Exception):
                publisher.undeclare()
        self._publishers.clear()
        session, self._session = self._session, None
        if session is not None:
            await asyncio.get_running_loop().run_in_executor(self._pool, session.close)
        metrics.BUS_CONNECTED.set(0)
        self._pool.shutdown(wait=False, cancel_futures=True)

    # -- publish ----------------------------------------------------------------------------------

    def publish(self, key: str, message: BaseModel, urgency: Urgency = Urgency.DATA) -> None:
        """Fire-and-forget put. Raises BusNotConnected when there is no session."""
        payload, attachment = encode(message)
        self._publisher(key, urgency).put(payload, attachment=attachment)
        metrics.BUS_MESSAGES.labels(topic=_topic(key), direction="out").inc()

    def _publisher(self, key: str, urgency: Urgency) -> zenoh.Publisher:
        """Declared publishers, cached per key and urgency: no key resolution on the hot path."""
        session = self._require()
        cached = self._publishers.get((key, urgency))
        if cached is not None and cached[0] is session:
            return cached[1]
        if len(self._publishers) > 4096:  # many robots: keep the cache bounded
            for _, old in self._publishers.values():
                with contextlib.suppress(Exception):
                    old.undeclare()
            self._publishers.clear()
        blocking = urgency is Urgency.REAL_TIME
        # Express (no batching) for every message: a robot sends a few frames a second, not a stream
        # of small samples, so latency matters more than batching efficiency (≈ 0.4 ms less per round
        # trip in `sayso bench bus`).
        publisher = session.declare_publisher(
            key,
            priority=_PRIORITY[urgency],
            congestion_control=zenoh.CongestionControl.BLOCK if blocking else zenoh.CongestionControl.DROP,
            express=True,
        )
        self._publishers[(key, urgency)] = (session, publisher)
        return publisher

    async def publish_acked(
        self,
        key: str,
        message: BaseModel,
        *,
        urgency: Urgency = Urgency.DATA,
        deadline_s: float | None = None,
        min_acks: int = 1,
    ) -> int:
        """Send until at least `min_acks` receivers have handled the message; return the acks.

        Retries with jittered backoff through router outages and not-yet-connected sessions.
        Raises NotAcknowledged after `deadline_s` (None: keep trying until cancelled).
        """
        payload, attachment = encode(message)
        msg_id = f"{time.time_ns():x}{random.getrandbits(32):08x}"
        started = time.monotonic()
        delay = 0.05
        while True:
            acks = 0
            if self.connected:
                try:
                    acks = await self._query(key, msg_id, payload, attachment, urgency)
                except Exception as exc:
                    self.last_error = str(exc)
                    log.debug("acked publish on %s failed: %s", key, exc)
            if acks >= min_acks:
                metrics.BUS_MESSAGES.labels(topic=_topic(key), direction="out").inc()
                return acks
            metrics.BUS_RETRIES.labels(topic=_topic(key)).inc()
            if deadline_s is not None and time.monotonic() - started + delay > deadline_s:
                raise NotAcknowledged(f"no acknowledgement for {key} within {deadline_s:.1f}s")
            await asyncio.sleep(delay * (0.5 + random.random()))
            delay = min(delay * 2, 1.0)

    async def deliver(
        self, key: str, message: BaseModel, *, urgency: Urgency = Urgency.DATA, deadline_s: float | None = None
    ) -> int:
        """The pipeline's hand-off: a put for observers (`subscribe`) and an acknowledged send for
        the next stage (`serve`). Returns once the next stage has handled the message."""
        if self.connected:
            try:
                self.publish(key, message, urgency)
            except Exception as exc:  # observers are best effort; the acked send is what counts
                log.debug("put on %s failed: %s", key, exc)
        return await self.publish_acked(key, message, urgency=urgency, deadline_s=deadline_s)

    async def _query(
        self, key: str, msg_id: str, payload: bytes, attachment: bytes | None, urgency: Urgency
    ) -> int:
        session = self._require()
        loop = asyncio.get_running_loop()
        done: asyncio.Future[int] = loop.create_future()
        acks = 0
        lock = threading.Lock()

        def on_reply(reply: zenoh.Reply) -> None:
            nonlocal acks
            ok = reply.ok
            if ok is not None and ok.payload.to_bytes() == _ACK:
                with lock:
                    acks += 1

        def finish() -> None:
            if not done.done():
                done.set_result(acks)

        def on_done() -> None:
            loop.call_soon_threadsafe(finish)

        session.get(
            f"{key}?{_MSG_ID}={msg_id}",
            zenoh.handlers.Callback(on_reply, on_done),
            target=zenoh.QueryTarget.ALL,
            consolidation=zenoh.ConsolidationMode.NONE,
            timeout=self.config.ack_timeout_s,
            payload=payload,
            attachment=attachment,
            priority=_PRIORITY[urgency],
            congestion_control=zenoh.CongestionControl.BLOCK,
        )
        return await asyncio.wait_for(done, timeout=self.config.ack_timeout_s + 1.0)

    # -- receive ----------------------------------------------------------------------------------

    def subscribe(self, pattern: str, model_type: type[M], handler: Handler[M]) -> None:
        """Call `handler(message, key)` in the event loop for every valid message on `pattern`."""
        self._register(_Declaration("subscriber", pattern, model_type, handler))

    def serve(self, pattern: str, model_type: type[M], handler: Handler[M]) -> None:
        """Receive acked messages: reply only after `handler` has finished without error."""
        self._register(_Declaration("queryable", pattern, model_type, handler))

    def _register(self, decl: _Declaration) -> None:
        self._declarations.append(decl)
        if self.connected:
            self._declare(decl)

    def _declare(self, decl: _Declaration) -> None:
        session = self._require()
        loop = self._loop
        assert loop is not None
        if decl.kind == "subscriber":
            queue: asyncio.Queue[tuple[BaseModel, str]] = asyncio.Queue()
            decl.queue = queue
            decl.worker = loop.create_task(self._drain(decl, queue))

            def on_sample(sample: zenoh.Sample) -> None:
                key = str(sample.key_expr)
                att = sample.attachment.to_bytes() if sample.attachment is not None else None
                msg = self._decode(decl.model_type, key, sample.payload.to_bytes(), att)
                if msg is not None:
                    loop.call_soon_threadsafe(queue.put_nowait, (msg, key))

            decl.entity = session.declare_subscriber(decl.pattern, on_sample)
        else:

            def on_query(query: zenoh.Query) -> None:
                key = str(query.key_expr)
                msg_id = str(query.parameters.get(_MSG_ID) or "")
                if query.payload is None:
                    query.reply_err(b"no payload")
                    return
                att = query.attachment.to_bytes() if query.attachment is not None else None
                msg = self._decode(decl.model_type, key, query.payload.to_bytes(), att)
                if msg is None:
                    query.reply_err(b"invalid message")  # retrying will not help; do not ack
                    return
                if msg_id and not self._dedup.first_time(f"{decl.pattern}|{msg_id}"):
                    query.reply(query.key_expr, _ACK)  # already handled: acknowledge again
                    return
                fut: concurrent.futures.Future[None] = asyncio.run_coroutine_threadsafe(decl.handler(msg, key), loop)
                try:
                    fut.result(timeout=max(self.config.ack_timeout_s * 5, 5.0))
                except Exception as exc:
                    self._dedup.forget(f"{decl.pattern}|{msg_id}")
                    log.exception("handler for %s failed; not acknowledged", key)
                    query.reply_err(str(exc).encode()[:200])
                    return
                query.reply(query.key_expr, _ACK)

            decl.entity = session.declare_queryable(decl.pattern, on_query)

    def _decode(self, model_type: type[M], key: str, payload: bytes, attachment: bytes | None) -> M | None:
        try:
            msg = decode(model_type, payload, attachment)
        except DecodeError as exc:
            metrics.BUS_INVALID.labels(topic=_topic(key)).inc()
            log.warning("dropped invalid message on %s: %s", key, exc)
            return None
        metrics.BUS_MESSAGES.labels(topic=_topic(key), direction="in").inc()
        return msg

    async def _drain(self, decl: _Declaration, queue: asyncio.Queue[tuple[BaseModel, str]]) -> None:
        while True:
            msg, key = await queue.get()
            try:
                await decl.handler(msg, key)
            except Exception:
                log.exception("subscriber handler for %s failed", key)

    def _require(self) -> zenoh.Session:
        if self._session is None or self._session.is_closed():
            raise BusNotConnected("the zenoh session is not open")
        return self._session


def _topic(key: str) -> str:
    parts = key.split("?")[0].split("/")
    return "/".join(parts[2:]) if len(parts) > 2 else key


def run_router(listen: list[str], connect: list[str] | None = None, stop: threading.Event | None = None) -> None:
    """A zenoh router in Python, for hosts without `zenohd`. Blocks until `stop` is set."""
    config = BusConfig(mode="router", listen=listen, connect=connect or [])
    session = open_session(config)
    log.info("zenoh router %s listening on %s", session.zid(), ", ".join(listen))
    stop = stop or threading.Event()
    try:
        while not stop.wait(0.5):
            pass
    finally:
        session.close()
