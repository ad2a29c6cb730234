"""`sayso eval --pipeline`: the rows through a real `sayso up`, so every term of Eq. 14 is measured.

For each reasoner, `sayso up` runs as its own process with SAYSO_REASONER set to it. What decides and
what takes time comes from the caller's environment (T_max, the models, the LLM, speech); where things
go does not: the child gets its own loopback port, a fresh SQLite file, an embedded Zenoh peer that
connects nowhere, no email, webhook or coordination endpoint (those recipients are `not_configured`;
the nearby channels go to the edge in the same process) and no API token, so an evaluation never
reaches a site's bus or people. Cooldown is 0, so no row folds into another's incident.

After one unscored warm-up observation, each row is one `POST /v1/observations?wait=true` with
the row's context and caption (captioning is skipped: T_caption is null) and one of the bundled
example frames in turn (decoded, T_camera, and run through Grad-CAM, T_heatmap). A row that names an
image sends that image instead, and without a caption when it has none: perception then captions it
(or, for a multimodal model, attaches it; the crop is the real Grad-CAM's, the row's `box` is not used).
The answer is the observation document: its decision is scored as in process, with the document's
latency (T_comm: stored → first delivery) as T_total. Rows go one at a time, so none waits behind another. Each
row has its own robot id; its zone is the row's (the zone is spoken in the message), so a High may
mute a later row's announcements in that zone: the decision, which is what is scored, does not
change, and T_comm is then the first delivery that was not muted.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from types import TracebackType
from typing import Any

import httpx
from pydantic import ValidationError

from services.reasoner.evaluation.results import Row, Run, decision_row, error_row, llm_note, summarise
from services.reasoner.evaluation.scenarios import ScenarioRow
from shared.contracts import Decision, Latency
from shared.procs import free_port, stop_process
from shared.settings import Settings

# Settings the child keeps from the caller: what decides and what takes time. Every other SAYSO_
# variable (bus, database, deliveries, token, robot filters, ROS 2) is dropped.
KEPT = re.compile(r"SAYSO_(T_MAX_S|CAPTION\w*|CAM_\w+|EMBEDDER|DEVICE|LLM_\w+|TTS\w*|LANGUAGE|MAX_IMAGE_\w+"
                  r"|MIN_IMAGE_SIDE|MODEL_IMAGE_SIDE|EDGE_MAX_SIDE|DELIVERY_TIMEOUT_S|DISPATCH_WORKERS)")
START_S = 90.0  # until /healthz answers
LOAD_S = 300.0  # until no model says it is still loading (a hub lookup without network retries ≈ 24 s)
_LOADING = re.compile(r"\bloading\b", re.IGNORECASE)


class PipelineError(Exception):
    """`sayso up` did not start or stopped; the message says why (with its log's last lines)."""


class RowFailed(Exception):
    """No decision came back for a row; scored as an error row."""


def example_frames() -> list[tuple[str, bytes]]:
    """The bundled example drawings (services/demo_data), sent in turn: the frame only drives T_camera
    and T_heatmap, since the caption is supplied."""
    root = resources.files("services") / "demo_data"
    names = sorted(p.name for p in root.iterdir() if p.name.endswith(".jpg"))
    return [(name, (root / name).read_bytes()) for name in names]


def child_env(mode: str, port: int, workdir: Path) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("SAYSO_") or KEPT.fullmatch(k)}
    env.update({
        "SAYSO_REASONER": mode, "SAYSO_HOST": "127.0.0.1", "SAYSO_PORT": str(port),
        "SAYSO_DB_PATH": str(workdir / "sayso.db"), "SAYSO_ZENOH_MODE": "peer",
        "SAYSO_ZENOH_MULTICAST_SCOUTING": "false", "SAYSO_COOLDOWN_S": "0",
        "SAYSO_RATE_LIMIT_PER_S": "1000", "SAYSO_RATE_LIMIT_BURST": "1000", "SAYSO_LOG_LEVEL": "WARNING",
    })
    return env


