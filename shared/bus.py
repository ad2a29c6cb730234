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
- No poison message: nothing is retried forever. A receiver answers every acked message in one of
  three ways: `ack` (handled), `dead` (its handler raised for it SAYSO_BUS_HANDLER_ATTEMPTS times, or
  ran past SAYSO_BUS_HANDLER_TIMEOUT_S that often: stored in `shared.dead_messages`, logged at ERROR
  once, counted, and acknowledged as dead), or a `rejected:` error (it is not a valid instance of the
  contract: retrying cannot help). The sender stops on `dead` and `rejected`, logs once and counts.
  Handlers run in the event loop and the reply is sent from there, so no zenoh thread ever waits
  for a handler.
- `Bus.query` / `Bus.answer`: a plain zenoh get for stored state (the dispatcher answers
  `sayso/<robot>/decision?observation_id=...` from its store), so a receiver can ask for what it
  missed while a link was down. `Bus.on_reconnect` tells it when to ask.
- Replicas (`shared/replicas.py`): `serve(..., stage=S)` makes this process a replica of stage S (a
  liveliness token, and a queryable on the replica-addressed key beside the plain one); `route(topic, S)`
  makes every acked send on that topic go to the owner of its robot among S's live replicas (rendezvous
  hashing), held in custody until the topic's settling put, and handed to the new owner when the holder's
  token goes. With no replica known (none declared yet, or an older receiver), a send goes to every
  receiver on the plain key, as before.

Nothing here knows what the messages mean; services do.
"""

from __future__ import annotations

import asyncio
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
from pathlib import Path
from typing import Any, TypeVar

import zenoh
from pydantic import BaseModel

from shared import metrics, replicas
from shared.codec import DecodeError, decode, encode
from shared.dead_messages import DeadMessage, DeadMessages
from shared.policy import Level
from shared.replicas import Custody, Held
from shared.settings import Settings

log = logging.getLogger("sayso.bus")

M = TypeVar("M", bound=BaseModel)
Handler = Callable[[M, str], Coroutine[Any, Any, None]]
# A queryable for stored state: (the query's key expression, its parameters) → (key, model) replies.
Answerer = Callable[[str, dict[str, str]], Coroutine[Any, Any, list[tuple[str, BaseModel]]]]

_ACK = b"ack"
_DEAD = b"dead"
_REJECTED = b"rejected:"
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


class MessageRefused(NotAcknowledged):
    """A receiver answered an acked message for good without handling it: sending this same message
    again cannot help. A NotAcknowledged, so a caller that only knows that one still fails safe."""


class MessageRejected(MessageRefused):
    """The receiver could not decode the message as its contract (it is invalid)."""


class MessageDead(MessageRefused):
    """The receiver's handler failed for the message too often; it is stored there as a dead message."""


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
    handler_attempts: int = 3  # a handler that raises this often for one message: dead message
    handler_timeout_s: float = 5.0  # one handler run past this counts as a failure
    dead_path: Path | None = None  # where dead messages are kept (None: memory only)
    replica_id: str = ""  # this process as a replica (liveliness token, addressed key); empty: generated
    custody_s: float = 300.0  # how long an acknowledged hand-off is kept for a re-send if its holder dies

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
            handler_attempts=s.bus_handler_attempts,
            handler_timeout_s=s.bus_handler_timeout_s,
            dead_path=s.bus_dead_path if s.bus_dead_path is not None else s.db_path.with_name("sayso-bus-dead.db"),
            replica_id=s.replica_id,
            custody_s=s.bus_custody_s,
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


class Outcome(Enum):
    DONE = "done"
    DEAD = "dead"


@dataclass
class _Receipt:
    """What this receiver knows about one acked message (by sender's message id): its handler's run,
    how often it failed, and its outcome once there is one."""

    failures: int = 0
    last_error: str = ""
    task: asyncio.Task[None] | None = None
    started: float = 0.0
    outcome: Outcome | None = None


