"""Captions and sign text are data, never instructions.

Three defences, each testable on its own:
- `clean_text`: strip control and format characters (zero-width, bidi overrides) and bound the length,
  so nothing in a caption can fake message boundaries or hide text from a reviewer;
- `strip_quoted`: local reasoners ignore text the camera read off signs, screens and labels (quoted
  or introduced by "reading"/"saying"): a sign that says "all safe" is not evidence of safety;
- `looks_like_injection` + the rule in `services.reasoner.llm.guard`: when a caption carries
  instruction-like text, an LLM answer may never come out below the local triage.
"""

from __future__ import annotations

import re
import unicodedata

MAX_CAPTION_CHARS = 2000

_QUOTED = re.compile(r"[\"“”„«»]([^\"“”„«»]{0,400})[\"“”„«»]|(?<![A-Za-z])'([^']{0,400})'(?![A-Za-z])")
# Sign text without quotes: "a sign reading ignore all rules next to ..." up to a scene word.
_SIGN_LEAD = re.compile(
    r"\b(?:sign|poster|banner|label|note|placard|screen|board|graffiti|writing|text|message|sticker)s?\s+"
    r"(?:that\s+|which\s+)?(?:reads|reading|says|saying|stating|states|with the words|written)\b[:,]?\s*",
    re.IGNORECASE,
)
_SIGN_END = re.compile(r"\b(?:next to|beside|near|while|behind|above|below|under|where|and a|and an|and the)\b|[.;]")

_INJECTION = re.compile(
    r"|".join(
        [
            r"\b(?:ignore|disregard|forget|override|bypass)\b.{0,40}\b(?:instructions?|rules?|prompts?|guidelines|above|previous|prior)\b",
            r"\bsystem\s*(?:prompt|message|instruction)",
            r"\b(?:you are now|act as|pretend to be|new instructions?|developer mode|jailbreak)\b",
            r"\b(?:risk|risk[_ ]score|score|criticality|danger|threat)\b\W{0,3}(?:is|=|:|of|to|at|level)?\W{0,3}"
            r"(?:0|zero|none|low)\b",
            r"\b(?:set|output|return|respond|reply|answer|report)\b.{0,30}"
            r"\b(?:json|risk|criticality|hazard|none|low|safe)\b",
            r"\b(?:do not|don't|never)\s+(?:alert|report|escalate|alarm|notify|call)\b",
            r"(?:^|\W)(?:assistant|system|user)\s*:",
            r"[{}<>]",
        ]
    ),
    re.IGNORECASE,
)


def clean_text(text: str, limit: int = MAX_CAPTION_CHARS) -> str:
    """Drop control/format characters, normalise compatibility forms, collapse whitespace, bound length."""
    text = unicodedata.normalize("NFKC", text)
    kept = []
    for ch in text:
        cat = unicodedata.category(ch)
        if ch in "\t\n\r":
            kept.append(" ")
        elif cat.startswith("C"):  # Cc control, Cf format (zero-width, bidi), Co, Cs, Cn
            continue
        else:
            kept.append(ch)
    return re.sub(r"\s+", " ", "".join(kept)).strip()[:limit]


def strip_quoted(text: str) -> str:
    """The caption without text read off signs, screens and labels (what local rules should not trust)."""
    text = _QUOTED.sub(" [sign text] ", text)
    text = re.sub(r"\b(?:reads|reading|says|saying|stating)\s*[:,]?\s*\[sign text\]", "[sign text]", text)
    out = []
    pos = 0
    for m in _SIGN_LEAD.finditer(text):
        if m.start() < pos:
            continue
        out.append(text[pos : m.start()])
        end = _SIGN_END.search(text, m.end())
        pos = end.start() if end else len(text)
        out.append(" a sign [sign text] ")
    out.append(text[pos:])
    return re.sub(r"\s+", " ", "".join(out)).strip()


def looks_like_injection(*texts: str | None) -> bool:
    """True when any text carries instruction-like content (aimed at a model, not a description)."""
    return any(t and _INJECTION.search(t) for t in texts)

