"""What the console shows, computed from the store's documents: the filters (kept in the URL), the
incident list in duty order, and an incident's timeline. Pure functions of their inputs, no I/O, no
HTML: the templates only lay these out."""

from __future__ import annotations

from dataclasses import dataclass, field
from datetime import datetime, timedelta
from typing import Any
from urllib.parse import urlencode

from services.dispatcher.records import IncidentRow
from services.dispatcher.store import StoredDecision
from shared.contracts import Delivery, DeliveryStatus, Incident, IncidentState, NoteKind
from shared.ids import InvalidId, check_id
from shared.policy import Level

# The time filter: how far back an incident's last activity may be.
SINCE = {"1h": timedelta(hours=1), "24h": timedelta(days=1), "7d": timedelta(days=7), "30d": timedelta(days=30)}
STATE_ORDER = {IncidentState.OPEN: 0, IncidentState.ACKNOWLEDGED: 1, IncidentState.RESOLVED: 2}
LEVELS = [Level.HIGH, Level.MEDIUM, Level.LOW]
LIST_LIMIT = 200


@dataclass
class Filters:
    """The list's filters, read from the query string and written back into every link."""

    robot_id: str | None = None
    zone: str | None = None
    level: Level | None = None
    state: IncidentState | None = None
    since: str | None = None  # a key of SINCE
    errors: list[str] = field(default_factory=list)

    @classmethod
    def parse(cls, query: dict[str, str]) -> Filters:
        f = cls()
        for name in ("robot_id", "zone"):
            value = query.get(name, "").strip()
            if value:
                try:
                    setattr(f, name, check_id(value, name))
                except InvalidId as exc:
                    f.errors.append(f"{exc}; the filter was left out.")
        choices: tuple[tuple[str, type[Level] | type[IncidentState]], ...] = (("level", Level),
                                                                             ("state", IncidentState))
        for name, kind in choices:
            value = query.get(name, "").strip()
            if value:
                try:
                    setattr(f, name, kind(value))
                except ValueError:
                    f.errors.append(f"{name} {value[:20]!r} is not one of {', '.join(k.value for k in kind)}; "
                                    "the filter was left out.")
        since = query.get("since", "").strip()
        if since:
            if since in SINCE:
                f.since = since
            else:
                f.errors.append(f"since {since[:20]!r} is not one of {', '.join(SINCE)}; the filter was left out.")
        return f

    def params(self) -> dict[str, str]:
        values = {"robot_id": self.robot_id, "zone": self.zone, "level": self.level.value if self.level else None,
                  "state": self.state.value if self.state else None, "since": self.since}
        return {k: v for k, v in values.items() if v}

    def query(self) -> str:
        return urlencode(self.params())

    @property
    def active(self) -> bool:
        return bool(self.params())

    def since_time(self, now: datetime) -> datetime | None:
        return now - SINCE[self.since] if self.since else None


@dataclass(frozen=True)
class ListRow:
    incident: Incident
    last_seen_at: datetime
    sightings: int  # observations folded into the incident (each counted once)
    folded: int  # of them, those recorded without being announced again

    @property
    def open(self) -> bool:
        return self.incident.state is not IncidentState.RESOLVED


def sightings(incident: Incident) -> tuple[int, int]:
    """(observations seen, of them not re-announced). A reminder re-uses its decision's observation and a
    resolution is no sighting, so neither counts."""
    seen: dict[str, bool] = {}
    for entry in incident.history:
        if entry.kind != "resolved" and entry.observation_id not in seen:
            seen[entry.observation_id] = entry.announced
    return len(seen), sum(1 for announced in seen.values() if not announced)


def list_rows(rows: list[IncidentRow]) -> list[ListRow]:
    """Duty order: open first, then acknowledged, then resolved; within each, the most critical first,
    then the one waiting longest (open) or the latest (resolved)."""
    out = [ListRow(r.incident, r.last_seen_at, *sightings(r.incident)) for r in rows]

    def key(row: ListRow) -> tuple[int, int, float]:
        inc = row.incident
        age = inc.opened_at.timestamp() if row.open else -inc.updated_at.timestamp()
        return STATE_ORDER[inc.state], -inc.criticality.rank, age

    return sorted(out, key=key)


