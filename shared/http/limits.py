"""Admission: a rate limit per client address and a bound on requests in progress — and, where a
request's criticality is known before it runs, Highs and Mediums first.

- `rate_limit` (SAYSO_RATE_LIMIT_PER_S, bursts of SAYSO_RATE_LIMIT_BURST per address): 429.
- `Admission` holds SAYSO_MAX_INFLIGHT + SAYSO_INFLIGHT_RESERVED slots. A request of unknown level
  (every route but `POST /v1/assessments`) or a Low takes one only while fewer than SAYSO_MAX_INFLIGHT
  are in use and no Medium or High is waiting, else it is shed at once: 503 with Retry-After.
  A Medium or High is never refused by either bound: it takes
  a free slot, the reserved ones included, or waits for the next one to be released, ahead of
  everything else (Highs before Mediums, each in arrival order). It still spends a rate-limit token
  when its client has one, so a client cannot dodge its limit for the Lows it sends.
- A Low within its rate gives way while any High holds a slot, for at most `LOW_YIELD_S`, and only
  then takes a slot of its own: the requests share one event loop, so a High would otherwise take
  turns with every Low in progress (measured: a High's request at p99 waited 0.3-0.9 s under a 64-way
  burst). A waiting Low holds no slot: Lows that held theirs while waiting made the Highs past the
  reserved slots wait for them (p50 1.2 s in one burst).
- Every shed request is counted in `sayso_admission_total{level,outcome}`.
"""

from __future__ import annotations

import asyncio
import heapq
import itertools
import math
import time
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager

from fastapi import Request

from shared import metrics
from shared.http.errors import ApiError
from shared.policy import Level

LOW_YIELD_S = 1.0  # the longest a Low within its rate waits for the Highs in progress


def client_address(request: Request) -> str:
    """Every client shares the one SAYSO_API_TOKEN, so the token names no client: its address does."""
    return request.client.host if request.client else "unknown"


