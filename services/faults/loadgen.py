"""A load generator in a process of its own: `python -m services.faults.loadgen --url URL ...`.

It sends `POST /v1/assessments` (`dispatch: true`) — every `--high-every`-th a High, the rest Lows —
`--concurrency` at a time, and prints one JSON line per request: `{"i", "high", "status", "t0",
"observation_id", "filed"}`, where `t0` is `time.perf_counter()` when the request was sent (the
system-wide monotonic clock on Linux, so the driver's receivers can compare their arrival times).

A process of its own because a Python driver that sends 64 requests at once and also hosts the
receivers spends the whole burst waiting for its own GIL: it would measure itself, not Sayso.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import sys
import time
from typing import Any

import httpx

HIGH_CAPTION = "a man pointing a gun at people in a crowded corridor"
LOW_CAPTION = "an empty plastic bottle on the floor"


async def run(url: str, tag: str, total: int, high_every: int, concurrency: int, robots: int, gap_s: float) -> None:
    gate = asyncio.Semaphore(concurrency)
    out = sys.stdout

    async with httpx.AsyncClient(base_url=url, timeout=120,
                                 limits=httpx.Limits(max_connections=concurrency + 4)) as client:

        async def one(i: int) -> None:
            high = i % high_every == 0
            body: dict[str, Any] = {"robot_id": f"{tag}-r{i % robots}", "zone": f"{tag}-z{i}",
                                    "location_type": "corridor", "people_count": 4,
                                    "caption": HIGH_CAPTION if high else LOW_CAPTION, "dispatch": True}
            async with gate:
                t0 = time.perf_counter()
                try:
                    r = await client.post("/v1/assessments", json=body)
                    status, doc, header = r.status_code, (r.json() if r.status_code == 200 else {}), \
                        r.headers.get("x-sayso-dispatch")
                except httpx.HTTPError as exc:
                    status, doc, header = 0, {"error": str(exc)}, None
                if gap_s:
                    await asyncio.sleep(gap_s)
            out.write(json.dumps({"i": i, "high": high, "status": status, "t0": t0,
                                  "observation_id": doc.get("observation_id"), "filed": header == "filed"}) + "\n")

        await asyncio.gather(*(one(i) for i in range(total)))
    out.flush()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m services.faults.loadgen")
    ap.add_argument("--url", required=True)
    ap.add_argument("--tag", required=True, help="prefix of robot and zone ids")
    ap.add_argument("--total", type=int, default=1000)
    ap.add_argument("--high-every", type=int, default=20, help="every N-th request is a High (20: 5 %%)")
    ap.add_argument("--concurrency", type=int, default=64)
    ap.add_argument("--robots", type=int, default=8)
    ap.add_argument("--gap-s", type=float, default=0.0, help="pause after each request (idle runs)")
    args = ap.parse_args(argv)
    asyncio.run(run(args.url, args.tag, args.total, args.high_every, args.concurrency, args.robots, args.gap_s))
    return 0


if __name__ == "__main__":
    sys.exit(main())
