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