class TokenBuckets:
    """A token bucket per client: `rate_per_s` tokens a second, at most `burst` saved up."""

    def __init__(self, rate_per_s: float, burst: int, max_clients: int = 10_000) -> None:
        self.rate = rate_per_s
        self.burst = float(burst)
        self.max_clients = max_clients
        self._buckets: dict[str, tuple[float, float]] = {}

    def _tokens(self, client: str, now: float) -> float:
        tokens, last = self._buckets.get(client, (self.burst, now))
        return min(self.burst, tokens + (now - last) * self.rate)

    def allow(self, client: str, now: float | None = None) -> float:
        """Take a token: 0.0 when there was one; otherwise seconds until there will be (none taken)."""
        now = time.monotonic() if now is None else now
        tokens = self._tokens(client, now)
        if tokens >= 1.0:
            self._store(client, tokens - 1.0, now)
            return 0.0
        self._store(client, tokens, now)
        return (1.0 - tokens) / self.rate

    def wait(self, client: str, now: float | None = None) -> float:
        """Seconds until this client has a token (0.0: it has one now); takes none."""
        now = time.monotonic() if now is None else now
        tokens = self._tokens(client, now)
        return 0.0 if tokens >= 1.0 else (1.0 - tokens) / self.rate

    def take(self, client: str, now: float | None = None) -> None:
        """Spend a token if there is one (a failure that counts against the client either way)."""
        now = time.monotonic() if now is None else now
        self._store(client, max(0.0, self._tokens(client, now) - 1.0), now)

    def _store(self, client: str, tokens: float, now: float) -> None:
        self._buckets[client] = (tokens, now)
        if len(self._buckets) > self.max_clients:  # forget the idlest half
            self._buckets = dict(sorted(self._buckets.items(), key=lambda kv: kv[1][1])[self.max_clients // 2:])


RateLimiter = TokenBuckets  # the name older code and tests use


def _rate_limited(request: Request, level: Level | None) -> None:
    limiter: TokenBuckets = request.app.state.rate_limiter
    wait = limiter.allow(client_address(request))
    if wait <= 0:
        return
    if level is not None and level >= Level.MEDIUM:
        metrics.ADMISSION.labels(level=level.value, outcome="over_rate_admitted").inc()
        return  # never refused: a hazard report outranks the limit
    retry_after = max(1, math.ceil(wait))  # Retry-After takes whole seconds; the sentence says the same
    metrics.ADMISSION.labels(level=_label(level), outcome="shed_rate").inc()
    raise ApiError(429, f"Too many requests from this client (SAYSO_RATE_LIMIT_PER_S per second, bursts of "
                        f"SAYSO_RATE_LIMIT_BURST); retry in {retry_after} s.",
                   headers={"Retry-After": str(retry_after)})


async def rate_limit(request: Request) -> None:
    """The dependency for routes whose requests have no criticality (treated as Lows)."""
    _rate_limited(request, None)


def _label(level: Level | None) -> str:
    return level.value if level is not None else "unknown"


class Full(Exception):
    """No slot for a Low (or a request of unknown level) right now."""


class Admission:
    """`capacity` slots; Lows may use `capacity - reserved` of them; Mediums and Highs queue, never refused."""

    def __init__(self, capacity: int, reserved: int) -> None:
        self.capacity = capacity
        self.low_share = max(1, capacity - reserved)
        self.in_use = 0
        self.highs = 0  # Highs holding a slot: Lows give way while there are any
        self._no_highs = asyncio.Event()
        self._no_highs.set()
        self._waiting: list[tuple[int, int, asyncio.Future[None]]] = []  # (-rank, arrival, future)
        self._arrivals = itertools.count()

    @property
    def waiting(self) -> int:
        return len(self._waiting)

    async def acquire(self, level: Level | None) -> None:
        if level is None or level < Level.MEDIUM:
            if self.in_use >= self.low_share or self._waiting:
                raise Full
            self.in_use += 1
            return
        if self.in_use < self.capacity and not self._waiting:
            self.in_use += 1
            self._holds(level)
            return
        future: asyncio.Future[None] = asyncio.get_running_loop().create_future()
        heapq.heappush(self._waiting, (-level.rank, next(self._arrivals), future))
        metrics.QUEUE_DEPTH.labels(queue="http_admission").set(len(self._waiting))
        try:
            await future  # the releasing request hands its slot over
        except asyncio.CancelledError:
            if future.done() and not future.cancelled():
                self.release()  # the slot came as the client left: pass it on
            raise
        self._holds(level)

    def _holds(self, level: Level) -> None:
        if level is Level.HIGH:
            self.highs += 1
            self._no_highs.clear()

    async def give_way(self, max_s: float = LOW_YIELD_S) -> None:
        """For a Low about to take a slot: return once no High holds one, or after `max_s`."""
        if self.highs:
            try:
                await asyncio.wait_for(self._no_highs.wait(), max_s)
            except TimeoutError:
                pass

    def release(self, level: Level | None = None) -> None:
        """Give a slot back (`level`: what the holder was admitted as) or pass it to the next waiter."""
        if level is Level.HIGH:
            self.highs -= 1
            if not self.highs:
                self._no_highs.set()
        while self._waiting:
            _, _, future = heapq.heappop(self._waiting)
            metrics.QUEUE_DEPTH.labels(queue="http_admission").set(len(self._waiting))
            if not future.done():
                future.set_result(None)  # the slot passes straight to the most urgent waiter
                return
        self.in_use -= 1


@asynccontextmanager
async def admitted(request: Request, level: Level | None) -> AsyncIterator[None]:
    """Hold an admission slot for the request, by its level (None: unknown, treated as a Low)."""
    _rate_limited(request, level)
    gate: Admission = request.app.state.admission
    if level is Level.LOW:
        await gate.give_way()  # before it takes a slot: a Low waiting for the Highs holds none they need
    try:
        await gate.acquire(level)
    except Full:
        metrics.ADMISSION.labels(level=_label(level), outcome="shed_inflight").inc()
        raise ApiError(503, "The server is at its limit of requests in progress (SAYSO_MAX_INFLIGHT; "
                            "SAYSO_INFLIGHT_RESERVED more are kept for Medium and High reports); retry shortly.",
                       headers={"Retry-After": "1"}) from None
    metrics.ADMISSION.labels(level=_label(level), outcome="admitted").inc()
    try:
        yield
    finally:
        gate.release(level)


async def bounded(request: Request) -> AsyncIterator[None]:
    """The dependency for routes whose requests have no criticality: a slot from the Low share."""
    gate: Admission = request.app.state.admission
    try:
        await gate.acquire(None)
    except Full:
        metrics.ADMISSION.labels(level="unknown", outcome="shed_inflight").inc()
        raise ApiError(503, "The server is at its limit of requests in progress; retry shortly.",
                       headers={"Retry-After": "1"}) from None
    try:
        yield
    finally:
        gate.release()
