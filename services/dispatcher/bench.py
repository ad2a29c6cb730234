"""`sayso bench priority` and `sayso bench fallback`: the dispatcher's two targets, measured on a
real in-process zenoh peer with a robot that acknowledges the nearby channels, and SQLite on disk.

priority: 500 Low deliveries queued behind a slow channel (the robot takes --slow-ms to acknowledge
          each), then one High; the time until the High's speech is acknowledged, with the priority
          queue and with FIFO. Target: FIFO / priority >= 100.
fallback: observations whose assessment never comes (the reasoner is stuck on an LLM that never
          answers), T_max short; the fallback must reach the robot within T_max + 100 ms, 50 of 50.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import statistics
import tempfile
import time
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from services.dispatcher.engine import Dispatcher
from services.dispatcher.scheduler import Discipline
from shared.bus import Bus, BusConfig
from shared.contracts import (
    AlarmState,
    Assessment,
    AssessmentEvent,
    Context,
    Latency,
    NavHazard,
    Observation,
    Source,
    SpeechAlert,
    VisualAlert,
)
from shared.keys import Topic, all_robots, key
from shared.policy import Feasibility, Level, TimeSensitivity
from shared.settings import Settings


def _event(zone: str, high: bool) -> AssessmentEvent:
    a = (Assessment(hazard="weapon", criticality_level=Level.HIGH, time_sensitivity=TimeSensitivity.IMMEDIATE,
                    feasibility=Feasibility.HELP_NEEDED, risk_score=9.5, message="Weapon seen. Move away now.")
         if high else
         Assessment(hazard="trash", criticality_level=Level.LOW, time_sensitivity=TimeSensitivity.NEAR_FUTURE,
                    feasibility=Feasibility.ROBOT, risk_score=2.0, message="Is this litter yours?"))
    return AssessmentEvent(observation_id=f"{zone}-{'h' if high else 'l'}", robot_id="bench",
                           context=Context(location_type="corridor", zone=zone),
                           captured_at=datetime.now(UTC),
                           assessment=a, source=Source.RULES)


class _Robot:
    """Acknowledges nearby deliveries after `delay_s`, one at a time, and notes when each arrived."""

    def __init__(self, bus: Bus, delay_s: float) -> None:
        self.delay_s = delay_s
        self.speech_arrived: dict[str, float] = {}
        self.changed = asyncio.Event()

        async def on_speech(msg: SpeechAlert, _key: str) -> None:
            await asyncio.sleep(self.delay_s)
            self.speech_arrived.setdefault(msg.observation_id, time.perf_counter())
            self.changed.set()

        async def on_other(msg: Any, _key: str) -> None:
            await asyncio.sleep(self.delay_s)

        bus.serve(all_robots(Topic.SPEECH), SpeechAlert, on_speech)
        for topic, model in ((Topic.VISUAL, VisualAlert), (Topic.ALARM, AlarmState), (Topic.NAV_HAZARD, NavHazard)):
            bus.serve(all_robots(topic), model, on_other)


    async def wait_for(self, condition: Callable[[], bool], within_s: float) -> None:
        """Wait until `condition()` holds after a speech arrival (or the timeout passes)."""
        deadline = time.perf_counter() + within_s
        while not condition() and time.perf_counter() < deadline:
            self.changed.clear()
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(self.changed.wait(), max(0.0, deadline - time.perf_counter()))


def _settings(tmp: Path, name: str, **extra: Any) -> Settings:
    base: dict[str, Any] = dict(db_path=tmp / f"{name}.db", tts="none", queue_max=100_000, dispatch_workers=1,
                                delivery_timeout_s=30.0, cooldown_s=0.0, renotify_s=3600, resolve_after_s=3600)
    base.update(extra)
    return Settings(**base)


async def _priority_run(discipline: Discipline, lows: int, slow_s: float, tmp: Path) -> float:
    bus = Bus(BusConfig(mode="peer", listen=["tcp/127.0.0.1:0"], ack_timeout_s=5.0))
    await bus.connect()
    robot = _Robot(bus, slow_s)
    dispatcher = Dispatcher(_settings(tmp, discipline), bus, discipline=discipline)
    await dispatcher.start()
    try:
        for n in range(lows):
            await dispatcher.accept(_event(f"z{n}", high=False))
        high = _event("vault", high=True)
        started = time.perf_counter()
        await dispatcher.accept(high)
        await robot.wait_for(lambda: high.observation_id in robot.speech_arrived, within_s=120)
        return robot.speech_arrived[high.observation_id] - started
    finally:
        await dispatcher.stop()
        await bus.close()


def main_priority(argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="sayso bench priority", description=__doc__)
    p.add_argument("--lows", type=int, default=500)
    p.add_argument("--slow-ms", type=float, default=10.0, help="the slow channel: robot ack time per delivery")
    args = p.parse_args(argv)

    async def run() -> dict[str, Any]:
        with tempfile.TemporaryDirectory() as tmp:
            prio = await _priority_run("priority", args.lows, args.slow_ms / 1000, Path(tmp))
            fifo = await _priority_run("fifo", args.lows, args.slow_ms / 1000, Path(tmp))
        return {"lows": args.lows, "slow_ms": args.slow_ms, "high_latency_priority_s": round(prio, 4),
                "high_latency_fifo_s": round(fifo, 4), "ratio": round(fifo / prio, 1), "target_ratio": 100,
                "meets_target": fifo / prio >= 100}

    result = asyncio.run(run())
    print(f"{result['lows']} Low queued behind a channel that takes {args.slow_ms:g} ms per delivery, then one High")
    print(f"  High delivered after {result['high_latency_priority_s'] * 1000:.1f} ms with the priority queue")
    print(f"  High delivered after {result['high_latency_fifo_s'] * 1000:.1f} ms with FIFO")
    print(f"  FIFO / priority = {result['ratio']}x (target >= 100x)")
    print(json.dumps(result))
    return 0 if result["meets_target"] else 1


async def _fallback_runs(runs: int, t_max: float, spacing_s: float, tts: str, tmp: Path) -> list[float]:
    bus = Bus(BusConfig(mode="peer", listen=["tcp/127.0.0.1:0"], ack_timeout_s=2.0))
    await bus.connect()
    robot = _Robot(bus, 0.0)
    settings = _settings(tmp, "fallback", t_max_s=t_max, tts=tts, dispatch_workers=4)
    dispatcher = Dispatcher(settings, bus)
    await dispatcher.start()
    bus.subscribe(all_robots(Topic.OBSERVATION), Observation, dispatcher.on_observation)
    captured: dict[str, float] = {}
    try:
        for n in range(runs):
            # The edge spent 40 ms on camera + Grad-CAM before publishing: the clock started then.
            obs = Observation(robot_id="bench", context=Context(location_type="corridor", zone=f"fz{n}"),
                              latency=Latency(camera_s=0.02, heatmap_s=0.02))
            captured[obs.observation_id] = time.perf_counter() - 0.04
            bus.publish(key("bench", Topic.OBSERVATION), obs)
            await asyncio.sleep(spacing_s)
        await robot.wait_for(lambda: len(robot.speech_arrived) >= runs, within_s=t_max + 5)
        return [robot.speech_arrived.get(o, float("inf")) - (c + t_max) for o, c in captured.items()]
    finally:
        await dispatcher.stop()
        await bus.close()


def main_fallback(argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="sayso bench fallback", description=__doc__)
    p.add_argument("--runs", type=int, default=50)
    p.add_argument("--t-max", type=float, default=0.5, help="T_max in seconds (short, for the benchmark)")
    p.add_argument("--spacing-ms", type=float, default=20.0, help="time between observations")
    p.add_argument("--tts", choices=["espeak-ng", "none"], default="espeak-ng")
    args = p.parse_args(argv)

    async def run() -> list[float]:
        with tempfile.TemporaryDirectory() as tmp:
            return await _fallback_runs(args.runs, args.t_max, args.spacing_ms / 1000, args.tts, Path(tmp))

    lateness = asyncio.run(run())
    finite = [x for x in lateness if x != float("inf")]
    within = sum(1 for x in lateness if x <= 0.1)
    worst = max(lateness)
    print(f"{args.runs} observations, no assessment ever arrives, T_max = {args.t_max:g} s, TTS {args.tts}")
    print(f"  fallback speech acknowledged by the robot within T_max + 100 ms: {within}/{args.runs}")
    if finite:
        print(f"  lateness after T_max: median {statistics.median(finite) * 1000:.1f} ms, "
              f"worst {worst * 1000:.1f} ms")
    result = {"runs": args.runs, "within_budget": within, "worst_lateness_ms": round(worst * 1000, 1)
              if worst != float("inf") else None, "t_max_s": args.t_max,
              "median_lateness_ms": round(statistics.median(finite) * 1000, 1) if finite else None}
    print(json.dumps(result))
    return 0 if within == args.runs else 1