class SaysoUp:
    """`sayso up` as its own process, started, waited for, and stopped by `with`."""

    def __init__(self, mode: str, workdir: Path, t_max_s: float) -> None:
        self.mode = mode
        self.port = free_port()
        self.log_path = workdir / "sayso-up.log"
        self.env = child_env(mode, self.port, workdir)
        self.t_max_s = t_max_s
        self.notes: list[str] = []
        self.proc: subprocess.Popen[bytes] | None = None
        self.client = httpx.Client(base_url=f"http://127.0.0.1:{self.port}", timeout=10)

    def __enter__(self) -> SaysoUp:
        with self.log_path.open("wb") as log:
            self.proc = subprocess.Popen([sys.executable, "-m", "services.cli", "up"], env=self.env,
                                         stdout=log, stderr=subprocess.STDOUT)
        try:
            self._wait_healthy()
            self._wait_loaded()
        except BaseException:
            self.close()
            raise
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None) -> None:
        self.close()

    def close(self) -> None:
        self.client.close()
        if self.proc is not None:
            stop_process(self.proc)

    def log_tail(self) -> str:
        try:
            return self.log_path.read_text(errors="replace")[-2000:].strip()
        except OSError:
            return ""

    def check_alive(self) -> None:
        assert self.proc is not None
        if self.proc.poll() is not None:
            raise PipelineError(f"sayso up (reasoner {self.mode}) exited with status {self.proc.returncode}; "
                                f"its log ends:\n{self.log_tail()}")

    def _wait_healthy(self) -> None:
        deadline = time.monotonic() + START_S
        while time.monotonic() < deadline:
            self.check_alive()
            try:
                if self.client.get("/healthz").status_code == 200:
                    return
            except httpx.HTTPError:
                pass
            time.sleep(0.1)
        raise PipelineError(f"sayso up (reasoner {self.mode}) did not answer /healthz within {START_S:.0f} s; "
                            f"its log ends:\n{self.log_tail()}")

    def _wait_loaded(self) -> None:
        """Until no model is still loading (so no row is timed against a load), then note what is degraded."""
        deadline = time.monotonic() + LOAD_S
        degraded: list[dict[str, Any]] = []
        while time.monotonic() < deadline:
            self.check_alive()
            try:
                degraded = self.client.get("/readyz").json().get("degraded", [])
            except (httpx.HTTPError, ValueError):
                degraded = [{"component": "http", "detail": "loading"}]
            if not any(_LOADING.search(str(p.get("detail", ""))) for p in degraded):
                break
            time.sleep(0.25)
        self.notes = [f"{p['component']}: {p['detail']}" for p in degraded if p.get("component") != "dispatcher"]

    def submit(self, row: ScenarioRow, robot_id: str, frame: tuple[str, bytes], zone: str | None = None
               ) -> dict[str, Any]:
        """One row as an observation with its caption; the observation document once decided."""
        self.check_alive()
        data = {"robot_id": robot_id, "zone": zone or row.zone, "location_type": row.location_type,
                "people_count": str(row.people_count),
                "vulnerable_present": "true" if row.vulnerable_present else "false"}
        if row.caption.strip():
            data["caption"] = row.caption
        try:
            r = self.client.post("/v1/observations", params={"wait": "true"}, data=data,
                                 files={"image": (frame[0], frame[1], "image/jpeg")},
                                 timeout=1.1 * self.t_max_s + 20)
        except httpx.HTTPError as exc:
            self.check_alive()
            raise RowFailed(f"POST /v1/observations failed: {type(exc).__name__}: {exc}") from exc
        if r.status_code != 200:
            raise RowFailed(f"POST /v1/observations answered {r.status_code}: {r.text[:300]}")
        doc: dict[str, Any] = r.json()
        if doc.get("decision") is None:
            raise RowFailed(f"no decision within T_max ({r.headers.get('X-Sayso-Wait')}; status {doc.get('status')})")
        return doc


def evaluate_through_pipeline(rows: list[ScenarioRow], mode: str, settings: Settings,
                              on_row: Callable[[Row], None] = lambda _: None) -> Run:
    frames = example_frames()
    out: list[Row] = []
    with tempfile.TemporaryDirectory(prefix="sayso-eval-") as tmp, SaysoUp(mode, Path(tmp), settings.t_max_s) as up:
        try:  # one unscored pass first, in a zone of its own: no row is timed against a cold start
            up.submit(rows[0], "eval-warmup", frames[0], zone="eval-warmup")
        except RowFailed:
            pass  # the row itself will say what is wrong
        for index, row in enumerate(rows):
            try:
                path = Path(row.image) if row.image else None
                frame = (path.name, path.read_bytes()) if path else frames[index % len(frames)]
                doc = up.submit(row, f"eval-{index}", frame)
                # T_total is the document's: the decision's stages plus T_comm, known once delivered
                decision = Decision.model_validate(doc["decision"]).model_copy(
                    update={"latency": Latency.model_validate(doc["latency"])})
                out.append(decision_row(row, decision, mode, settings.t_max_s))
            except RowFailed as exc:
                out.append(error_row(row, mode, str(exc)))
            except ValidationError as exc:
                out.append(error_row(row, mode, f"the decision document does not validate: {exc}"))
            on_row(out[-1])
        own = sum(row.image is not None for row in rows)
        frames_note = (f"frames: the {len(frames)} bundled example drawings in turn" if not own else
                       f"frames: the rows' own images ({own}), else the {len(frames)} bundled example drawings")
        notes = [*up.notes, f"Grad-CAM model {settings.cam_model}; {frames_note}; captions supplied where the row has "
                            "one (captioning skipped); remote and coordination deliveries not configured",
                 *llm_note(mode, settings)]
    # The pipeline's decision documents do not say how the LLM was asked: those counts are null here.
    summary = summarise(out, mode, llm_failures=None, llm_changes=None, pipeline=True)
    return Run(mode, summary, out, pipeline=True, notes=notes)
