"""Scenario files for `sayso eval` (INTERFACES.md): one JSON object per line, validated on load.

A row may name an image (`image`: a path, relative to the scenario file) for a multimodal model, and a
`box` (normalised 0..1, as `heatmap_summary.box`) whose crop goes along as the second image, as the salient
crop does in the pipeline; such a row may leave `caption` out (the paper's Gemini configuration sees
the image only). A bad file (missing, not UTF-8, a line that is not a JSON object, a missing or invalid
field, an unknown hazard or level, an image that is missing or does not decode, duplicate ids, no rows)
is one `EvalError` naming `FILE:LINE:` and what to fix.
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from shared.contracts import Box, Context, LocationType, known_hazards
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
    caption: Annotated[str, Field(max_length=2000)] = ""
    image: Annotated[str, Field(min_length=1, max_length=1000)] | None = None  # a path (relative to the file)
    box: Box | None = None  # the salient region: its crop is the second image
    location_type: LocationType
    zone: SafeId = "eval"
    people_count: Annotated[int, Field(ge=0, le=100_000)] = 0
    vulnerable_present: bool = False
    expected: Expected

    @model_validator(mode="after")
    def _something_to_read(self) -> ScenarioRow:
        if not self.caption.strip() and self.image is None:
            raise ValueError("give a caption, an image path (image), or both")
        if self.box is not None and self.image is None:
            raise ValueError("box crops the row's image: give image too")
        return self

    def context(self) -> Context:
        return Context(location_type=self.location_type, zone=self.zone, people_count=self.people_count,
                       vulnerable_present=self.vulnerable_present)

    def images(self, max_side: int, max_bytes: int) -> tuple[bytes | None, bytes | None]:
        """(frame JPEG, crop JPEG) as perception would attach them: bounded, no metadata; (None, None)
        without an image."""
        if self.image is None:
            return None, None
        from PIL import Image, ImageOps

        from shared.images import bounded_jpeg

        with Image.open(self.image) as im:
            frame = (ImageOps.exif_transpose(im) or im).convert("RGB")
        crop = None
        if self.box is not None:
            w, h = frame.size
            px = (int(self.box.x0 * w), int(self.box.y0 * h), max(int(self.box.x0 * w) + 1, round(self.box.x1 * w)),
                  max(int(self.box.y0 * h) + 1, round(self.box.y1 * h)))
            crop = bounded_jpeg(frame.crop(px), max_side, max_bytes).data
        return bounded_jpeg(frame, max_side, max_bytes).data, crop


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
        if row.image is not None:
            row.image = str(_checked_image(path, number, row.image))
        seen.add(row.id)
        rows.append(row)
    if not rows:
        raise EvalError(f"{path}: no scenarios in the file")
    return rows


def _checked_image(path: Path, number: int, image: str) -> Path:
    """The row's image path, resolved against the scenario file's folder; it must be an image."""
    from PIL import Image

    where = (path.parent / image).resolve()
    try:
        data = where.read_bytes()
    except OSError as exc:
        raise EvalError(f"{path}:{number}: image {image!r}: cannot read {where} ({exc.strerror or exc}); "
                        "give a path relative to the scenario file") from None
    try:
        with Image.open(io.BytesIO(data)) as im:
            im.verify()
    except Exception:  # Pillow raises OSError, SyntaxError or ValueError for broken files
        raise EvalError(f"{path}:{number}: image {image!r} is not an image Pillow can read") from None
    return where
