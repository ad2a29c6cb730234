"""`sayso bench perception`: BLIP-base captioning time, unbatched and at batch 4 and 8, and memory.

The model is BLIP-base built locally with random weights (transformers' default `BlipConfig` is
BLIP-base, 384 px, 12+12 layers): the same FLOPs as `Salesforce/blip-image-captioning-base`
without a download. Every caption is forced to exactly `--tokens` tokens, so random weights cost
what real ones do. It runs through the service's own `Captioner` (preprocess → _forward →
postprocess) on 640×480 frames.

Memory is measured twice: this process's peak RSS, and (unless --quick or --no-service) that of
a real `sayso serve perception` process that loads the same BLIP-base from disk with
`from_pretrained` and captions 8 observations (frame + crop each) sent over zenoh: the service's
own peak RSS (VmHWM). Last stdout line: one JSON object of the figures.
"""

from __future__ import annotations

import argparse
import asyncio
import io
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any, cast

import numpy as np
import torch
from PIL import Image

from services.perception.captioner import Captioner, quantize, resolve_device, set_torch_threads
from services.perception.tiny import random_blip
from shared.procs import free_port, stop_process

SIZES = (1, 4, 8)
SERVICE_OBSERVATIONS = 8


def rss_mb() -> float:
    """Current resident set size (Linux /proc), in MB."""
    try:
        with open("/proc/self/statm") as f:
            pages = int(f.read().split()[1])
        return pages * os.sysconf("SC_PAGE_SIZE") / 2**20
    except OSError:
        return float("nan")


def peak_rss_mb() -> float:
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak / 2**20 if platform.system() == "Darwin" else peak / 1024  # bytes on macOS, KiB on Linux


def frames(n: int, seed: int = 0) -> list[Image.Image]:
    rng = np.random.default_rng(seed)
    return [Image.fromarray(rng.integers(0, 256, (480, 640, 3), dtype=np.uint8)) for _ in range(n)]


def timed(captioner: Captioner, images: list[Image.Image]) -> tuple[float, float]:
    """(wall seconds, CPU seconds of this process) for one call: one forward pass."""
    started, cpu_started = time.perf_counter(), time.process_time()
    captions = captioner(images)
    elapsed, cpu = time.perf_counter() - started, time.process_time() - cpu_started
    if len(captions) != len(images) or not all(captions):
        raise RuntimeError("every image must get a caption")
    return elapsed, cpu


def size_ratio(figures: dict[str, object], size: int, per_caption: float) -> float:
    """Throughput at `size` over unbatched throughput."""
    return float(str(figures[f"batch{size}_images_per_s"])) * per_caption


