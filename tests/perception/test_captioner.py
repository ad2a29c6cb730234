"""Captioner: loads once, captions in order with bounded length, and degrades with a sentence."""

from __future__ import annotations

import time
from pathlib import Path

import pytest
import torch

from services.perception.captioner import Captioner, CaptionerState, looks_like_path, resolve_device
from tests.perception.conftest import noise_image, sample

READY = ("sayso_model_ready", {"model": "captioner"})


def test_loads_from_a_local_directory_and_reports_ready(tiny_captioner_dir: Path) -> None:
    captioner = Captioner(str(tiny_captioner_dir), device="cpu")
    assert captioner.state is CaptionerState.LOADING
    assert "loading" in (captioner.problem() or "")
    assert sample(*READY) == 0
    captioner.load()
    assert captioner.ready and captioner.problem() is None
    assert sample(*READY) == 1
    assert captioner.wait(0) is True


def test_one_caption_per_image_in_order(tiny_captioner: Captioner) -> None:
    images = [noise_image(seed) for seed in (11, 12, 13, 14)]
    together = tiny_captioner(images)
    alone = [tiny_captioner([im])[0] for im in images]
    assert together == alone
    assert tiny_captioner([]) == []


def test_caption_length_is_bounded(tiny_captioner_dir: Path) -> None:
    captioner = Captioner(str(tiny_captioner_dir), device="cpu", max_new_tokens=3)
    captioner.load()
    captions = captioner([noise_image(seed) for seed in range(5)])
    assert all(1 <= len(c.split()) <= 3 for c in captions)


def test_missing_path_fails_with_a_sentence_that_says_how_to_fix_it() -> None:
    captioner = Captioner("/nonexistent/blip", device="cpu")
    captioner.load()
    assert captioner.state is CaptionerState.FAILED
    problem = captioner.problem() or ""
    assert "not found at /nonexistent/blip" in problem
    assert "SAYSO_CAPTIONER" in problem and "sayso models tiny" in problem
    assert sample(*READY) == 0
    with pytest.raises(RuntimeError, match="not found"):
        captioner([noise_image(0)])


def test_incomplete_directory_names_the_missing_files(tmp_path: Path, tiny_captioner_dir: Path) -> None:
    (tmp_path / "config.json").write_text((tiny_captioner_dir / "config.json").read_text())
    captioner = Captioner(str(tmp_path), device="cpu")
    captioner.load()
    problem = captioner.problem() or ""
    assert captioner.state is CaptionerState.FAILED
    assert "weights (model.safetensors)" in problem and "tokenizer" in problem
    assert "config.json," not in problem  # it is there, so it is not listed


def test_corrupt_weights_fail_without_raising(tmp_path: Path, tiny_captioner_dir: Path) -> None:
    for f in tiny_captioner_dir.iterdir():
        (tmp_path / f.name).write_bytes(f.read_bytes())
    (tmp_path / "model.safetensors").write_bytes(b"not safetensors")
    captioner = Captioner(str(tmp_path), device="cpu")
    captioner.load()
    assert captioner.state is CaptionerState.FAILED
    assert f"captioner at {tmp_path} could not be loaded" in (captioner.problem() or "")


def test_hub_id_offline_fails_fast_without_a_download(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HF_HUB_OFFLINE", "1")
    captioner = Captioner("sayso-tests/no-such-blip", device="cpu")
    started = time.monotonic()
    captioner.load()
    assert time.monotonic() - started < 10  # a hub attempt would hang ≈ 24 s
    problem = captioner.problem() or ""
    assert "not in the local Hugging Face cache and HF_HUB_OFFLINE is set" in problem
    assert "sayso models tiny" in problem


def test_paths_and_hub_ids_are_told_apart() -> None:
    assert not looks_like_path("Salesforce/blip-image-captioning-base")
    assert not looks_like_path("blip")
    for path in ("/models/blip", "./blip", "../x/blip", "~/blip", "models/blip/base"):
        assert looks_like_path(path), path


def test_device_selection() -> None:
    assert resolve_device("cpu") == ("cpu", None)
    assert resolve_device("auto") == ("cuda" if torch.cuda.is_available() else "cpu", None)
    if not torch.cuda.is_available():
        device, warning = resolve_device("cuda")
        assert device == "cpu" and warning is not None and "SAYSO_DEVICE=cuda" in warning


def test_a_device_that_refuses_the_weights_is_named_with_the_fix(tiny_captioner_dir: Path) -> None:
    captioner = Captioner(str(tiny_captioner_dir), device="no-such-device")
    captioner.load()
    assert captioner.state is CaptionerState.FAILED
    problem = captioner.problem() or ""
    assert "could not be placed on no-such-device" in problem and "SAYSO_DEVICE=cpu" in problem


def test_a_slow_hub_lookup_says_how_to_go_offline(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("HF_HUB_OFFLINE", raising=False)
    captioner = Captioner("Salesforce/blip-image-captioning-base", device="cpu")
    captioner.loading_since = 1000.0  # load() began (in its thread) at t = 1000 s
    assert "still loading;" in (captioner.problem(now=1003.0) or "")
    slow = captioner.problem(now=1042.0) or ""
    assert "still loading after 42 s, trying the Hugging Face hub" in slow
    assert "HF_HUB_OFFLINE=1" in slow and "sayso models tiny" in slow
    monkeypatch.setenv("HF_HUB_OFFLINE", "1")  # offline: no hub lookup is running, so no such advice
    assert "Hugging Face hub" not in (captioner.problem(now=1042.0) or "")
