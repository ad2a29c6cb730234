"""`sayso bench pipeline`: end to end through `sayso up`, submit → decision delivered.

For each model size (tiny, and BLIP-base / ResNet-18-size random weights: the same FLOPs as the real
models), it starts `sayso up` as its own process with those models, waits until both models are
loaded, submits the bundled example images over HTTP with `?wait=true` (captioning runs: no caption is
supplied), and reads the per-stage breakdown of Eq. 14 from each decision. Then it measures the time to
the first alert of a High hazard: from submit until the robot's nearby delivery (speech or alarm) is
confirmed. Random captioners cannot see a person on the floor, so that run supplies the caption and
says so; its captioning cost is the T_caption measured above.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from importlib import resources
from pathlib import Path
from typing import Any

import httpx

from shared.procs import free_port, stop_process

STAGES = ("camera_s", "heatmap_s", "caption_s", "llm_s", "comm_s", "total_s")
NEARBY = {"speech", "alarm", "visual"}


def write_models(root: Path, size: str) -> tuple[Path, Path]:
    """Write a captioner and a Grad-CAM classifier of `size` ('tiny' or 'base') under `root`."""
    from services.edge_capture.tiny import write_tiny_cam
    from services.perception.tiny import write_tiny_captioner

    cam, captioner = root / size / "cam", root / size / "captioner"
    if size == "tiny":
        write_tiny_cam(cam)
        write_tiny_captioner(captioner)
        return cam, captioner
    from transformers import AutoImageProcessor, ResNetForImageClassification

    from services.edge_capture.tiny import resnet18_config
    from services.perception.tiny import random_blip

    write_tiny_cam(cam)  # for its image-processor config and labels
    processor = AutoImageProcessor.from_pretrained(cam)
    model = ResNetForImageClassification(resnet18_config())  # type: ignore[arg-type]
    model.save_pretrained(cam)
    processor.save_pretrained(cam)
    blip, blip_processor = random_blip("base")
    blip.save_pretrained(captioner)
    blip_processor.save_pretrained(captioner)
    return cam, captioner


def _percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q / 100 * (len(ordered) - 1)))]


def _examples() -> list[tuple[dict[str, Any], bytes]]:
    root = resources.files("services") / "demo_data"
    manifest = json.loads((root / "examples.json").read_text())
    return [(e, (root / e["image"]).read_bytes()) for e in manifest]


def _form(entry: dict[str, Any], caption: str | None = None) -> dict[str, str]:
    data = {
        "robot_id": entry["robot_id"], "zone": entry["zone"], "location_type": entry["location_type"],
        "people_count": str(entry["people_count"]),
        "vulnerable_present": "true" if entry["vulnerable_present"] else "false",
    }
    if caption:
        data["caption"] = caption
    return data


def _wait_models(client: httpx.Client, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    last: Any = None
    while time.monotonic() < deadline:
        try:
            r = client.get("/readyz")
            last = r.json()
            model_problems = [p for p in last.get("degraded", []) if p["component"] in ("edge", "perception")]
            if r.status_code == 200 and not model_problems:
                return
        except httpx.HTTPError:
            pass
        time.sleep(0.25)
    raise TimeoutError(f"models not ready after {timeout:.0f}s: {last}")


def run_size(size: str, rounds: int, workdir: Path) -> dict[str, Any]:
    cam, captioner = write_models(workdir, size)
    port = free_port()
    env = {
        **os.environ,
        "SAYSO_CAM_MODEL": str(cam), "SAYSO_CAPTIONER": str(captioner), "SAYSO_PORT": str(port),
        "SAYSO_DB_PATH": str(workdir / f"{size}.db"), "SAYSO_T_MAX_S": "60", "SAYSO_COOLDOWN_S": "0",
        "SAYSO_RATE_LIMIT_PER_S": "1000", "SAYSO_RATE_LIMIT_BURST": "1000", "SAYSO_LOG_LEVEL": "WARNING",
        "HF_HUB_OFFLINE": "1",
    }
    proc = subprocess.Popen([sys.executable, "-m", "services.cli", "up", "--port", str(port)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    stages: dict[str, list[float]] = {s: [] for s in STAGES}
    wall: list[float] = []
    try:
        with httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=120) as client:
            _wait_models(client, 180)
            examples = _examples()
            for i in range(rounds):
                for entry, image in examples:
                    entry = {**entry, "zone": f"{entry['zone']}-{size}-{i}"}  # no cooldown folding
                    t0 = time.perf_counter()
                    r = client.post("/v1/observations", params={"wait": "true"}, data=_form(entry),
                                    files={"image": (entry["image"], image, "image/jpeg")})
                    wall.append(time.perf_counter() - t0)
                    decision = r.json().get("decision") if r.status_code == 200 else None
                    if decision is None:
                        raise RuntimeError(f"no decision for {entry['image']}: HTTP {r.status_code} {r.text[:300]}")
                    for s in STAGES:
                        value = decision["latency"].get(s)
                        if value is not None:
                            stages[s].append(float(value))
            first_alert = _time_to_first_high_alert(client, examples[0][1], size)
            comm_mean, total_mean = _metric_means(client.get("/metrics").text)
    finally:
        stop_process(proc)
    return {
        "models": size,
        "n": len(wall),
        **{f"{s[:-2]}_median_s": round(statistics.median(v), 4) for s, v in stages.items() if v},
        **{f"{s[:-2]}_p95_s": round(_percentile(v, 95), 4) for s, v in stages.items() if v},
        "submit_to_decision_median_s": round(statistics.median(wall), 4),
        "submit_to_decision_p95_s": round(_percentile(wall, 95), 4),
        "first_high_alert_s": round(first_alert, 4),
        # T_comm happens after the decision document is written, so it comes from /metrics.
        "comm_mean_s": round(comm_mean, 4),
        "total_to_first_delivery_mean_s": round(total_mean, 4),
    }


def _metric_means(text: str) -> tuple[float, float]:
    """Means of T_comm and of T_total (capture → first delivery) from the Prometheus text."""
    values: dict[str, float] = {}
    for line in text.splitlines():
        for name in ('sayso_stage_seconds_sum{stage="comm"}', 'sayso_stage_seconds_count{stage="comm"}',
                     "sayso_total_seconds_sum", "sayso_total_seconds_count"):
            if line.startswith(name + " "):
                values[name] = float(line.rsplit(" ", 1)[1])
    comm_n = values.get('sayso_stage_seconds_count{stage="comm"}', 0.0)
    total_n = values.get("sayso_total_seconds_count", 0.0)
    comm = values.get('sayso_stage_seconds_sum{stage="comm"}', 0.0) / comm_n if comm_n else float("nan")
    total = values.get("sayso_total_seconds_sum", 0.0) / total_n if total_n else float("nan")
    return comm, total


def _time_to_first_high_alert(client: httpx.Client, image: bytes, size: str) -> float:
    entry = {"robot_id": "bench-high", "zone": f"ward-{size}", "location_type": "corridor", "people_count": 1,
             "vulnerable_present": False, "image": "high.jpg"}
    t0 = time.perf_counter()
    r = client.post("/v1/observations", data=_form(entry, caption="a person lying motionless on the floor"),
                    files={"image": ("high.jpg", image, "image/jpeg")})
    observation_id = r.json()["observation_id"]
    deadline = t0 + 60
    while time.perf_counter() < deadline:
        doc = client.get(f"/v1/observations/{observation_id}").json()
        decision = doc.get("decision") or {}
        delivered = [d for d in doc.get("deliveries", []) if d["channel"] in NEARBY and d["status"] == "delivered"]
        if delivered:
            if decision.get("criticality") != "High":
                raise RuntimeError(f"expected a High decision, got {decision.get('criticality')}")
            return time.perf_counter() - t0
        time.sleep(0.005)
    raise TimeoutError("no nearby alert within 60 s")


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="sayso bench pipeline", description=__doc__)
    parser.add_argument("--models", choices=("tiny", "base", "both"), default="both")
    parser.add_argument("--rounds", type=int, default=3, help="passes over the five example images")
    args = parser.parse_args(argv)
    sizes = ["tiny", "base"] if args.models == "both" else [args.models]
    results = []
    with tempfile.TemporaryDirectory(prefix="sayso-bench-") as tmp:
        for size in sizes:
            print(f"== {size} models: {args.rounds} x 5 example images through `sayso up` ...", flush=True)
            res = run_size(size, args.rounds if size == "tiny" else max(1, args.rounds // 3), Path(tmp))
            results.append(res)
            print("  stage medians (s): " + "  ".join(
                f"{s[:-2]} {res.get(f'{s[:-2]}_median_s', '-')}" for s in STAGES if s != "comm_s")
                + f"  comm (mean, /metrics) {res['comm_mean_s']}")
            print(f"  submit->decision median {res['submit_to_decision_median_s']} s, "
                  f"p95 {res['submit_to_decision_p95_s']} s; first High alert {res['first_high_alert_s']} s "
                  "(caption supplied)")
    print(json.dumps({"benchmark": "pipeline", "t_max_s_paper": 20.0, "results": results}))
    return 0
