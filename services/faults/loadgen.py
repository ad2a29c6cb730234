"""A load generator in a process of its own: `python -m services.faults.loadgen --url URL ...`.

It sends `POST /v1/assessments` (`dispatch: true`) — every `--high-every`-th a High, the rest Lows —
`--concurrency` at a time, and prints one JSON line per request: `{"i", "high", "status", "t0", "t1",
"observation_id", "filed"}`, where `t0` is `time.perf_counter()` just before the request is written
to its socket and `t1` when its answer has been read (the system-wide monotonic clock on Linux, so
the driver's receivers can compare their arrival times).

A process of its own because a Python driver that sends 64 requests at once and also hosts the
receivers spends the whole burst waiting for its own GIL: it would measure itself, not Sayso.

Plain HTTP/1.1 on one keep-alive connection per concurrent sender, not httpx, for the same reason:
traced with httpcore's trace hooks on this box, an httpx client driving 64 requests at once spent up
to 2 s between `client.post()` and writing the request's first byte (its event loop turning over once
every ≈ 60 ms on two shared cores), so a High's "submit" time was mostly the client's own queue.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import sys
import time
from collections.abc import Iterator
from typing import Any
from urllib.parse import urlsplit

HIGH_CAPTION = "a man pointing a gun at people in a crowded corridor"
LOW_CAPTION = "an empty plastic bottle on the floor"
PATH = "/v1/assessments"


class Connection:
    """One keep-alive HTTP/1.1 connection; opened again when the server closes it."""

    def __init__(self, host: str, port: int) -> None:
        self.host, self.port = host, port
        self.reader: asyncio.StreamReader | None = None
        self.writer: asyncio.StreamWriter | None = None

    async def post_json(self, path: str, body: bytes) -> tuple[int, dict[str, str], bytes, float]:
        """(status, lower-cased headers, body, t0), `t0` taken just before the request is written."""
        t0 = time.perf_counter()
        if self.writer is None:
            self.reader, self.writer = await asyncio.open_connection(self.host, self.port)
        assert self.reader is not None
        self.writer.write(b"POST %s HTTP/1.1\r\nHost: %s:%d\r\nContent-Type: application/json\r\n"
                          b"Content-Length: %d\r\n\r\n%s" % (path.encode(), self.host.encode(), self.port,
                                                             len(body), body))
        head = await self.reader.readuntil(b"\r\n\r\n")
        lines = head.decode("latin-1").split("\r\n")
        status = int(lines[0].split(" ", 2)[1])
        headers = {}
        for line in lines[1:]:
            name, _, value = line.partition(":")
            if name:
                headers[name.strip().lower()] = value.strip()
        data = await self.reader.readexactly(int(headers.get("content-length", "0")))
        if headers.get("connection", "").lower() == "close":
            await self.close()
        return status, headers, data, t0

    async def close(self) -> None:
        writer, self.reader, self.writer = self.writer, None, None
        if writer is not None:
            writer.close()
            try:
                await writer.wait_closed()
            except OSError:
                pass


async def run(url: str, tag: str, total: int, high_every: int, concurrency: int, robots: int, gap_s: float) -> None:
    parts = urlsplit(url)
    host, port = parts.hostname or "127.0.0.1", parts.port or 80
    out = sys.stdout
    order: Iterator[int] = iter(range(total))  # shared: each sender takes the next request in turn

    async def sender() -> None:
        conn = Connection(host, port)
        try:
            for i in order:
                high = i % high_every == 0
                doc: dict[str, Any] = {"robot_id": f"{tag}-r{i % robots}", "zone": f"{tag}-z{i}",
                                       "location_type": "corridor", "people_count": 4,
                                       "caption": HIGH_CAPTION if high else LOW_CAPTION, "dispatch": True}
                t0 = time.perf_counter()
                try:
                    status, headers, data, t0 = await asyncio.wait_for(
                        conn.post_json(PATH, json.dumps(doc).encode()), 120)
                    answer = json.loads(data) if status == 200 else {}
                    filed = headers.get("x-sayso-dispatch") == "filed"
                except (OSError, asyncio.IncompleteReadError, TimeoutError, ValueError):
                    await conn.close()
                    status, answer, filed = 0, {}, False
                t1 = time.perf_counter()
                out.write(json.dumps({"i": i, "high": high, "status": status, "t0": t0, "t1": t1,
                                      "observation_id": answer.get("observation_id"), "filed": filed}) + "\n")
                if gap_s:
                    await asyncio.sleep(gap_s)
        finally:
            await conn.close()

    await asyncio.gather(*(sender() for _ in range(min(concurrency, total))))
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
