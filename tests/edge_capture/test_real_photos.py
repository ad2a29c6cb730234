"""The packaged EfficientNet-Lite0 (real ImageNet weights) on real photos from scikit-image's wheel.

The boxes were drawn by hand on the photos (normalised x0, y0, x1, y1): the cat's head in chelsea.png
(451×300, the cat fills the frame), the cup in coffee.png (600×400, a cup of espresso on a saucer)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest
import torch
from PIL import Image

from services.edge_capture.attention import upsample
from services.edge_capture.backbones import PACKAGED, default_cam_model, imagenet_labels, packaged_available
from services.edge_capture.explainer import Explainer, load_gradcam
from services.edge_capture.gradcam import GradCam
from shared.objects import OBJECT_HAZARDS

pytestmark = pytest.mark.skipif(not packaged_available(), reason="needs the cam extra (scripts/setup.sh)")

CAT_HEAD = (0.15, 0.05, 0.85, 0.95)
CUP = (0.28, 0.03, 0.70, 0.58)


def real_photo(name: str) -> Image.Image:
    spec = importlib.util.find_spec("skimage")
    if spec is None or not spec.submodule_search_locations:
        pytest.skip("scikit-image (the dev extra) ships the photos")
    return Image.open(Path(next(iter(spec.submodule_search_locations))) / "data" / name).convert("RGB")


@pytest.fixture(scope="module")
def cam() -> GradCam:
    loaded: GradCam = load_gradcam(PACKAGED, "cpu")
    return loaded


def heat_on(cam: GradCam, img: Image.Image) -> tuple[np.ndarray, list[tuple[str, float]]]:
    out = cam(img.resize((224, 224)))
    order = np.argsort(out.probabilities)[::-1][:3]
    top = [(cam.id2label[int(i)].split(",")[0], float(out.probabilities[i])) for i in order]
    return upsample(out.cam, img.width, img.height), top


def inside(heat: np.ndarray, box: tuple[float, float, float, float]) -> tuple[bool, float, float]:
    """(peak inside the box, mean heat inside, mean heat outside)."""
    h, w = heat.shape
    x0, y0, x1, y1 = (round(box[0] * w), round(box[1] * h), round(box[2] * w), round(box[3] * h))
    mask = np.zeros_like(heat, dtype=bool)
    mask[y0:y1, x0:x1] = True
    y, x = np.unravel_index(int(np.argmax(heat)), heat.shape)
    return bool(mask[y, x]), float(heat[mask].mean()), float(heat[~mask].mean())


def test_it_is_the_default_and_loads_its_packaged_weights() -> None:
    assert default_cam_model() == PACKAGED
    assert len(imagenet_labels()) == 1000 and imagenet_labels()[285] == "Egyptian cat"
    explainer = Explainer(None, device="cpu")
    assert explainer.configured == PACKAGED
    explainer.start_loading()
    assert explainer.wait_loaded(60) and explainer.ready, explainer.problem()
    assert explainer._cam.layer is explainer._cam.model._conv_head  # the target layer
    assert not any(p.requires_grad for p in explainer._cam.model.parameters())  # frozen
    explainer.close()


def test_the_cat_is_seen_and_the_map_points_at_its_head(cam: GradCam) -> None:
    heat, top = heat_on(cam, real_photo("chelsea.png"))
    assert top[0][0] == "Egyptian cat" and top[0][1] > 0.6
    assert {name for name, _ in top} <= {"Egyptian cat", "tabby", "tiger cat", "lynx"}
    peak_in, mean_in, mean_out = inside(heat, CAT_HEAD)
    assert peak_in and mean_in > mean_out


def test_the_espresso_is_seen_and_the_map_points_at_the_cup(cam: GradCam) -> None:
    heat, top = heat_on(cam, real_photo("coffee.png"))
    assert top[0][0] == "espresso" and top[0][1] > 0.6
    peak_in, mean_in, mean_out = inside(heat, CUP)
    assert peak_in and mean_in > 1.5 * mean_out


def test_hooked_leaf_grad_equals_full_autograd_on_efficientnet(cam: GradCam) -> None:
    img = real_photo("coffee.png").resize((224, 224))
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


def test_the_summary_carries_the_top_three_as_object_hints() -> None:
    explainer = Explainer(PACKAGED, device="cpu")
    explainer.start_loading()
    assert explainer.wait_loaded(60) and explainer.ready
    summary = explainer.explain_sync(real_photo("coffee.png")).summary
    explainer.close()
    assert [o.label for o in summary.objects] == [x.label for x in summary.top_labels]
    assert summary.objects[0].label == "espresso" and summary.objects[0].p == pytest.approx(
        summary.top_labels[0].probability, abs=1e-4)
    assert len(summary.objects) == 3 and summary.peak in ("center", "upper center")


def test_every_object_hint_names_an_imagenet_class() -> None:
    first_names = {name.split(",")[0].strip().lower() for name in imagenet_labels()}
    assert set(OBJECT_HAZARDS) <= first_names, set(OBJECT_HAZARDS) - first_names