def main(argv: list[str]) -> int:
    if argv[:1] == ["--variant-worker"]:  # compare_int8's child process: MODE SIZE TOKENS ROUNDS DIR
        return variant_worker(argv[1], argv[2], int(argv[3]), int(argv[4]), argv[5])
    parser = argparse.ArgumentParser(prog="sayso bench perception", description=__doc__.splitlines()[0])
    parser.add_argument("--size", choices=("base", "tiny"), default="base", help="BLIP-base (default) or tiny")
    parser.add_argument("--tokens", type=int, default=20, help="caption length in tokens (forced)")
    parser.add_argument("--repeats", type=int, default=2,
                        help="rounds; each times 4 unbatched captions, a batch of 4 and a batch of 8")
    parser.add_argument("--quick", action="store_true", help="one round of 2 unbatched, a batch of 4 and of 8")
    parser.add_argument("--device", choices=("auto", "cpu", "cuda"), default="auto")
    parser.add_argument("--threads", type=int, default=0, help="torch threads (SAYSO_CAPTION_THREADS); 0: default")
    parser.add_argument("--service", action=argparse.BooleanOptionalAction, default=None,
                        help="also measure a `sayso serve perception` process (default: on, off with --quick)")
    parser.add_argument("--quantize", choices=("int8-bf16", "int8", "none"), default="int8-bf16",
                        help="the captioner timed for the batch figures (SAYSO_CAPTION_QUANTIZE; default int8-bf16)")
    parser.add_argument("--compare", action=argparse.BooleanOptionalAction, default=True,
                        help="time fp32 against int8 for the first caption (frame alone; frame + crop in one "
                             "pass) and measure their token agreement (default: on)")
    args = parser.parse_args(argv)
    if args.tokens < 1 or args.repeats < 1:
        parser.error("--tokens and --repeats must be at least 1")
    singles_per_round = 2 if args.quick else 4
    rounds = 1 if args.quick else args.repeats

    device, warning = resolve_device(args.device)
    set_torch_threads(args.threads)
    load_start = os.getloadavg()[0]  # other work on the machine skews CPU timings: say how much
    rss_start = rss_mb()
    built = time.perf_counter()
    built_model, processor = random_blip(args.size)
    dtype = torch.float16 if device == "cuda" else torch.float32
    model: Any = cast(Any, built_model).to(device=device, dtype=dtype)
    build_s = time.perf_counter() - built
    params_m = sum(p.numel() for p in model.parameters()) / 1e6
    rss_loaded = rss_mb()
    print(f"BLIP-{args.size}: {params_m:.0f} M parameters on {device} ({torch.get_num_threads()} threads), "
          f"built in {build_s:.1f} s; RSS {rss_start:.0f} → {rss_loaded:.0f} MB" + (f"; {warning}" if warning else ""))
    figures: dict[str, object] = {}
    if args.compare and device == "cpu":
        figures.update(compare_int8(args.size, args.tokens, rounds=1 if args.quick else 3))
    # Quantised in place: the comparison above ran in processes of its own, so fp32 need not stay.
    timed_model, applied = quantize(model, args.quantize) if device == "cpu" else (model, "none")
    captioner = Captioner.from_loaded(timed_model, processor, device=device, max_new_tokens=args.tokens)
    captioner.min_new_tokens = args.tokens  # exactly N tokens per caption, whatever the weights say

    # Warm-up, once per batch shape: the first call at a new shape pays for allocations and kernel
    # selection (seconds on a CPU), which a long-running service pays once, not per caption.
    warmup_s = {size: round(timed(captioner, frames(size, seed=90 + size))[0], 3) for size in SIZES}
    print(f"warm-up (first call per batch size, not counted): {warmup_s}")

    # Rounds interleave the sizes, so load from other work on the machine hits all of them alike;
    # each figure is the median over rounds.
    wall: dict[int, list[float]] = {size: [] for size in SIZES}
    cpu: dict[int, list[float]] = {size: [] for size in SIZES}
    for r in range(rounds):
        for size in SIZES:
            for i in range(singles_per_round if size == 1 else 1):
                w, c = timed(captioner, frames(size, seed=1000 * r + 100 * size + i))
                wall[size].append(w)
                cpu[size].append(c)
    figures.update({
        "model": f"blip-{args.size}",
        "device": device,
        "quantize": applied,
        "threads": torch.get_num_threads(),
        "tokens": args.tokens,
        "params_m": round(params_m, 1),
        "rounds": rounds,
    })
    per_caption = statistics.median(wall[1])
    figures["seconds_per_caption_unbatched"] = round(per_caption, 4)
    figures["unbatched_images_per_s"] = round(1 / per_caption, 3)
    figures["cpu_seconds_per_caption_unbatched"] = round(statistics.median(cpu[1]), 4)
    print(f"unbatched: {per_caption:.3f} s per {args.tokens}-token caption "
          f"({1 / per_caption:.2f} images/s, median of {len(wall[1])})")
    for size in SIZES[1:]:
        batch_s = statistics.median(wall[size])
        figures[f"batch{size}_s"] = round(batch_s, 4)
        figures[f"batch{size}_seconds_per_caption"] = round(batch_s / size, 4)
        figures[f"batch{size}_images_per_s"] = round(size / batch_s, 3)
        figures[f"batch{size}_cpu_seconds_per_caption"] = round(statistics.median(cpu[size]) / size, 4)
        print(f"batch {size}: {batch_s:.3f} s per batch, {batch_s / size:.3f} s per caption "
              f"({size / batch_s:.2f} images/s, median of {len(wall[size])})")
    figures["throughput_ratio"] = round(size_ratio(figures, 8, per_caption), 3)
    figures["throughput_ratio_batch4"] = round(size_ratio(figures, 4, per_caption), 3)
    figures["rss_loaded_mb"] = round(rss_loaded, 1)
    figures["peak_rss_mb"] = round(peak_rss_mb(), 1)
    figures["peak_rss_target_mb"] = 2560
    if args.service if args.service is not None else not args.quick:
        del captioner, model, built_model, timed_model  # the service process loads its own copy
        figures.update(measure_service(args.size, args.tokens, args.device, args.threads, quantize=args.quantize))
        print(f"sayso serve perception with BLIP-{args.size}: peak RSS {figures['service_peak_rss_mb']} MB, "
              f"{SERVICE_OBSERVATIONS} observations in {figures['service_seconds']} s "
              f"(median caption_s {figures['service_median_caption_s']})")
    figures["load_avg_start"] = round(load_start, 2)
    figures["load_avg_end"] = round(os.getloadavg()[0], 2)
    figures["cpus"] = os.cpu_count()
    print(f"batch-8 / unbatched throughput: {figures['throughput_ratio']}x; "
          f"peak RSS {figures['peak_rss_mb']} MB (target ≤ 2560 MB)")
    print(json.dumps(figures), flush=True)
    return 0


