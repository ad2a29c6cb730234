"""Fixtures for flows that cross services: tiny models written by `sayso models tiny`, `sayso serve NAME`
as its own process on a zenoh router (the router fixture is in tests/conftest.py), and the four services
in this process as `sayso up` builds them (`in_process`)."""

from __future__ import annotations

import asyncio
import os
import signal
import subprocess
import sys
import time
from collections.abc import AsyncIterator, Callable, Coroutine, Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from tests.conftest import REPO, free_port

InProcess = Callable[..., Coroutine[Any, Any, tuple[Any, httpx.AsyncClient]]]


@pytest.fixture(scope="session")
def tiny_models(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A directory with captioner/ and cam/, written by the real CLI command."""
    root = tmp_path_factory.mktemp("tiny-models")
    out = subprocess.run([sys.executable, "-m", "services.cli", "models", "tiny", str(root)], cwd=REPO,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert (root / "captioner" / "config.json").is_file() and (root / "cam" / "config.json").is_file()
    return root


class ServiceProcess:
    """`sayso serve NAME` on 127.0.0.1, as a compose container runs it."""

    def __init__(self, name: str, env: dict[str, str], log_path: Path) -> None:
        self.name = name
        self.port = free_port()
        self.base_url = f"http://127.0.0.1:{self.port}"
        self.log_path = log_path
        self._log = log_path.open("wb")
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "services.cli", "serve", name, "--host", "127.0.0.1", "--port", str(self.port)],
            cwd=REPO, env=env, stdout=self._log, stderr=subprocess.STDOUT,
        )

    def wait_healthy(self, timeout: float = 60.0) -> None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                raise AssertionError(f"sayso serve {self.name} exited: {self.log()}")
            try:
                if httpx.get(f"{self.base_url}/healthz", timeout=1).status_code == 200:
                    return
            except httpx.HTTPError:
                pass
            time.sleep(0.1)
        raise AssertionError(f"sayso serve {self.name} not healthy after {timeout}s: {self.log()}")

    def readyz(self) -> dict[str, object]:
        body: dict[str, object] = httpx.get(f"{self.base_url}/readyz", timeout=5).json()
        return body

    def log(self) -> str:
        self._log.flush()
        return self.log_path.read_text(errors="replace")[-3000:]

    def stop(self) -> None:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)
        self._log.close()


ServeFactory = Callable[..., ServiceProcess]


@pytest.fixture
def serve(tmp_path: Path) -> Iterator[ServeFactory]:
    """serve(name, router_endpoint, **SAYSO_settings) → a started, healthy service process."""
    started: list[ServiceProcess] = []

    def start(name: str, router_endpoint: str, **settings: str) -> ServiceProcess:
        env = {k: v for k, v in os.environ.items() if not k.startswith("SAYSO_")}
        env.update({"HF_HUB_OFFLINE": "1", "SAYSO_LOG_LEVEL": "WARNING", "SAYSO_ZENOH_MODE": "client",
                    "SAYSO_ZENOH_CONNECT": router_endpoint})
        env.update({f"SAYSO_{k.upper()}": v for k, v in settings.items()})
        service = ServiceProcess(name, env, tmp_path / f"{name}-{len(started)}.log")
        started.append(service)
        service.wait_healthy()
        return service

    yield start
    for service in reversed(started):
        service.stop()


@pytest.fixture
async def in_process(tmp_path: Path) -> AsyncIterator[InProcess]:
    """in_process(**settings) → (app, client): the four services on one in-process bus, as `sayso up` builds
    them, started, with the Grad-CAM model loaded and the captioner settled (no captioner unless given)."""
    from services.cli import SERVICES, build_server_app
    from shared.settings import Settings

    stacks: list[Any] = []

    async def start(**overrides: Any) -> tuple[Any, httpx.AsyncClient]:
        settings = Settings(**{"captioner": str(tmp_path / "no-such-captioner"), "db_path": tmp_path / "sayso.db",
                               "tts": "none", **overrides})
        app = build_server_app(SERVICES, settings)
        lifespan = app.router.lifespan_context(app)
        await lifespan.__aenter__()
        client = httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://sayso", timeout=30)
        stacks.append((lifespan, client))
        edge, perception = app.state.components["edge"], app.state.components["perception"]
        assert await asyncio.to_thread(edge.explainer.wait_loaded, 60) and edge.explainer.ready
        await asyncio.wait_for(perception.model_settled.wait(), 60)
        deadline = time.monotonic() + 10
        while not app.state.bus.connected and time.monotonic() < deadline:
            await asyncio.sleep(0.05)
        return app, client

    yield start
    for lifespan, client in reversed(stacks):
        await client.aclose()
        await lifespan.__aexit__(None, None, None)
