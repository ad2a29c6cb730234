"""The four-process layout as real processes: `sayso router` and `sayso serve edge|perception|reasoner|
dispatcher` (or `sayso up`), each of which can be SIGKILLed and started again on the same port.

Every child gets the caller's environment minus any SAYSO_* variable, plus the settings it is given,
and logs to its own file (the last lines come with any failure).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Mapping
from pathlib import Path

import httpx

from shared.procs import free_port, wait_for_port

REPO = Path(__file__).resolve().parents[2]


def child_env(settings: Mapping[str, str]) -> dict[str, str]:
    """The environment of a child: ours without SAYSO_*, offline hub, then `settings` as SAYSO_<NAME>."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("SAYSO_")}
    env.update({"HF_HUB_OFFLINE": "1", "TRANSFORMERS_OFFLINE": "1", "PYTHONUNBUFFERED": "1"})
    env.update({f"SAYSO_{k.upper()}": str(v) for k, v in settings.items()})
    return env


class Process:
    """One child process with a log file; `kill()` is SIGKILL, `start()` again reuses the same command."""

    def __init__(self, name: str, argv: list[str], env: dict[str, str], log_dir: Path) -> None:
        self.name = name
        self.argv = argv
        self.env = env
        self.log_path = log_dir / f"{name}.log"
        self.proc: subprocess.Popen[bytes] | None = None
        self.starts = 0

    def spawn(self) -> None:
        self.starts += 1
        with self.log_path.open("ab") as log:
            log.write(f"\n--- start {self.starts}: {' '.join(self.argv)}\n".encode())
            log.flush()
            self.proc = subprocess.Popen(self.argv, cwd=REPO, env=self.env, stdout=log, stderr=subprocess.STDOUT)

    @property
    def alive(self) -> bool:
        return self.proc is not None and self.proc.poll() is None

    def kill(self) -> None:
        """SIGKILL: no shutdown code runs, nothing is flushed that was not already."""
        if self.proc is not None and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGKILL)
            self.proc.wait(10)

    def stop(self, grace_s: float = 15.0) -> None:
        if self.proc is not None and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(grace_s)
            except subprocess.TimeoutExpired:
                self.kill()

    def cpu_s(self) -> float:
        """CPU seconds (user + system) the process has used so far (Linux /proc)."""
        if self.proc is None:
            return 0.0
        try:
            fields = Path(f"/proc/{self.proc.pid}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            return 0.0
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")

    def wait_quiet(self, timeout_s: float = 120.0, window_s: float = 1.0, busy_share: float = 0.1) -> bool:
        """Wait until the process uses less than `busy_share` of a core over `window_s` (its model loaders
        and start-up work are done): a measurement must not race them for the CPU. False on timeout."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            before = self.cpu_s()
            time.sleep(window_s)
            if self.cpu_s() - before < busy_share * window_s:
                return True
        return False

    def log_tail(self, chars: int = 3000) -> str:
        try:
            return self.log_path.read_text(errors="replace")[-chars:]
        except OSError:
            return ""


class Router(Process):
    def __init__(self, log_dir: Path, port: int | None = None) -> None:
        self.port = port or free_port()
        self.endpoint = f"tcp/127.0.0.1:{self.port}"
        super().__init__("router", [sys.executable, "-m", "services.cli", "router", "--listen", self.endpoint],
                         child_env({}), log_dir)

    def start(self) -> Router:
        self.spawn()
        wait_for_port(self.port)
        return self


class Service(Process):
    """`sayso serve NAME` (or `sayso up` for NAME "up") on 127.0.0.1 and a port of its own."""

    def __init__(self, name: str, settings: Mapping[str, str], log_dir: Path, port: int | None = None) -> None:
        self.port = port or free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        command = ["up"] if name == "up" else ["serve", name]
        super().__init__(name, [sys.executable, "-m", "services.cli", *command, "--host", "127.0.0.1",
                                "--port", str(self.port)], child_env(settings), log_dir)

    def start(self, timeout_s: float = 90.0) -> Service:
        self.spawn()
        self.wait_healthy(timeout_s)
        return self

    def restart(self, timeout_s: float = 90.0) -> Service:
        self.kill()
        return self.start(timeout_s)

    def wait_healthy(self, timeout_s: float = 90.0) -> None:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if not self.alive:
                raise RuntimeError(f"{self.name} exited: {self.log_tail()}")
            try:
                if httpx.get(f"{self.url}/healthz", timeout=1).status_code == 200:
                    return
            except httpx.HTTPError:
                pass
            time.sleep(0.1)
        raise RuntimeError(f"{self.name} not healthy after {timeout_s:.0f}s: {self.log_tail()}")

    def ready(self) -> tuple[bool, object]:
        try:
            r = httpx.get(f"{self.url}/readyz", timeout=5)
        except httpx.HTTPError as exc:
            return False, str(exc)
        return r.status_code == 200, r.json()


class Timing:
    """The settings that bound a fault in time. CI keeps them short, so a "60 s" outage can be a few
    seconds; the retry window stays the default day, so nothing is given up during any fault."""

    def __init__(self, *, backoff_s: float = 0.2, backoff_max_s: float = 1.0, delivery_timeout_s: float = 2.0,
                 t_max_s: float = 8.0) -> None:
        self.backoff_s = backoff_s
        self.backoff_max_s = backoff_max_s
        self.delivery_timeout_s = delivery_timeout_s
        self.t_max_s = t_max_s


class FaultStack:
    """The four-process layout against real receivers: `sayso router`, `sayso serve dispatcher` and
    `reasoner` (and `edge` + `perception` with tiny models when `models` is given), a webhook receiver,
    a coordination API receiver, an SMTP server and a robot on the bus.

    The edge is told to serve the nearby alerts of no robot (`SAYSO_EDGE_ROBOTS`), so the robot
    receiver is the one that acknowledges them and every nearby alert is counted where it lands."""

    ROBOT_PLACEHOLDER = "no-robot-here"

    def __init__(self, workdir: Path, *, timing: Timing | None = None, models: Path | None = None) -> None:
        from services.faults.receivers import HttpReceiver, RobotReceiver, SmtpReceiver

        self.workdir = workdir
        self.timing = timing or Timing()
        self.models = models
        self.db_path = workdir / "dispatcher.db"
        self.webhook = HttpReceiver()
        self.coordination = HttpReceiver()
        self.smtp = SmtpReceiver()
        self.router = Router(workdir)
        self.robot = RobotReceiver(self.router.endpoint)
        self.services: dict[str, Service] = {}

    def common(self) -> dict[str, str]:
        t = self.timing
        return {"zenoh_mode": "client", "zenoh_connect": self.router.endpoint, "log_level": "WARNING",
                "t_max_s": f"{t.t_max_s:g}", "tts": "none"}

    def settings(self, name: str) -> dict[str, str]:
        t = self.timing
        s = self.common()
        if name == "dispatcher":
            s.update({
                "db_path": str(self.db_path), "smtp_host": "127.0.0.1", "smtp_port": str(self.smtp.port),
                "email_remote_to": "oncall@example.org", "email_coordination_to": "security@example.org",
                "webhook_remote_url": f"{self.webhook.url}/hook", "coordination_url": f"{self.coordination.url}/api",
                "delivery_backoff_s": f"{t.backoff_s:g}", "delivery_backoff_max_s": f"{t.backoff_max_s:g}",
                "delivery_timeout_s": f"{t.delivery_timeout_s:g}",
            })
        elif name == "reasoner":
            s.update({"reasoner": "rules", "db_path": str(self.workdir / "reasoner.db")})
        elif name == "edge":
            assert self.models is not None
            s.update({"cam_model": str(self.models / "cam"), "edge_robots": self.ROBOT_PLACEHOLDER,
                      "db_path": str(self.workdir / "edge.db")})
        elif name == "perception":
            assert self.models is not None
            s.update({"captioner": str(self.models / "captioner"), "db_path": str(self.workdir / "perception.db")})
        return s

    @property
    def names(self) -> tuple[str, ...]:
        return ("dispatcher", "reasoner", "perception", "edge") if self.models else ("dispatcher", "reasoner")

    def start(self) -> FaultStack:
        self.webhook.start()
        self.coordination.start()
        self.smtp.start()
        self.router.start()
        for name in self.names:
            self.services[name] = Service(name, self.settings(name), self.workdir)
        for service in self.services.values():  # all spawn at once: start-up is mostly imports
            service.spawn()
        for service in self.services.values():
            service.wait_healthy(180)
        # Healthy is not settled: the reasoner loads its semantic backstop (torch, MiniLM) and the edge and
        # perception their models in background threads for several CPU seconds, holding the GIL. A
        # fault measured meanwhile would measure that.
        for service in self.services.values():
            service.wait_quiet(timeout_s=180)
        self.robot.start()
        return self

    def stop(self) -> None:
        for service in reversed(list(self.services.values())):
            service.stop()
        self.robot.stop()
        self.router.kill()
        for receiver in (self.webhook, self.coordination, self.smtp):
            receiver.stop()

    @property
    def dispatcher(self) -> Service:
        return self.services["dispatcher"]

    @property
    def reasoner(self) -> Service:
        return self.services["reasoner"]

    @property
    def edge(self) -> Service:
        return self.services["edge"]

    def logs(self) -> str:
        """The last lines of every process's log, for a failing assertion."""
        parts = [f"--- {p.name} ---\n{p.log_tail(1500)}" for p in [self.router, *self.services.values()]]
        return "\n".join(parts)
