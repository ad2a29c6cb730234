"""BLIP captioning, shaped like a Hugging Face pipeline: preprocess → _forward → postprocess.

The model is loaded once, by `load()`, which the service runs in a background thread at start: a hub
lookup with no network retries for ≈ 24 s, so it never happens on a request path. Loading never
raises: on failure the captioner records one sentence saying what is missing and how to provide it
(`/readyz` shows it) and sets `sayso_model_ready{model="captioner"}` to 0.
"""

from __future__ import annotations

import logging
import threading
import time
import warnings
from collections.abc import Sequence
from enum import StrEnum
from pathlib import Path
from typing import Any

import torch
from PIL import Image

from shared import metrics
from shared.hf import HUB, PULL_HINT, hub_offline, local_files_only, looks_like_path, resolve_source

log = logging.getLogger("sayso.perception.captioner")

TINY_HINT = "`sayso models tiny DIR`, then DIR/captioner"
SLOW_HUB_S = 10.0  # a hub lookup still running after this long is most likely a host without network


class DeviceError(RuntimeError):
    """The weights loaded, but the device would not take them."""


class CaptionerState(StrEnum):
    LOADING = "loading"
    READY = "ready"
    FAILED = "failed"


def native_bf16() -> bool:
    """The CPU computes bf16 in hardware (AVX512-BF16 or AMX); elsewhere bf16 is emulated and slow."""
    cpu = torch.cpu
    return bool(getattr(cpu, "_is_avx512_bf16_supported", lambda: False)()
                or getattr(cpu, "_is_amx_tile_supported", lambda: False)())


class Bf16Vision(torch.nn.Module):
    """BLIP's vision encoder in bf16 behind an fp32 face: pixels in, fp32 hidden states out. Its
    577-token attention and MLPs are large matrix products, which AMX / AVX512-BF16 run ≈ 2× faster
    than fp32 and faster than dynamic int8 (whose activations are re-quantised on every call)."""

    def __init__(self, vision: Any) -> None:
        super().__init__()
        self.vision = vision.to(torch.bfloat16)
        self.config = vision.config

    def forward(self, pixel_values: torch.Tensor, **kwargs: Any) -> Any:
        out = self.vision(pixel_values=pixel_values.to(torch.bfloat16), **kwargs)
        for name in ("last_hidden_state", "pooler_output"):
            if getattr(out, name, None) is not None:
                setattr(out, name, getattr(out, name).float())
        return out


def quantize(model: Any, mode: str) -> tuple[Any, str]:
    """BLIP for a CPU: `int8` (every linear layer int8), `int8-bf16` (the decoder int8, the vision
    encoder bf16 where the CPU has native bf16, else int8 too) or `none`. Returns (model, what was done)."""
    if mode == "none":
        return model, "none"
    if mode == "int8-bf16" and native_bf16():
        model.text_decoder = quantize_int8(model.text_decoder)
        model.vision_model = Bf16Vision(model.vision_model)
        return model, "int8-bf16"
    return quantize_int8(model), "int8"


def quantize_int8(model: Any) -> Any:
    """Dynamic int8 quantisation of every `nn.Linear` (weights int8, activations quantised per batch):
    on a CPU BLIP-base's vision encoder and decoder are matrix products over these layers, and the
    decoder is bound by reading its weights once per token, which int8 makes 4× smaller. Measured in
    docs/perception.md (speed, and token agreement with fp32)."""
    from torch.ao.quantization import quantize_dynamic

    with warnings.catch_warnings():  # torch points eager-mode users to torchao; the API still works
        warnings.simplefilter("ignore")
        return quantize_dynamic(model, {torch.nn.Linear}, dtype=torch.qint8)


def resolve_device(requested: str) -> tuple[str, str | None]:
    """(device, warning): `auto` picks CUDA when torch sees a GPU, else the CPU."""
    has_cuda = torch.cuda.is_available()
    if requested == "cuda" and not has_cuda:
        return "cpu", "SAYSO_DEVICE=cuda but torch sees no CUDA device; captioning on the CPU instead"
    if requested == "auto":
        return ("cuda" if has_cuda else "cpu"), None
    return requested, None


