"""`sayso bench notify`: how fast a High alert reaches a webhook, API accept → webhook received.

Sayso: `sayso up` as its own process (rules reasoner, the policy, the SQLite outbox, the webhook
channel; the nearby channels go to the in-process edge as in any `sayso up`), and `POST
/v1/assessments` with `dispatch: true` for a High, each in a zone of its own (no cooldown folding).
The clock starts when the request is sent and stops when the webhook receiver (uvicorn on loopback,
in this process) has the document.

Alertmanager, when its binary is on the PATH (`prometheus-alertmanager` from Debian, or
`alertmanager`; install it with `apt-get install prometheus-alertmanager`, it is not a Sayso
dependency): the same receiver, `group_wait: 0s`, one group per alert, `POST /api/v2/alerts` →
webhook received. The two run alternately, alert by alert, so both see the same machine.

Prints both and ends with `{"benchmark": "notify", "sayso_median_ms", "alertmanager_median_ms",
"ratio", ...}`; `ratio` is Alertmanager's median over Sayso's (> 1: Sayso is ahead), null without
Alertmanager.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import shutil
import statistics
import subprocess
import tempfile
import time
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import httpx

from services.faults.receivers import HttpReceiver
from services.faults.stack import Process, Service, child_env
from shared.procs import free_port, wait_for_port

HIGH_CAPTION = "a man pointing a gun at people in a crowded corridor"
ALERTMANAGER_BINARIES = ("prometheus-alertmanager", "alertmanager")


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q / 100 * (len(ordered) - 1)))]


def summary(values_s: list[float]) -> dict[str, float]:
    ms = [v * 1000 for v in values_s]
    return {"median_ms": round(statistics.median(ms), 1), "p90_ms": round(percentile(ms, 90), 1),
            "min_ms": round(min(ms), 1), "max_ms": round(max(ms), 1)}


def alertmanager_binary() -> str | None:
    for name in ALERTMANAGER_BINARIES:
        found = shutil.which(name)
        if found:
            return found
    return None


class Alertmanager(Process):
    """Alertmanager on loopback, clustering off, every alert its own group, sent at once."""

    def __init__(self, binary: str, receiver_url: str, workdir: Path) -> None:
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        config = workdir / "alertmanager.yml"
        config.write_text(
            "route:\n  receiver: hook\n  group_by: ['alert_id']\n  group_wait: 0s\n  group_interval: 1m\n"
            "  repeat_interval: 4h\nreceivers:\n  - name: hook\n    webhook_configs:\n"
            f"      - url: {receiver_url}/alertmanager\n        send_resolved: false\n")
        (workdir / "am-data").mkdir(exist_ok=True)
        super().__init__("alertmanager", [binary, f"--config.file={config}", f"--storage.path={workdir / 'am-data'}",
                                          f"--web.listen-address=127.0.0.1:{self.port}", "--cluster.listen-address=",
                                          "--log.level=warn"], child_env({}), workdir)

    def start(self) -> Alertmanager:
        self.spawn()
        wait_for_port(self.port, timeout=30)
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            try:
                if httpx.get(f"{self.url}/-/ready", timeout=1).status_code == 200:
                    return self
            except httpx.HTTPError:
                pass
            time.sleep(0.1)
        raise RuntimeError(f"alertmanager not ready: {self.log_tail()}")


async def post(client: httpx.AsyncClient, path: str, body: Any, fresh: bool) -> tuple[httpx.Response, float]:
    """POST `body`; with `fresh`, through a new client made for this one request (what a one-shot
    `httpx.post` does), its making counted in the time. Returns the response and when it started."""
    t0 = time.perf_counter()
    if not fresh:
        return await client.post(path, json=body), t0
    async with httpx.AsyncClient(base_url=client.base_url, timeout=60) as once:
        return await once.post(path, json=body), t0


async def one_sayso(client: httpx.AsyncClient, receiver: HttpReceiver, n: int, run: str, fresh: bool) -> float:
    body = {"robot_id": "bench-notify", "zone": f"{run}-{n}", "location_type": "corridor", "people_count": 4,
            "caption": HIGH_CAPTION, "dispatch": True}
    r, t0 = await post(client, "/v1/assessments", body, fresh)
    if r.status_code != 200 or r.json().get("criticality") != "High":
        raise RuntimeError(f"POST /v1/assessments answered {r.status_code}: {r.text[:300]}")
    arrived = await receiver.tally.arrival(r.json()["observation_id"], timeout_s=30)
    return arrived - t0


async def one_alertmanager(client: httpx.AsyncClient, receiver: HttpReceiver, n: int, run: str,
                           fresh: bool) -> float:
    alert_id = f"{run}-{n}"
    alert = [{"labels": {"alertname": "SaysoBenchHigh", "alert_id": alert_id, "severity": "critical"},
              "annotations": {"summary": HIGH_CAPTION}, "startsAt": datetime.now(UTC).isoformat()}]
    r, t0 = await post(client, "/api/v2/alerts", alert, fresh)
    if r.status_code != 200:
        raise RuntimeError(f"Alertmanager answered {r.status_code}: {r.text[:300]}")
    arrived = await receiver.tally.arrival(alert_id, timeout_s=30)
    return arrived - t0


async def measure(sayso_url: str, am_url: str | None, receiver: HttpReceiver, alerts: int,
                  warmup: int, fresh: bool) -> tuple[list[float], list[float]]:
    sayso: list[float] = []
    am: list[float] = []
    run = f"r{int(time.time())}"
    async with httpx.AsyncClient(base_url=sayso_url, timeout=60) as s, \
            httpx.AsyncClient(base_url=am_url or sayso_url, timeout=60) as a:
        for n in range(warmup + alerts):
            took = await one_sayso(s, receiver, n, run, fresh)
            if n >= warmup:
                sayso.append(took)
            if am_url is not None:
                took = await one_alertmanager(a, receiver, n, run, fresh)
                if n >= warmup:
                    am.append(took)
            await asyncio.sleep(0.05)  # let both settle (the Sayso response, stored delivery updates)
    return sayso, am


def sayso_settings(workdir: Path, receiver: HttpReceiver, tts: str) -> dict[str, str]:
    return {"reasoner": "rules", "db_path": str(workdir / "sayso.db"), "webhook_remote_url": f"{receiver.url}/hook",
            "tts": tts, "log_level": "WARNING", "rate_limit_per_s": "1000", "rate_limit_burst": "1000"}


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="sayso bench notify", description=__doc__.split("\n\n")[0])
    ap.add_argument("--alerts", type=int, default=30, help="alerts measured on each side")
    ap.add_argument("--warmup", type=int, default=3)
    ap.add_argument("--tts", choices=("espeak-ng", "none"), default="espeak-ng",
                    help="speech synthesis in the Sayso process (as deployed: espeak-ng)")
    ap.add_argument("--no-alertmanager", action="store_true", help="measure Sayso alone")
    ap.add_argument("--fresh-client", action="store_true",
                    help="a new HTTP client per alert, its making counted (as a one-shot httpx.post): shows what "
                         "client set-up adds to both sides")
    args = ap.parse_args(argv)

    binary = None if args.no_alertmanager else alertmanager_binary()
    if binary is None and not args.no_alertmanager:
        print("alertmanager: not found on PATH (apt-get install prometheus-alertmanager); Sayso alone")
    with tempfile.TemporaryDirectory(prefix="sayso-bench-notify-") as tmp:
        workdir = Path(tmp)
        receiver = HttpReceiver().start()
        sayso = Service("up", sayso_settings(workdir, receiver, args.tts), workdir)
        am = Alertmanager(binary, receiver.url, workdir) if binary else None
        try:
            sayso.start()
            # Healthy is not settled: the edge, perception and the semantic backstop load their models in
            # threads for seconds after start; alerts measured meanwhile measure that (89 ms instead of 20).
            if not sayso.wait_quiet(timeout_s=180):
                print("sayso: still busy after 180 s of start-up; measuring anyway")
            if am is not None:
                am.start()
                version = subprocess.run([binary or "", "--version"], capture_output=True, text=True, timeout=10)
                print(f"alertmanager: {(version.stdout or version.stderr).splitlines()[0]}")
            sayso_s, am_s = asyncio.run(measure(sayso.url, am.url if am else None, receiver, args.alerts,
                                                args.warmup, args.fresh_client))
        finally:
            sayso.stop()
            if am is not None:
                am.stop()
            receiver.stop()

    result: dict[str, Any] = {"benchmark": "notify", "alerts": args.alerts, "tts": args.tts,
                              "fresh_client": args.fresh_client}
    s = summary(sayso_s)
    print(f"sayso        POST /v1/assessments (High, dispatch) → webhook: median {s['median_ms']} ms, "
          f"p90 {s['p90_ms']} ms, min {s['min_ms']}, max {s['max_ms']} ({len(sayso_s)} alerts)")
    result.update({"sayso_median_ms": s["median_ms"], "sayso_p90_ms": s["p90_ms"]})
    if am_s:
        a = summary(am_s)
        print(f"alertmanager POST /api/v2/alerts → webhook:                   median {a['median_ms']} ms, "
              f"p90 {a['p90_ms']} ms, min {a['min_ms']}, max {a['max_ms']} ({len(am_s)} alerts)")
        ratio = round(a["median_ms"] / s["median_ms"], 2) if s["median_ms"] > 0 else None
        print(f"ratio (alertmanager median / sayso median): {ratio}")
        result.update({"alertmanager_median_ms": a["median_ms"], "alertmanager_p90_ms": a["p90_ms"],
                       "ratio": ratio})
    else:
        result.update({"alertmanager_median_ms": None, "alertmanager_p90_ms": None, "ratio": None})
    print(json.dumps(result))
    return 0
