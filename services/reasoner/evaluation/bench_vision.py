"""`sayso bench vision [--n N]`: what the vision path costs Sayso itself, model time excluded.

No vision-language weights can be had on these machines, so the model's own time (≈ 5 s for Gemini 2.0
Flash in the paper) is not measured here. What is measured, per image set (the bundled example frames,
real photos from scikit-image's wheel when installed, and one frame at the edge's largest side):
- perception's share: decode the observation's JPEG, cut the salient crop, encode both as bounded,
  metadata-free JPEGs (`shared.images.bounded_jpeg`), in ms, and the JPEG sizes;
- the reasoner's share: check both against the bound (`llm.vision.prepare`: header only when they keep
  it) and build the request body with the base64 data URLs, in ms, and the body's size;
- one whole `Engine("vlm")` assessment through the real client against an in-process transport that
  answers at once (httpx.MockTransport: no network, no model), beside the same call without images.
Ends with one JSON line of those figures.
"""

from __future__ import annotations

import argparse
import asyncio
import importlib.util
import io
import json
import statistics
import time
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

import httpx
from PIL import Image

from services.reasoner.engine import Engine
from services.reasoner.llm import prompt
from services.reasoner.llm.client import LLMClient
from services.reasoner.llm.vision import prepare
from services.reasoner.scene import SceneInput
from shared.contracts import Context
from shared.images import bounded_jpeg
from shared.settings import Settings

ANSWER = {"hazard": "person_down", "criticality_level": "High", "time_sensitivity": "Immediate",
          "feasibility": "Help Needed", "risk_score": 9,
          "message": "Warning: someone is down here. Stay with them now and call for help.",
          "rationale": "a person lying on the floor"}
BOX = (0.25, 0.35, 0.75, 0.95)  # a salient box like Grad-CAM's: the lower middle of the frame
CONTEXT = Context(location_type="corridor", zone="corridor-2f", people_count=1)
CAPTION = "a person lying on the floor"  # the same caption with and without images: the same local triage


def image_sets() -> list[tuple[str, bytes]]:
    """(name, JPEG as the edge publishes it): example frames, real photos, one at the edge's largest side."""
    root = resources.files("services") / "demo_data"
    out = [(p.name, (root / p.name).read_bytes()) for p in sorted(root.iterdir(), key=lambda p: p.name)
           if p.name.endswith(".jpg")][:2]
    spec = importlib.util.find_spec("skimage")
    if spec is not None and spec.submodule_search_locations:
        data = Path(next(iter(spec.submodule_search_locations))) / "data"
        for name in ("coffee.png", "astronaut.png"):
            if (data / name).is_file():
                out.append((name, _jpeg(Image.open(data / name).convert("RGB"))))
    big = Image.open(io.BytesIO(out[-1][1])).convert("RGB").resize((1280, 960), Image.Resampling.BICUBIC)
    out.append(("1280x960", _jpeg(big)))
    return out


def _jpeg(image: Image.Image) -> bytes:
    buf = io.BytesIO()
    image.save(buf, "JPEG", quality=90)
    return buf.getvalue()


def timed(fn: Callable[[], Any], n: int) -> tuple[float, Any]:
    """Median milliseconds of `fn` over n runs (after one warm-up), and its last result."""
    result = fn()
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        result = fn()
        times.append((time.perf_counter() - t0) * 1000)
    return round(statistics.median(times), 3), result


def perception_share(jpeg: bytes, side: int, max_bytes: int) -> tuple[bytes, bytes]:
    with Image.open(io.BytesIO(jpeg)) as im:
        frame = im.convert("RGB")
    w, h = frame.size
    crop = frame.crop((int(BOX[0] * w), int(BOX[1] * h), int(BOX[2] * w), int(BOX[3] * h)))
    return bounded_jpeg(frame, side, max_bytes).data, bounded_jpeg(crop, side, max_bytes).data


def request_body(scene: SceneInput, side: int, max_bytes: int) -> bytes:
    parts = prepare(scene.images, side, max_bytes)
    body = {"model": "m", "messages": prompt.messages(scene, parts), "response_format": prompt.response_format()}
    return json.dumps(body).encode()


async def assessments(scenes: list[SceneInput], n: int, settings: Settings) -> dict[str, float]:
    """Median ms of one whole assessment, images and text only, against an answer-at-once transport."""
    reply = {"choices": [{"message": {"role": "assistant", "content": json.dumps(ANSWER)}}]}

    def answer(_request: httpx.Request) -> httpx.Response:
        return httpx.Response(200, json=reply)

    client = LLMClient("http://model.invalid/v1", "m", transport=httpx.MockTransport(answer),
                       image_max_side=settings.llm_image_max_side, image_max_bytes=settings.llm_image_max_bytes)
    engine = Engine("vlm", vlm=client)
    out: dict[str, float] = {}
    text = [SceneInput.build(CAPTION, CONTEXT)] * len(scenes)
    for label, use in (("with_images", scenes), ("text_only", text)):
        times = []
        for i in range(n + 1):
            t0 = time.perf_counter()
            await engine.final(use[i % len(use)], 10.0)
            if i:  # the first is a warm-up
                times.append((time.perf_counter() - t0) * 1000)
        out[f"{label}_median_ms"] = round(statistics.median(times), 3)
    await engine.aclose()
    return out


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="sayso bench vision")
    p.add_argument("--n", type=int, default=30, help="runs per figure (after one warm-up)")
    args = p.parse_args(argv)
    settings = Settings()
    side, max_bytes = settings.llm_image_max_side, settings.llm_image_max_bytes
    print(f"bound: {side} px, {max_bytes} bytes per image (SAYSO_LLM_IMAGE_MAX_SIDE / _BYTES)")
    rows: dict[str, dict[str, Any]] = {}
    scenes = []
    for name, jpeg in image_sets():
        encode_ms, (frame, crop) = timed(lambda j=jpeg: perception_share(j, side, max_bytes), args.n)  # type: ignore[misc]
        scene = SceneInput.build(CAPTION, CONTEXT, frame_jpeg=frame, crop_jpeg=crop)
        scenes.append(scene)
        build_ms, body = timed(lambda s=scene: request_body(s, side, max_bytes), args.n)  # type: ignore[misc]
        with Image.open(io.BytesIO(frame)) as im:
            frame_size = im.size
        rows[name] = {"perception_ms": encode_ms, "frame": f"{frame_size[0]}x{frame_size[1]}",
                      "frame_bytes": len(frame), "crop_bytes": len(crop), "reasoner_ms": build_ms,
                      "request_bytes": len(body)}
        print(f"{name:>22}: perception (decode, crop, encode both) {encode_ms:7.2f} ms; frame {rows[name]['frame']} "
              f"{len(frame) / 1024:6.1f} KiB, crop {len(crop) / 1024:6.1f} KiB; reasoner (check, base64, body) "
              f"{build_ms:6.2f} ms; request {len(body) / 1024:6.1f} KiB")
    whole = asyncio.run(assessments(scenes, args.n, settings))
    print(f"one vlm assessment, model answering at once: {whole['with_images_median_ms']:.2f} ms with both images, "
          f"{whole['text_only_median_ms']:.2f} ms text only")
    print(json.dumps({"benchmark": "vision", "max_side": side, "max_bytes": max_bytes, "images": rows, **whole}))
    return 0
