"""`sayso bench faults`: the fault suite's faults at full length, on the four-process layout.

One stack (`services.faults.stack.FaultStack`: `sayso router`, `sayso serve dispatcher|reasoner|
perception|edge` with tiny models, a webhook receiver, a coordination API receiver, an SMTP server and
a robot on the bus), the production retry settings (backoff 0.5 s doubling to 60 s, a day's window),
and these faults one after another (`services.faults.scenarios`):

- `smtp_down`: SMTP down `--outage-s` (60) while Highs are sent, then back;
- `webhook_500`: the webhook answers 500 for `--outage-s`, then 200;
- `dispatcher_kill9`: every receiver down, the dispatcher SIGKILLed with every delivery pending and
  failing, started again, the receivers back `--down-after-restart-s` (10) later;
- `router_sigkill`: the router SIGKILLed for `--router-down-s` (5) while images and assessments stream;
- `poison`: far-future / far-past timestamps and malformed input at the HTTP edges and on the bus;
- `burst`: `--burst` (1000) assessments, 5 % High, concurrency 64, from a load generator process.

Each prints its count and what is behind it; the last line is `{"benchmark": "faults", "faults": {NAME:
{"sent", "delivered", "lost", "duplicated", "stuck"}, ...}, "highs_refused": N, "high_p99_ratio": X}`
(High submit → webhook p99 under the burst ÷ the p99 of `--idle-highs` (200) Highs sent one at a time on
the same warm processes just before; p50/p90/p99 of both and the load average come with it).
Needs the dev extra (aiosmtpd) and the ml extra (the edge's tiny models): `scripts/setup.sh --dev`.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Coroutine
from pathlib import Path
from typing import Any

from services.faults import scenarios
from services.faults.ledger import Count
from services.faults.stack import REPO, FaultStack, Timing

FAULTS = ("smtp_down", "webhook_500", "dispatcher_kill9", "router_sigkill", "poison", "burst")


def plan(args: argparse.Namespace) -> dict[str, Callable[[FaultStack], Coroutine[Any, Any, Count]]]:
    return {
        "smtp_down": lambda s: scenarios.smtp_down(s, alerts=args.alerts, outage_s=args.outage_s),
        "webhook_500": lambda s: scenarios.webhook_500(s, alerts=args.alerts, outage_s=args.outage_s),
        "dispatcher_kill9": lambda s: scenarios.dispatcher_kill9(s, alerts=args.alerts * 2,
                                                                 down_after_restart_s=args.down_after_restart_s),
        "router_sigkill": lambda s: scenarios.router_sigkill(s, images=args.alerts * 2, assessments=args.alerts * 2,
                                                             outage_s=args.router_down_s, stream_s=10.0),
        "poison": scenarios.poison,
        "burst": lambda s: scenarios.burst(s, total=args.burst, high_every=20, concurrency=64,
                                           idle_highs=args.idle_highs),
    }


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="sayso bench faults", description=__doc__.split("\n\n")[0])
    ap.add_argument("--outage-s", type=float, default=60.0, help="SMTP down / webhook 500 for this long")
    ap.add_argument("--router-down-s", type=float, default=5.0)
    ap.add_argument("--down-after-restart-s", type=float, default=10.0,
                    help="receivers stay down this long after the dispatcher's restart")
    ap.add_argument("--alerts", type=int, default=20, help="Highs per fault (twice that for kill -9 and router)")
    ap.add_argument("--burst", type=int, default=1000)
    ap.add_argument("--idle-highs", type=int, default=200,
                    help="Highs sent one at a time, right before the burst, for the idle reference")
    ap.add_argument("--backoff-max-s", type=float, default=60.0,
                    help="SAYSO_DELIVERY_BACKOFF_MAX_S (production: 60): how soon a receiver back gets its backlog")
    ap.add_argument("--only", default=",".join(FAULTS), help=f"comma-separated subset of {', '.join(FAULTS)}")
    args = ap.parse_args(argv)
    chosen = [f.strip() for f in args.only.split(",") if f.strip()]
    unknown = sorted(set(chosen) - set(FAULTS))
    if unknown:
        print(f"sayso bench faults: unknown fault(s) {unknown}; choose from {', '.join(FAULTS)}", file=sys.stderr)
        return 2
    try:
        import aiosmtpd  # noqa: F401
    except ImportError:
        print("sayso bench faults needs aiosmtpd (the dev extra: scripts/setup.sh --dev)", file=sys.stderr)
        return 2

    faults: dict[str, dict[str, int]] = {}
    extras: dict[str, dict[str, Any]] = {}
    with tempfile.TemporaryDirectory(prefix="sayso-bench-faults-") as tmp:
        workdir = Path(tmp)
        models = workdir / "models"
        made = subprocess.run([sys.executable, "-m", "services.cli", "models", "tiny", str(models)], cwd=REPO,
                              capture_output=True, text=True, timeout=300)
        if made.returncode != 0:
            print(f"sayso bench faults: could not write the tiny models: {made.stderr[-500:]}", file=sys.stderr)
            return 2
        timing = Timing(backoff_s=0.5, backoff_max_s=args.backoff_max_s, delivery_timeout_s=5.0, t_max_s=20.0)
        began = time.monotonic()
        stack = FaultStack(workdir, timing=timing, models=models).start()
        print(f"stack up and settled in {time.monotonic() - began:.0f} s (router {stack.router.endpoint}; "
              f"backoff {timing.backoff_s:g} s → {timing.backoff_max_s:g} s)", flush=True)
        try:
            runs = plan(args)
            for name in chosen:
                began = time.monotonic()
                result = asyncio.run(runs[name](stack))
                faults[name] = result.figures()
                extras[name] = result.extra
                print(f"{name:17s} {time.monotonic() - began:6.0f} s  {result.explain()}", flush=True)
                print(f"{'':17s}         {json.dumps(result.extra, default=str)[:600]}", flush=True)
        finally:
            stack.stop()

    burst = extras.get("burst", {})
    line: dict[str, Any] = {"benchmark": "faults", "faults": faults,
                            "highs_refused": burst.get("highs_refused"), "high_p99_ratio": burst.get("high_p99_ratio")}
    if burst:
        line.update({k: burst.get(k) for k in (
            "idle_high_n", "idle_high_p50_ms", "idle_high_p90_ms", "idle_high_p99_ms", "burst_high_n",
            "burst_high_p50_ms", "burst_high_p90_ms", "burst_high_p99_ms", "lows_shed", "accepted", "burst_s",
            "load_average", "cpu_s")})
    print(json.dumps(line))
    clean = all(f["lost"] == 0 and f["duplicated"] == 0 and f["stuck"] == 0 for f in faults.values())
    return 0 if clean and not burst.get("highs_refused") else 1