def missing_files(directory: Path) -> list[str]:
    """What a BLIP directory written by `save_pretrained` has and this one lacks."""
    wanted = {
        "config.json": ("config.json",),
        "weights (model.safetensors)": ("model.safetensors", "model.safetensors.index.json", "pytorch_model.bin"),
        "image processor (processor_config.json)": ("processor_config.json", "preprocessor_config.json"),
        "tokenizer (tokenizer.json or vocab.txt)": ("tokenizer.json", "vocab.txt"),
    }
    return [what for what, names in wanted.items() if not any((directory / n).exists() for n in names)]


def set_torch_threads(threads: int) -> None:
    """Torch's intra-op threads for the calling thread's parallel regions (OpenMP keeps this per
    thread), so BLIP's worker thread can use fewer cores than Grad-CAM or the embedder beside it.
    0 keeps torch's default. On a busy 2-core host one thread often beats two."""
    if threads > 0:
        torch.set_num_threads(threads)


def _short(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    return text[:160]


class Captioner:
    """Captions PIL images with a BLIP captioning model; thread-compatible, not thread-safe
    (the batcher calls it from one worker thread)."""

    def __init__(
        self, source: str, *, device: str = "auto", max_new_tokens: int = 30, quantize: str = "none",
        models_dir: Path | None = None,
    ) -> None:
        self.configured = source
        self.source = resolve_source(source, models_dir)  # a pulled copy in SAYSO_MODELS_DIR wins
        self.quantize = quantize  # CPU only: "int8", "int8-bf16" or "none" (after load: what was applied)
        self.requested_device = device
        self.device = "cpu"
        self.device_warning: str | None = None
        self.max_new_tokens = max_new_tokens
        self.min_new_tokens = 1
        self.state = CaptionerState.LOADING
        self.loading_since: float | None = None  # time.monotonic() when load() began
        self.error: str | None = None
        self.model: Any = None
        self.processor: Any = None
        self._suppress: list[int] = []
        self._loaded = threading.Event()
        metrics.MODEL_READY.labels(model="captioner").set(0)

    @classmethod
    def from_loaded(
        cls, model: Any, processor: Any, *, device: str = "cpu", max_new_tokens: int = 30, source: str = "memory"
    ) -> Captioner:
        """Wrap a model already in memory (the benchmark builds BLIP-base without writing it out)."""
        captioner = cls(source, device=device, max_new_tokens=max_new_tokens)
        captioner._adopt(model, processor)
        return captioner

    # -- loading ------------------------------------------------------------------------------------

    @property
    def ready(self) -> bool:
        return self.state is CaptionerState.READY

    def wait(self, timeout: float | None = None) -> bool:
        """Block until loading has finished (either way); True when it has."""
        return self._loaded.wait(timeout)

    def load(self) -> None:
        """Load processor and model once; never raises (the outcome is in `state` and `error`)."""
        if self._loaded.is_set():
            return
        self.loading_since = time.monotonic()
        try:
            self._load()
        except Exception as exc:
            self.error = self._explain(exc)
            self.state = CaptionerState.FAILED
            metrics.MODEL_READY.labels(model="captioner").set(0)
            log.warning("%s", self.error)
        finally:
            self._loaded.set()

    def _load(self) -> None:
        from transformers import BlipForConditionalGeneration, BlipProcessor

        from shared.hf import MODEL_LOAD_LOCK

        local = Path(self.source).expanduser()
        if not local.exists() and looks_like_path(self.source):
            raise FileNotFoundError(self.source)
        if local.is_dir() and (missing := missing_files(local)):
            raise FileNotFoundError(f"{local} lacks {', '.join(missing)}")
        where = str(local) if local.exists() else self.source
        self.device, self.device_warning = resolve_device(self.requested_device)
        # fp16 halves memory and time on a GPU; CPUs stay in fp32 (fp16 matmuls are slow there).
        dtype = torch.float16 if self.device == "cuda" else torch.float32
        offline = local_files_only(self.source)  # a local dir, HF_HUB_OFFLINE, or the hub probe failed
        with MODEL_LOAD_LOCK:  # transformers' meta-device init is process-global (see shared/hf.py)
            processor = BlipProcessor.from_pretrained(where, local_files_only=offline)
            model: Any = BlipForConditionalGeneration.from_pretrained(where, local_files_only=offline, dtype=dtype)
        try:
            model = model.to(self.device)
        except Exception as exc:  # e.g. CUDA out of memory: not a missing-weights problem
            raise DeviceError(f"{type(exc).__name__}: {_short(exc)}") from exc
        if self.device == "cpu":
            model, self.quantize = quantize(model.eval(), self.quantize)
        self._adopt(model, processor)
        log.info("captioner %s loaded on %s (quantisation: %s)", self.configured, self.device,
                 self.quantize if self.device == "cpu" else "none")

    def _adopt(self, model: Any, processor: Any) -> None:
        self.model = model.eval()
        self.processor = processor
        tokenizer = processor.tokenizer
        # A caption must be words: never let the decoder spend a step on [PAD], [CLS], [DEC] ...
        self._suppress = [i for i in tokenizer.all_special_ids if i != tokenizer.sep_token_id]
        self.state = CaptionerState.READY
        self.error = None
        self._loaded.set()
        metrics.MODEL_READY.labels(model="captioner").set(1)

    def _explain(self, exc: BaseException) -> str:
        fix = f"set SAYSO_CAPTIONER to a local BLIP directory (e.g. from {TINY_HINT})"
        if isinstance(exc, DeviceError):
            return (
                f"captioner {self.source} loaded but could not be placed on {self.device} ({exc}): "
                "free the device or set SAYSO_DEVICE=cpu"
            )
        if isinstance(exc, FileNotFoundError) and Path(self.source).expanduser().is_dir():
            return f"captioner directory {exc}: {fix}"
        if isinstance(exc, FileNotFoundError) and looks_like_path(self.source):
            return f"captioner weights not found at {self.source}: {fix}, or to a Hugging Face id with hub access"
        if Path(self.source).expanduser().exists():
            return (
                f"captioner at {self.source} could not be loaded ({_short(exc)}): it must hold a BLIP "
                f"config.json, weights and processor files; {fix}"
            )
        if hub_offline():
            return (
                f"captioner {self.source!r} is not in the local Hugging Face cache and HF_HUB_OFFLINE is set: "
                f"to get it {PULL_HINT}; or {fix}"
            )
        if HUB.reason is not None:  # the start-up probe found no hub: loaded from local files only
            return (
                f"captioner {self.source!r} is not on this machine and {HUB.reason}: to get it {PULL_HINT}; "
                f"or {fix}"
            )
        return (
            f"captioner {self.source!r} could not be fetched from the Hugging Face hub ({_short(exc)}): "
            f"allow hub access, or {fix}"
        )

    def problem(self, now: float | None = None) -> str | None:
        """A sentence for /readyz, or None when captioning works as configured."""
        if self.state is CaptionerState.LOADING:
            waited = (now or time.monotonic()) - self.loading_since if self.loading_since is not None else 0.0
            if waited > SLOW_HUB_S and not Path(self.source).expanduser().exists() and not hub_offline():
                return (
                    f"captioner {self.source} is still loading after {waited:.0f} s, trying the Hugging Face hub "
                    "(without network it retries for minutes): on an offline host set HF_HUB_OFFLINE=1 and "
                    f"SAYSO_CAPTIONER to a local BLIP directory (e.g. from {TINY_HINT}); "
                    "observations with a client caption flow meanwhile"
                )
            return f"captioner {self.source} is still loading; observations with a client caption flow meanwhile"
        if self.state is CaptionerState.FAILED:
            return self.error
        return self.device_warning

    # -- the pipeline -------------------------------------------------------------------------------

    def preprocess(self, images: Sequence[Image.Image]) -> dict[str, torch.Tensor]:
        inputs = self.processor(images=[im.convert("RGB") for im in images], return_tensors="pt")
        dtype = torch.float16 if self.device == "cuda" else torch.float32  # a bf16 encoder casts for itself
        return {"pixel_values": inputs["pixel_values"].to(self.device, dtype=dtype)}

    def _forward(self, inputs: dict[str, torch.Tensor]) -> torch.Tensor:
        with torch.inference_mode():
            ids: torch.Tensor = self.model.generate(
                **inputs,
                max_new_tokens=self.max_new_tokens,
                min_new_tokens=self.min_new_tokens,
                suppress_tokens=self._suppress,
                do_sample=False,
                num_beams=1,
            )
        return ids

    def postprocess(self, ids: torch.Tensor) -> list[str]:
        texts = self.processor.batch_decode(ids, skip_special_tokens=True)
        return [" ".join(t.split()) for t in texts]

    def __call__(self, images: Sequence[Image.Image]) -> list[str]:
        """One forward pass for the whole list; one caption per image, in order."""
        if not self.ready:
            raise RuntimeError(self.problem() or "captioner not ready")
        if not images:
            return []
        return self.postprocess(self._forward(self.preprocess(images)))
