"""`sayso up` loads the Grad-CAM classifier, BLIP and MiniLM in parallel threads. transformers 5's meta-device
init is process-global, so without `shared.hf.MODEL_LOAD_LOCK` one load leaked into another and BLIP came
up with meta tensors ("Cannot copy out of meta tensor"), leaving perception degraded on every start."""

from __future__ import annotations

import threading
from pathlib import Path

import pytest

from services.edge_capture.explainer import load_gradcam
from services.edge_capture.tiny import write_tiny_cam
from services.perception.captioner import Captioner
from services.perception.tiny import write_tiny_captioner


@pytest.fixture(scope="module")
def models(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("hf-models")
    write_tiny_cam(root / "cam")
    write_tiny_captioner(root / "captioner")
    return root


def test_captioner_and_cam_loaded_in_parallel_threads_both_work(models: Path) -> None:
    for _ in range(3):  # the race needed overlap; a few rounds make overlap near certain
        captioner = Captioner(str(models / "captioner"), device="cpu", max_new_tokens=3)
        cams: list[object] = []
        errors: list[BaseException] = []

        def cam(cams: list[object] = cams, errors: list[BaseException] = errors) -> None:
            try:
                cams.append(load_gradcam(str(models / "cam"), device="cpu"))
            except BaseException as exc:  # surfaced below
                errors.append(exc)

        threads = [threading.Thread(target=captioner.load), threading.Thread(target=cam)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(120)
        assert not errors, errors
        assert len(cams) == 1
        assert captioner.ready, captioner.problem()


# -- one HF_HUB_OFFLINE parser, one probe, pulled models found by id ---------------------------------


@pytest.mark.parametrize(("value", "offline"), [("1", True), ("true", True), ("ON", True), ("yes", True),
                                                ("0", False), ("off", False), ("false", False), ("", False),
                                                (" 1 ", True), ("no", False)])
def test_hf_hub_offline_is_read_as_huggingface_hub_reads_it(value: str, offline: bool) -> None:
    from huggingface_hub.constants import ENV_VARS_TRUE_VALUES

    from shared.hf import hub_offline

    assert hub_offline({"HF_HUB_OFFLINE": value}) is offline
    assert (value.strip().upper() in ENV_VARS_TRUE_VALUES) is offline  # the library's own rule
    assert hub_offline({}) is False


def test_the_probe_is_one_short_request_and_says_why_it_failed() -> None:
    import time

    from shared.hf import probe_hub
    from shared.procs import free_port

    closed = f"http://127.0.0.1:{free_port()}"
    started = time.perf_counter()
    failure = probe_hub(timeout_s=1.0, endpoint=closed)
    assert failure is not None and failure.startswith("ConnectError")
    assert time.perf_counter() - started < 1.5  # no retry storm


def test_the_probe_accepts_any_http_answer(tmp_path: Path) -> None:
    import http.server
    import threading

    from shared.hf import probe_hub

    class Forbidden(http.server.BaseHTTPRequestHandler):
        def do_HEAD(self) -> None:  # a proxy that refuses is still a network
            self.send_response(403)
            self.end_headers()

        def log_message(self, *_: object) -> None:
            pass

    server = http.server.HTTPServer(("127.0.0.1", 0), Forbidden)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        assert probe_hub(timeout_s=2.0, endpoint=f"http://127.0.0.1:{server.server_port}") is None
    finally:
        server.shutdown()


def test_hub_access_decides_once_and_logs_one_line(monkeypatch: pytest.MonkeyPatch,
                                                   caplog: pytest.LogCaptureFixture) -> None:
    from shared.hf import HubAccess
    from shared.procs import free_port

    monkeypatch.delenv("HF_HUB_OFFLINE", raising=False)
    monkeypatch.setenv("HF_ENDPOINT", f"http://127.0.0.1:{free_port()}")
    access = HubAccess(timeout_s=0.5)
    with caplog.at_level("WARNING", logger="sayso.models"):
        assert [access.local_only() for _ in range(5)] == [True] * 5
    [line] = [r.getMessage() for r in caplog.records if r.name == "sayso.models"]
    assert line.startswith("Models load from local files only: the Hugging Face hub (http://127.0.0.1:")
    assert "sayso models pull --dir DIR" in line and "SAYSO_MODELS_DIR=DIR" in line
    monkeypatch.setenv("HF_HUB_OFFLINE", "1")
    offline = HubAccess()
    assert offline.local_only() and offline.reason == "HF_HUB_OFFLINE is set"


def test_configured_ids_resolve_to_pulled_dirs(tmp_path: Path) -> None:
    from shared.hf import resolve_source, slug

    assert slug("Salesforce/blip-image-captioning-base") == "Salesforce--blip-image-captioning-base"
    (tmp_path / "microsoft--resnet-18").mkdir()
    assert resolve_source("microsoft/resnet-18", tmp_path) == "microsoft/resnet-18"  # no config.json: not a model
    (tmp_path / "microsoft--resnet-18" / "config.json").write_text("{}")
    assert resolve_source("microsoft/resnet-18", tmp_path) == str(tmp_path / "microsoft--resnet-18")
    assert resolve_source("microsoft/resnet-18", None) == "microsoft/resnet-18"
    assert resolve_source("/models/cam", tmp_path) == "/models/cam"  # a path stays a path
    assert resolve_source("other/model", tmp_path) == "other/model"


def hf_cache_with(root: Path, repo: str, write: object) -> Path:
    """A Hugging Face cache layout (hub/models--org--name/snapshots/<rev>/ holding symlinks into blobs/),
    as huggingface_hub leaves it on a connected machine, with a tiny model's files."""
    import hashlib

    repo_dir = root / "hub" / f"models--{repo.replace('/', '--')}"
    staging = root / "staging"
    write(staging)  # type: ignore[operator]
    snapshot = repo_dir / "snapshots" / ("a" * 40)
    for path in staging.rglob("*"):
        if path.is_file():
            data = path.read_bytes()
            blob = repo_dir / "blobs" / hashlib.sha256(data).hexdigest()
            blob.parent.mkdir(parents=True, exist_ok=True)
            blob.write_bytes(data)
            link = snapshot / path.relative_to(staging)
            link.parent.mkdir(parents=True, exist_ok=True)
            link.symlink_to(blob)
    return root


def test_models_pull_from_a_cache_writes_the_layout_the_services_load(tmp_path: Path) -> None:
    import json
    import os
    import subprocess
    import sys

    from tests.conftest import REPO

    repo = "Salesforce/blip-image-captioning-base"
    cache = hf_cache_with(tmp_path / "cache", repo, write_tiny_captioner)
    out = tmp_path / "pulled"
    env = {**os.environ, "HF_HUB_OFFLINE": "1", "SAYSO_CAPTIONER": repo}
    env.pop("SAYSO_CAM_MODEL", None)
    done = subprocess.run([sys.executable, "-m", "services.cli", "models", "pull", "--dir", str(out),
                           "--from", str(cache / "hub")], cwd=REPO, env=env, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    target = out / "Salesforce--blip-image-captioning-base"
    assert (target / "config.json").is_file() and (target / "model.safetensors").is_file()
    assert not (target / "model.safetensors").is_symlink()  # real files: the directory travels on its own
    assert json.loads((out / "sayso-models.json").read_text()) == {
        repo: {"role": "captioner", "dir": "Salesforce--blip-image-captioning-base"}}
    assert f"SAYSO_MODELS_DIR={out.resolve()}" in done.stdout
    assert "efficientnet-lite0 ships inside" in done.stdout  # the packaged CAM model needs no pulling
    # The configured id now loads from there, offline, through the service's own loader.
    captioner = Captioner(repo, device="cpu", max_new_tokens=3, models_dir=out)
    captioner.load()
    assert captioner.ready, captioner.problem()
    assert captioner.source == str(target)


def test_models_pull_offline_is_one_sentence_and_exit_2(tmp_path: Path) -> None:
    import os
    import subprocess
    import sys

    from shared.procs import free_port
    from tests.conftest import REPO

    base = {**os.environ, "SAYSO_CAPTIONER": "Salesforce/blip-image-captioning-base"}
    base.pop("HF_HUB_OFFLINE", None)
    for env in ({**base, "HF_ENDPOINT": f"http://127.0.0.1:{free_port()}"}, {**base, "HF_HUB_OFFLINE": "1"}):
        done = subprocess.run([sys.executable, "-m", "services.cli", "models", "pull", "--dir", str(tmp_path / "m")],
                              cwd=REPO, env=env, capture_output=True, text=True, timeout=60)
        assert done.returncode == 2
        [line] = done.stderr.strip().splitlines()
        assert line.startswith("sayso models pull: ") and line.endswith(".")
        assert "--from DIR" in line
    missing = subprocess.run([sys.executable, "-m", "services.cli", "models", "pull", "--dir", str(tmp_path / "m"),
                              "--from", str(tmp_path)], cwd=REPO, env=base, capture_output=True, text=True,
                             timeout=60)
    assert missing.returncode == 2
    assert "is not in" in missing.stderr and "models--Salesforce--blip-image-captioning-base" in missing.stderr
