"""`sayso up --demo`: the whole pipeline in one process, then the bundled examples through it.

Starts the all-in-one server (the same app as `sayso up`), waits until the bus is up, submits each
example image over real HTTP with `?wait=true`, and prints what the robot would say. Where no
captioner weights are present, the examples' captions are supplied with the images — and the output
says so plainly, because those decisions then test reasoning and delivery, not vision.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import time
from importlib import resources
from typing import Any

import httpx
import uvicorn

from shared.settings import Settings


def load_examples() -> list[tuple[dict[str, Any], bytes]]:
    root = resources.files("services") / "demo_data"
    manifest = json.loads((root / "examples.json").read_text())
    return [(entry, (root / entry["image"]).read_bytes()) for entry in manifest]


def _still_loading(ready: dict[str, Any]) -> bool:
    return any("still loading" in str(p.get("detail", "")) for p in ready.get("degraded", []))


async def _wait_ready(client: httpx.AsyncClient, within_s: float, settle_s: float = 30.0) -> dict[str, Any]:
    """/readyz once it answers 200, and once the models have finished loading (either way, at most
    `settle_s` more), so the note below says what is really missing."""
    deadline = time.monotonic() + within_s
    body: dict[str, Any] = {}
    while time.monotonic() < deadline:
        try:
            response = await client.get("/readyz")
            body = response.json()
            if response.status_code == 200:
                settled_by = time.monotonic() + settle_s
                while _still_loading(body) and time.monotonic() < settled_by:
                    await asyncio.sleep(0.2)
                    body = (await client.get("/readyz")).json()
                return body
        except httpx.HTTPError:
            pass
        await asyncio.sleep(0.2)
    raise TimeoutError(f"pipeline not ready after {within_s:.0f}s: {body}")


def _captioner_missing(ready: dict[str, Any]) -> str | None:
    for problem in ready.get("degraded", []):
        if problem.get("component") == "perception":
            return str(problem.get("detail"))
    return None


async def run_demo(base_url: str, settings: Settings) -> list[dict[str, Any]]:
    headers = {}
    if settings.api_token is not None:
        headers["Authorization"] = f"Bearer {settings.api_token.get_secret_value()}"
    decisions = []
    async with httpx.AsyncClient(base_url=base_url, headers=headers, timeout=settings.t_max_s + 15) as client:
        ready = await _wait_ready(client, 60)
        missing = _captioner_missing(ready)
        if missing:
            print("\nNote: no captioner weights are loaded; /readyz and the log say why and what to run.\n"
                  "      The examples' captions are supplied with the images, so these decisions exercise\n"
                  "      Grad-CAM (if its model loaded), reasoning, policy and delivery, not BLIP captioning.\n")
        print(f"{'image':24} {'k':7} {'alarm':6} {'recipients':34} {'source':9} message")
        for entry, image in load_examples():
            data = {k: str(entry[k]).lower() if isinstance(entry[k], bool) else str(entry[k])
                    for k in ("robot_id", "zone", "location_type", "people_count", "vulnerable_present")}
            if missing:
                data["caption"] = entry["caption"]
            response = await client.post("/v1/observations", params={"wait": "true"}, data=data,
                                         files={"image": (entry["image"], image, "image/jpeg")})
            doc = response.json()
            decision = doc.get("decision") if response.status_code == 200 else None
            if decision is None:
                print(f"{entry['image']:24} no decision (HTTP {response.status_code}): {doc}")
                continue
            decisions.append(decision)
            print(f"{entry['image']:24} {decision['criticality']:7} {decision['alarm']!s:6} "
                  f"{','.join(decision['recipients']):34} {decision['source']:9} {decision['message']}")
        print("\nDecision documents (one JSON line each):")
        for decision in decisions:
            print(json.dumps(decision))
    return decisions


async def _main(host: str, port: int, exit_after: bool) -> int:
    from services.cli import SERVICES, build_server_app

    settings = Settings()
    app = build_server_app(SERVICES, settings)
    server = uvicorn.Server(uvicorn.Config(app, host=host, port=port, log_level="warning", access_log=False))
    serving = asyncio.create_task(server.serve())
    while not server.started:
        if serving.done():
            return 1
        await asyncio.sleep(0.05)
    base_url = f"http://{'127.0.0.1' if host in ('0.0.0.0', '::') else host}:{port}"
    print(f"Sayso is up on {base_url} (all four services, embedded zenoh). Ctrl-C stops it.")
    try:
        decisions = await run_demo(base_url, settings)
    except Exception as exc:
        print(f"demo failed: {exc}")
        decisions = []
    if exit_after:
        server.should_exit = True
        await serving
        return 0 if decisions else 1
    print(f"\nStill serving on {base_url}: try "
          "`sayso submit IMAGE --robot r1 --zone z1 --location-type corridor --wait`.")
    await serving
    return 0


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="sayso up --demo")
    parser.add_argument("--host", default="127.0.0.1")
    parser.add_argument("--port", type=int, default=8080)
    parser.add_argument("--exit", action="store_true")
    args = parser.parse_args(argv)
    try:
        return asyncio.run(_main(args.host, args.port, args.exit))
    except KeyboardInterrupt:
        return 0