def compare_int8(size: str, tokens: int, rounds: int) -> dict[str, object]:
    """fp32 against dynamic int8 (every linear layer) and int8-bf16 (decoder int8, vision encoder bf16
    where the CPU has it natively): the first caption's time (the frame alone, and frame + crop in one
    pass) and how far each agrees with fp32. Each variant runs in a fresh process of its own (the same
    seeded random BLIP), one after another: measured in one process, three 224 M-parameter models and
    their kernels disturbed each other's timings several-fold here.

    With random weights only token agreement can be measured (there is no caption quality to score),
    and it is a harsh measure: random logits are nearly flat, so a small numeric change flips a near-tie.
    Reported: the free-running agreement (each model decodes its own tokens, so one early flip changes
    every later token), the teacher-forced one (given fp32's tokens, does the variant pick the same next
    token?), the logits' cosine similarity, the fp32 top-1 margin that says how near the ties are, and
    whether a frame's caption changes with its batch-mates (dynamic int8 scales activations per batch)."""
    out: dict[str, object] = {}
    with tempfile.TemporaryDirectory(prefix="sayso-bench-quant-") as tmp:
        for mode in ("none", "int8", "int8-bf16"):
            done = subprocess.run(
                [sys.executable, "-m", "services.perception.bench", "--variant-worker", mode, size, str(tokens),
                 str(rounds), tmp], capture_output=True, text=True, timeout=900)
            if done.returncode != 0:
                raise RuntimeError(f"variant {mode} failed: {done.stderr[-2000:]}")
            figures = json.loads(done.stdout.strip().splitlines()[-1])
            if figures.pop("applied") != mode:
                continue  # int8-bf16 without native bf16 is int8: nothing new to time
            name = "fp32" if mode == "none" else mode.replace("-", "_")
            out.update({k.replace("variant", name): v for k, v in figures.items()})
    for name in ("int8", "int8_bf16"):
        if f"{name}_frame_s" not in out:
            continue
        frame_s = float(str(out[f"{name}_frame_s"]))
        out[f"{name}_frame_speedup"] = round(float(str(out["fp32_frame_s"])) / frame_s, 3)
        print(f"{name}: first caption {frame_s} s (fp32 {out['fp32_frame_s']} s, {out[f'{name}_frame_speedup']}x); "
              f"frame + crop in one pass {out[f'{name}_frame_and_crop_s']} s (fp32 {out['fp32_frame_and_crop_s']} s); "
              f"token agreement with fp32 (random weights): free-running {out[f'{name}_token_agreement']}, "
              f"teacher-forced {out[f'{name}_teacher_forced_agreement']}, logit cosine {out[f'{name}_logit_cosine']}; "
              f"alone vs in a batch of 8: {out[f'{name}_alone_vs_batched_token_agreement']}")
    print(f"fp32 top-1 logit margin, median over steps: {out.get('fp32_top1_margin_median')} (random weights: "
          "near-ties, which any rounding flips)")
    return out


