"""`sayso bench edge`: Grad-CAM per 224×224 frame with the edge's default model, and peak RSS.

By default the model is the edge's own default: the packaged EfficientNet-Lite0 with its real
ImageNet weights (the `cam` extra), on a real photo (scikit-image's `chelsea.png` when installed,
whose top-1 label is printed); `--model resnet18-random` times random weights of microsoft/resnet-18's
shape, saved and loaded through `from_pretrained`; `--model ID_OR_PATH` any classifier. Each frame goes
through the edge's own code: intake (T_camera: decode and normalise the JPEG) and T_heatmap (resize,
forward, backward, summary, overlay). Targets: median T_heatmap ≤ 80 ms with the real weights
(≤ 100 ms for the others), peak RSS ≤ 1 GB. The paper's anchor: capture + Grad-CAM ≈ 2.5 s on a
Jetson Nano.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import tempfile
import time
from pathlib import Path

TARGET_MS = 100.0
TARGET_PACKAGED_MS = 80.0
TARGET_RSS_MB = 1024.0
RANDOM_RESNET = "resnet18-random"


def _percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, round(q * (len(ordered) - 1))))]


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # Linux: KiB


def real_photo() -> Path | None:
    """scikit-image's chelsea.png (a real photo inside its wheel), found without importing skimage."""
    import importlib.util

    spec = importlib.util.find_spec("skimage")
    if spec is None or not spec.submodule_search_locations:
        return None
    path = Path(next(iter(spec.submodule_search_locations))) / "data" / "chelsea.png"
    return path if path.is_file() else None


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="sayso bench edge", description=__doc__)
    parser.add_argument("--frames", type=int, default=50)
    parser.add_argument("--warmup", type=int, default=5)
    parser.add_argument("--model", default=None,
                        help=f"HF id or path, or {RANDOM_RESNET} (default: the edge's default, the packaged "
                             "EfficientNet-Lite0 when installed)")
    parser.add_argument("--threads", type=int, default=0, help="torch threads (0: torch's default)")
    args = parser.parse_args(argv)

    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    import numpy as np
    import torch
    from PIL import Image

    import services.edge_capture.service  # noqa: F401  (the edge's whole import footprint, for RSS)
    from services.edge_capture.backbones import PACKAGED, chosen
    from services.edge_capture.explainer import Explainer
    from services.edge_capture.intake import Limits, decode_image, encode_jpeg
    from services.edge_capture.tiny import imagenet_processor, resnet18_config

    photo = real_photo()
    if photo is not None:
        image, input_name = Image.open(photo).convert("RGB"), f"{photo.name} ({{}}x{{}} JPEG)"
    else:
        rng = np.random.default_rng(0)
        image, input_name = Image.fromarray(rng.integers(0, 255, (480, 640, 3), dtype=np.uint8), "RGB"), \
            "random pixels ({}x{} JPEG; install scikit-image for a real photo)"
    jpeg = encode_jpeg(image)
    input_name = input_name.format(*image.size)
    with tempfile.TemporaryDirectory() as tmp:
        source = chosen(args.model) if args.model != RANDOM_RESNET else None
        label = source or "ResNet-18 shape, random weights"
        if source is None:
            from transformers import ResNetForImageClassification

            torch.manual_seed(0)
            source = str(Path(tmp) / "resnet18")
            ResNetForImageClassification(resnet18_config()).save_pretrained(source)  # type: ignore[arg-type]
            imagenet_processor().save_pretrained(source)
        explainer = Explainer(source, threads=args.threads)
        explainer.start_loading()
        explainer.wait_loaded()
        if not explainer.ready:
            print(f"cannot load {source}: {explainer.error}")
            return 1

        limits = Limits()

        def run(frames: int) -> tuple[list[float], list[float], int]:
            camera: list[float] = []
            heatmap: list[float] = []
            flat = 0
            for i in range(args.warmup + frames):
                started = time.perf_counter()
                frame = decode_image(jpeg, limits)
                cam_ms = (time.perf_counter() - started) * 1000
                explanation = explainer.explain_sync(frame.image)
                if i >= args.warmup:
                    camera.append(cam_ms)
                    heatmap.append(explanation.seconds * 1000)
                    flat += explanation.flat
            return camera, heatmap, flat

        camera_ms, heatmap_ms, flat = run(args.frames)
        top = explainer.explain_sync(decode_image(jpeg, limits).image).summary.objects
        threads = torch.get_num_threads()
        one_thread: list[float] = []
        if threads > 1:  # on a busy host one thread is often faster and steadier: show both
            torch.set_num_threads(1)
            one_thread = run(max(5, args.frames // 2))[1]
            torch.set_num_threads(threads)
        explainer.close()

    result = {
        "bench": "edge",
        "model": label,
        "frames": args.frames,
        "input": f"224x224 (from {input_name})",
        "top1": f"{top[0].label} ({top[0].p:.2f})" if top else None,
        "torch_threads": threads,
        "camera_median_ms": round(statistics.median(camera_ms), 2),
        "heatmap_median_ms": round(statistics.median(heatmap_ms), 2),
        "heatmap_p95_ms": round(_percentile(heatmap_ms, 0.95), 2),
        "edge_median_ms": round(statistics.median(c + h for c, h in zip(camera_ms, heatmap_ms, strict=True)), 2),
        "heatmap_1thread_median_ms": round(statistics.median(one_thread), 2) if one_thread else None,
        "heatmap_1thread_p95_ms": round(_percentile(one_thread, 0.95), 2) if one_thread else None,
        "load_average_1m": round(os.getloadavg()[0], 2),
        "omp_wait_policy": os.environ.get("OMP_WAIT_POLICY"),
        "flat_maps": flat,
        "peak_rss_mb": round(_peak_rss_mb(), 1),
        "target_rss_mb": TARGET_RSS_MB,
        "paper_jetson_nano_s": 2.5,
    }
    target = TARGET_PACKAGED_MS if source == PACKAGED else TARGET_MS
    result["target_heatmap_ms"] = target
    result["meets_targets"] = result["heatmap_median_ms"] <= target and result["peak_rss_mb"] <= TARGET_RSS_MB
    print(f"Grad-CAM ({label}), {args.frames} frames of {input_name}, {result['torch_threads']} torch threads; "
          f"top-1 {result['top1']}")
    print(f"  T_camera  median {result['camera_median_ms']} ms (decode + normalise the JPEG)")
    print(f"  T_heatmap median {result['heatmap_median_ms']} ms, p95 {result['heatmap_p95_ms']} ms "
          f"(target <= {target:.0f} ms; Jetson Nano in the paper: ~2500 ms with capture)")
    if one_thread:
        print(f"  T_heatmap with 1 torch thread: median {result['heatmap_1thread_median_ms']} ms, "
              f"p95 {result['heatmap_1thread_p95_ms']} ms (load average {result['load_average_1m']})")
    print(f"  peak RSS  {result['peak_rss_mb']} MB (target <= {TARGET_RSS_MB:.0f} MB)")
    print(json.dumps(result))
    return 0
