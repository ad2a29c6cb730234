"""Wire format for the contracts on Zenoh: JSON for the fields, raw bytes for the blobs.

A model's binary fields (its `BLOBS`, e.g. an observation's JPEG) are never base64'd into JSON.
The payload is exactly the model's JSON. The attachment, when there are blobs, is a small header —
a 4-byte big-endian length, then a JSON list of `[field, length]` — followed by the blobs back to
back. Decoding validates the model in full (pydantic-core parses the JSON itself: no Python dicts
on the hot path).
"""

from __future__ import annotations

import json
import struct
from typing import TypeVar

from pydantic import BaseModel, ValidationError

M = TypeVar("M", bound=BaseModel)

_HEADER = struct.Struct(">I")


class DecodeError(ValueError):
    """A message on the bus that is not a valid instance of the expected contract."""


def encode(model: BaseModel) -> tuple[bytes, bytes | None]:
    """Model → (payload JSON bytes, attachment bytes or None)."""
    payload = model.__pydantic_serializer__.to_json(model, exclude=set(getattr(model, "BLOBS", ())))
    index: list[list[object]] = []
    blobs: list[bytes] = []
    for name in getattr(model, "BLOBS", ()):
        value = getattr(model, name)
        if value is not None:
            index.append([name, len(value)])
            blobs.append(value)
    if not index:
        return payload, None
    header = json.dumps(index, separators=(",", ":")).encode()
    return payload, b"".join([_HEADER.pack(len(header)), header, *blobs])


def decode(model_type: type[M], payload: bytes, attachment: bytes | None = None) -> M:
    """(payload, attachment) → validated model. Raises DecodeError naming what was wrong."""
    blobs = _split_blobs(model_type, attachment) if attachment else {}
    try:
        model = model_type.model_validate_json(payload)
    except ValidationError as exc:
        raise DecodeError(f"{model_type.__name__}: {exc}") from exc
    for name, value in blobs.items():
        setattr(model, name, value)  # bytes from the attachment: nothing to validate but their type
    return model


def _split_blobs(model_type: type[BaseModel], attachment: bytes) -> dict[str, bytes]:
    allowed = getattr(model_type, "BLOBS", ())
    try:
        (size,) = _HEADER.unpack_from(attachment, 0)
        index = json.loads(attachment[_HEADER.size : _HEADER.size + size])
        offset = _HEADER.size + size
        out: dict[str, bytes] = {}
        for name, length in index:
            if name not in allowed:
                raise DecodeError(f"{model_type.__name__}: {name!r} is not a binary field")
            if not isinstance(length, int) or length < 0 or offset + length > len(attachment):
                raise DecodeError(f"{model_type.__name__}: blob {name!r} lies outside the attachment")
            out[name] = attachment[offset : offset + length]
            offset += length
    except DecodeError:
        raise
    except (struct.error, ValueError, TypeError) as exc:
        raise DecodeError(f"{model_type.__name__}: malformed attachment header ({exc})") from exc
    return out
