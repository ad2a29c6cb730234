"""What the dispatcher says in each language (data: `data/locale.yaml`): mail subjects and labels, the
honesty stage's sentences, the robot's question, reminders, the T_max fallback's phrases and the
messages of an escalation by reply. Loaded and checked once; a missing key fails at start."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import yaml
from pydantic import BaseModel, ConfigDict

from shared.contracts import LANGUAGES, Language
from shared.policy import Level

DATA = Path(__file__).with_name("data") / "locale.yaml"


class Routed(BaseModel):
    model_config = ConfigDict(extra="forbid")
    both: str
    remote: str
    coordination: str


class Words(BaseModel):
    model_config = ConfigDict(extra="forbid")
    levels: dict[Level, str]
    hazards: dict[str, str]
    subject: str
    reminder_tag: str
    reminder: str
    oncall_tag: str  # an on-call chain's step (issue #16)
    oncall: str
    resolved_subject: str  # the "resolved" message to whoever was told
    resolved: str
    no_longer_seen: str
    labels: dict[str, str]
    routed: Routed
    plain: dict[Level, str]
    question: str
    escalated: dict[Level, str]
    fallback_unknown: str
    fallback_last_known: str

    def level(self, k: Level) -> str:
        return self.levels[k]

    def hazard(self, name: str) -> str:
        return self.hazards.get(name, name.replace("_", " "))


LABELS = ("robot", "zone", "hazard", "criticality", "risk", "time", "feasibility", "people", "vulnerable", "source",
          "incident", "why", "all_clear")


@cache
def _all() -> dict[Language, Words]:
    raw = yaml.safe_load(DATA.read_text(encoding="utf-8"))
    words: dict[Language, Words] = {}
    for language in LANGUAGES:
        if language not in raw:
            raise ValueError(f"{DATA}: no entry for language {language!r}")
        w = Words.model_validate(raw[language])
        missing = [f"levels.{k.value}" for k in Level if k not in w.levels] + \
                  [f"labels.{n}" for n in LABELS if n not in w.labels] + \
                  [f"escalated.{k.value}" for k in (Level.MEDIUM, Level.HIGH) if k not in w.escalated] + \
                  [f"plain.{k.value}" for k in Level if k not in w.plain]
        if missing:
            raise ValueError(f"{DATA}: {language}: missing {missing}")
        words[language] = w
    return words


def words(language: Language = "en") -> Words:
    return _all()[language]


def check_all() -> None:
    _all()