def variant_worker(mode: str, size: str, tokens: int, rounds: int, shared_dir: str) -> int:
    """One variant in this process: timings, then agreement against fp32's saved tokens and logits."""
    model, processor = random_blip(size)  # type: ignore[arg-type]
    model, applied = quantize(model.eval(), mode)
    c = Captioner.from_loaded(model, processor, device="cpu", max_new_tokens=tokens)
    c.min_new_tokens = tokens
    for n in (1, 2):
        timed(c, frames(n, seed=70 + n))  # warm-up per shape
    wall: dict[int, list[float]] = {1: [], 2: []}
    for r in range(rounds):
        for n in (1, 2):
            wall[n].append(timed(c, frames(n, seed=300 + 10 * r + n))[0])
    figures: dict[str, object] = {"applied": applied, "variant_frame_s": round(statistics.median(wall[1]), 4),
                                  "variant_frame_and_crop_s": round(statistics.median(wall[2]), 4)}
    images = frames(8, seed=500)
    ids = c._forward(c.preprocess(images))
    saved = Path(shared_dir) / "fp32.pt"
    with torch.inference_mode():
        reference_ids = torch.load(saved) if saved.exists() else ids
        logits = c.model(pixel_values=c.preprocess(images)["pixel_values"], input_ids=reference_ids[:, :-1]).logits
        logits = logits.float()
    if mode == "none":
        torch.save(ids, saved)
        torch.save(logits, Path(shared_dir) / "fp32_logits.pt")
        top2 = logits.topk(2, dim=-1).values
        figures["variant_top1_margin_median"] = round(float((top2[..., 0] - top2[..., 1]).median()), 4)
    else:
        reference_logits = torch.load(Path(shared_dir) / "fp32_logits.pt")
        same = reference_ids[:, 1:] == ids[:, 1:]  # position 0 is BLIP's [DEC] start token
        flips = [int(row.logical_not().nonzero()[0]) if not bool(row.all()) else row.numel() for row in same]
        figures.update({
            "variant_token_agreement": round(float(same.float().mean()), 4),
            "variant_first_divergence_median": statistics.median(flips),
            "variant_teacher_forced_agreement": round(float((logits.argmax(-1) == reference_logits.argmax(-1))
                                                            .float().mean()), 4),
            "variant_logit_cosine": round(float(torch.nn.functional.cosine_similarity(
                logits, reference_logits, dim=-1).mean()), 5),
        })
    alone = torch.cat([c._forward(c.preprocess([im])) for im in images])
    figures["variant_alone_vs_batched_token_agreement"] = round(float((alone[:, 1:] == ids[:, 1:]).float().mean()), 4)
    figures["agreement_images"] = len(images)
    print(json.dumps(figures), flush=True)
    return 0


