"""Identifiers that end up inside Zenoh key expressions.

A `*`, `$` or `/` in a robot id would let one robot subscribe to or publish on another's keys,
so every id is checked against one pattern before it gets anywhere near the bus.
"""

from __future__ import annotations

import re
import uuid
from typing import Annotated

from pydantic import AfterValidator, Field

ID_PATTERN = r"^[A-Za-z0-9_-]{1,64}$"
_ID_RE = re.compile(ID_PATTERN)


class InvalidId(ValueError):
    """An id that may not be used in a key expression."""


def check_id(value: str, what: str = "id") -> str:
    """Return `value` if it is a safe id, else raise InvalidId naming what was wrong."""
    if not isinstance(value, str):
        raise InvalidId(f"{what} must be a string")
    if not value:
        raise InvalidId(f"{what} is empty; use 1-64 characters from A-Z a-z 0-9 _ -")
    if len(value) > 64:
        raise InvalidId(f"{what} has {len(value)} characters; the limit is 64")
    if not _ID_RE.fullmatch(value):
        bad = sorted({c for c in value if not re.fullmatch(r"[A-Za-z0-9_-]", c)})
        raise InvalidId(
            f"{what} {value!r} contains {''.join(bad)!r}; only A-Z a-z 0-9 _ - are allowed"
        )
    return value


def _pydantic_check(value: str) -> str:
    return check_id(value)


# The pattern is documented in JSON schemas (OpenAPI) and checked by `check_id`, whose sentence names the
# bad characters.
SafeId = Annotated[str, AfterValidator(_pydantic_check), Field(json_schema_extra={"pattern": ID_PATTERN})]
"""A robot id, zone, observation id or incident id: `^[A-Za-z0-9_-]{1,64}$`."""


def new_id() -> str:
    """A fresh observation / incident / delivery id (32 hex characters, key-expression safe)."""
    return uuid.uuid4().hex
