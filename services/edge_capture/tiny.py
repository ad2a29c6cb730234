"""`sayso models tiny DIR` → DIR/cam: a tiny random-weight ResNet image classifier, saved with
`save_pretrained` beside the same image-processor config as microsoft/resnet-18, so it loads
through exactly the code path of real weights. (A random MobileNetV2 gives an all-zero
Grad-CAM map; a random ResNet does not.)"""

from __future__ import annotations

from pathlib import Path
from typing import Any

# A few real ImageNet class names (the hazard-relevant ones), so summaries read like the real thing.
TINY_LABELS = (
    "cleaver, meat cleaver, chopper",
    "letter opener, paper knife, paperknife",
    "revolver, six-gun, six-shooter",
    "assault rifle, assault gun",
    "ashcan, trash can, garbage can, wastebin",
    "plastic bag",
    "backpack, back pack, knapsack, packsack, rucksack, haversack",
    "bucket, pail",
    "swab, swob, mop",
    "water bottle",
    "carton",
    "stretcher",
)


def write_tiny_cam(path: Path) -> None:
    """Write the tiny model to `path`. The directory is made first, so a DIR that cannot be created
    fails (OSError) before the slow imports; `sayso models tiny` turns that into one sentence."""
    path = Path(path)
    path.mkdir(parents=True, exist_ok=True)
    import torch
    from transformers import ResNetConfig, ResNetForImageClassification

    config = ResNetConfig(
        layer_type="basic",
        depths=[1, 1, 1],
        hidden_sizes=[8, 16, 32],
        embedding_size=8,
        id2label=dict(enumerate(TINY_LABELS)),  # also sets num_labels
        label2id={name: i for i, name in enumerate(TINY_LABELS)},
    )
    torch.manual_seed(0)  # the same tiny model every time: reproducible tests
    ResNetForImageClassification(config).save_pretrained(path)
    imagenet_processor().save_pretrained(path)


def imagenet_processor() -> Any:
    """The image-processor config microsoft/resnet-18 ships (ConvNeXt-style, ImageNet mean/std)."""
    from transformers.models.convnext import ConvNextImageProcessorPil

    return ConvNextImageProcessorPil(
        size={"shortest_edge": 224},
        crop_pct=0.875,
        image_mean=[0.485, 0.456, 0.406],
        image_std=[0.229, 0.224, 0.225],
    )


def resnet18_config(num_labels: int = 1000) -> object:
    """ResNet-18's shape (same FLOPs as microsoft/resnet-18), for the benchmark."""
    from transformers import ResNetConfig

    config = ResNetConfig(layer_type="basic", depths=[2, 2, 2, 2], hidden_sizes=[64, 128, 256, 512],
                          embedding_size=64)
    config.num_labels = num_labels
    return config
