"""Scenario files for `sayso eval` (INTERFACES.md): one JSON object per line, validated on load.

A bad file (missing, not UTF-8, a line that is not a JSON object, a missing or invalid field, an
unknown hazard or level, duplicate ids, no rows) is one `EvalError` naming `FILE:LINE:` and what to fix.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from shared.contracts import Context, LocationType, known_hazards
from shared.ids import SafeId
from shared.policy import Level


class EvalError(Exception):
    """A problem with the command line or the scenario file; the message says what to fix."""


class Expected(BaseModel):
    model_config = ConfigDict(extra="forbid")
    hazard: Annotated[list[str], Field(min_length=1)]
    criticality: Annotated[list[Level], Field(min_length=1)]

    @field_validator("hazard")
    @classmethod
    def _known(cls, value: list[str]) -> list[str]:
        unknown = sorted(set(value) - known_hazards())
        if unknown:
            raise ValueError(f"unknown hazard(s) {unknown}; expected from {sorted(known_hazards())}")
        return value


class ScenarioRow(BaseModel):
    model_config = ConfigDict(extra="ignore")
    id: Annotated[str, Field(min_length=1, max_length=200)]
    caption: Annotated[str, Field(min_length=1, max_length=2000)]
    location_type: LocationType
    zone: SafeId = "eval"
    people_count: Annotated[int, Field(ge=0, le=100_000)] = 0
    vulnerable_present: bool = False
    expected: Expected

    def context(self) -> Context:
        return Context(location_type=self.location_type, zone=self.zone, people_count=self.people_count,
                       vulnerable_present=self.vulnerable_present)


def load_scenarios(path: Path) -> list[ScenarioRow]:
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        raise EvalError(f"{path}: no such file; give a JSONL scenario file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise EvalError(f"{path}: cannot read it as UTF-8 text ({exc})") from None
    rows: list[ScenarioRow] = []
    seen: set[str] = set()
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            doc = json.loads(line)
        except json.JSONDecodeError as exc:
            raise EvalError(f"{path}:{number}: not valid JSON ({exc.msg}); write one JSON object per line") from None
        if not isinstance(doc, dict):
            raise EvalError(f"{path}:{number}: each line must be a JSON object, got {type(doc).__name__}")
        try:
            row = ScenarioRow.model_validate(doc)
        except ValidationError as exc:
            problems = "; ".join(f"{'.'.join(str(x) for x in e['loc'])}: {e['msg']}" for e in exc.errors())
            raise EvalError(f"{path}:{number}: {problems}") from None
        if row.id in seen:
            raise EvalError(f"{path}:{number}: duplicate id {row.id!r}; ids must be unique")
        seen.add(row.id)
        rows.append(row)
    if not rows:
        raise EvalError(f"{path}: no scenarios in the file")
    return rows
