"""Grad-CAM on the tiny random ResNet (loaded with from_pretrained), and its summary in words."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
import torch
from PIL import Image

from services.edge_capture.attention import overlay_jpeg, peak_words, summarise
from services.edge_capture.explainer import Explainer, load_gradcam
from services.edge_capture.gradcam import GradCam
from services.edge_capture.tiny import TINY_LABELS
from tests.edge_capture.conftest import scene_image


@pytest.fixture(scope="module")
def cam(tiny_cam: Path) -> GradCam:
    loaded: GradCam = load_gradcam(str(tiny_cam), "cpu")
    return loaded


def test_tiny_model_loads_through_from_pretrained(tiny_cam: Path) -> None:
    from transformers import AutoImageProcessor, AutoModelForImageClassification

    model = AutoModelForImageClassification.from_pretrained(tiny_cam)
    processor = AutoImageProcessor.from_pretrained(tiny_cam, backend="pil")
    assert type(model).__name__ == "ResNetForImageClassification"
    assert model.config.id2label[0].startswith("cleaver")
    assert list(processor.image_mean) == pytest.approx([0.485, 0.456, 0.406])


def test_map_is_not_zero_with_random_resnet(cam: GradCam) -> None:
    out = cam(scene_image(224, 224))
    assert not out.flat
    assert out.cam.shape[0] > 1 and out.cam.max() == pytest.approx(1.0)
    assert (out.cam > 0).mean() > 0.01
    assert out.probabilities.shape == (len(TINY_LABELS),)
    assert out.probabilities.sum() == pytest.approx(1.0, abs=1e-4)
    assert out.class_index == int(np.argmax(out.probabilities))


def test_hooked_leaf_grad_equals_full_autograd(cam: GradCam) -> None:
    """The cheap leaf trick gives exactly Grad-CAM as computed through the whole graph."""
    img = scene_image(224, 224, seed=3)
    fast = cam(img).cam
    acts: list[torch.Tensor] = []
    handle = cam.layer.register_forward_hook(lambda _m, _i, o: acts.append(o))
    try:
        x = cam.preprocess(img).requires_grad_(True)  # gradients flow through the whole backbone
        logits = cam.logits(x)
        grad = torch.autograd.grad(logits[0, int(logits[0].argmax())], acts[0])[0]
    finally:
        handle.remove()
    ref = torch.relu((grad[0].mean((1, 2))[:, None, None] * acts[0][0]).sum(0)).detach()
    np.testing.assert_allclose(fast, (ref / ref.max()).numpy(), atol=1e-5)


def test_map_follows_the_image(cam: GradCam) -> None:
    a = cam(scene_image(224, 224, seed=1)).cam
    flipped = np.asarray(scene_image(224, 224, seed=1))[:, ::-1]
    b = cam(Image.fromarray(np.ascontiguousarray(flipped))).cam
    assert not np.allclose(a, b)


@pytest.mark.parametrize(
    ("x", "y", "words"),
    [(0.1, 0.1, "upper left"), (0.5, 0.1, "upper center"), (0.9, 0.5, "middle right"),
     (0.5, 0.5, "center"), (0.2, 0.9, "lower left"), (0.99, 0.99, "lower right")],
)
def test_peak_in_words(x: float, y: float, words: str) -> None:
    assert peak_words(x, y) == words


def test_summary_of_a_known_map() -> None:
    heat = np.zeros((14, 14), dtype=np.float32)
    heat[9:13, 1:5] = 1.0  # one hot block in the lower left
    heat[1, 12] = 0.3  # a weak blip elsewhere stays below threshold
    probs = np.array([0.1, 0.6, 0.05, 0.25], dtype=np.float32)
    summary = summarise(heat, probs, {0: "a", 1: "cleaver, meat cleaver", 2: "c", 3: "d"}, threshold=0.5, side=224)
    assert summary.peak == "lower left"
    assert 0.04 < summary.salient_share < 0.15
    assert summary.box.x0 < 0.12 and summary.box.x1 < 0.4 and summary.box.y0 > 0.55 and summary.box.y1 > 0.85
    assert [x.label for x in summary.top_labels] == ["cleaver", "d", "a"]
    assert summary.top_labels[0].probability == pytest.approx(0.6)
    assert "lower left" in summary.describe()


def test_flat_map_says_so() -> None:
    summary = summarise(np.zeros((7, 7), dtype=np.float32), np.array([1.0]), {0: "x"})
    assert summary.peak.startswith("nowhere") and summary.salient_share == 0.0


def test_overlay_is_a_jpeg_with_the_frame_aspect(cam: GradCam) -> None:
    frame = scene_image(800, 400)
    jpeg = overlay_jpeg(frame, cam(frame.resize((224, 224))).cam)
    img = Image.open(io.BytesIO(jpeg))
    assert img.format == "JPEG" and img.size == (640, 320)


def test_explainer_degrades_on_a_missing_model(tmp_path: Path) -> None:
    explainer = Explainer(str(tmp_path / "nothing-here"))
    explainer.start_loading()
    assert explainer.wait_loaded(60)
    assert explainer.state == "failed" and not explainer.ready
    problem = explainer.problem()
    assert problem is not None and "SAYSO_CAM_MODEL" in problem and "sayso models tiny" in problem


def test_explainer_end_to_end(tiny_cam: Path) -> None:
    explainer = Explainer(str(tiny_cam))
    explainer.start_loading()
    assert explainer.wait_loaded(60) and explainer.ready and explainer.problem() is None
    result = explainer.explain_sync(scene_image(640, 480))
    assert result.seconds > 0 and len(result.summary.top_labels) == 3
    assert {x.label for x in result.summary.top_labels} <= {n.split(",")[0] for n in TINY_LABELS}
    assert 0 < result.summary.salient_share <= 1
    explainer.close()


def test_folding_batch_norms_keeps_the_function(tiny_cam: Path) -> None:
    from transformers import AutoModelForImageClassification

    from services.edge_capture.gradcam import fold_batch_norms

    model = AutoModelForImageClassification.from_pretrained(tiny_cam).eval()
    with torch.no_grad():
        for m in model.modules():  # non-trivial running statistics, as trained weights have
            if isinstance(m, torch.nn.BatchNorm2d) and m.running_mean is not None and m.running_var is not None:
                m.running_mean.uniform_(-0.5, 0.5)
                m.running_var.uniform_(0.5, 2.0)
        x = torch.randn(2, 3, 224, 224)
        before = model(pixel_values=x).logits
        fold_batch_norms(model)
        assert not any(isinstance(m, torch.nn.BatchNorm2d) for m in model.modules())
        np.testing.assert_allclose(model(pixel_values=x).logits.numpy(), before.numpy(), atol=1e-4)


def test_loading_beside_another_loader_thread_does_not_break_imports(tiny_cam: Path) -> None:
    """In `sayso up` perception loads BLIP in its own thread while the edge loads its classifier: a
    first `import transformers` in two threads at once breaks one of them. Run it fresh."""
    import subprocess
    import sys

    script = f"""
import threading
import torch  # noqa: F401  (so both threads reach transformers' first import at the same moment)
from services.edge_capture.explainer import Explainer
errors = []
def blip():
    try:
        from transformers import BlipForConditionalGeneration  # noqa: F401
    except Exception as exc:
        errors.append(repr(exc))
e = Explainer({str(tiny_cam)!r}, device="cpu")
e.start_loading()
t = threading.Thread(target=blip)
t.start(); t.join(); e.wait_loaded(60)
print("STATE", e.state, "ERRORS", errors)
"""
    root = Path(__file__).resolve().parents[2]
    out = subprocess.run([sys.executable, "-c", script], cwd=root, capture_output=True, text=True, timeout=120)
    assert "STATE ready ERRORS []" in out.stdout, out.stdout + out.stderr
