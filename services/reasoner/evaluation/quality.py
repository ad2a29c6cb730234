"""Message quality, measured (issue 12, item 5): per level, how long messages are, how easy to read,
whether an urgent one leads with what to do, and whether a Low one stays an inquiry.

- words: mean and max words per message;
- reading_ease: Flesch reading ease, 206.835 − 1.015·(words/sentences) − 84.6·(syllables/words),
  syllables counted from pyphen's hyphenation dictionary (offline; textstat fetches NLTK data at run
  time); ≥ 70 reads as plain English;
- instruction_first (High): the first word, after an optional "please", is an instruction verb;
- inquiry (Low): the message asks a question and carries no alert or urgent words.
Targets: High ≤ 25 words with an instruction first; reading ease ≥ 70. `message_quality` returns
data (the HTML report of issue 17 draws it).
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict

from services.reasoner.evaluation.scoring import sentences
from services.reasoner.messages import register
from shared.policy import Level

DATA = Path(__file__).with_name("data") / "quality.yaml"
HIGH_MAX_WORDS = 25
MIN_READING_EASE = 70.0
_WORD = re.compile(r"[A-Za-z][A-Za-z'’-]*|\d+")


class QualityWords(BaseModel):
    model_config = ConfigDict(extra="forbid")
    instruction_verbs: set[str]
    labels: set[str]


@cache
def _words() -> QualityWords:
    return QualityWords.model_validate(yaml.safe_load(DATA.read_text(encoding="utf-8")))


@cache
def _hyphenator() -> Any:
    import pyphen

    return pyphen.Pyphen(lang="en_US")


def words(text: str) -> list[str]:
    return _WORD.findall(text)


def syllables(word: str) -> int:
    """Syllables of an English word: pyphen's hyphenation points + 1 (digits count one per digit)."""
    if word.isdigit():
        return len(word)
    return max(1, len(_hyphenator().positions(word.lower().strip("'’-"))) + 1)


def reading_ease(text: str) -> float:
    ws = words(text)
    if not ws:
        return 0.0
    n_sentences = max(1, sentences(text))
    return 206.835 - 1.015 * (len(ws) / n_sentences) - 84.6 * (sum(syllables(w) for w in ws) / len(ws))


def instruction_first(text: str) -> bool:
    ws = [w.lower() for w in words(text)]
    while ws and ws[0] in _words().labels:
        return False  # "Warning: ..." opens with a label, not with what to do
    if ws and ws[0] == "please":
        ws = ws[1:]
    return bool(ws) and ws[0] in _words().instruction_verbs


def inquiry(text: str) -> bool:
    return "?" in text and register(text) is Level.LOW


def message_quality(rows: list[tuple[Level, str]]) -> dict[str, Any]:
    """{level: {n, words_mean, words_max, reading_ease_mean, reading_ease_min, ...}} for the messages
    delivered (hazard detected), with instruction_first for High and inquiry for Low."""
    out: dict[str, Any] = {}
    for level in Level:
        msgs = [m for k, m in rows if k is level]
        if not msgs:
            continue
        counts = [len(words(m)) for m in msgs]
        ease = [reading_ease(m) for m in msgs]
        figures: dict[str, Any] = {
            "n": len(msgs),
            "words_mean": round(sum(counts) / len(counts), 1),
            "words_max": max(counts),
            "reading_ease_mean": round(sum(ease) / len(ease), 1),
            "reading_ease_min": round(min(ease), 1),
        }
        if level is Level.HIGH:
            figures["instruction_first"] = round(sum(map(instruction_first, msgs)) / len(msgs), 4)
            figures["within_25_words"] = round(sum(c <= HIGH_MAX_WORDS for c in counts) / len(msgs), 4)
        if level is Level.LOW:
            figures["inquiry"] = round(sum(map(inquiry, msgs)) / len(msgs), 4)
        out[level.value] = figures
    return out


def describe(quality: dict[str, Any]) -> list[str]:
    """One printable line per level."""
    lines = []
    for level, f in quality.items():
        extra = ""
        if "instruction_first" in f:
            extra = f", instruction first {f['instruction_first']:.0%}, ≤ 25 words {f['within_25_words']:.0%}"
        if "inquiry" in f:
            extra = f", inquiry {f['inquiry']:.0%}"
        lines.append(f"messages {level:>6}: n {f['n']}, words {f['words_mean']} (max {f['words_max']}), "
                     f"reading ease {f['reading_ease_mean']} (min {f['reading_ease_min']}){extra}")
    return lines
