"""Message templates m_t per hazard and criticality (data: `data/messages.yaml`), and the register a
message is written in.

Character follows k (Eq. 11): Low is a calm inquiry, Medium an alert, High urgent and led by what to
do. Templates say only what the robot knows; whether anyone was told is the dispatcher's to say.
`register` reads the register back from any text (an LLM's too): urgent words → High, alert words →
Medium, else Low.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

import yaml
from pydantic import BaseModel, ConfigDict

from shared.contracts import known_hazards
from shared.policy import Level

DATA = Path(__file__).with_name("data") / "messages.yaml"
Templates = dict[Level, str]


class MessageFile(BaseModel):
    model_config = ConfigDict(extra="forbid")
    none: str
    hazards: dict[str, Templates]
    generic: Templates

    def check(self) -> MessageFile:
        unknown = sorted(set(self.hazards) - known_hazards())
        missing = [f"{h}.{k.value}" for h, t in {**self.hazards, "generic": self.generic}.items()
                   for k in Level if k not in t]
        if unknown or missing:
            raise ValueError(f"{DATA}: unknown hazards {unknown}, missing levels {missing}")
        return self


@cache
def templates() -> MessageFile:
    return MessageFile.model_validate(yaml.safe_load(DATA.read_text(encoding="utf-8"))).check()


_URGENT = re.compile(
    r"!|\b(?:warning|danger|dangerous|emergency|immediately|right now|now|urgent(?:ly)?|evacuate|"
    r"leave the area|get to safety|get out|run)\b", re.IGNORECASE)
_ALERT = re.compile(
    r"\b(?:caution|attention|careful|alert|avoid|keep clear|keep your distance|keep back|stay back|"
    r"stay away|do not (?:touch|use|handle|enter|approach)|don't (?:touch|use|handle|enter|approach)|"
    r"notified|security|be aware|watch out)\b", re.IGNORECASE)


def register(text: str) -> Level:
    """The register a message is written in: urgent words → High, alert words → Medium, else Low."""
    if _URGENT.search(text):
        return Level.HIGH
    if _ALERT.search(text):
        return Level.MEDIUM
    return Level.LOW


def spoken_zone(zone: str) -> str:
    return zone.replace("_", " ").replace("-", " ")


def message_for(hazard: str, k: Level, zone: str) -> str:
    """The template m_t for a hazard at criticality k in a zone (1-3 sentences, instructive)."""
    where = spoken_zone(zone)
    data = templates()
    if hazard == "none":
        return data.none.format(where=where)
    return data.hazards.get(hazard, data.generic)[k].format(where=where)
