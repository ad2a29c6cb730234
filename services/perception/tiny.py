"""Random-weight BLIP captioners built locally, in Hugging Face format.

`write_tiny_captioner(DIR)` is what `sayso models tiny DIR` writes to `DIR/captioner`: a BLIP a few
hundred kilobytes large, with a working WordPiece tokenizer and the PIL image processor, saved with
`save_pretrained` so the service loads it with exactly the `from_pretrained` code it uses for
`Salesforce/blip-image-captioning-base`. Its captions are English words in random order.

`random_blip(size="base")` builds the same architecture at BLIP-base size (transformers' default
`BlipConfig` is BLIP-base) for the benchmark: the same FLOPs as the paper's model, no download.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import torch
from transformers import (
    BertTokenizer,
    BlipConfig,
    BlipForConditionalGeneration,
    BlipImageProcessorPil,
    BlipProcessor,
)

# BERT's special tokens, plus BLIP's decoder start token [DEC] (the captioning model's bos_token).
SPECIALS = ("[PAD]", "[UNK]", "[CLS]", "[SEP]", "[MASK]")
DECODER_START = "[DEC]"

# Words the tiny captioner can say: enough variety that different images get different captions.
TINY_WORDS = (
    "a an the of on in at with near and is are there two some "
    "person man woman child people worker dog cat floor ground table chair bench counter shelf door "
    "wall window corridor hallway kitchen room office street knife scissors bottle cup bag box "
    "backpack suitcase water liquid puddle fire smoke flame trash paper cable ladder cart "
    "lying sitting standing walking holding open broken red blue green white black large small"
).split()

BLIP_BASE_VOCAB = 30524  # bert-base-uncased (30522) + [DEC] + [ENC], as in the released checkpoint
BLIP_BASE_IMAGE_SIDE = 384

Size = Literal["tiny", "base"]


def make_tokenizer(words: list[str], vocab_size: int | None = None) -> BertTokenizer:
    """A BERT WordPiece tokenizer over `words`, padded with filler tokens up to `vocab_size`."""
    tokens = [*SPECIALS, *dict.fromkeys(words)]
    if vocab_size is not None:
        # Filler pieces stand in for BERT's 30k vocabulary, so ids the model emits all decode.
        tokens += [f"w{i}" for i in range(vocab_size - len(tokens) - 1)]
    tokens.append(DECODER_START)
    vocab = {token: i for i, token in enumerate(tokens)}
    return BertTokenizer(vocab=vocab, do_lower_case=True, bos_token=DECODER_START, model_max_length=512)


def make_processor(tokenizer: BertTokenizer, image_side: int) -> BlipProcessor:
    """The BLIP processor with the PIL image processor (the torchvision one cannot run here)."""
    images = BlipImageProcessorPil(size={"height": image_side, "width": image_side})
    return BlipProcessor(image_processor=images, tokenizer=tokenizer)


def blip_config(tokenizer: BertTokenizer, size: Size) -> BlipConfig:
    ids = {
        "vocab_size": len(tokenizer.get_vocab()),
        "bos_token_id": tokenizer.bos_token_id,
        "sep_token_id": tokenizer.sep_token_id,
        "eos_token_id": tokenizer.sep_token_id,
        "pad_token_id": tokenizer.pad_token_id,
    }
    if size == "base":
        return BlipConfig(text_config=ids)  # transformers' defaults are BLIP-base
    # Tiny, but with initialisation wide enough that the image actually steers the caption
    # (BLIP's default vision init of 1e-10 makes every image look the same to the decoder).
    text = {
        **ids,
        "hidden_size": 32,
        "encoder_hidden_size": 32,
        "intermediate_size": 64,
        "num_hidden_layers": 2,
        "num_attention_heads": 2,
        "max_position_embeddings": 64,
        "initializer_range": 0.2,
    }
    vision = {
        "hidden_size": 32,
        "intermediate_size": 64,
        "num_hidden_layers": 2,
        "num_attention_heads": 2,
        "image_size": 32,
        "patch_size": 8,
        "initializer_range": 1.0,
    }
    return BlipConfig(text_config=text, vision_config=vision, projection_dim=32, initializer_range=0.2)


def random_blip(size: Size = "tiny", seed: int = 0) -> tuple[BlipForConditionalGeneration, BlipProcessor]:
    """A random-weight BLIP captioning model and its processor, built without any download."""
    if size == "base":
        tokenizer = make_tokenizer(TINY_WORDS, vocab_size=BLIP_BASE_VOCAB)
        side = BLIP_BASE_IMAGE_SIDE
    else:
        tokenizer = make_tokenizer(TINY_WORDS)
        side = 32
    config = blip_config(tokenizer, size)
    torch.manual_seed(seed)
    model = BlipForConditionalGeneration(config).eval()
    return model, make_processor(tokenizer, side)


def write_tiny_captioner(path: Path) -> None:
    """Write a tiny random BLIP to `path`, loadable with `BlipProcessor` / `BlipForConditionalGeneration`
    `.from_pretrained(path)` (and therefore usable as SAYSO_CAPTIONER)."""
    path = Path(path)
    path.mkdir(parents=True, exist_ok=True)
    model, processor = random_blip("tiny")
    model.save_pretrained(path)
    processor.save_pretrained(path)