# -- the incident page ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Attempt:
    at: datetime
    number: int
    ok: bool
    error: str | None


@dataclass(frozen=True)
class Entry:
    """One line of an incident's timeline."""

    at: datetime
    kind: str  # decision, fallback, renotify, resolved, delivery, suppressed, note
    title: str
    detail: str = ""
    level: Level | None = None
    status: str | None = None  # a delivery's status, or a note's kind
    author: str | None = None
    observation_id: str | None = None
    attempts: tuple[Attempt, ...] = ()
    delivery: Delivery | None = None


def _attempts(raw: list[dict[str, Any]]) -> tuple[Attempt, ...]:
    return tuple(Attempt(datetime.fromisoformat(a["at"]), int(a["attempt"]), bool(a["ok"]), a["error"])
                 for a in raw)


def timeline(incident: Incident, deliveries: list[Delivery], attempts: dict[str, list[dict[str, Any]]]
             ) -> list[Entry]:
    """Every decision that touched the incident, every delivery with its attempts, every suppression with
    its reason, every operator action — newest first."""
    entries: list[Entry] = []
    for h in incident.history:
        if h.kind == "resolved":
            kind, title = "resolved", "Resolved"
        elif h.message.startswith("re-notified"):
            kind, title = "renotify", "Re-notified (not yet acknowledged)"
        elif h.source.value == "fallback":
            kind, title = "fallback", f"T_max fallback: {h.criticality.value}"
        else:
            what = "New incident" if h.kind == "new" else "Seen again"
            kind, title = "decision", f"{what}: {h.criticality.value}, risk {h.risk_score:g} ({h.source.value})"
        if kind in ("decision", "fallback") and not h.announced:
            title += " — recorded, not announced"
        entries.append(Entry(h.at, kind, title, h.message, level=h.criticality, observation_id=h.observation_id))
    for d in deliveries:
        tries = _attempts(attempts.get(d.delivery_id, []))
        title = f"{d.channel.value} to {d.recipient.value}: {d.status.value.replace('_', ' ')}"
        if d.attempts:
            title += f" after {d.attempts} attempt{'s' if d.attempts != 1 else ''}"
        entries.append(Entry(d.created_at, "delivery", title, d.last_error or "", status=d.status.value,
                             observation_id=d.observation_id, attempts=tries, delivery=d))
    for s in incident.suppressed:
        where = s.channel.value if s.channel else (s.recipient.value if s.recipient else "all channels")
        entries.append(Entry(s.at, "suppressed", f"Not sent ({s.reason.value}): {where}", s.detail,
                             status=s.reason.value, observation_id=s.observation_id))
    for n in incident.notes:
        title = {NoteKind.ACKNOWLEDGED: "Acknowledged", NoteKind.RESOLVED: "Resolved by an operator",
                 NoteKind.NOTE: "Note"}[n.kind]
        entries.append(Entry(n.at, "note", title, n.comment, status=n.kind.value, author=n.author))
    order = {"note": 0, "resolved": 1, "renotify": 2, "decision": 3, "fallback": 3, "suppressed": 4, "delivery": 5}
    # Newest first; at the same instant the cause above its effects (a decision above the deliveries and
    # suppressions it made, an operator's note above what it retired).
    return sorted(entries, key=lambda e: (-e.at.timestamp(), order[e.kind]))


def delivery_counts(deliveries: list[Delivery]) -> dict[str, int]:
    counts = {s.value: 0 for s in DeliveryStatus}
    for d in deliveries:
        counts[d.status.value] += 1
    return counts


def selected_decision(decisions: list[StoredDecision], observation_id: str | None) -> StoredDecision | None:
    """The decision to describe: the newest for the chosen observation, else the incident's newest."""
    chosen = [s for s in decisions if s.decision.observation_id == observation_id] if observation_id else []
    pool = chosen or decisions
    return pool[-1] if pool else None