def _vm_hwm_mb(pid: int) -> float:
    """A process's peak resident set size (VmHWM), in MB."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024
    return float("nan")


def measure_service(
    size: str, tokens: int, device: str, threads: int = 0, timeout_s: float = 420.0, quantize: str = "int8"
) -> dict[str, object]:
    """Peak RSS of a real `sayso serve perception` process captioning over zenoh."""
    import logging

    import httpx

    logging.getLogger("httpx").setLevel(logging.WARNING)  # not one line per status poll

    with tempfile.TemporaryDirectory(prefix="sayso-bench-blip-") as tmp:
        model, processor = random_blip(size)  # type: ignore[arg-type]
        model.save_pretrained(tmp)
        processor.save_pretrained(tmp)
        del model
        endpoint, http_port = f"tcp/127.0.0.1:{free_port()}", free_port()
        env = {k: v for k, v in os.environ.items() if not k.startswith("SAYSO_")}
        env.update({"SAYSO_CAPTIONER": tmp, "SAYSO_DEVICE": device, "SAYSO_CAPTION_MAX_TOKENS": str(tokens),
                    "SAYSO_CAPTION_THREADS": str(threads), "SAYSO_CAPTION_QUANTIZE": quantize,
                    "SAYSO_ZENOH_MODE": "peer", "SAYSO_ZENOH_LISTEN": endpoint, "HF_HUB_OFFLINE": "1",
                    "SAYSO_LOG_LEVEL": "WARNING"})
        proc = subprocess.Popen(
            [sys.executable, "-m", "services.cli", "serve", "perception", "--host", "127.0.0.1",
             "--port", str(http_port)],
            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )
        try:
            deadline = time.monotonic() + timeout_s
            state = "starting"
            while state != "ready":
                if proc.poll() is not None or time.monotonic() > deadline:
                    raise RuntimeError(f"sayso serve perception did not load the model (state {state})")
                try:
                    status = httpx.get(f"http://127.0.0.1:{http_port}/v1/perception/status", timeout=2).json()
                    state = status["captioner"]["state"]
                    if state == "failed":
                        raise RuntimeError(status["captioner"]["problem"])
                except httpx.HTTPError:
                    pass
                time.sleep(0.2)
            loaded_mb = _vm_hwm_mb(proc.pid)
            elapsed, caption_s = asyncio.run(_drive_service(endpoint, deadline))
            return {
                "service_loaded_rss_mb": round(loaded_mb, 1),
                "service_peak_rss_mb": round(_vm_hwm_mb(proc.pid), 1),
                "service_seconds": round(elapsed, 3),
                "service_median_caption_s": round(statistics.median(caption_s), 3),
            }
        finally:
            stop_process(proc)


async def _drive_service(endpoint: str, deadline: float) -> tuple[float, list[float]]:
    """Send observations (frame + salient box) and wait for every scene; (seconds, caption_s list)."""
    from shared.bus import Bus, BusConfig
    from shared.contracts import Box, Context, HeatmapSummary, Observation, Scene
    from shared.keys import Topic, all_robots, key

    bus = Bus(BusConfig(mode="peer", connect=[endpoint]))
    scenes: asyncio.Queue[Scene] = asyncio.Queue()

    async def on_scene(scene: Scene, _key: str) -> None:
        await scenes.put(scene)

    bus.serve(all_robots(Topic.SCENE), Scene, on_scene)
    await bus.connect()
    try:
        observations = []
        for i, image in enumerate(frames(SERVICE_OBSERVATIONS, seed=7)):
            buf = io.BytesIO()
            image.save(buf, "JPEG", quality=90)
            summary = HeatmapSummary(peak="centre", salient_share=0.2, box=Box(x0=0.3, y0=0.3, x1=0.7, y1=0.7))
            observations.append(Observation(
                robot_id=f"bench{i % 4}", context=Context(location_type="corridor", zone="z1"),
                image=buf.getvalue(), heatmap_summary=summary,
            ))
        started = time.perf_counter()
        remaining = deadline - time.monotonic()
        await asyncio.gather(*(bus.deliver(key(o.robot_id, Topic.OBSERVATION), o, deadline_s=remaining)
                               for o in observations))
        got = [await asyncio.wait_for(scenes.get(), deadline - time.monotonic()) for _ in observations]
        return time.perf_counter() - started, [s.latency.caption_s or 0.0 for s in got]
    finally:
        await bus.close()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
