"""The labelled hazard descriptions (`data/prototypes.yaml`), validated on load."""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Annotated

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from shared.contracts import known_hazards
from shared.policy import Level

DATA = Path(__file__).with_name("data") / "prototypes.yaml"


class PrototypeFile(BaseModel):
    model_config = ConfigDict(extra="forbid")
    descriptions: Annotated[list[tuple[str, Level, Annotated[str, Field(min_length=3)]]], Field(min_length=1)]

    @field_validator("descriptions")
    @classmethod
    def _known(cls, rows: list[tuple[str, Level, str]]) -> list[tuple[str, Level, str]]:
        unknown = sorted({h for h, _, _ in rows} - known_hazards())
        if unknown:
            raise ValueError(f"unknown hazard(s) {unknown}")
        return rows


@cache
def prototypes(path: Path = DATA) -> tuple[tuple[str, Level, str], ...]:
    """(hazard, level, description) for every labelled description."""
    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
        return tuple(PrototypeFile.model_validate(doc).descriptions)
    except (OSError, yaml.YAMLError, ValidationError) as exc:
        raise ValueError(f"{path}: {exc}") from None
