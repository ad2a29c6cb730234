"""Fixtures for flows that cross services: tiny models written by `sayso models tiny`, and
`sayso serve NAME` as its own process on a zenoh router (the router fixture is in tests/conftest.py)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import httpx
import pytest

from tests.conftest import REPO, free_port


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