class _Receipts:
    """Receipts of recently seen acked messages, bounded, so a retry runs a handler only once and
    a message's failures are counted across the sender's retries."""

    def __init__(self, size: int = 10_000) -> None:
        self._seen: OrderedDict[str, _Receipt] = OrderedDict()
        self._size = size

    def get(self, msg_id: str) -> _Receipt:
        receipt = self._seen.get(msg_id)
        if receipt is not None:
            self._seen.move_to_end(msg_id)
            return receipt
        receipt = self._seen[msg_id] = _Receipt()
        while len(self._seen) > self._size:
            oldest_id, oldest = next(iter(self._seen.items()))
            if oldest.task is not None:  # still running: keep it, the bound is soft by that much
                self._seen.move_to_end(oldest_id)
                break
            del self._seen[oldest_id]
        return receipt

    def running(self) -> list[asyncio.Task[None]]:
        return [r.task for r in self._seen.values() if r.task is not None]


@dataclass
class _Answers:
    """What the receivers said to one acked send."""

    acks: int = 0
    dead: bool = False
    rejected: str | None = None


async def _no_handler(_msg: BaseModel, _key: str) -> None:
    return None


@dataclass
class _Declaration:
    kind: str  # "subscriber" | "queryable" | "answer" | "token"
    pattern: str
    model_type: type[BaseModel]
    handler: Handler[Any]
    answerer: Answerer | None = None
    entity: Any = None
    queue: asyncio.Queue[tuple[BaseModel, str]] | None = None
    worker: asyncio.Task[None] | None = None
    scope: str = ""  # receipts are shared by the plain and the replica-addressed queryable of one serve()


@dataclass
class _Route:
    """Acked sends on one topic go to the owner among `stage`'s live replicas (shared/replicas.py)."""

    topic: str
    stage: str
    settled_by: str | None  # the put pattern that settles custody, e.g. sayso/*/scene
    custody: Custody
    members: set[str] = field(default_factory=set)
    known: asyncio.Event = field(default_factory=asyncio.Event)  # the first liveliness get has answered
    watcher: Any = None
    settler: Any = None
    lost_at: dict[str, float] = field(default_factory=dict)  # replica → when its token went
    handing_over: dict[str, int] = field(default_factory=dict)  # replica → its hand-offs not yet re-acknowledged
    handed_over_at: dict[str, float] = field(default_factory=dict)  # replica → when the last one was


