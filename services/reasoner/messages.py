"""Message templates m_t per hazard and criticality, in each language Sayso speaks (data:
`data/messages.yaml` for English, `data/messages.<code>.yaml` for es, fr, de), the one combined message
for a scene with several hazards, and the register a message is written in.

Character follows k (Eq. 11): Low is a calm inquiry, Medium an alert, High urgent and led by what to
do. Templates say only what the robot knows; whether anyone was told is the dispatcher's to say.
`register` reads the register back from any text (an LLM's too): urgent words → High, alert words →
Medium, else Low.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from functools import cache
from pathlib import Path

import yaml
from pydantic import BaseModel, ConfigDict, Field

from shared.contracts import LANGUAGES, Language, known_hazards
from shared.policy import Level

DATA_DIR = Path(__file__).with_name("data")
DATA = DATA_DIR / "messages.yaml"
Templates = dict[Level, str]


def data_file(language: Language) -> Path:
    return DATA if language == "en" else DATA_DIR / f"messages.{language}.yaml"


class Register(BaseModel):
    model_config = ConfigDict(extra="forbid")
    urgent: str
    alert: str


class MessageFile(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)
    none: str
    hazards: dict[str, Templates]
    generic: Templates
    combined: Templates  # the opening sentence of a message for several hazards: {things} in {where}
    and_: str = Field(alias="and")
    things: dict[str, str]  # each hazard as a noun phrase ("a person on the floor")
    register_words: Register | None = Field(None, alias="register")  # English: the patterns below, in code

    def check(self, path: Path) -> MessageFile:
        unknown = sorted(set(self.hazards) - known_hazards())
        missing = [f"{h}.{k.value}" for h, t in {**self.hazards, "generic": self.generic,
                                                 "combined": self.combined}.items() for k in Level if k not in t]
        missing += [f"things.{h}" for h in [*self.hazards, "unknown"] if h not in self.things]
        if unknown or missing:
            raise ValueError(f"{path}: unknown hazards {unknown}, missing {missing}")
        if self.register_words is not None:
            for name in ("urgent", "alert"):
                try:
                    re.compile(getattr(self.register_words, name))
                except re.error as exc:
                    raise ValueError(f"{path}: register.{name} does not compile: {exc}") from None
        return self


@cache
def templates(language: Language = "en") -> MessageFile:
    path = data_file(language)
    return MessageFile.model_validate(yaml.safe_load(path.read_text(encoding="utf-8"))).check(path)


def check_all() -> None:
    """Load every language's file (import time of the reasoner: a broken file fails at start)."""
    for language in LANGUAGES:
        templates(language)


_URGENT = re.compile(
    r"!|\b(?:warning|danger|dangerous|emergency|immediately|right now|now|urgent(?:ly)?|evacuate|"
    r"leave the area|get to safety|get out|run)\b", re.IGNORECASE)
_ALERT = re.compile(
    r"\b(?:caution|attention|careful|alert|avoid|keep clear|keep your distance|keep back|stay back|"
    r"stay away|do not (?:touch|use|handle|enter|approach)|don't (?:touch|use|handle|enter|approach)|"
    r"notified|security|be aware|watch out)\b", re.IGNORECASE)


@cache
def _patterns(language: Language) -> tuple[re.Pattern[str], re.Pattern[str]]:
    reg = templates(language).register_words
    if reg is None:
        return _URGENT, _ALERT
    return re.compile(reg.urgent, re.IGNORECASE), re.compile(reg.alert, re.IGNORECASE)


def register(text: str, language: Language = "en") -> Level:
    """The register a message is written in: urgent words → High, alert words → Medium, else Low."""
    urgent, alert = _patterns(language)
    if urgent.search(text):
        return Level.HIGH
    if alert.search(text):
        return Level.MEDIUM
    return Level.LOW


def spoken_zone(zone: str) -> str:
    return zone.replace("_", " ").replace("-", " ")


def message_for(hazard: str, k: Level, zone: str, language: Language = "en") -> str:
    """The template m_t for a hazard at criticality k in a zone (1-3 sentences, instructive)."""
    where = spoken_zone(zone)
    data = templates(language)
    if hazard == "none":
        return data.none.format(where=where)
    return data.hazards.get(hazard, data.generic)[k].format(where=where)


_FIRST_SENTENCE = re.compile(r"^[^.!?]*[.!?]+\s*")


def combined_message(hazards: Sequence[str], k: Level, worst_message: str, zone: str,
                     language: Language = "en") -> str:
    """One message for a scene with several hazards, worst first: "Warning: fire and a person on the floor
    in corridor 2." then the worst hazard's own message (without its first sentence when that opens like
    the combined one, "Caution: a spill in ...")."""
    data = templates(language)
    things = [data.things.get(h, data.things["unknown"]) for h in hazards]
    listed = things[0] if len(things) == 1 else f"{', '.join(things[:-1])} {data.and_} {things[-1]}"
    opening = data.combined[k].format(things=listed, where=spoken_zone(zone))
    rest = worst_message.strip()
    opener = opening.split(" ", 1)[0]
    if rest.split(" ", 1)[0].lower() == opener.lower():
        first = _FIRST_SENTENCE.match(rest)
        if first is not None and first.group().rstrip().endswith("."):
            rest = rest[first.end():]  # "Caution: a spill in lobby." says what the opening said
        else:  # the first sentence is a question to keep ("..., are you all right?"): only the opener goes
            rest = rest[len(opener):].lstrip()
            rest = rest[:1].upper() + rest[1:]
    text = f"{opening} {rest}".strip()
    return text[0].upper() + text[1:]
