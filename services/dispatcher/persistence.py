"""Incidents that live in time: how long a hazard may stay before it escalates, how long unseen before it
resolves, what counts as worsening, and which recipient groups hear that it resolved. Data, from a YAML
file (`SAYSO_PERSISTENCE_FILE`; unset: `data/persistence.yaml`, packaged). `TimeRules.why_escalate` is
pure: the incident's sightings, this decision and the time in, a reason (or None) out; the escalated
decision itself is made by the policy (`shared.decide.escalated_decision`)."""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime
from itertools import pairwise
from pathlib import Path
from typing import Annotated

from pydantic import AfterValidator, Field

from services.dispatcher.config_files import FileModel, load
from services.dispatcher.timing import seconds_between
from shared.contracts import Decision, Hazard, Incident, Recipient, known_hazards
from shared.settings import Settings

DEFAULT_FILE = Path(__file__).parent / "data" / "persistence.yaml"
SETTING = "SAYSO_PERSISTENCE_FILE"

Window_s = Annotated[float, Field(gt=0, le=30 * 86400)]


class WindowEntry(FileModel):
    persist_s: Window_s | None = None
    resolve_after_s: Window_s | None = None


class WorseningEntry(FileModel):
    rho_rise: Annotated[float, Field(gt=0, le=10)] | None = 1.0
    rising_sightings: Annotated[int, Field(ge=2, le=20)] = 3
    people_rise: Annotated[int, Field(ge=1, le=100_000)] | None = 3
    vulnerable_arriving: bool = True


class ResolvedEntry(FileModel):
    nearby: bool = False
    remote: bool = True
    coordination: bool = True


def _hazard(name: str) -> str:
    if name == Hazard.NONE.value or name not in known_hazards():
        raise ValueError(f"{name!r} is not a hazard; use one of {sorted(known_hazards() - {'none'})} "
                         "(a site adds its own with SAYSO_SITE_HAZARDS)")
    return name


class PersistenceFile(FileModel):
    default: WindowEntry = WindowEntry(persist_s=900)
    hazards: dict[Annotated[str, AfterValidator(_hazard)], WindowEntry] = Field(default_factory=dict)
    worsening: WorseningEntry = WorseningEntry()
    resolved: ResolvedEntry = ResolvedEntry()


@dataclass(frozen=True)
class Window:
    persist_s: float | None  # None: never escalates by staying
    resolve_after_s: float


def _duration(seconds: float) -> str:
    return f"{int(seconds // 60)} min" if seconds >= 60 else f"{seconds:.0f} s"


class TimeRules:
    def __init__(self, spec: PersistenceFile, resolve_after_s: float) -> None:
        self.spec = spec
        base = spec.default
        default_resolve = base.resolve_after_s or resolve_after_s
        self.default = Window(base.persist_s, default_resolve)
        self.windows: dict[str, Window] = {}
        for hazard, entry in spec.hazards.items():
            given = entry.model_fields_set
            self.windows[hazard] = Window(
                entry.persist_s if "persist_s" in given else self.default.persist_s,
                (entry.resolve_after_s if "resolve_after_s" in given else None) or default_resolve)
        self.resolved_to = frozenset(r for r in Recipient if getattr(spec.resolved, r.value))

    def window(self, hazard: str) -> Window:
        return self.windows.get(hazard, self.default)

    def shortest_s(self) -> float:
        """The shortest window of any kind: how often the sweeper must look."""
        values = [w.resolve_after_s for w in (self.default, *self.windows.values())]
        values += [w.persist_s for w in (self.default, *self.windows.values()) if w.persist_s]
        return min(values)

    def why_escalate(self, incident: Incident, decision: Decision, now: datetime) -> str | None:
        """Why this sighting raises the incident one level — it stays past its window, or it worsens
        (ρ rising across sightings, more people, vulnerable people arriving) — or None."""
        first = incident.first_seen_at or incident.opened_at
        baseline = incident.escalated_at or first
        since = [s for s in incident.sightings if s.at >= baseline]  # since the last escalation by time
        count = incident.sighting_count + 1
        window = self.window(incident.hazard)
        if window.persist_s is not None and seconds_between(baseline, now) >= window.persist_s:
            return f"escalated: present for {_duration(seconds_between(first, now))} across {count} sightings"
        w = self.spec.worsening
        if not since:
            return None
        if w.vulnerable_arriving and decision.vulnerable_present and not any(s.vulnerable_present for s in since):
            return (f"escalated: vulnerable people now present (none in the {len(since)} sighting"
                    f"{'s' if len(since) != 1 else ''} before)")
        fewest = min(s.people_count for s in since)
        if w.people_rise is not None and decision.people_count >= fewest + w.people_rise:
            return f"escalated: more people nearby ({fewest} → {decision.people_count})"
        if w.rho_rise is not None and len(since) + 1 >= w.rising_sightings:
            run = [s.risk_score for s in since[-(w.rising_sightings - 1):]] + [decision.risk_score]
            rising = all(b > a for a, b in pairwise(run))
            if rising and run[-1] - run[0] >= w.rho_rise:
                return (f"escalated: risk rising across {len(run)} sightings ("
                        + " → ".join(f"{r:g}" for r in run) + ")")
        return None


def load_rules(settings: Settings) -> TimeRules:
    path = settings.persistence_file or DEFAULT_FILE
    return TimeRules(load(path, PersistenceFile, SETTING), settings.resolve_after_s)
