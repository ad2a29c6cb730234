"""Fixtures: a real in-process zenoh peer, a robot serving the nearby channels, an SMTP server,
HTTP receivers for the webhook and coordination endpoints, and the dispatcher on a virtual clock."""

from __future__ import annotations

import os
from collections.abc import AsyncIterator, Callable, Iterator
from dataclasses import dataclass
from datetime import UTC, datetime, timedelta
from pathlib import Path
from typing import Any

import pytest

from services.dispatcher.clock import VirtualClock, settle
from services.dispatcher.engine import Dispatcher
from services.dispatcher.service import DispatcherComponent
from shared import topology
from shared.bus import Bus, BusConfig
from shared.contracts import (
    Assessment,
    AssessmentEvent,
    Context,
    Feasibility,
    Latency,
    Level,
    Observation,
    Source,
    TimeSensitivity,
)
from shared.ids import new_id
from shared.settings import Settings
from tests.dispatcher.harness import Receiver, Robot, SmtpServer, until

DATA = Path(__file__).parent / "data"


@pytest.fixture
def smtp() -> Iterator[SmtpServer]:
    server = SmtpServer().start()
    yield server
    server.stop()


@pytest.fixture
def webhook() -> Iterator[Receiver]:
    r = Receiver().start()
    yield r
    r.stop()


@pytest.fixture
def coordination() -> Iterator[Receiver]:
    r = Receiver().start()
    yield r
    r.stop()


@pytest.fixture
async def bus() -> AsyncIterator[Bus]:
    b = Bus(BusConfig(mode="peer", listen=["tcp/127.0.0.1:0"], ack_timeout_s=0.5))
    await b.connect()
    yield b
    await b.close()


@pytest.fixture
def robot(bus: Bus) -> Robot:
    return Robot(bus).serve()


@pytest.fixture
def db_url(request: pytest.FixtureRequest) -> str | None:
    """SAYSO_TEST_DB=postgresql runs the dispatcher's and the console's tests on PostgreSQL (the few that
    make their own SQLite file — migration, kill -9 subprocesses — stay on it); unset: SQLite, as CI runs
    them. test_store.py runs on both always."""
    if os.environ.get("SAYSO_TEST_DB") == "postgresql":
        url: str = request.getfixturevalue("pg_url")
        return url
    return None


@pytest.fixture
def settings(tmp_path: Path, smtp: SmtpServer, webhook: Receiver, coordination: Receiver,
             db_url: str | None) -> Settings:
    return Settings(
        db_path=tmp_path / "dispatcher.db", db_url=db_url, smtp_host="127.0.0.1", smtp_port=smtp.port,
        email_remote_to="oncall@example.org", email_coordination_to="security@example.org",
        webhook_remote_url=f"{webhook.url}/hook", coordination_url=f"{coordination.url}/coordination",
        cooldown_s=120, renotify_s=300, resolve_after_s=3600, t_max_s=20, delivery_backoff_s=0.01,
        delivery_timeout_s=2.0, queue_max=1000,
    )


@pytest.fixture
def clock() -> VirtualClock:
    return VirtualClock()


@dataclass
class Running:
    component: DispatcherComponent
    clock: VirtualClock
    bus: Bus

    @property
    def dispatcher(self) -> Dispatcher:
        return self.component.dispatcher

    async def advance(self, seconds: float) -> None:
        await self.clock.advance(seconds)
        await settle()

    async def sent(self, timeout: float = 15.0) -> None:
        """Wait (real time) until no attempt is due or under way: deliveries are real I/O."""
        scheduler = self.dispatcher.scheduler
        assert scheduler is not None
        await until(lambda: not scheduler.busy(), timeout, "due attempts done")

    async def drive(self, virtual_s: float, until: Callable[[], bool] | None = None, step_s: float = 0.5,
                    what: str = "condition") -> float:
        """Move virtual time on in steps, letting each step's due attempts finish on the real clock,
        until `until()` holds (then return the virtual seconds it took) or `virtual_s` have passed."""
        elapsed = 0.0
        while True:
            await self.sent()
            if until is not None and until():
                return elapsed
            if elapsed >= virtual_s:
                if until is not None:
                    raise AssertionError(f"{what} not reached in {virtual_s} s of virtual time")
                return elapsed
            await self.advance(step_s)
            elapsed += step_s


@pytest.fixture
async def make_dispatcher(bus: Bus, clock: VirtualClock, db_url: str | None) -> AsyncIterator[Callable[..., Any]]:
    # (db_url: its database outlives the dispatchers made here)
    started: list[DispatcherComponent] = []

    async def make(settings: Settings) -> Running:
        component = DispatcherComponent(settings, bus, clock=clock)
        await topology.start(component, bus)
        started.append(component)
        return Running(component, clock, bus)

    yield make
    for c in started:
        await c.stop()


@pytest.fixture
async def running(make_dispatcher: Callable[..., Any], settings: Settings, robot: Robot) -> Running:
    result: Running = await make_dispatcher(settings)
    return result


def assessment(
    *, hazard: str = "sharp_object", rho: float = 9.0, d: Level = Level.HIGH,
    tau: TimeSensitivity = TimeSensitivity.IMMEDIATE, phi: Feasibility = Feasibility.HELP_NEEDED,
    robot: str = "r1", zone: str = "corridor-2f", observation_id: str | None = None, final: bool = True,
    source: Source = Source.LLM, overlay: bytes | None = None, clock: VirtualClock | None = None,
    message: str | None = None,
) -> AssessmentEvent:
    captured = clock.now() if clock else datetime.now(UTC)
    return AssessmentEvent(
        observation_id=observation_id or new_id(), robot_id=robot,
        context=Context(location_type="corridor", zone=zone, people_count=3),
        captured_at=captured,
        assessment=Assessment(hazard=hazard, criticality_level=d, time_sensitivity=tau, feasibility=phi,
                              risk_score=rho, message=message or f"Careful: {hazard.replace('_', ' ')} ahead.",
                              rationale="test"),
        source=source, final=final, overlay_jpeg=overlay,
    )


def low(**kw: Any) -> AssessmentEvent:
    base: dict[str, Any] = dict(hazard="trash", rho=2.0, d=Level.LOW, tau=TimeSensitivity.NEAR_FUTURE,
                                phi=Feasibility.ROBOT)
    base.update(kw)
    return assessment(**base)


def medium(**kw: Any) -> AssessmentEvent:
    base: dict[str, Any] = dict(hazard="spill", rho=6.0, d=Level.MEDIUM, tau=TimeSensitivity.SOON,
                                phi=Feasibility.POC)
    base.update(kw)
    return assessment(**base)


def observation(robot: str = "r1", zone: str = "corridor-2f", camera_s: float = 0.5,
                heatmap_s: float = 0.5) -> Observation:
    return Observation(robot_id=robot, context=Context(location_type="corridor", zone=zone),
                       latency=Latency(camera_s=camera_s, heatmap_s=heatmap_s))


def seconds(td: timedelta) -> float:
    return td.total_seconds()
