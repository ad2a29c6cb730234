"""`sayso submit IMAGE... --robot R --zone Z --location-type T [...] [--wait] [--api URL]`.

A small client of the edge's `POST /v1/observations`. With `--wait`, prints each decision as one
JSON line (the decision document) as soon as the pipeline has decided. Exit status: 0 when every
image was accepted (and, with --wait, decided), 1 otherwise; errors go to stderr with the server's
own sentence.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

import httpx


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="sayso submit", description="Submit images to the Sayso edge API.")
    p.add_argument("images", nargs="+", type=Path, metavar="IMAGE")
    p.add_argument("--robot", required=True, help="robot id ([A-Za-z0-9_-]{1,64})")
    p.add_argument("--zone", required=True, help="zone name ([A-Za-z0-9_-]{1,64})")
    p.add_argument("--location-type", required=True, help="e.g. kitchen, corridor, lobby")
    p.add_argument("--people", type=int, default=0, help="people in view")
    p.add_argument("--vulnerable", action="store_true", help="children, patients or elderly present")
    p.add_argument("--caption", default=None, help="skip captioning and use this caption")
    p.add_argument("--wait", action="store_true", help="wait for each decision and print it as JSON")
    p.add_argument("--api", default=os.environ.get("SAYSO_API", "http://127.0.0.1:8080"),
                   help="edge API base URL (default $SAYSO_API or http://127.0.0.1:8080)")
    p.add_argument("--timeout", type=float, default=None,
                   help="seconds to wait per image (default: SAYSO_T_MAX_S + 10)")
    return p


def submit_one(client: httpx.Client, args: argparse.Namespace, image: Path) -> dict[str, Any]:
    data = {
        "robot_id": args.robot,
        "zone": args.zone,
        "location_type": args.location_type,
        "people_count": str(args.people),
        "vulnerable_present": "true" if args.vulnerable else "false",
    }
    if args.caption:
        data["caption"] = args.caption
    files = {"image": (image.name, image.read_bytes(), "application/octet-stream")}
    params = {"wait": "true"} if args.wait else {}
    response = client.post("/v1/observations", data=data, files=files, params=params)
    if response.status_code >= 400:
        try:
            detail = response.json().get("detail", response.text)
        except ValueError:
            detail = response.text
        raise RuntimeError(f"{image}: HTTP {response.status_code}: {detail}")
    body: dict[str, Any] = response.json()
    return body


def main(argv: list[str]) -> int:
    args = build_parser().parse_args(argv)
    missing = [str(p) for p in args.images if not p.is_file()]
    if missing:
        print(f"sayso submit: no such file: {', '.join(missing)}", file=sys.stderr)
        return 2
    t_max = float(os.environ.get("SAYSO_T_MAX_S", "20"))
    timeout = args.timeout if args.timeout is not None else t_max + 10
    headers = {}
    token = os.environ.get("SAYSO_API_TOKEN")
    if token:
        headers["Authorization"] = f"Bearer {token}"
    failures = 0
    with httpx.Client(base_url=args.api, headers=headers, timeout=timeout) as client:
        for image in args.images:
            try:
                body = submit_one(client, args, image)
            except httpx.TransportError as exc:
                # Nothing answered (refused, unreachable, timed out): say where we looked and what to check.
                why = str(exc) or type(exc).__name__
                print(f"sayso submit: {image}: no answer from the edge API at {args.api} ({why}). "
                      "Check that it is running (sayso up, or sayso serve edge) and that --api or SAYSO_API "
                      "names its address.", file=sys.stderr)
                failures += 1
                continue
            except (RuntimeError, httpx.HTTPError) as exc:
                print(f"sayso submit: {exc}", file=sys.stderr)
                failures += 1
                continue
            if not args.wait:
                print(json.dumps({"image": str(image), "observation_id": body.get("observation_id")}))
                continue
            decision = body.get("decision")
            if decision is None:
                print(f"sayso submit: {image}: no decision yet (status {body.get('status')}); "
                      f"see GET /v1/observations/{body.get('observation_id')}", file=sys.stderr)
                failures += 1
                continue
            print(json.dumps(decision), flush=True)
    return 1 if failures else 0
