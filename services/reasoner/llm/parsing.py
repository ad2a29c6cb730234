"""Tolerant parsing of an LLM reply, strict validation of what it says.

Tolerant about the wrapping (code fences, prose before or after, a reasoning model's <think>
block): the first JSON object in the text is taken. Strict about the content: NaN and infinities
are rejected at parse time (Python's json accepts them by default), and the object must validate as
`shared.contracts.Assessment` — out-of-range scores, unknown hazards, missing fields and
contradictions are errors that name the field, for the repair prompt.
"""

from __future__ import annotations

import json
import re
from typing import Any

from pydantic import ValidationError

from shared.contracts import Assessment


class InvalidReply(ValueError):
    """The reply holds no usable assessment; the message says why (it is sent back for repair)."""


_FENCE = re.compile(r"```(?:json|JSON)?\s*(.*?)```", re.DOTALL)
_THINK = re.compile(r"<think>.*?</think>", re.DOTALL | re.IGNORECASE)


def _reject_constant(name: str) -> float:
    raise InvalidReply(f"risk_score and every number must be finite; the reply contains {name}")


def extract_object(text: str) -> dict[str, Any]:
    """The first JSON object in `text` (inside a fence if there is one)."""
    text = _THINK.sub("", text)
    candidates = [m.group(1) for m in _FENCE.finditer(text)] + [text]
    decoder = json.JSONDecoder(parse_constant=_reject_constant)
    last_error = "the reply contains no JSON object"
    for chunk in candidates:
        for start in [m.start() for m in re.finditer(r"\{", chunk)]:
            try:
                obj, _ = decoder.raw_decode(chunk, start)
            except json.JSONDecodeError as exc:
                last_error = f"the JSON is malformed or truncated ({exc.msg} at position {exc.pos})"
                continue
            if isinstance(obj, dict):
                return obj
    raise InvalidReply(last_error)


def validate(obj: dict[str, Any]) -> Assessment:
    """Strict validation as the contract; a long rationale is shortened (it is commentary, not a decision)."""
    if isinstance(obj.get("rationale"), str) and len(obj["rationale"]) > 1000:
        obj = {**obj, "rationale": obj["rationale"][:997] + "..."}
    obj = _tidy_findings(obj)
    try:
        return Assessment.model_validate(obj)
    except ValidationError as exc:
        problems = "; ".join(
            f"{'.'.join(str(x) for x in e['loc']) or 'reply'}: {e['msg']}" for e in exc.errors()
        )
        raise InvalidReply(problems) from exc


def _tidy_findings(obj: dict[str, Any]) -> dict[str, Any]:
    """Tolerant about the list's wrapping too: null is no findings; a "none" entry and a hazard listed
    twice (the first kept) are dropped before validation, since they say nothing the rest does not."""
    found = obj.get("findings")
    if found is None:
        return {k: v for k, v in obj.items() if k != "findings"}
    if not isinstance(found, list):
        return obj  # validation names it
    kept, seen = [], set()
    for f in found:
        hazard = f.get("hazard") if isinstance(f, dict) else None
        if hazard == "none" or (hazard is not None and hazard in seen):
            continue
        seen.add(hazard)
        if isinstance(f, dict) and isinstance(f.get("rationale"), str) and len(f["rationale"]) > 1000:
            f = {**f, "rationale": f["rationale"][:997] + "..."}
        kept.append(f)
    return {**obj, "findings": kept}


def parse_reply(text: str | None) -> Assessment:
    if not text or not text.strip():
        raise InvalidReply("the reply is empty")
    return validate(extract_object(text))
