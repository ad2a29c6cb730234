"""`sayso bench pipeline`: end to end through `sayso up`, submit → decision delivered.

For each model size (tiny, and BLIP-base / ResNet-18-size random weights: the same FLOPs as the real
models), it starts `sayso up` as its own process with those models, waits until both models are
loaded, submits the bundled example images over HTTP with `?wait=true` (captioning runs: no caption is
supplied), and reads the per-stage breakdown of Eq. 14 from each decision, and submit → first decision
(the decision's `decided_at` less the submit time, one host and one clock: what a robot waits for;
`?wait=true` itself returns later, once the decision's deliveries have settled). Then it measures the
time to the first alert of a High hazard: from submit until the robot's nearby delivery (speech or
alarm) is confirmed. Random captioners cannot see a person on the
floor, so that run supplies the caption and says so; its captioning cost is the T_caption measured above.

At BLIP-base size it runs twice in the same call, so the comparison is on the same machine and load:
`base-before` (fp32, the frame and its crop captioned in one pass before the first scene: the code
before issue 11, SAYSO_CAPTION_QUANTIZE=none SAYSO_CAPTION_REGION=with_frame) and `base` (the defaults:
int8, the frame's caption decides first, the crop's follows as an update). A last run, `no-captioner`,
submits a real photo (scikit-image's chelsea.png when installed) to a `sayso up` with no captioner
weights and the default Grad-CAM model: submit → decision on the object hints.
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
from datetime import UTC, datetime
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


BEFORE = {"SAYSO_CAPTION_QUANTIZE": "none", "SAYSO_CAPTION_REGION": "with_frame"}


def run_size(size: str, rounds: int, workdir: Path, label: str | None = None,
             extra_env: dict[str, str] | None = None) -> dict[str, Any]:
    cam, captioner = (workdir / size / "cam", workdir / size / "captioner")
    if not (captioner / "config.json").is_file():
        cam, captioner = write_models(workdir, size)
    label = label or size
    port = free_port()
    env = {
        **os.environ,
        "SAYSO_CAM_MODEL": str(cam), "SAYSO_CAPTIONER": str(captioner), "SAYSO_PORT": str(port),
        "SAYSO_DB_PATH": str(workdir / f"{label}.db"), "SAYSO_T_MAX_S": "60", "SAYSO_COOLDOWN_S": "0",
        "SAYSO_RATE_LIMIT_PER_S": "1000", "SAYSO_RATE_LIMIT_BURST": "1000", "SAYSO_LOG_LEVEL": "WARNING",
        "HF_HUB_OFFLINE": "1", **(extra_env or {}),
    }
    proc = subprocess.Popen([sys.executable, "-m", "services.cli", "up", "--port", str(port)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    stages: dict[str, list[float]] = {s: [] for s in STAGES}
    wall: list[float] = []
    first: list[float] = []
    try:
        with httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=120) as client:
            _wait_models(client, 180)
            examples = _examples()
            for i in range(rounds):
                for entry, image in examples:
                    entry = {**entry, "zone": f"{entry['zone']}-{label}-{i}"}  # no cooldown folding
                    t0, submitted = time.perf_counter(), datetime.now(UTC)
                    r = client.post("/v1/observations", params={"wait": "true"}, data=_form(entry),
                                    files={"image": (entry["image"], image, "image/jpeg")})
                    wall.append(time.perf_counter() - t0)
                    decision = r.json().get("decision") if r.status_code == 200 else None
                    if decision is None:
                        raise RuntimeError(f"no decision for {entry['image']}: HTTP {r.status_code} {r.text[:300]}")
                    # ?wait=true returns on the first decision, then waits for its deliveries: the decision's
                    # own timestamp (same host, same clock) says when the first decision was made.
                    first.append((datetime.fromisoformat(decision["decided_at"]) - submitted).total_seconds())
                    for s in STAGES:
                        value = decision["latency"].get(s)
                        if value is not None:
                            stages[s].append(float(value))
            first_alert = _time_to_first_high_alert(client, examples[0][1], label)
            comm_mean, total_mean = _metric_means(client.get("/metrics").text)
    finally:
        stop_process(proc)
    return {
        "models": label,
        "n": len(wall),
        "first_decision_median_s": round(statistics.median(first), 4),
        "first_decision_p95_s": round(_percentile(first, 95), 4),
        **{f"{s[:-2]}_median_s": round(statistics.median(v), 4) for s, v in stages.items() if v},
        **{f"{s[:-2]}_p95_s": round(_percentile(v, 95), 4) for s, v in stages.items() if v},
        "submit_to_decision_median_s": round(statistics.median(wall), 4),
        "submit_to_decision_p95_s": round(_percentile(wall, 95), 4),
        "first_high_alert_s": round(first_alert, 4),
        # T_comm happens after the decision document is written, so it comes from /metrics.
        "comm_mean_s": round(comm_mean, 4),
        "total_to_first_delivery_mean_s": round(total_mean, 4),
    }


def first_decision_s(client: httpx.Client, form: dict[str, str], name: str, image: bytes,
                     timeout_s: float = 60.0) -> float:
    """Submit (202) and poll the document every 50 ms until it carries a decision, in seconds. (Polling
    faster takes the GIL from the captioner in the same process and slows what it measures.)"""
    t0 = time.perf_counter()
    r = client.post("/v1/observations", data=form, files={"image": (name, image, "image/jpeg")})
    if r.status_code != 202:
        raise RuntimeError(f"submit refused: HTTP {r.status_code} {r.text[:300]}")
    url = f"/v1/observations/{r.json()['observation_id']}"
    while time.perf_counter() - t0 < timeout_s:
        if client.get(url).json().get("decision") is not None:
            return time.perf_counter() - t0
        time.sleep(0.05)
    raise TimeoutError(f"no decision within {timeout_s:.0f} s")


def run_without_captioner(workdir: Path, rounds: int) -> dict[str, Any]:
    """A real photo, the default Grad-CAM model, no captioner weights: submit → decision on the hints."""
    from services.edge_capture.bench import real_photo

    photo = real_photo()
    image = photo.read_bytes() if photo is not None else _examples()[0][1]
    port = free_port()
    env = {k: v for k, v in os.environ.items() if k != "SAYSO_CAM_MODEL"}
    env.update({"SAYSO_CAPTIONER": str(workdir / "no-such-captioner"), "SAYSO_PORT": str(port),
                "SAYSO_DB_PATH": str(workdir / "nocap.db"), "SAYSO_LOG_LEVEL": "WARNING", "HF_HUB_OFFLINE": "1",
                "SAYSO_RATE_LIMIT_PER_S": "1000", "SAYSO_RATE_LIMIT_BURST": "1000"})
    proc = subprocess.Popen([sys.executable, "-m", "services.cli", "up", "--port", str(port)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    times: list[float] = []
    try:
        with httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=60) as client:
            deadline = time.monotonic() + 120
            while time.monotonic() < deadline:  # the CAM model ready, the captioner settled (failed)
                try:
                    degraded = client.get("/readyz").json().get("degraded", [])
                    if not any(p["component"] == "edge" or "still loading" in p["detail"] for p in degraded):
                        break
                except httpx.HTTPError:
                    pass
                time.sleep(0.25)
            for i in range(max(3, rounds * 3)):
                form = {"robot_id": "bench-nocap", "zone": f"hall-{i}", "location_type": "corridor",
                        "people_count": "1", "vulnerable_present": "false"}
                times.append(first_decision_s(client, form, "photo.png", image))
            r = client.post("/v1/observations", params={"wait": "true"}, files={"image": ("photo.png", image)},
                            data={"robot_id": "bench-nocap", "zone": "hall-x", "location_type": "corridor"})
            r.raise_for_status()
            body = r.json()
            labels = [o["label"] for o in (body.get("heatmap_summary") or {}).get("objects", [])]
            source = (body.get("decision") or {}).get("source")
    finally:
        stop_process(proc)
    return {"models": "no-captioner", "photo": photo.name if photo else "s1_knife_corridor.jpg",
            "n": len(times), "first_decision_median_s": round(statistics.median(times), 4),
            "first_decision_p95_s": round(_percentile(times, 95), 4), "top3": labels, "source": source}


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
    parser.add_argument("--before", action=argparse.BooleanOptionalAction, default=True,
                        help="at BLIP-base size, also run the code path before issue 11 (fp32, frame + crop "
                             "before the first scene) in the same call (default: on)")
    args = parser.parse_args(argv)
    sizes = ["tiny", "base"] if args.models == "both" else [args.models]
    runs: list[tuple[str, str, dict[str, str] | None]] = []
    for size in sizes:
        if size == "base" and args.before:
            runs.append(("base", "base-before", BEFORE))
        runs.append((size, size, None))
    results = []
    with tempfile.TemporaryDirectory(prefix="sayso-bench-") as tmp:
        for size, label, extra in runs:
            print(f"== {label} models: {args.rounds} x 5 example images through `sayso up` ...", flush=True)
            res = run_size(size, args.rounds if size == "tiny" else max(1, args.rounds // 3), Path(tmp),
                           label=label, extra_env=extra)
            results.append(res)
            print("  stage medians (s): " + "  ".join(
                f"{s[:-2]} {res.get(f'{s[:-2]}_median_s', '-')}" for s in STAGES if s != "comm_s")
                + f"  comm (mean, /metrics) {res['comm_mean_s']}")
            print(f"  submit->first decision median {res['first_decision_median_s']} s, p95 "
                  f"{res['first_decision_p95_s']} s; ?wait=true (decision + its deliveries) median "
                  f"{res['submit_to_decision_median_s']} s; first High alert {res['first_high_alert_s']} s "
                  "(caption supplied)")
        print("== no captioner weights, default Grad-CAM model, a real photo ...", flush=True)
        res = run_without_captioner(Path(tmp), args.rounds)
        results.append(res)
        print(f"  submit->decision median {res['first_decision_median_s']} s, p95 {res['first_decision_p95_s']} s "
              f"(source {res['source']}, top-3 {res['top3']})")
    print(json.dumps({"benchmark": "pipeline", "t_max_s_paper": 20.0, "load_average_1m": round(os.getloadavg()[0], 2),
                      "results": results}))
    return 0
