"""Fixtures every room may use: free ports, a `sayso router` process on loopback, and a PostgreSQL server
(one per session, a fresh database per test: `pg_url`)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from collections.abc import AsyncIterator, Iterator
from pathlib import Path

import pytest

from shared.bus import Bus, BusConfig
from shared.procs import free_port, wait_for_port
from tests.postgres import PostgresServer
from tests.postgres import unavailable as postgres_unavailable

__all__ = ["REPO", "RouterProcess", "free_port", "wait_for_port"]

os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")

REPO = Path(__file__).resolve().parents[1]


class RouterProcess:
    """`sayso router` as its own process; kill() and start() again on the same port."""

    def __init__(self, port: int) -> None:
        self.port = port
        self.endpoint = f"tcp/127.0.0.1:{port}"
        self.proc: subprocess.Popen[bytes] | None = None

    def start(self) -> None:
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "services.cli", "router", "--listen", self.endpoint],
            cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )
        wait_for_port(self.port)

    def kill(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGKILL)
            self.proc.wait(10)
        self.proc = None


@pytest.fixture
async def bus() -> AsyncIterator[Bus]:
    """An in-process zenoh peer: delivers to its own subscribers and queryables (no network)."""
    b = Bus(BusConfig(mode="peer"))
    await b.connect()
    yield b
    await b.close()


@pytest.fixture(scope="session")
def postgres_server() -> Iterator[PostgresServer]:
    why = postgres_unavailable()
    if why is not None:
        pytest.skip(f"no PostgreSQL server: {why}")
    server = PostgresServer().start()
    yield server
    server.stop()


@pytest.fixture
def pg_url(postgres_server: PostgresServer) -> Iterator[str]:
    """A fresh, empty database on the session's PostgreSQL server (its URL, for SAYSO_DB_URL)."""
    url = postgres_server.create_database()
    yield url
    postgres_server.drop_database(url)


@pytest.fixture
def router() -> Iterator[RouterProcess]:
    r = RouterProcess(free_port())
    r.start()
    yield r
    r.kill()
