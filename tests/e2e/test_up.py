"""`sayso up` as a new user meets it: one process, tiny models, real HTTP, real espeak-ng, real SQLite.

Submits with `sayso submit --wait` (its own process), checks the decision arrives within T_max, that the
policy shows in it (High → alarm, all recipients; Low → no alarm, nearby only), and that `/metrics`
then carries non-zero stage histograms and passes `promtool check metrics` (when promtool is present).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest

from shared.contracts import Decision
from shared.procs import stop_process
from tests.conftest import REPO, free_port

pytestmark = pytest.mark.slow
EXAMPLES = REPO / "services" / "demo_data"
T_MAX_S = 20.0


@pytest.fixture(scope="module")
def up(tiny_models: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    port = free_port()
    env = {
        **os.environ,
        "SAYSO_CAPTIONER": str(tiny_models / "captioner"),
        "SAYSO_CAM_MODEL": str(tiny_models / "cam"),
        "SAYSO_DB_PATH": str(tmp_path_factory.mktemp("db") / "sayso.db"),
        "SAYSO_T_MAX_S": str(T_MAX_S),
        "SAYSO_LOG_LEVEL": "WARNING",
        "HF_HUB_OFFLINE": "1",
    }
    for var in ("SAYSO_LLM_BASE_URL", "SAYSO_SMTP_HOST", "SAYSO_API_TOKEN", "SAYSO_REASONER"):
        env.pop(var, None)
    proc = subprocess.Popen([sys.executable, "-m", "services.cli", "up", "--port", str(port)], cwd=REPO, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 120
        ready: dict[str, Any] = {}
        while time.monotonic() < deadline:
            assert proc.poll() is None, proc.stdout.read() if proc.stdout else "sayso up exited"
            try:
                r = httpx.get(f"{base}/readyz", timeout=2)
                ready = r.json()
                models_pending = [p for p in ready.get("degraded", [])
                                  if p["component"] in ("edge", "perception")]
                if r.status_code == 200 and not models_pending:
                    break
            except httpx.HTTPError:
                pass
            time.sleep(0.2)
        else:
            pytest.fail(f"sayso up not ready with tiny models: {ready}")
        yield base
    finally:
        stop_process(proc)


def submit(base: str, image: Path, *args: str) -> list[Decision]:
    out = subprocess.run(
        [sys.executable, "-m", "services.cli", "submit", str(image), "--api", base, "--wait", *args],
        cwd=REPO, capture_output=True, text=True, timeout=T_MAX_S + 30,
    )
    assert out.returncode == 0, out.stderr
    return [Decision.model_validate_json(line) for line in out.stdout.splitlines() if line.strip()]


def test_submit_wait_prints_a_decision_within_t_max(up: str) -> None:
    t0 = time.monotonic()
    [decision] = submit(up, EXAMPLES / "s3_person_down.jpg", "--robot", "r-up-1", "--zone", "corridor-1f",
                        "--location-type", "corridor", "--people", "1",
                        "--caption", "a person lying on the floor")
    elapsed = time.monotonic() - t0
    assert elapsed < T_MAX_S
    assert decision.hazard == "person_down"
    assert decision.criticality == "High" and decision.alarm
    assert [r.value for r in decision.recipients] == ["nearby", "remote", "coordination"]
    assert decision.latency.total_s is not None and decision.latency.total_s <= T_MAX_S


def test_same_knife_two_contexts(up: str) -> None:
    [kitchen] = submit(up, EXAMPLES / "s2_knife_kitchen.jpg", "--robot", "r-up-2", "--zone", "kitchen-1f",
                       "--location-type", "kitchen", "--people", "1",
                       "--caption", "a knife next to a cutting board with bread")
    [corridor] = submit(up, EXAMPLES / "s1_knife_corridor.jpg", "--robot", "r-up-2", "--zone", "corridor-2f",
                        "--location-type", "corridor", "--people", "2",
                        "--caption", "a person holding a knife near other people")
    assert (kitchen.criticality, kitchen.alarm, [r.value for r in kitchen.recipients]) == ("Low", False, ["nearby"])
    assert corridor.criticality == "High" and corridor.alarm and corridor.character == "urgent"


def test_captioner_runs_when_no_caption_is_given(up: str) -> None:
    with httpx.Client(base_url=up, timeout=T_MAX_S + 10) as c:
        r = c.post("/v1/observations", params={"wait": "true"},
                   data={"robot_id": "r-up-3", "zone": "lobby", "location_type": "lobby", "people_count": "0",
                         "vulnerable_present": "false"},
                   files={"image": ("s5.jpg", (EXAMPLES / "s5_trash.jpg").read_bytes(), "image/jpeg")})
        assert r.status_code == 200, r.text
        doc = r.json()
    assert doc["scene"]["caption"], "the tiny captioner should have produced text"
    assert doc["heatmap_summary"]["top_labels"], "Grad-CAM summary missing"
    for stage in ("camera_s", "heatmap_s", "caption_s", "llm_s"):
        assert doc["latency"][stage] is not None and doc["latency"][stage] >= 0, stage
    assert doc["decision"] is not None and doc["status"] == "decided"


def test_wait_returns_the_deliveries_and_t_comm(up: str) -> None:
    """?wait=true returns once the decision's deliveries have settled: the robot's nearby channels
    (served by the edge in this process) are confirmed, so the document has them and T_comm."""
    with httpx.Client(base_url=up, timeout=T_MAX_S + 10) as c:
        r = c.post("/v1/observations", params={"wait": "true"},
                   data={"robot_id": "r-up-5", "zone": "corridor-3f", "location_type": "corridor",
                         "people_count": "2", "caption": "a person holding a knife near other people"},
                   files={"image": ("s1.jpg", (EXAMPLES / "s1_knife_corridor.jpg").read_bytes(), "image/jpeg")})
    assert r.status_code == 200, r.text
    assert r.headers["x-sayso-wait"] == "decided" and r.headers["x-sayso-deliveries"] == "settled"
    doc = r.json()
    assert doc["decision"]["delivery_ids"], "the decision names its deliveries"
    channels = {d["channel"]: d["status"] for d in doc["deliveries"]}
    assert {"speech", "visual", "alarm", "nav"} <= set(channels) and channels["speech"] == "delivered"
    assert doc["latency"]["comm_s"] is not None and doc["latency"]["comm_s"] < T_MAX_S
    assert doc["latency"]["total_s"] >= doc["latency"]["comm_s"]


def test_dispatched_assessment_names_its_incident(up: str) -> None:
    body = {"robot_id": "r-up-6", "zone": "corridor-4f", "location_type": "corridor", "people_count": 2,
            "caption": "a person holding a knife near other people", "dispatch": True}
    with httpx.Client(base_url=up, timeout=T_MAX_S + 10) as c:
        r = c.post("/v1/assessments", json=body)
        assert r.status_code == 200, r.text
        d = r.json()
        assert r.headers["x-sayso-dispatch"] == "filed" and d["incident_id"]
        incident = c.get(f"/v1/incidents/{d['incident_id']}").json()
        assert incident["zone"] == "corridor-4f" and incident["history"][-1]["observation_id"] == d["observation_id"]
        bad = c.post("/v1/assessments", json={**body, "robot_id": "robot one"})
        assert bad.status_code == 400 and bad.json()["field"] == "robot_id"


def test_metrics_show_stage_histograms_and_pass_promtool(up: str) -> None:
    submit(up, EXAMPLES / "s4_toy_gun.jpg", "--robot", "r-up-4", "--zone", "playroom", "--location-type",
           "playroom")
    text = httpx.get(f"{up}/metrics", timeout=5, follow_redirects=False).text
    counts = {}
    for line in text.splitlines():
        if line.startswith("sayso_stage_seconds_count{"):
            stage = line.split('stage="', 1)[1].split('"', 1)[0]
            counts[stage] = float(line.rsplit(" ", 1)[1])
    for stage in ("camera", "heatmap", "caption", "llm", "comm"):
        assert counts.get(stage, 0) > 0, f"no {stage} observations in /metrics: {counts}"
    assert any(line.startswith("sayso_total_seconds_count ") and float(line.split()[-1]) > 0
               for line in text.splitlines())
    promtool = shutil.which("promtool") or str(REPO / ".tmp" / "promtool" / "usr" / "bin" / "promtool")
    if not Path(promtool).is_file():
        pytest.skip("promtool not installed (scripts/check_deploy.sh fetches it)")
    check = subprocess.run([promtool, "check", "metrics"], input=text, capture_output=True, text=True)
    assert check.returncode == 0, check.stdout + check.stderr


def test_demo_runs_the_examples_and_exits(tiny_models: Path, tmp_path: Path) -> None:
    port = free_port()
    env = {**os.environ, "SAYSO_DB_PATH": str(tmp_path / "demo.db"), "SAYSO_LOG_LEVEL": "WARNING",
           "HF_HUB_OFFLINE": "1", "SAYSO_CAPTIONER": str(tmp_path / "no-such-captioner"),
           "SAYSO_CAM_MODEL": str(tiny_models / "cam")}
    env.pop("SAYSO_LLM_BASE_URL", None)
    out = subprocess.run([sys.executable, "-m", "services.cli", "up", "--demo", "--exit-after-demo", "--port",
                          str(port)], cwd=REPO, env=env, capture_output=True, text=True, timeout=180)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "captions are supplied" in out.stdout  # said plainly: no captioner weights
    lines = [json.loads(line) for line in out.stdout.splitlines() if line.startswith("{")]
    assert len(lines) == 5
    by_image = {d["zone"]: d for d in lines}
    assert by_image["corridor-2f"]["criticality"] == "High"
    assert by_image["kitchen-1f"]["criticality"] == "Low" and not by_image["kitchen-1f"]["alarm"]
