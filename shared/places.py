"""Location types Sayso reads a meaning from (θ_env), so the edge can say when it got one it cannot.

The paper's θ_env is open: any `location_type` is accepted. The reasoner reads a place by the words in
it ("kitchen", "Hospital Ward 3", "party_room"): food preparation, care, children, play, a home, a
staff-only room, a shared passage, a shop, a workplace, a public hub, the open air. A location type with
none of those words is still accepted; the observation document then carries a warning saying it was
read as an ordinary place, and the reasoner's rationale says the same.

The words live in one data file, `shared/data/places.yaml`: this module recognises a location type when
any of its families matches, and the reasoner's vocabulary (`services/reasoner/rules/vocabulary.py`)
loads the same families to build its `Place` (`services/reasoner/rules/context.py`), so the two cannot
drift apart. (`shared` may not import a service, so the file lives here and the reasoner reads it.)
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path
from typing import Annotated

import yaml
from pydantic import BaseModel, ConfigDict, Field, RootModel, StringConstraints, ValidationError

PLACES_FILE = Path(__file__).with_name("data") / "places.yaml"
_REF = re.compile(r"\{\{([a-z][a-z0-9_]*)\}\}")


class PlaceFamily(BaseModel):
    """One family of place words: regular-expression alternatives, whole words (no other kind here)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    note: str = ""
    terms: Annotated[list[Annotated[str, Field(min_length=1)]], Field(min_length=1)]


class PlaceFile(RootModel[dict[Annotated[str, StringConstraints(pattern=r"^[a-z][a-z0-9_]*$")], PlaceFamily]]):
    pass


def load_places(path: Path = PLACES_FILE) -> dict[str, PlaceFamily]:
    """The place families of `path`, validated; a reference must name a family of the same file."""
    try:
        families = PlaceFile.model_validate(yaml.safe_load(path.read_text(encoding="utf-8"))).root
    except (OSError, yaml.YAMLError, ValidationError) as exc:
        raise ValueError(f"{path}: {exc}") from None
    for name, family in families.items():
        for ref in (m for term in family.terms for m in _REF.findall(term)):
            if ref not in families:
                raise ValueError(f"{path}: family {name!r} refers to unknown family {ref!r}")
    return families


@cache
def _place() -> re.Pattern[str]:
    # A reference adds no words of its own (the family it names is in the file too): the union of every
    # family's own terms is every word the reasoner reads a place from.
    terms = [t for family in load_places().values() for t in family.terms if not _REF.fullmatch(t)]
    return re.compile(r"\b(?:" + "|".join(terms) + r")\b")


def words_of(location_type: str) -> str:
    """`Hospital_Ward-3` → `hospital ward 3`: how the reasoner reads a location type."""
    return re.sub(r"[_\-.]+", " ", location_type.lower())


def recognised(location_type: str) -> bool:
    return _place().search(words_of(location_type)) is not None


def unrecognised_warning(location_type: str) -> str | None:
    """The observation document's warning for a location type with no known place word, else None."""
    if recognised(location_type):
        return None
    return (f"location_type {location_type!r} names no place type Sayso knows (such as kitchen, corridor, ward, "
            "classroom, warehouse or lobby); it was accepted and read as an ordinary place, with no food, care, "
            "child, work or shared-space context. Use a known word if one fits.")
