"""`sayso bench bus`: round trip of a 100 KB observation through the Python router, two processes.

The measuring process publishes a typed Observation (JSON + a 100 KB JPEG attachment) with the bus
layer; an echo process decodes it with the same layer and publishes it back. Both hops go through a
`sayso router` process, so the figure includes the contract and serialisation layer twice, the
zenoh-thread → asyncio bridge twice, and four loopback TCP legs.

In the same run, on the same router, raw zenoh-python does the same round trip with the same bytes
(payload and attachment as the bus encodes them, no decoding, no event loop): `raw_p99_ms`, and the bus
layer's cost over it, `overhead_p99_ms` (target ≤ 1 ms at p99 for 100 KB).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import queue
import statistics
import subprocess
import sys
import threading
import time
from typing import Any

import numpy as np
import zenoh

from shared.bus import Bus, BusConfig, Urgency, open_session
from shared.codec import encode
from shared.contracts import Context, Observation
from shared.keys import PREFIX
from shared.procs import free_port, wait_for_port

PING = f"{PREFIX}/bench/observation"
PONG = f"{PREFIX}/bench/echo"
# Both measure a High's path: REAL_TIME priority with congestion control BLOCK (a DATA put may be dropped
# under load, which would stall a round trip for its timeout), express, as the bus declares it.
RAW_QOS: dict[str, Any] = {"express": True, "priority": zenoh.Priority.REAL_TIME,
                           "congestion_control": zenoh.CongestionControl.BLOCK}
RAW_PING = f"{PREFIX}/bench-raw/observation"
RAW_PONG = f"{PREFIX}/bench-raw/echo"


def _jpeg(size: int) -> bytes:
    import cv2

    rng = np.random.default_rng(1)
    side = 160
    while True:
        ok, buf = cv2.imencode(".jpg", rng.integers(0, 255, (side, side, 3), dtype=np.uint8))
        if ok and len(buf) >= size:
            return bytes(buf)
        side += 16


async def _echo(endpoint: str) -> None:
    bus = Bus(BusConfig(mode="client", connect=[endpoint]))

    async def back(obs: Observation, _key: str) -> None:
        bus.publish(PONG, obs, Urgency.REAL_TIME)

    bus.subscribe(PING, Observation, back)
    await bus.connect()
    print("ready", flush=True)
    await asyncio.Event().wait()


async def _measure(endpoint: str, n: int, warmup: int, size: int) -> list[float]:
    bus = Bus(BusConfig(mode="client", connect=[endpoint]))
    replies: asyncio.Queue[tuple[Observation, float]] = asyncio.Queue()

    async def on_pong(obs: Observation, _key: str) -> None:
        replies.put_nowait((obs, time.perf_counter()))

    bus.subscribe(PONG, Observation, on_pong)
    await bus.connect()
    image = _jpeg(size)
    ctx = Context(location_type="corridor", zone="bench")
    # Wait until the echo's subscription has propagated.
    while True:
        bus.publish(PING, Observation(robot_id="bench", context=ctx, image=image), Urgency.REAL_TIME)
        try:
            await asyncio.wait_for(replies.get(), 0.2)
            break
        except TimeoutError:
            continue
    rtts: list[float] = []
    for i in range(warmup + n):
        obs = Observation(robot_id="bench", context=ctx, image=image)
        t0 = time.perf_counter()
        bus.publish(PING, obs, Urgency.REAL_TIME)
        back, t1 = await asyncio.wait_for(replies.get(), 5)
        if back.observation_id != obs.observation_id or back.image != image:
            raise RuntimeError("echo returned a different observation")
        if i >= warmup:
            rtts.append((t1 - t0) * 1000)
    await bus.close()
    return rtts


def _raw_session(endpoint: str) -> zenoh.Session:
    return open_session(BusConfig(mode="client", connect=[endpoint]))


def _echo_raw(endpoint: str) -> None:
    """Raw zenoh: every sample on RAW_PING is put back on RAW_PONG as it came (no decoding)."""
    session = _raw_session(endpoint)
    pub = session.declare_publisher(RAW_PONG, **RAW_QOS)
    sub = session.declare_subscriber(RAW_PING, lambda s: pub.put(s.payload, attachment=s.attachment))
    print("ready", flush=True)
    threading.Event().wait()
    sub.undeclare()  # (never reached: the bench kills this process) keeps the subscriber referenced


def _measure_raw(endpoint: str, n: int, warmup: int, size: int) -> list[float]:
    """The same round trip with raw zenoh-python: the bytes the bus would send, put and awaited in a thread."""
    session = _raw_session(endpoint)
    replies: queue.Queue[float] = queue.Queue()
    sub = session.declare_subscriber(RAW_PONG, lambda _s: replies.put(time.perf_counter()))
    pub = session.declare_publisher(RAW_PING, **RAW_QOS)
    payload, attachment = encode(Observation(robot_id="bench", context=Context(location_type="corridor", zone="b"),
                                             image=_jpeg(size)))
    while True:  # until the echo's subscription has propagated
        pub.put(payload, attachment=attachment)
        try:
            replies.get(timeout=0.2)
            break
        except queue.Empty:
            continue
    rtts: list[float] = []
    for i in range(warmup + n):
        t0 = time.perf_counter()
        pub.put(payload, attachment=attachment)
        t1 = replies.get(timeout=5)
        if i >= warmup:
            rtts.append((t1 - t0) * 1000)
    sub.undeclare()
    session.close()
    return rtts


def _percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q / 100 * (len(ordered) - 1)))]


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="sayso bench bus", description=__doc__)
    parser.add_argument("--n", type=int, default=2000, help="measured round trips")
    parser.add_argument("--warmup", type=int, default=200)
    parser.add_argument("--size", type=int, default=100_000, help="JPEG bytes")
    parser.add_argument("--echo", help=argparse.SUPPRESS)  # internal: run as the echo process
    parser.add_argument("--echo-raw", help=argparse.SUPPRESS)  # internal: the raw zenoh echo process
    args = parser.parse_args(argv)
    if args.echo:
        asyncio.run(_echo(args.echo))
        return 0
    if args.echo_raw:
        _echo_raw(args.echo_raw)
        return 0

    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    env = {**os.environ, "SAYSO_LOG_LEVEL": "WARNING"}
    router = subprocess.Popen([sys.executable, "-m", "services.cli", "router", "--listen", endpoint],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    echoes: list[subprocess.Popen[Any]] = []
    try:
        wait_for_port(port)
        for mode in ("--echo", "--echo-raw"):
            echo = subprocess.Popen([sys.executable, "-m", "services.cli", "bench", "bus", f"{mode}={endpoint}"],
                                    stdout=subprocess.PIPE, text=True, env=env)
            echoes.append(echo)
            assert echo.stdout is not None
            if echo.stdout.readline().strip() != "ready":
                raise RuntimeError("echo process failed to start")
        raw = _measure_raw(endpoint, args.n, args.warmup, args.size)
        rtts = asyncio.run(_measure(endpoint, args.n, args.warmup, args.size))
    finally:
        for proc in [*echoes, router]:
            proc.kill()
            proc.wait()
    result = {
        "benchmark": "bus",
        "payload_bytes": args.size,
        "n": len(rtts),
        "median_ms": round(statistics.median(rtts), 3),
        "p95_ms": round(_percentile(rtts, 95), 3),
        "p99_ms": round(_percentile(rtts, 99), 3),
        "max_ms": round(max(rtts), 3),
        "target_p99_ms": 2.0,
        "raw_median_ms": round(statistics.median(raw), 3),
        "raw_p99_ms": round(_percentile(raw, 99), 3),
        "overhead_median_ms": round(statistics.median(rtts) - statistics.median(raw), 3),
        "overhead_p99_ms": round(_percentile(rtts, 99) - _percentile(raw, 99), 3),
        "target_overhead_p99_ms": 1.0,
    }
    print(f"round trip of a {args.size // 1000} KB observation through the Python router, two processes")
    print(f"  n={result['n']}  median {result['median_ms']} ms  p95 {result['p95_ms']} ms  "
          f"p99 {result['p99_ms']} ms  max {result['max_ms']} ms  (target p99 <= 2 ms)")
    print(f"  raw zenoh-python, same bytes, same router: median {result['raw_median_ms']} ms  "
          f"p99 {result['raw_p99_ms']} ms")
    print(f"  the bus layer's cost over raw: median {result['overhead_median_ms']} ms  "
          f"p99 {result['overhead_p99_ms']} ms  (target p99 <= 1 ms)")
    print(json.dumps(result))
    return 0
