"""Settings that map names to values in one line, `KEY=VALUE,KEY=VALUE` (SAYSO_ZONE_LANGUAGES,
SAYSO_DELIVERY_RETRY_WINDOWS): one parser, so each such setting splits, trims and refuses alike."""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

K = TypeVar("K")
V = TypeVar("V")


def parse_key_values(value: str, setting: str, shape: str, item: Callable[[str, str], tuple[K, V]]) -> dict[K, V]:
    """`a=1, b=2` → {key: value}, each pair (trimmed) checked by `item(key, value)`; empty items are
    skipped and a repeated key keeps its last value. A ValueError names the setting and the item:
    `shape` (e.g. "ZONE=LANGUAGE (e.g. lobby=es)") for an item without `=`, else what `item` raised."""
    pairs: dict[K, V] = {}
    for part in (p.strip() for p in value.split(",")):
        if not part:
            continue
        name, sep, raw = part.partition("=")
        if not sep:
            raise ValueError(f"{setting}: {part!r} is not {shape}")
        try:
            key, parsed = item(name.strip(), raw.strip())
        except ValueError as exc:
            raise ValueError(f"{setting}: {part!r}: {exc}") from None
        pairs[key] = parsed
    return pairs
