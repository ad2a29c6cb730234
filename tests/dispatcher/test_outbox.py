"""The durable outbox: stored before the upstream acknowledgement; after kill -9 nothing pending is
lost and the receiver processes each idempotency key once."""

from __future__ import annotations

import asyncio
import contextlib
import os
import signal
import sqlite3
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import psycopg
import pytest

from shared.bus import Bus, BusConfig
from shared.contracts import Channel, DeliveryStatus
from shared.keys import Topic, key
from tests.dispatcher.conftest import Running, assessment, medium
from tests.dispatcher.harness import Receiver, Robot, SmtpServer, free_port, until

ROOT = Path(__file__).resolve().parents[2]


async def test_decision_and_deliveries_are_stored_before_the_ack(running: Running, robot: Robot) -> None:
    event = medium(clock=running.clock)
    await running.bus.deliver(key("r1", Topic.ASSESSMENT), event, deadline_s=10)
    # The acknowledgement has come back: a separate connection must see everything already.
    settings = running.dispatcher.settings
    if settings.db_url is not None:  # SAYSO_TEST_DB=postgresql: the same question to the server
        with psycopg.connect(settings.db_url.get_secret_value()) as pg:
            found = pg.execute("SELECT count(*) FROM decisions WHERE observation_id=%s", (event.observation_id,))
            assert found.fetchone() == (1,)
            channels = {r[0] for r in pg.execute("SELECT channel FROM deliveries WHERE observation_id=%s",
                                                 (event.observation_id,))}
        assert channels == {"speech", "visual", "alarm", "nav", "email", "webhook"}
        return
    db = sqlite3.connect(settings.db_path)
    decisions = db.execute("SELECT count(*) FROM decisions WHERE observation_id=?", (event.observation_id,))
    assert decisions.fetchone()[0] == 1
    channels = {r[0] for r in db.execute("SELECT channel FROM deliveries WHERE observation_id=?",
                                         (event.observation_id,))}
    assert channels == {"speech", "visual", "alarm", "nav", "email", "webhook"}
    assert db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    db.close()


