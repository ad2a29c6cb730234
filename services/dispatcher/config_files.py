"""The dispatcher's YAML files (persistence windows, on-call chains, quiet hours): read once at start,
checked whole, and refused with one sentence per problem that names the file, the entry and what to fix
(`ConfigError`), so a bad file stops the dispatcher before it sends anything instead of half-working."""

from __future__ import annotations

from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

M = TypeVar("M", bound=BaseModel)


class ConfigError(ValueError):
    """A configuration file that cannot be used, and what to change in it."""


class FileModel(BaseModel):
    """Base of the files' schemas: an unknown key is a typo, and is refused."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


def _where(loc: tuple[int | str, ...]) -> str:
    return ".".join(str(p) for p in loc) or "(top level)"


def load(path: Path, model: type[M], setting: str) -> M:
    """Parse `path` as YAML into `model`; any problem is a ConfigError naming `setting` and the entry."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"{setting}={path}: cannot read it ({exc.strerror or exc}); point {setting} at "
                          "a readable YAML file or unset it") from None
    try:
        raw: Any = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f"{setting}={path}: not valid YAML ({str(exc).splitlines()[0]})") from None
    if raw is None:
        raw = {}
    if not isinstance(raw, dict):
        raise ConfigError(f"{setting}={path}: the file must hold a mapping (key: value), not a "
                          f"{type(raw).__name__}")
    try:
        return model.model_validate(raw)
    except ValidationError as exc:
        problems = "; ".join(f"{_where(e['loc'])}: {e['msg']}" for e in exc.errors(include_url=False))
        raise ConfigError(f"{setting}={path}: {problems}") from None
