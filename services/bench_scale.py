"""`sayso bench scale --replicas 1,2,4`: perception replicas sharing robots, over real processes and a router.

A `sayso router`; N perception replicas, each its own process, whose captioner costs a fixed
`--caption-s` per image (a sleep of the measured BLIP-base time on two CPU cores, 2.3 s: the figure is about
how the work is distributed, not about what two cores can compute); one `sayso serve reasoner` (rules) and
one `sayso serve dispatcher` (SQLite, T_max far away, so every decision is the reasoner's); this process is
the robots' edge and their loudspeakers. `--robots` robots each keep one frame in flight (the next is sent
when the previous one's scene appears), so every replica is busy. For each N: throughput (scenes per second
once all are busy); each observation must be captioned once (`duplicates` counts those captioned twice) and
must reach its robot's loudspeaker (`lost`), by one delivery (`duplicate_alerts`: a second loudspeaker delivery
for an observation in the dispatcher's outbox; `alerts_resent`: the same delivery heard again after a late
acknowledgement, which at-least-once sending allows). Then, with the most replicas, one is
SIGKILLed under load: `takeover_s` is the time from the kill until every frame it had accepted is
acknowledged by its robot's new owner; those frames still reach their loudspeaker (`lost`).

Last line: {"benchmark": "scale", "throughput": {"1": .., "2": .., "4": ..}, "speedup_4": X, "lost": N,
"duplicate_alerts": N, "takeover_s": X}. Targets: 4 replicas ≥ 3.5 × one, 0 lost, takeover ≤ 2 s.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import io
import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from shared.procs import free_port, stop_process, wait_for_port

BLIP_BASE_CPU_S = 2.3  # one 20-token BLIP-base caption on this 2-core CPU (docs/benchmarks.md)
CAPTION = "a knife lying on the floor of a busy corridor"


# -- a perception replica whose captioner has a fixed cost ------------------------------------------


def _fixed_cost_captioner(caption_s: float) -> Any:
    from services.perception.captioner import Captioner, CaptionerState

    class FixedCost(Captioner):
        """The real batching and worker around a model that only waits: `caption_s` per image."""

        def load(self) -> None:
            self.state = CaptionerState.READY
            self._loaded.set()

        def __call__(self, images: Sequence[Any]) -> list[str]:
            time.sleep(caption_s * len(images))
            return [CAPTION] * len(images)

    return FixedCost(f"fixed-cost:{caption_s:g}s")


async def _replica(endpoint: str, replica_id: str, caption_s: float) -> None:
    from services.perception.service import PerceptionComponent
    from shared import topology
    from shared.bus import Bus, BusConfig
    from shared.settings import Settings

    # One image per batch: with a fixed cost per image batching changes no throughput, only makes the
    # completions come in bursts; unbatched they come evenly and a short window measures them well.
    settings = Settings(zenoh_mode="client", zenoh_connect=endpoint, replica_id=replica_id, caption_batch_size=1)
    bus = Bus(BusConfig.from_settings(settings))
    topology.declare_routes(bus)
    component = PerceptionComponent(settings, bus, captioner=_fixed_cost_captioner(caption_s))
    await topology.start(component, bus)
    await bus.connect()
    print("ready", flush=True)
    await asyncio.Event().wait()


# -- the robots, their edge and their loudspeakers ----------------------------------------------------


def _jpeg() -> bytes:
    from PIL import Image

    buf = io.BytesIO()
    Image.new("RGB", (64, 48), (120, 90, 60)).save(buf, "JPEG")
    return buf.getvalue()


@dataclass
class Fleet:
    """What this process saw: scenes (captions) and loudspeaker alerts per observation, and when."""

    scenes: Counter[str] = field(default_factory=Counter)
    alerts: Counter[str] = field(default_factory=Counter)
    scene_log: list[tuple[float, str]] = field(default_factory=list)  # (when, robot) of each first scene
    robot_of: dict[str, str] = field(default_factory=dict)
    waiting: dict[str, asyncio.Event] = field(default_factory=dict)  # robot → its frame's scene arrived

    async def on_scene(self, scene: Any, _key: str) -> None:
        self.scenes[scene.observation_id] += 1
        if self.scenes[scene.observation_id] == 1:
            self.scene_log.append((time.monotonic(), scene.robot_id))
            event = self.waiting.get(scene.robot_id)
            if event is not None:
                event.set()

    async def on_speech(self, alert: Any, _key: str) -> None:
        self.alerts[alert.observation_id] += 1


async def _until(done: Callable[[], bool], timeout_s: float, every_s: float = 0.1) -> bool:
    """Poll another process's effect (no event to wait on) until `done()` or the timeout; whether it held."""
    deadline = time.monotonic() + timeout_s
    while not done():
        if time.monotonic() > deadline:
            return False
        await asyncio.sleep(every_s)
    return True