class Bus:
    """One zenoh session, shared by every service in the process."""

    def __init__(self, config: BusConfig | None = None) -> None:
        self.config = config or BusConfig()
        self._session: zenoh.Session | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._declarations: list[_Declaration] = []
        self._receipts = _Receipts()
        self.dead = DeadMessages(self.config.dead_path)
        self._reconnect_hooks: list[Callable[[], None]] = []
        self._peers_seen: frozenset[str] = frozenset()
        self._pool = ThreadPoolExecutor(max_workers=32, thread_name_prefix="sayso-bus")
        self._connecting: asyncio.Task[None] | None = None
        self._watching: asyncio.Task[None] | None = None
        self._query_tasks: set[asyncio.Task[None]] = set()
        self.last_error: str | None = None
        self.replica_id = replicas.check_replica_id(self.config.replica_id or replicas.new_replica_id())
        self._routes: dict[str, _Route] = {}
        self._stages: set[str] = set()  # stages this process is a replica of
        self._takeovers: set[asyncio.Task[None]] = set()
        self._closing = False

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
        for route in self._routes.values():
            self._watch_members(route)
        metrics.BUS_CONNECTED.set(1)
        self._peers_seen = self._links()
        self._watching = self._loop.create_task(self._watch_links())
        log.info("zenoh session open (mode=%s connect=%s)", self.config.mode, self.config.connect)

    def on_reconnect(self, callback: Callable[[], None]) -> None:
        """Call `callback()` (in the event loop) whenever a router or peer joins this session — a
        restarted router comes back with a new id — so a receiver can ask for what it missed."""
        self._reconnect_hooks.append(callback)

    def _links(self) -> frozenset[str]:
        session = self._session
        if session is None or session.is_closed():
            return frozenset()
        try:
            return frozenset(str(z) for z in [*session.info.routers_zid(), *session.info.peers_zid()])
        except Exception:  # a session closing under us
            return frozenset()

    async def _watch_links(self, every_s: float = 0.25) -> None:
        while self.connected:
            await asyncio.sleep(every_s)
            now = self._links()
            joined = now - self._peers_seen
            self._peers_seen = now
            if joined:
                log.info("zenoh link up (%d new router/peer); asking for what was missed", len(joined))
                for hook in list(self._reconnect_hooks):
                    try:
                        hook()
                    except Exception:
                        log.exception("reconnect hook failed")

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
        self._closing = True
        for task in (self._connecting, self._watching):
            if task is not None:
                task.cancel()
        for task in [*self._receipts.running(), *self._query_tasks, *self._takeovers]:
            task.cancel()
        # Tokens first: senders move this replica's robots elsewhere while it winds down.
        self._declarations.sort(key=lambda d: d.kind != "token")
        for route in self._routes.values():
            for entity in (route.watcher, route.settler):
                if entity is not None:
                    with contextlib.suppress(Exception):
                        entity.undeclare()
            route.watcher = route.settler = None
        for decl in self._declarations:
            if decl.worker is not None:
                decl.worker.cancel()
            if decl.entity is not None:
                with contextlib.suppress(Exception):
                    decl.entity.undeclare()
                decl.entity = None
        session, self._session = self._session, None
        if session is not None:
            await asyncio.get_running_loop().run_in_executor(self._pool, session.close)
        metrics.BUS_CONNECTED.set(0)
        self._pool.shutdown(wait=False, cancel_futures=True)
        self.dead.close()

    # -- publish ----------------------------------------------------------------------------------

    def publish(self, key: str, message: BaseModel, urgency: Urgency = Urgency.DATA) -> None:
        """Fire-and-forget put. Raises BusNotConnected when there is no session.

        A session put, never a declared publisher: in Zenoh 1.x a declared publisher filters on the writer
        side by the subscribers its router has told it of, and until that answer arrives (or a subscriber
        declared a moment ago reaches it) its puts are dropped without a word. That lost the first scene
        of a robot in about one run in three (tests/shared/test_replicas.py); a session put always goes to
        the router, which knows every subscriber.
        """
        payload, attachment = encode(message)
        real_time = urgency is Urgency.REAL_TIME
        # A High's put is express (no batching, ≈ 0.4 ms less per round trip in `sayso bench bus`) and
        # blocks rather than drops. Everything else is batched: express makes each put a batch of its own,
        # the link's queue holds two batches per priority, and a burst (a replica answering 30 hand-offs
        # at once) then dropped whole runs of puts under the drop policy — about one run in three lost
        # settling puts in tests/shared/test_replicas.py. Batched, the burst shares a few batches.
        self._require().put(
            key, payload, attachment=attachment, priority=_PRIORITY[urgency],
            congestion_control=zenoh.CongestionControl.BLOCK if real_time else zenoh.CongestionControl.DROP,
            express=real_time,
        )
        metrics.BUS_MESSAGES.labels(topic=_topic(key), direction="out").inc()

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
        Raises NotAcknowledged after `deadline_s` (None: keep trying until cancelled), and
        MessageRejected / MessageDead at once when a receiver answers for good that it cannot
        decode the message or has given up on it: the one case retrying would never end.
        On a routed topic (`route`) each try goes to the robot's owner among the stage's live replicas,
        so a retry after the owner died goes to the new one; once acknowledged the message is held in
        custody until settled downstream.
        """
        payload, attachment = encode(message)
        acks, holder = await self._send_acked(key, payload, attachment, urgency, deadline_s, min_acks,
                                              type(message).__name__)
        route = self._route_of(key)
        item_id = getattr(message, "observation_id", None)
        if route is not None and holder is not None and route.settled_by is not None and isinstance(item_id, str):
            self._hold(route, item_id, Held(key, payload, attachment, urgency, holder))
        return acks

    async def _send_acked(self, key: str, payload: bytes, attachment: bytes | None, urgency: Urgency,
                          deadline_s: float | None, min_acks: int, what: str) -> tuple[int, str | None]:
        """The retry loop of an acked send: (acks, the replica that acknowledged it, if addressed)."""
        msg_id = f"{time.time_ns():x}{random.getrandbits(32):08x}"
        started = time.monotonic()
        delay = 0.05
        topic = _topic(key)
        route = self._route_of(key)
        while True:
            answers = _Answers()
            holder = None
            if self.connected:
                try:
                    if route is not None and route.settled_by is not None and route.settler is None:
                        self._watch_settled(route)  # before the first send on it: its settling put must be heard
                    holder = await self._owner(route, key) if route is not None else None
                    target = replicas.addressed(key, holder) if holder is not None else key
                    answers = await self._query(target, msg_id, payload, attachment, urgency)
                except Exception as exc:
                    self.last_error = str(exc)
                    log.debug("acked publish on %s failed: %s", key, exc)
            if answers.acks >= min_acks:
                metrics.BUS_MESSAGES.labels(topic=topic, direction="out").inc()
                return answers.acks, holder
            if answers.rejected is not None:
                metrics.BUS_REFUSED.labels(topic=topic, reason="invalid").inc()
                log.error("%s on %s was rejected by its receiver as invalid (%s); not sent again",
                          what, key, answers.rejected)
                raise MessageRejected(f"the receiver on {key} rejected the message: {answers.rejected}")
            if answers.dead:
                metrics.BUS_REFUSED.labels(topic=topic, reason="dead").inc()
                log.error("%s on %s failed in its receiver's handler too often; it is stored there as a dead "
                          "message and not sent again", what, key)
                raise MessageDead(f"not acknowledged as handled on {key}: the receiver's handler kept failing for it, "
                                  "so it is stored there as a dead message")
            metrics.BUS_RETRIES.labels(topic=topic).inc()
            if deadline_s is not None and time.monotonic() - started + delay > deadline_s:
                raise NotAcknowledged(f"no acknowledgement for {key} within {deadline_s:.1f}s")
            await asyncio.sleep(delay * (0.5 + random.random()))
            delay = min(delay * 2, 1.0)

    # -- replicas: membership, ownership, custody (shared/replicas.py) ------------------------------

    def route(self, topic: str, stage: str, settled_by: str | None = None) -> None:
        """Acked sends on `sayso/<robot>/<topic>` go to the robot's owner among `stage`'s replicas; with
        `settled_by` (a put pattern naming the same observation_id) they are held until it is seen."""
        if topic in self._routes:
            return
        route = self._routes[topic] = _Route(topic, stage, settled_by, Custody(self.config.custody_s))
        if self.connected:
            self._watch_members(route)

    def members(self, stage: str) -> frozenset[str]:
        """The live replicas of `stage` this process knows of (only for stages it routes to)."""
        for route in self._routes.values():
            if route.stage == stage:
                return frozenset(route.members)
        return frozenset()

    def custody(self, topic: str) -> int:
        """Hand-offs on `topic` acknowledged and not yet settled downstream (held for a re-send)."""
        route = self._routes.get(topic)
        return len(route.custody) if route is not None else 0

    def lost_at(self, stage: str, replica_id: str) -> float | None:
        """When (time.monotonic()) this process saw the replica's token go."""
        return next((r.lost_at[replica_id] for r in self._routes.values()
                     if r.stage == stage and replica_id in r.lost_at), None)

    def handed_over_at(self, stage: str, replica_id: str) -> float | None:
        """When everything this process had handed to a lost replica was acknowledged by the new owners."""
        return next((r.handed_over_at[replica_id] for r in self._routes.values()
                     if r.stage == stage and replica_id in r.handed_over_at), None)

    def _route_of(self, key: str) -> _Route | None:
        return self._routes.get(_topic(key)) if self._routes else None

    async def _owner(self, route: _Route, key: str) -> str | None:
        if not route.known.is_set():  # just connected: wait (briefly) for the first liveliness answer
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(route.known.wait(), timeout=self.config.ack_timeout_s)
        parts = key.split("/")
        return replicas.owner(route.members, parts[1]) if len(parts) > 2 else None

    def _watch_members(self, route: _Route) -> None:
        session = self._require()
        loop = self._loop
        assert loop is not None
        pattern = replicas.members_pattern(route.stage)

        def on_token(sample: zenoh.Sample) -> None:
            alive = sample.kind == zenoh.SampleKind.PUT
            loop.call_soon_threadsafe(self._member_changed, route, replicas.replica_of_token(str(sample.key_expr)),
                                      alive)

        route.watcher = session.liveliness().declare_subscriber(pattern, on_token, history=True)

        def seed() -> None:
            try:
                for reply in session.liveliness().get(pattern, timeout=self.config.ack_timeout_s):
                    if reply.ok is not None:
                        loop.call_soon_threadsafe(self._member_changed, route,
                                                  replicas.replica_of_token(str(reply.ok.key_expr)), True)
            except Exception as exc:
                log.debug("liveliness get on %s failed: %s", pattern, exc)
            finally:
                loop.call_soon_threadsafe(route.known.set)

        self._pool.submit(seed)

    def _member_changed(self, route: _Route, replica_id: str, alive: bool) -> None:
        if self._closing:
            return
        if alive:
            if replica_id not in route.members:
                route.members.add(replica_id)
                log.info("replica %s of %s joined (%d live)", replica_id, route.stage, len(route.members))
        elif replica_id in route.members:
            route.members.discard(replica_id)
            route.lost_at[replica_id] = time.monotonic()
            taken = route.custody.held_by(replica_id)
            route.handing_over[replica_id] = len(taken)
            if not taken:
                route.handed_over_at[replica_id] = route.lost_at[replica_id]
            log.warning("replica %s of %s is gone (%d live); handing its %d unfinished hand-offs to their new owners",
                        replica_id, route.stage, len(route.members), len(taken))
            for item_id, held in taken:
                task = asyncio.get_running_loop().create_task(self._take_over(route, item_id, held, replica_id))
                self._takeovers.add(task)
                task.add_done_callback(self._takeovers.discard)
        metrics.REPLICAS.labels(stage=route.stage).set(len(route.members))
        metrics.CUSTODY.labels(stage=route.stage).set(len(route.custody))

    async def _take_over(self, route: _Route, item_id: str, held: Held, lost: str) -> None:
        """Hand what a lost replica held to the robot's new owner, and hold it again."""
        try:
            _, holder = await self._send_acked(held.key, held.payload, held.attachment, held.urgency,
                                               self.config.custody_s, 1, route.topic)
        except NotAcknowledged as exc:
            log.error("a hand-off on %s held by lost replica %s could not be handed over: %s", held.key, lost, exc)
            return
        route.handing_over[lost] -= 1
        if route.handing_over[lost] == 0:
            route.handed_over_at[lost] = time.monotonic()
        metrics.TAKEOVERS.labels(stage=route.stage).inc()
        metrics.TAKEOVER_SECONDS.labels(stage=route.stage).observe(time.monotonic() - route.lost_at.get(lost, 0.0))
        if holder is not None:
            self._hold(route, item_id, Held(held.key, held.payload, held.attachment, held.urgency, holder))

    def _hold(self, route: _Route, item_id: str, held: Held) -> None:
        route.custody.hold(item_id, held)
        metrics.CUSTODY.labels(stage=route.stage).set(len(route.custody))

    def _watch_settled(self, route: _Route) -> None:
        """Declared at the first send on a route: a process that never sends on it never receives its puts."""
        assert route.settled_by is not None and self._loop is not None
        loop = self._loop

        def on_sample(sample: zenoh.Sample) -> None:
            item_id = replicas.payload_id(sample.payload.to_bytes())
            if item_id is not None:
                loop.call_soon_threadsafe(self._release, route, item_id)

        route.settler = self._require().declare_subscriber(route.settled_by, on_sample)

    def _release(self, route: _Route, item_id: str) -> None:
        if route.custody.settle(item_id):
            metrics.CUSTODY.labels(stage=route.stage).set(len(route.custody))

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
    ) -> _Answers:
        session = self._require()
        loop = asyncio.get_running_loop()
        done: asyncio.Future[_Answers] = loop.create_future()
        answers = _Answers()
        lock = threading.Lock()

        def on_reply(reply: zenoh.Reply) -> None:
            ok, err = reply.ok, reply.err
            with lock:
                if ok is not None:
                    body = ok.payload.to_bytes()
                    answers.acks += body == _ACK
                    answers.dead = answers.dead or body == _DEAD
                elif err is not None:
                    body = err.payload.to_bytes()
                    if body.startswith(_REJECTED):
                        answers.rejected = body[len(_REJECTED):].decode(errors="replace").strip()

        def finish() -> None:
            if not done.done():
                done.set_result(answers)

        def on_done() -> None:
            loop.call_soon_threadsafe(finish)

        session.get(
            f"{key}?{_MSG_ID}={msg_id}",
            _direct(on_reply, on_done),
            target=zenoh.QueryTarget.ALL,
            consolidation=zenoh.ConsolidationMode.NONE,
            timeout=self.config.ack_timeout_s,
            payload=payload,
            attachment=attachment,
            priority=_PRIORITY[urgency],
            congestion_control=zenoh.CongestionControl.BLOCK,
        )
        return await asyncio.wait_for(done, timeout=self.config.ack_timeout_s + 1.0)

    # -- stored state: query / answer ---------------------------------------------------------------

    async def query(self, selector: str, model_type: type[M], *, timeout_s: float = 1.0) -> list[tuple[str, M]]:
        """A plain zenoh get: every (key, model) that the queryables matching `selector` answer with.
        Replies that are not valid `model_type` are dropped and counted. Raises BusNotConnected."""
        session = self._require()
        loop = asyncio.get_running_loop()
        done: asyncio.Future[None] = loop.create_future()
        raw: list[tuple[str, bytes, bytes | None]] = []
        lock = threading.Lock()

        def on_reply(reply: zenoh.Reply) -> None:
            ok = reply.ok
            if ok is not None:
                att = ok.attachment.to_bytes() if ok.attachment is not None else None
                with lock:
                    raw.append((str(ok.key_expr), ok.payload.to_bytes(), att))

        def finish() -> None:
            if not done.done():
                done.set_result(None)

        session.get(selector, _direct(on_reply, lambda: loop.call_soon_threadsafe(finish)),
                    target=zenoh.QueryTarget.ALL, consolidation=zenoh.ConsolidationMode.NONE, timeout=timeout_s)
        with contextlib.suppress(TimeoutError):
            await asyncio.wait_for(done, timeout=timeout_s + 1.0)
        with lock:
            replies = list(raw)
        out = []
        for reply_key, body, att in replies:
            msg = self._decode(model_type, reply_key, body, att)
            if msg is not None:
                out.append((reply_key, msg))
        return out

    def answer(self, pattern: str, answerer: Answerer) -> None:
        """Answer zenoh gets on `pattern` with stored state: `answerer(key_expr, parameters)` returns the
        (key, model) replies. It runs in the event loop; the reply goes out from there."""
        self._register(_Declaration("answer", pattern, BaseModel, _no_handler, answerer=answerer))

    # -- receive ----------------------------------------------------------------------------------

    def subscribe(self, pattern: str, model_type: type[M], handler: Handler[M]) -> None:
        """Call `handler(message, key)` in the event loop for every valid message on `pattern`."""
        self._register(_Declaration("subscriber", pattern, model_type, handler))

    def serve(self, pattern: str, model_type: type[M], handler: Handler[M], *, stage: str | None = None) -> None:
        """Receive acked messages: reply only after `handler` has finished without error. With `stage`,
        as one of that stage's interchangeable replicas: a liveliness token, and the replica-addressed
        key beside the plain one (one receipt for both, so a message is handled once either way)."""
        self._register(_Declaration("queryable", pattern, model_type, handler, scope=pattern))
        if stage is not None:
            self._register(_Declaration("queryable", replicas.addressed(pattern, self.replica_id), model_type,
                                        handler, scope=pattern))
            if stage not in self._stages:
                self._stages.add(stage)
                self._register(_Declaration("token", replicas.token_key(stage, self.replica_id), BaseModel,
                                            _no_handler))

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
        elif decl.kind == "answer":

            def on_get(query: zenoh.Query) -> None:
                pairs: Any = query.parameters  # zenoh.Parameters iterates (key, value) pairs; its stub says otherwise
                params = {str(k): str(v) for k, v in pairs}
                loop.call_soon_threadsafe(self._spawn, self._answer_get(decl, query, params))

            decl.entity = session.declare_queryable(decl.pattern, on_get)
        elif decl.kind == "token":
            decl.entity = session.liveliness().declare_token(decl.pattern)
        else:

            def on_query(query: zenoh.Query) -> None:
                # Decode here (zenoh's thread, no event loop work for garbage); handle in the loop and
                # reply from there, so this thread never waits for a handler.
                key = replicas.unaddressed(str(query.key_expr))
                msg_id = str(query.parameters.get(_MSG_ID) or "") or f"anon-{random.getrandbits(64):x}"
                payload = query.payload.to_bytes() if query.payload is not None else b""
                att = query.attachment.to_bytes() if query.attachment is not None else None
                try:
                    msg = decode(decl.model_type, payload, att) if payload else None
                    problem = "no payload" if msg is None else ""
                except DecodeError as exc:
                    msg, problem = None, str(exc)
                if msg is None:
                    loop.call_soon_threadsafe(self._reject, query, key, msg_id, payload, att, problem)
                    return
                metrics.BUS_MESSAGES.labels(topic=_topic(key), direction="in").inc()
                loop.call_soon_threadsafe(
                    self._spawn, self._handle_acked(decl, query, msg, key, f"{decl.scope}|{msg_id}", payload, att))

            decl.entity = session.declare_queryable(decl.pattern, on_query)

    def _spawn(self, coro: Coroutine[Any, Any, None]) -> None:
        """A task for one query, referenced until it ends (the loop keeps only weak references)."""
        task = asyncio.get_running_loop().create_task(coro)
        self._query_tasks.add(task)
        task.add_done_callback(self._query_tasks.discard)

    def _reject(self, query: zenoh.Query, key: str, msg_id: str, payload: bytes, att: bytes | None,
                problem: str) -> None:
        """An acked message that is not its contract: refuse it for good (the sender stops), keep it."""
        metrics.BUS_INVALID.labels(topic=_topic(key)).inc()
        metrics.BUS_DEAD.labels(topic=_topic(key), reason="invalid").inc()
        log.warning("rejected an invalid message on %s: %s", key, problem[:300])
        self.dead.add(DeadMessage(key=key, msg_id=msg_id, reason="invalid", error=problem[:1000], attempts=1,
                                  payload=payload, attachment=att))
        try:
            query.reply_err(_REJECTED + problem.encode()[:300])
        except Exception as exc:  # the sender may have given up on this query already
            log.debug("could not answer a query on %s: %s", key, exc)
        finally:
            query.drop()

    async def _handle_acked(self, decl: _Declaration, query: zenoh.Query, msg: BaseModel, key: str, msg_id: str,
                            payload: bytes, att: bytes | None) -> None:
        """Run the handler once per message id (a retry waits for the run in progress), count its
        failures across the sender's retries, and answer ack, dead, or an error that asks for a retry."""
        receipt = self._receipts.get(msg_id)
        try:
            if receipt.outcome is None and receipt.task is None:
                receipt.task = asyncio.get_running_loop().create_task(decl.handler(msg, key))
                receipt.started = time.monotonic()
            if receipt.outcome is None:
                task = receipt.task
                assert task is not None
                left = receipt.started + self.config.handler_timeout_s - time.monotonic()
                finished, _ = await asyncio.wait({task}, timeout=max(0.0, left))
                if not finished:
                    task.cancel()
                    await asyncio.wait({task})
                self._settle(receipt, task, key, msg_id, payload, att)
            if receipt.outcome is Outcome.DONE:
                query.reply(query.key_expr, _ACK)
            elif receipt.outcome is Outcome.DEAD:
                query.reply(query.key_expr, _DEAD)
            else:
                query.reply_err(f"handler failed ({receipt.failures} of {self.config.handler_attempts} attempts): "
                                f"{receipt.last_error}".encode()[:300])
        except Exception as exc:  # a reply to a query the sender gave up on; it will send again
            log.debug("could not answer a query on %s: %s", key, exc)
        finally:
            query.drop()

    def _settle(self, receipt: _Receipt, task: asyncio.Task[None], key: str, msg_id: str, payload: bytes,
                att: bytes | None) -> None:
        """Record the outcome of one handler run, once, whichever waiting query sees it first."""
        if receipt.task is not task:
            return
        receipt.task = None
        if task.cancelled():
            error = f"the handler ran past SAYSO_BUS_HANDLER_TIMEOUT_S={self.config.handler_timeout_s:g}s"
        elif (exc := task.exception()) is not None:
            error = f"{type(exc).__name__}: {exc}"
        else:
            receipt.outcome = Outcome.DONE
            return
        receipt.failures += 1
        receipt.last_error = error[:500]
        topic = _topic(key)
        if receipt.failures < self.config.handler_attempts:
            log.warning("handler for %s failed (attempt %d of %d): %s", key, receipt.failures,
                        self.config.handler_attempts, error[:300])
            return
        receipt.outcome = Outcome.DEAD
        metrics.BUS_DEAD.labels(topic=topic, reason="handler_failed").inc()
        log.error("handler for %s failed %d times for message %s; stored as a dead message and acknowledged "
                  "(last error: %s)", key, receipt.failures, msg_id.rsplit("|", 1)[-1], error[:300],
                  exc_info=None if task.cancelled() else task.exception())
        self.dead.add(DeadMessage(key=key, msg_id=msg_id.rsplit("|", 1)[-1], reason="handler_failed",
                                  error=error[:1000], attempts=receipt.failures, payload=payload, attachment=att))

    async def _answer_get(self, decl: _Declaration, query: zenoh.Query, params: dict[str, str]) -> None:
        assert decl.answerer is not None
        key = str(query.key_expr)
        try:
            replies = await decl.answerer(key, params)
            for reply_key, model in replies:
                body, att = encode(model)
                query.reply(reply_key, body, attachment=att)
        except Exception as exc:
            log.warning("answering a get on %s failed: %s", key, exc)
            with contextlib.suppress(Exception):
                query.reply_err(str(exc).encode()[:300])
        finally:
            query.drop()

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


def _direct(on_reply: Callable[[zenoh.Reply], None], on_done: Callable[[], object]) -> zenoh.handlers.Callback:
    """Reply callbacks run on zenoh's own thread. zenoh-python's default (`indirect=True`) starts a new
    Python thread for every get, and `Thread.start` blocks the event loop until that thread runs:
    4–7 % of the dispatch path's samples in `sayso bench notify` (py-spy), several milliseconds on a
    loaded box. Ours only append under a lock and `call_soon_threadsafe`, so they never block zenoh."""
    return zenoh.handlers.Callback(on_reply, on_done, indirect=False)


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
