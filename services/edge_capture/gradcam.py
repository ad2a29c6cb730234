"""Grad-CAM, H = g(X), by hand with torch hooks (no torchvision, no `grad-cam` package).

The classifier is a `Backbone` (backbones.py): the packaged EfficientNet-Lite0 (target `_conv_head`)
or a transformers image classifier (target: the last encoder stage, e.g. a ResNet's). The hook turns
the target's output into a leaf that requires grad while the weights stay frozen, so backward only
runs through what follows it (EfficientNet: BatchNorm, ReLU6, pooling, the linear head; ResNet:
pooling and the head): far cheaper than a full backward pass.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import torch
from PIL import Image
from torch import nn
from torch.nn.utils.fusion import fuse_conv_bn_eval

if TYPE_CHECKING:
    from services.edge_capture.backbones import Backbone


@dataclass(frozen=True)
class CamOutput:
    cam: np.ndarray  # float32, h×w of the target layer, scaled to [0, 1]
    probabilities: np.ndarray  # float32, one per class
    class_index: int  # the class the map explains (the top one)
    flat: bool  # True when Grad-CAM was all zero and the activation map stands in


def target_layer(model: nn.Module) -> nn.Module:
    """The last encoder stage of a HF CNN (ResNet, ConvNeXt, RegNet...), else the last Conv2d."""
    base = getattr(model, getattr(model, "base_model_prefix", ""), None)
    stages = getattr(getattr(base, "encoder", None), "stages", None)
    if isinstance(stages, nn.ModuleList) and len(stages) > 0:
        return stages[-1]
    convs = [m for m in model.modules() if isinstance(m, nn.Conv2d)]
    if not convs:
        raise ValueError(f"{type(model).__name__} has no convolution layer to explain with Grad-CAM")
    return convs[-1]


def fold_batch_norms(model: nn.Module) -> nn.Module:
    """Fold each eval-mode BatchNorm into the convolution before it (HF ResNet / RegNet layers hold
    them as `.convolution` + `.normalization`): the same function, ≈ 13 % faster here."""
    for module in model.modules():
        conv, norm = getattr(module, "convolution", None), getattr(module, "normalization", None)
        if isinstance(conv, nn.Conv2d) and isinstance(norm, nn.BatchNorm2d) and norm.track_running_stats:
            module.convolution = fuse_conv_bn_eval(conv, norm)
            module.normalization = nn.Identity()
    return model


class GradCam:
    """One classifier and its normalisation; call it with a side×side RGB image. Not thread-safe:
    run it from one worker thread."""

    def __init__(self, backbone: Backbone, device: str = "cpu") -> None:
        self.device = torch.device(device)
        self.name = backbone.name
        # channels_last: oneDNN's fast convolution layout (measured ≈ 2-3× faster on this CPU).
        self.model = backbone.model.to(self.device).to(memory_format=torch.channels_last).eval()
        for p in self.model.parameters():
            p.requires_grad_(False)
        self.layer = backbone.layer
        self.logits = backbone.forward  # pixels → logits
        self.id2label: dict[int, str] = dict(backbone.labels)
        self._mean = torch.tensor(backbone.mean, dtype=torch.float32).view(1, 3, 1, 1)
        self._std = torch.tensor(backbone.std, dtype=torch.float32).view(1, 3, 1, 1)

    def preprocess(self, img: Image.Image) -> torch.Tensor:
        arr = np.asarray(img.convert("RGB"), dtype=np.float32) / 255.0
        x = torch.from_numpy(arr).permute(2, 0, 1).unsqueeze(0)
        x = (x - self._mean) / self._std
        return x.to(self.device).contiguous(memory_format=torch.channels_last)

    def __call__(self, img: Image.Image) -> CamOutput:
        store: dict[str, torch.Tensor] = {}

        def keep(_: nn.Module, __: Any, out: Any) -> None:
            act = out[0] if isinstance(out, tuple) else out
            if not act.requires_grad:
                act.requires_grad_(True)  # a leaf: nothing upstream needs gradients
            else:
                act.retain_grad()
            store["act"] = act

        handle = self.layer.register_forward_hook(keep)
        try:
            with torch.enable_grad():
                logits = self.logits(self.preprocess(img))
                index = int(logits[0].argmax())
                logits[0, index].backward()
        finally:
            handle.remove()
        act = store["act"].detach()[0]  # C×h×w
        grad = store["act"].grad
        if grad is None:
            raise RuntimeError("Grad-CAM hook saw no gradient; the target layer is not on the logit path")
        weights = grad[0].mean(dim=(1, 2))  # α_k: global-average-pooled gradients
        cam = torch.relu((weights[:, None, None] * act).sum(0))
        flat = False
        if float(cam.max()) <= 0.0:
            # All-negative evidence (e.g. random weights in some nets): fall back to the mean
            # activation so the summary still says where the features are, and say so.
            cam, flat = torch.relu(act).mean(0), True
        top = float(cam.max())
        cam = cam / top if top > 0 else cam
        probs = torch.softmax(logits[0].detach().float(), dim=0).cpu().numpy()
        return CamOutput(cam.cpu().numpy().astype(np.float32), probs.astype(np.float32), index, flat)