async def _run(endpoint: str, args: argparse.Namespace, env: dict[str, str]) -> dict[str, Any]:
    from shared import replicas, topology
    from shared.bus import Bus, BusConfig
    from shared.contracts import Context, Observation
    from shared.keys import Topic, key

    fleet = Fleet()
    bus = Bus(BusConfig(mode="client", connect=[endpoint], replica_id="bench-edge"))
    topology.declare_routes(bus)
    async def held(_alert: Any, _key: str) -> None:  # the other nearby channels: acknowledged, not counted
        return None

    topology.register(bus, [topology.Subscription(Topic.SCENE, fleet.on_scene),
                            topology.HandOff(Topic.SPEECH, fleet.on_speech),
                            *(topology.HandOff(t, held) for t in (Topic.VISUAL, Topic.ALARM, Topic.NAV_HAZARD))])
    await bus.connect()
    image = _jpeg()
    robots = [f"robot-{n}" for n in range(args.robots)]
    sent: list[str] = []
    running = True
    seq = 0

    async def robot(robot_id: str) -> None:
        nonlocal seq
        while running:
            seq += 1
            obs = Observation(robot_id=robot_id, image=image,
                              context=Context(location_type="corridor", zone=f"z{seq}", people_count=3))
            fleet.robot_of[obs.observation_id] = robot_id
            event = fleet.waiting[robot_id] = asyncio.Event()
            await bus.deliver(key(robot_id, Topic.OBSERVATION), obs, deadline_s=600)
            sent.append(obs.observation_id)  # acknowledged: from here on it must reach the loudspeaker
            await event.wait()

    procs: list[subprocess.Popen[str]] = []

    def spawn(n: int) -> subprocess.Popen[str]:
        proc = subprocess.Popen([sys.executable, "-m", "services.cli", "bench", "scale", f"--replica={endpoint}",
                                 f"--replica-id=perception-{n}", f"--caption-s={args.caption_s}"],
                                stdout=subprocess.PIPE, text=True, env=env)
        assert proc.stdout is not None
        if proc.stdout.readline().strip() != "ready":
            raise RuntimeError("a perception replica failed to start")
        return proc

    async def members(n: int) -> frozenset[str]:
        deadline = time.monotonic() + 30
        while len(bus.members("perception")) != n:
            if time.monotonic() > deadline:
                raise RuntimeError(f"never saw {n} perception replicas")
            await asyncio.sleep(0.05)
        return bus.members("perception")

    throughput: dict[str, float] = {}
    takeover_s: float | None = None
    walkers: list[asyncio.Task[None]] = []
    try:
        for n in args.replicas:
            while len(procs) < n:
                procs.append(spawn(len(procs)))
            while len(procs) > n:
                stop_process(procs.pop())
            live = await members(n)
            shares = Counter(replicas.owner(live, r) for r in robots)
            if len(shares) < n:
                raise RuntimeError(f"with {len(robots)} robots one of {n} replicas owns none; give more --robots")
            if not walkers:
                walkers = [asyncio.create_task(robot(r)) for r in robots]
            # Settled: every robot has had two scenes since the change (the frame a former owner still held,
            # then one sent to its new owner), so every replica is busy with its own robots only. Then time
            # `--captions` scenes of each replica (attributed by their robot's owner) and add up the rates.
            changed = len(fleet.scene_log)
            def settled(changed: int = changed) -> bool:
                since = Counter(r for _, r in fleet.scene_log[changed:])
                return min(since[r] for r in robots) >= 2

            if len(throughput) and not await _until(settled, 4 * len(robots) * args.caption_s + 30, 0.05):
                raise RuntimeError(f"{n} replicas: some robots never got two scenes")
            start = len(fleet.scene_log)

            def per_replica(live: frozenset[str] = live, start: int = start) -> dict[str, list[float]]:
                times: dict[str, list[float]] = {r: [] for r in live}
                for at, robot_id in fleet.scene_log[start:]:
                    times[str(replicas.owner(live, robot_id))].append(at)
                return times

            if not await _until(lambda: min(len(t) for t in per_replica().values()) >= args.captions,
                                args.captions * args.caption_s * 4 + 30, 0.05):
                raise RuntimeError(f"{n} replicas: too few scenes ({ {r: len(t) for r, t in per_replica().items()} })")
            rates = [(args.captions - 1) / (t[args.captions - 1] - t[0]) for t in per_replica().values()]
            throughput[str(n)] = round(sum(rates), 3)
            print(f"  {n} replica(s): {throughput[str(n)]} scenes/s  (robots per replica: "
                  f"{sorted(shares.values(), reverse=True)})", flush=True)
        # Takeover: kill one replica under load.
        victim = procs[0]
        lost_id = f"perception-{0}"
        killed = time.monotonic()
        victim.send_signal(signal.SIGKILL)
        victim.wait()
        procs.pop(0)
        await members(len(procs))
        await _until(lambda: bus.handed_over_at("perception", lost_id) is not None, 30, 0.01)
        done = bus.handed_over_at("perception", lost_id)
        seen = bus.lost_at("perception", lost_id)
        takeover_s = round(done - killed, 3) if done is not None else None
        if takeover_s is not None and seen is not None:
            print(f"  killed {lost_id}: its token gone {seen - killed:.3f} s after the kill, every frame it held "
                  f"acknowledged by its robot's new owner {takeover_s} s after", flush=True)
        await asyncio.sleep(4 * args.caption_s)
    finally:
        running = False
        for task in walkers:
            task.cancel()
        await asyncio.gather(*walkers, return_exceptions=True)
    # Drain: every frame sent must reach its robot's loudspeaker.
    await _until(lambda: all(fleet.alerts[i] for i in sent), 60 + len(sent) * args.caption_s / max(1, len(procs)))
    for proc in procs:
        stop_process(proc)
    await bus.close()
    lost = sum(1 for i in sent if fleet.alerts[i] == 0)
    # A second alert for an observation is a second loudspeaker delivery in the dispatcher's outbox (a second
    # decision); the same delivery heard twice is at-least-once sending after an acknowledgement that did not
    # come back in time (same delivery, the robot may deduplicate by observation): counted apart.
    with contextlib.closing(sqlite3.connect(args.db)) as db:
        (second,) = db.execute("SELECT count(*) - count(DISTINCT observation_id) FROM deliveries "
                               "WHERE channel='speech'").fetchone()
    return {
        "benchmark": "scale",
        "caption_s": args.caption_s,
        "robots": args.robots,
        "throughput": throughput,
        "speedup_4": round(throughput["4"] / throughput["1"], 2) if {"1", "4"} <= set(throughput) else None,
        "observations": len(sent),
        "duplicates": sum(max(0, c - 1) for c in fleet.scenes.values()),
        "lost": lost,
        "duplicate_alerts": int(second),
        "alerts_resent": sum(max(0, c - 1) for c in fleet.alerts.values()),
        "takeover_s": takeover_s,
        "target_speedup_4": 3.5,
        "target_takeover_s": 2.0,
    }


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="sayso bench scale", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--replicas", default="1,2,4", help="replica counts to measure, comma-separated")
    parser.add_argument("--caption-s", type=float, default=BLIP_BASE_CPU_S, help="fixed cost of one caption")
    parser.add_argument("--robots", type=int, default=0, help="robots, each with a frame in flight (default 8 per "
                                                            "replica at the largest count)")
    parser.add_argument("--captions", type=int, default=10, help="captions measured per replica at each count")
    parser.add_argument("--replica", help=argparse.SUPPRESS)  # internal: run as one perception replica
    parser.add_argument("--replica-id", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.replica:
        asyncio.run(_replica(args.replica, args.replica_id, args.caption_s))
        return 0
    try:
        args.replicas = sorted({int(x) for x in args.replicas.split(",") if x.strip()})
    except ValueError:
        parser.error("--replicas is a comma-separated list of counts, e.g. 1,2,4")
    if not args.replicas or min(args.replicas) < 1:
        parser.error("--replicas: counts of at least 1")
    if max(args.replicas) < 2:
        parser.error("--replicas: the takeover needs a count of at least 2")
    args.robots = args.robots or 8 * max(args.replicas)

    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    workdir = Path(os.environ.get("TMPDIR", "/tmp")) / f"sayso-bench-scale-{os.getpid()}"
    workdir.mkdir(parents=True, exist_ok=True)
    args.db = str(workdir / "sayso.db")
    env = {k: v for k, v in os.environ.items() if not k.startswith("SAYSO_")}
    env.update({"SAYSO_LOG_LEVEL": "WARNING", "SAYSO_ZENOH_MODE": "client", "SAYSO_ZENOH_CONNECT": endpoint,
                "HF_HUB_OFFLINE": "1"})
    router = subprocess.Popen([sys.executable, "-m", "services.cli", "router", "--listen", endpoint],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    services: list[subprocess.Popen[bytes]] = []
    try:
        wait_for_port(port)
        for name, extra in (("reasoner", {"SAYSO_REASONER": "rules"}),
                            ("dispatcher", {"SAYSO_DB_PATH": args.db, "SAYSO_TTS": "none",
                                            "SAYSO_T_MAX_S": "3600"})):
            http = free_port()
            services.append(subprocess.Popen(
                [sys.executable, "-m", "services.cli", "serve", name, "--host", "127.0.0.1", "--port", str(http)],
                env={**env, **extra}, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
            wait_for_port(http, timeout=60)
        print(f"perception replicas of fixed cost {args.caption_s:g} s per caption, {args.robots} robots, "
              "one frame each in flight", flush=True)
        result = asyncio.run(_run(endpoint, args, env))
    finally:
        for proc in [*services, router]:
            stop_process(proc)
    print(f"  speedup with 4: {result['speedup_4']}x (target >= 3.5); lost {result['lost']}, duplicate captions "
          f"{result['duplicates']}, duplicate alerts {result['duplicate_alerts']} (the same alert re-sent after a "
          f"late acknowledgement: {result['alerts_resent']}); takeover {result['takeover_s']} s (target <= 2 s)")
    print(json.dumps(result))
    return 0
