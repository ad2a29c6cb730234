"""The tiny BLIP that `sayso models tiny` writes loads with the same from_pretrained code as real weights."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from transformers import BlipForConditionalGeneration, BlipProcessor

from services.perception.captioner import Captioner
from services.perception.tiny import DECODER_START, random_blip
from tests.perception.conftest import noise_image


def test_directory_holds_a_complete_hugging_face_blip(tiny_captioner_dir: Path) -> None:
    names = {p.name for p in tiny_captioner_dir.iterdir()}
    assert {"config.json", "model.safetensors", "processor_config.json", "tokenizer.json"} <= names
    config = json.loads((tiny_captioner_dir / "config.json").read_text())
    assert config["architectures"] == ["BlipForConditionalGeneration"]
    assert (tiny_captioner_dir / "model.safetensors").stat().st_size < 5_000_000


def test_processor_uses_pil_images_and_a_working_tokenizer(tiny_captioner_dir: Path) -> None:
    processor = BlipProcessor.from_pretrained(tiny_captioner_dir)
    # The torchvision image processor cannot run here; the PIL one must be what loads.
    assert type(processor.image_processor).__name__ == "BlipImageProcessorPil"
    tok = processor.tokenizer
    encoded = tok("A person lying on the floor near a knife")["input_ids"]
    assert tok.unk_token_id not in encoded
    assert tok.decode(encoded, skip_special_tokens=True) == "a person lying on the floor near a knife"
    assert tok.bos_token == DECODER_START


def test_model_config_matches_the_tokenizer(tiny_captioner_dir: Path) -> None:
    processor = BlipProcessor.from_pretrained(tiny_captioner_dir)
    model: Any = BlipForConditionalGeneration.from_pretrained(tiny_captioner_dir)
    text = model.config.text_config
    tok = processor.tokenizer
    assert text.vocab_size == len(tok.get_vocab())
    assert (text.bos_token_id, text.sep_token_id, text.pad_token_id) == (
        tok.bos_token_id, tok.sep_token_id, tok.pad_token_id,
    )
    pixels = processor(images=[noise_image(0)], return_tensors="pt")["pixel_values"]
    assert tuple(pixels.shape[-2:]) == (model.config.vision_config.image_size,) * 2


def test_random_captions_are_words_and_depend_on_the_image(tiny_captioner: Captioner) -> None:
    captions = tiny_captioner([noise_image(seed) for seed in range(6)])
    assert all(c and c.strip() == c for c in captions)
    assert all("[" not in c for c in captions)  # no special tokens leak into text
    assert len(set(captions)) >= 3  # the image steers the decoder, even with random weights


def test_base_size_builder_is_blip_base() -> None:
    built, processor = random_blip("base")
    model: Any = built
    params = sum(p.numel() for p in model.parameters())
    assert 200e6 < params < 300e6  # BLIP-base captioning: ViT-B/16 + BERT-base decoder, ≈ 247 M
    assert model.config.vision_config.image_size == 384
    assert processor.image_processor.size == {"height": 384, "width": 384}
    assert model.config.text_config.vocab_size == len(processor.tokenizer.get_vocab()) == 30524


def test_sayso_models_tiny_writes_a_captioner_the_service_loads(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from services.cli import main

    assert main(["models", "tiny", str(tmp_path)]) == 0
    assert "SAYSO_CAPTIONER" in capsys.readouterr().out
    captioner = Captioner(str(tmp_path / "captioner"), device="cpu", max_new_tokens=5)
    captioner.load()
    assert captioner.ready, captioner.problem()
    assert all(captioner([noise_image(1), noise_image(2)]))
