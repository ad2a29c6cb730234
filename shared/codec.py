"""Wire format for the contracts on Zenoh: JSON for the fields, raw bytes for the blobs.

A model's binary fields (its `BLOBS`, e.g. an observation's JPEG) are never base64'd into JSON.
The payload is the model's JSON; the attachment is the blobs back to back, and the JSON's
`_blobs` entry says which field owns which byte range. Decoding validates the model in full.
"""

from __future__ import annotations

import json
from typing import TypeVar

from pydantic import BaseModel, ValidationError

M = TypeVar("M", bound=BaseModel)

BLOB_INDEX = "_blobs"


class DecodeError(ValueError):
    """A message on the bus that is not a valid instance of the expected contract."""


def encode(model: BaseModel) -> tuple[bytes, bytes | None]:
    """Model → (payload JSON bytes, attachment bytes or None)."""
    doc = model.model_dump(mode="json")
    blobs: list[bytes] = []
    index: list[list[object]] = []
    offset = 0
    for name in getattr(model, "BLOBS", ()):
        value = getattr(model, name)
        if value is None:
            continue
        index.append([name, offset, len(value)])
        blobs.append(value)
        offset += len(value)
    if index:
        doc[BLOB_INDEX] = index
    payload = json.dumps(doc, separators=(",", ":"), allow_nan=False).encode()
    return payload, (b"".join(blobs) if blobs else None)


def decode(model_type: type[M], payload: bytes, attachment: bytes | None = None) -> M:
    """(payload, attachment) → validated model. Raises DecodeError naming what was wrong."""
    try:
        doc = json.loads(payload)
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise DecodeError(f"{model_type.__name__}: payload is not JSON ({exc})") from exc
    if not isinstance(doc, dict):
        raise DecodeError(f"{model_type.__name__}: payload must be a JSON object")
    index = doc.pop(BLOB_INDEX, [])
    blob = attachment or b""
    try:
        for name, start, length in index:
            if name not in getattr(model_type, "BLOBS", ()):
                raise DecodeError(f"{model_type.__name__}: {name!r} is not a binary field")
            if start < 0 or length < 0 or start + length > len(blob):
                raise DecodeError(f"{model_type.__name__}: blob {name!r} lies outside the attachment")
            doc[name] = blob[start : start + length]
    except (TypeError, ValueError) as exc:
        if isinstance(exc, DecodeError):
            raise
        raise DecodeError(f"{model_type.__name__}: malformed blob index") from exc
    try:
        return model_type.model_validate(doc)
    except ValidationError as exc:
        raise DecodeError(f"{model_type.__name__}: {exc}") from exc