@pytest.fixture
def router_endpoint() -> Iterator[str]:
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    proc = subprocess.Popen([sys.executable, "-m", "services.cli", "router", "--listen", endpoint], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    assert proc.stdout is not None
    proc.stdout.readline()  # "sayso router listening on ..."
    yield endpoint
    proc.terminate()
    proc.wait(10)


def _env(router_endpoint: str, db_path: Path, **settings: str) -> dict[str, str]:
    """`sayso serve dispatcher`'s environment: this router and outbox, no TTS, fast retries, and only the
    channels given (whatever the calling shell has set is dropped)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("SAYSO_")}
    return {**env, "SAYSO_ZENOH_MODE": "client", "SAYSO_ZENOH_CONNECT": router_endpoint,
            "SAYSO_DB_PATH": str(db_path), "SAYSO_TTS": "none", "SAYSO_DELIVERY_BACKOFF_S": "0.05",
            "SAYSO_LOG_LEVEL": "WARNING", "PYTHONPATH": str(ROOT), **settings}


async def _robot_side(router_endpoint: str) -> tuple[Bus, Robot]:
    """The edge side on the same router, acknowledging the nearby channels."""
    bus = Bus(BusConfig(mode="client", connect=[router_endpoint], ack_timeout_s=1.0))
    await bus.connect()
    return bus, Robot(bus).serve()


def _start_dispatcher(env: dict[str, str], port: int) -> subprocess.Popen[bytes]:
    return subprocess.Popen([sys.executable, "-m", "services.cli", "serve", "dispatcher", "--host", "127.0.0.1",
                             "--port", str(port)], cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)


async def _ready(port: int, proc: subprocess.Popen[bytes]) -> None:
    async with httpx.AsyncClient() as c:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            assert proc.poll() is None, "dispatcher exited"
            try:
                if (await c.get(f"http://127.0.0.1:{port}/readyz")).status_code == 200:
                    return
            except httpx.HTTPError:
                pass
            await asyncio.sleep(0.1)  # polling another process's readiness: no event to wait on
    raise AssertionError("dispatcher did not become ready")


@pytest.mark.slow
async def test_kill_9_mid_delivery_loses_nothing_and_duplicates_nothing(tmp_path: Path,
                                                                         router_endpoint: str) -> None:
    slow = Receiver(delay_s=0.4).start()
    try:
        db_path = tmp_path / "outbox.db"
        env = _env(router_endpoint, db_path, SAYSO_WEBHOOK_REMOTE_URL=f"{slow.url}/hook", SAYSO_DISPATCH_WORKERS="1")
        port = free_port()
        proc = _start_dispatcher(env, port)
        bus, robot = await _robot_side(router_endpoint)
        try:
            await _ready(port, proc)
            events = [medium(zone=f"zone-{n}") for n in range(6)]
            for event in events:
                await bus.deliver(key("r1", Topic.ASSESSMENT), event, deadline_s=20)
            # Mid-delivery: the slow receiver has some requests, not all.
            await until(lambda: len(slow.requests) >= 2, what="deliveries under way")
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait(10)
            processed_before = len(slow.processed)
            assert processed_before < len(events), "the kill came too late to test anything"

            db = sqlite3.connect(db_path)
            keys = {k for (k,) in db.execute("SELECT idempotency_key FROM deliveries WHERE channel='webhook'")}
            pending = db.execute("SELECT count(*) FROM deliveries WHERE channel='webhook' AND status IN "
                                 "('pending', 'retrying')").fetchone()[0]
            db.close()
            assert len(keys) == len(events) and pending >= len(events) - processed_before

            proc = _start_dispatcher(env, port)
            await _ready(port, proc)
            await until(lambda: set(slow.processed) == keys, timeout=30, what="every key delivered")

            def statuses() -> set[str]:
                with contextlib.closing(sqlite3.connect(db_path)) as db:
                    return {s for (s,) in db.execute("SELECT status FROM deliveries WHERE channel='webhook'")}

            # The receiver processes a request before its response reaches the dispatcher.
            await until(lambda: statuses() == {DeliveryStatus.DELIVERED.value}, what="all marked delivered")
            # At-least-once sending + an idempotent receiver: each key processed exactly once,
            # even the one that was in flight when the process died.
            assert len(slow.processed) == len(events)
            assert {r.key for r in slow.requests} == keys
            assert all(k.endswith(f":{Channel.WEBHOOK.value}") for k in keys)
            assert len(robot.speech) >= len(events)
        finally:
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
                proc.wait(10)
            await bus.close()
    finally:
        slow.stop()


async def test_assessment_on_another_robots_key_is_dropped(running: Running, robot: Robot) -> None:
    event = medium(robot="r1", clock=running.clock)
    await running.bus.deliver(key("r2", Topic.ASSESSMENT), event, deadline_s=10)  # acked, not acted on
    assert running.dispatcher.store.deliveries(observation_id=event.observation_id) == []


@pytest.mark.slow
async def test_kill_9_with_40_pending_and_receivers_down_after_the_restart_loses_nothing(
        tmp_path: Path, router_endpoint: str) -> None:
    """Finding 2 as it was found: kill -9 with 40 remote deliveries pending (10 Highs × email,
    webhook, API, CAP), restart while every receiver is still down for another 0.6 s. The stored
    schedule continues by time: nothing is dead-lettered and each key is delivered once."""
    hook, coord, smtp = Receiver().start(), Receiver().start(), SmtpServer().start()
    hook.fail_next = coord.fail_next = 10**6
    smtp.down()
    try:
        db_path = tmp_path / "outbox.db"
        env = _env(router_endpoint, db_path, SAYSO_WEBHOOK_REMOTE_URL=f"{hook.url}/hook",
                   SAYSO_COORDINATION_URL=f"{coord.url}/coordination", SAYSO_SMTP_HOST="127.0.0.1",
                   SAYSO_SMTP_PORT=str(smtp.port), SAYSO_EMAIL_REMOTE_TO="oncall@example.org",
                   SAYSO_DELIVERY_BACKOFF_MAX_S="0.4")
        port = free_port()
        proc = _start_dispatcher(env, port)
        bus, _ = await _robot_side(router_endpoint)
        remote = "channel IN ('email', 'webhook', 'api', 'cap')"

        def query(sql: str) -> list[tuple[object, ...]]:
            with contextlib.closing(sqlite3.connect(db_path)) as db:
                return db.execute(sql).fetchall()

        try:
            await _ready(port, proc)
            for n in range(10):
                await bus.deliver(key("r1", Topic.ASSESSMENT), assessment(zone=f"zone-{n}"), deadline_s=20)
            # Far past the old budget (5 attempts in 0.75 s with this backoff): 6 attempts each.
            def failing() -> bool:
                ((least, count),) = query(f"SELECT min(attempts), count(*) FROM deliveries WHERE {remote}")
                return count == 40 and int(str(least)) >= 6

            await until(failing, timeout=30, what="40 deliveries failing")
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait(10)
            assert query(f"SELECT count(*) FROM deliveries WHERE {remote} AND status='retrying'") == [(40,)]

            proc = _start_dispatcher(env, port)
            await _ready(port, proc)
            await asyncio.sleep(0.6)  # the receivers stay down for 0.6 s after the restart
            assert query(f"SELECT count(*) FROM deliveries WHERE {remote} AND status='retrying'") == [(40,)]
            hook.fail_next = coord.fail_next = 0
            smtp.up()
            await until(lambda: query(f"SELECT count(*) FROM deliveries WHERE {remote} AND status='delivered'")
                        == [(40,)], timeout=30, what="every delivery after the outage")
            keys = {k for (k,) in query(f"SELECT idempotency_key FROM deliveries WHERE {remote}")}
            assert len(keys) == 40
            assert len(hook.processed) == 10 and len(coord.processed) == 20 and len(smtp.messages) == 10
            assert len({m["Message-ID"] for m in smtp.messages}) == 10
        finally:
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
                proc.wait(10)
            await bus.close()
    finally:
        hook.stop()
        coord.stop()
        smtp.stop()
