"""The durable outbox: decisions, incidents, deliveries, attempts, silences and T_max watches in
SQLite (WAL). All the dispatcher's SQL lives here, behind narrow methods (a PostgreSQL backend can
implement the same ones).

A decision and its pending deliveries are written in one transaction before the bus handler returns,
so the upstream acknowledgement means "stored". Each delivery carries its schedule (`next_attempt_at`,
`retry_until`), so after a crash (kill -9) every delivery that is not `delivered` or `dead_letter` is
loaded again and its retries continue by time, with the same idempotency key.
WAL with synchronous=NORMAL survives a process crash; SAYSO_DB_SYNC_FULL adds fsync per commit for
power loss. `PRAGMA user_version` is the schema version; older files are migrated on open.

Observations: for each observation whose decision touched an incident, its captions, and the JPEG the
edge published when that decision opened or announced the incident (what the robot saw when it said
something), kept for the console beside the decision's Grad-CAM overlay.
"""

from __future__ import annotations

import json
import sqlite3
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from services.dispatcher.records import UNFINISHED, DeliveryRow, IncidentRow, Note, Watch
from shared.contracts import (
    Channel,
    Decision,
    Delivery,
    DeliveryStatus,
    Incident,
    IncidentState,
    Recipient,
)
from shared.policy import Level

SCHEMA_VERSION = 3  # 3: the observations table (what the robot saw, for the console)

SCHEMA = """
CREATE TABLE IF NOT EXISTS decisions (
    decision_id TEXT PRIMARY KEY,
    observation_id TEXT NOT NULL,
    robot_id TEXT NOT NULL,
    zone TEXT NOT NULL,
    hazard TEXT NOT NULL,
    criticality TEXT NOT NULL,
    incident_id TEXT,
    created_at TEXT NOT NULL,
    doc TEXT NOT NULL,
    overlay BLOB
);
CREATE INDEX IF NOT EXISTS decisions_zone ON decisions (robot_id, zone, created_at);
CREATE INDEX IF NOT EXISTS decisions_observation ON decisions (observation_id, created_at);
CREATE TABLE IF NOT EXISTS incidents (
    incident_id TEXT PRIMARY KEY,
    robot_id TEXT NOT NULL,
    zone TEXT NOT NULL,
    hazard TEXT NOT NULL,
    criticality TEXT NOT NULL,
    state TEXT NOT NULL,
    opened_at TEXT NOT NULL,
    updated_at TEXT NOT NULL,
    last_seen_at TEXT NOT NULL,
    announced_at TEXT NOT NULL,
    renotified INTEGER NOT NULL DEFAULT 0,
    doc TEXT NOT NULL
);
CREATE INDEX IF NOT EXISTS incidents_key ON incidents (robot_id, zone, hazard, state);
CREATE TABLE IF NOT EXISTS deliveries (
    delivery_id TEXT PRIMARY KEY,
    decision_id TEXT NOT NULL,
    observation_id TEXT NOT NULL,
    incident_id TEXT,
    robot_id TEXT NOT NULL,
    channel TEXT NOT NULL,
    recipient TEXT NOT NULL,
    target TEXT NOT NULL,
    status TEXT NOT NULL,
    attempts INTEGER NOT NULL DEFAULT 0,
    idempotency_key TEXT NOT NULL UNIQUE,
    last_error TEXT,
    priority INTEGER NOT NULL,
    deadline TEXT NOT NULL,
    note TEXT NOT NULL DEFAULT '',
    created_at TEXT NOT NULL,
    updated_at TEXT NOT NULL,
    next_attempt_at TEXT,
    retry_until TEXT,
    event_no INTEGER,
    reminder INTEGER NOT NULL DEFAULT 0,
    base_attempts INTEGER NOT NULL DEFAULT 0
);
CREATE INDEX IF NOT EXISTS deliveries_status ON deliveries (status);
CREATE INDEX IF NOT EXISTS deliveries_incident ON deliveries (incident_id);
CREATE INDEX IF NOT EXISTS deliveries_observation ON deliveries (observation_id);
CREATE TABLE IF NOT EXISTS attempts (
    delivery_id TEXT NOT NULL,
    attempt INTEGER NOT NULL,
    at TEXT NOT NULL,
    ok INTEGER NOT NULL,
    error TEXT
);
CREATE TABLE IF NOT EXISTS silences (
    silence_id TEXT PRIMARY KEY,
    doc TEXT NOT NULL,
    ends_at TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS watches (
    observation_id TEXT PRIMARY KEY,
    robot_id TEXT NOT NULL,
    zone TEXT NOT NULL,
    deadline TEXT NOT NULL,
    state TEXT NOT NULL,
    doc TEXT NOT NULL,
    triage TEXT
);
CREATE INDEX IF NOT EXISTS watches_state ON watches (state);
CREATE TABLE IF NOT EXISTS observations (
    observation_id TEXT PRIMARY KEY,
    robot_id TEXT NOT NULL,
    created_at TEXT NOT NULL,
    caption TEXT,
    region_caption TEXT,
    frame BLOB
);
"""

# Columns that version 2 added to `deliveries` (a version-1 file gets them with ALTER TABLE).
ADDED_DELIVERY_COLUMNS = {
    "next_attempt_at": "TEXT",
    "retry_until": "TEXT",
    "event_no": "INTEGER",
    "reminder": "INTEGER NOT NULL DEFAULT 0",
    "base_attempts": "INTEGER NOT NULL DEFAULT 0",
}

OPEN_STATES = (IncidentState.OPEN.value, IncidentState.ACKNOWLEDGED.value)
UNFINISHED_STATES = tuple(s.value for s in UNFINISHED)


def _ts(value: datetime) -> str:
    return value.isoformat()


def _dt(value: str) -> datetime:
    return datetime.fromisoformat(value)


def _opt_dt(value: str | None) -> datetime | None:
    return datetime.fromisoformat(value) if value else None


@dataclass(frozen=True)
class StoredDecision:
    """A decision as the store keeps it: its id, when it was stored, and whether an overlay came with it."""

    decision_id: str
    stored_at: datetime
    decision: Decision
    has_overlay: bool


@dataclass(frozen=True)
class SeenObservation:
    caption: str | None
    region_caption: str | None
    has_frame: bool


def event_no_of(idempotency_key: str) -> int:
    """The `e<N>` part of a version-1 key (`<scope>:<observation>:e<N>:<channel>[...]`): migration only."""
    for part in idempotency_key.split(":"):
        if part.startswith("e") and part[1:].isdigit():
            return int(part[1:])
    return 0


class Store:
    def __init__(self, path: Path | str, *, sync_full: bool = False) -> None:
        if str(path) != ":memory:":
            Path(path).parent.mkdir(parents=True, exist_ok=True)
        self.path = str(path)
        self._db = sqlite3.connect(self.path, isolation_level=None, check_same_thread=False)
        self._db.row_factory = sqlite3.Row
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute(f"PRAGMA synchronous={'FULL' if sync_full else 'NORMAL'}")
        self._db.execute("PRAGMA busy_timeout=5000")
        self._migrate()
        self._depth = 0

    def _migrate(self) -> None:
        """Create the tables, or bring a file from an earlier version up to SCHEMA_VERSION (additive)."""
        version = int(self._db.execute("PRAGMA user_version").fetchone()[0])
        if version >= SCHEMA_VERSION:
            return
        self._db.execute("BEGIN IMMEDIATE")
        try:
            have = {r["name"] for r in self._db.execute("PRAGMA table_info(deliveries)")}
            if have:  # a version-1 file: add the schedule and the structured note to `deliveries`
                for column, decl in ADDED_DELIVERY_COLUMNS.items():
                    if column not in have:
                        self._db.execute(f"ALTER TABLE deliveries ADD COLUMN {column} {decl}")
                self._db.execute(
                    "UPDATE deliveries SET reminder = CAST(substr(note, 10) AS INTEGER), note = 'renotify' "
                    "WHERE note LIKE 'renotify:%'")
                legacy = self._db.execute("SELECT delivery_id, idempotency_key FROM deliveries WHERE event_no IS NULL")
                for r in legacy.fetchall():
                    self._db.execute("UPDATE deliveries SET event_no=? WHERE delivery_id=?",
                                     (event_no_of(r["idempotency_key"]), r["delivery_id"]))
            for statement in SCHEMA.split(";"):
                if statement.strip():
                    self._db.execute(statement)
            self._db.execute(f"PRAGMA user_version={SCHEMA_VERSION}")
        except BaseException:
            self._db.execute("ROLLBACK")
            raise
        self._db.execute("COMMIT")

    def close(self) -> None:
        self._db.close()

    @property
    def journal_mode(self) -> str:
        return str(self._db.execute("PRAGMA journal_mode").fetchone()[0])

    @contextmanager
    def transaction(self) -> Iterator[None]:
        """One atomic unit; nested uses join the outer transaction."""
        if self._depth:
            self._depth += 1
            try:
                yield
            finally:
                self._depth -= 1
            return
        self._db.execute("BEGIN IMMEDIATE")
        self._depth = 1
        try:
            yield
        except BaseException:
            self._db.execute("ROLLBACK")
            raise
        else:
            self._db.execute("COMMIT")
        finally:
            self._depth = 0

    # -- decisions --------------------------------------------------------------------------------

    def add_decision(self, decision_id: str, decision: Decision, overlay: bytes | None, at: datetime) -> None:
        self._db.execute(
            "INSERT OR REPLACE INTO decisions VALUES (?,?,?,?,?,?,?,?,?,?)",
            (
                decision_id, decision.observation_id, decision.robot_id, decision.zone, decision.hazard,
                decision.criticality.value, decision.incident_id, _ts(at), decision.model_dump_json(), overlay,
            ),
        )

    def decision(self, decision_id: str) -> tuple[Decision, bytes | None] | None:
        row = self._db.execute("SELECT doc, overlay FROM decisions WHERE decision_id=?", (decision_id,)).fetchone()
        if row is None:
            return None
        return Decision.model_validate_json(row["doc"]), row["overlay"]

    def latest_observation_decision(self, observation_id: str) -> Decision | None:
        """The newest decision stored for an observation (what a get on the decision key answers)."""
        row = self._db.execute(
            "SELECT doc FROM decisions WHERE observation_id=? ORDER BY created_at DESC, rowid DESC LIMIT 1",
            (observation_id,),
        ).fetchone()
        return Decision.model_validate_json(row["doc"]) if row else None

    def incident_decisions(self, incident_id: str) -> list[StoredDecision]:
        """Every decision filed under an incident, oldest first, with whether it kept an overlay."""
        rows = self._db.execute(
            "SELECT decision_id, created_at, doc, overlay IS NOT NULL AS has_overlay FROM decisions "
            "WHERE incident_id=? ORDER BY created_at, rowid", (incident_id,))
        return [StoredDecision(r["decision_id"], _dt(r["created_at"]), Decision.model_validate_json(r["doc"]),
                               bool(r["has_overlay"])) for r in rows]

    def overlay(self, observation_id: str) -> bytes | None:
        """The Grad-CAM overlay JPEG stored with an observation's newest decision that has one."""
        row = self._db.execute(
            "SELECT overlay FROM decisions WHERE observation_id=? AND overlay IS NOT NULL "
            "ORDER BY created_at DESC, rowid DESC LIMIT 1", (observation_id,)).fetchone()
        return bytes(row["overlay"]) if row else None

    def save_observation(self, observation_id: str, robot_id: str, at: datetime, *, caption: str | None,
                         region_caption: str | None, frame: bytes | None) -> None:
        """What the console shows of an observation; a later decision for it fills in only what is missing."""
        self._db.execute(
            "INSERT INTO observations VALUES (?,?,?,?,?,?) ON CONFLICT (observation_id) DO UPDATE SET "
            "caption=COALESCE(caption, excluded.caption), region_caption=COALESCE(region_caption, "
            "excluded.region_caption), frame=COALESCE(frame, excluded.frame)",
            (observation_id, robot_id, _ts(at), caption or None, region_caption or None, frame))

    def frame(self, observation_id: str) -> bytes | None:
        row = self._db.execute("SELECT frame FROM observations WHERE observation_id=? AND frame IS NOT NULL",
                               (observation_id,)).fetchone()
        return bytes(row["frame"]) if row else None

    def observations(self, observation_ids: Iterable[str]) -> dict[str, SeenObservation]:
        """Captions and whether a frame is kept, for these observations (those the store has)."""
        ids = list(observation_ids)
        if not ids:
            return {}
        marks = ",".join("?" * len(ids))
        rows = self._db.execute(
            "SELECT observation_id, caption, region_caption, frame IS NOT NULL AS has_frame FROM observations "
            f"WHERE observation_id IN ({marks})", ids)
        return {r["observation_id"]: SeenObservation(r["caption"], r["region_caption"], bool(r["has_frame"]))
                for r in rows}

    def zones(self, limit: int = 500) -> list[tuple[str, str]]:
        """(robot, zone) pairs decisions have named, newest first: what the console offers to choose."""
        rows = self._db.execute(
            "SELECT robot_id, zone, MAX(created_at) AS last FROM decisions GROUP BY robot_id, zone "
            "ORDER BY last DESC LIMIT ?", (limit,))
        return [(r["robot_id"], r["zone"]) for r in rows]

    def last_hazard_decision(self, robot_id: str, zone: str) -> Decision | None:
        """The latest decision for the robot and zone that named a hazard (the fallback's 'last known k')."""
        row = self._db.execute(
            "SELECT doc FROM decisions WHERE robot_id=? AND zone=? AND hazard NOT IN ('none', 'unknown') "
            "ORDER BY created_at DESC, rowid DESC LIMIT 1",
            (robot_id, zone),
        ).fetchone()
        return Decision.model_validate_json(row["doc"]) if row else None

    # -- incidents --------------------------------------------------------------------------------

    def save_incident(self, row: IncidentRow) -> None:
        inc = row.incident
        doc = inc.model_dump_json(exclude={"deliveries"})
        self._db.execute(
            "INSERT OR REPLACE INTO incidents VALUES (?,?,?,?,?,?,?,?,?,?,?,?)",
            (
                inc.incident_id, inc.robot_id, inc.zone, inc.hazard, inc.criticality.value, inc.state.value,
                _ts(inc.opened_at), _ts(inc.updated_at), _ts(row.last_seen_at), _ts(row.announced_at),
                row.renotified, doc,
            ),
        )

    def _incident_row(self, row: sqlite3.Row) -> IncidentRow:
        incident = Incident.model_validate_json(row["doc"])
        return IncidentRow(incident, _dt(row["last_seen_at"]), _dt(row["announced_at"]), row["renotified"])

    def incident(self, incident_id: str) -> IncidentRow | None:
        row = self._db.execute("SELECT * FROM incidents WHERE incident_id=?", (incident_id,)).fetchone()
        return self._incident_row(row) if row else None

    def active_incident(self, robot_id: str, zone: str, hazard: str) -> IncidentRow | None:
        row = self._db.execute(
            "SELECT * FROM incidents WHERE robot_id=? AND zone=? AND hazard=? AND state IN (?,?) "
            "ORDER BY opened_at DESC LIMIT 1",
            (robot_id, zone, hazard, *OPEN_STATES),
        ).fetchone()
        return self._incident_row(row) if row else None

    def active_incidents(
        self, *, robot_id: str | None = None, zone: str | None = None, criticality: Level | None = None
    ) -> list[IncidentRow]:
        sql = "SELECT * FROM incidents WHERE state IN (?,?)"
        args: list[Any] = [*OPEN_STATES]
        if robot_id is not None:
            sql += " AND robot_id=?"
            args.append(robot_id)
        if zone is not None:
            sql += " AND zone=?"
            args.append(zone)
        if criticality is not None:
            sql += " AND criticality=?"
            args.append(criticality.value)
        return [self._incident_row(r) for r in self._db.execute(sql + " ORDER BY opened_at", args)]

    def list_incidents(
        self, *, robot_id: str | None, zone: str | None, state: str | None, limit: int,
        criticality: str | None = None, since: datetime | None = None, until: datetime | None = None,
    ) -> list[IncidentRow]:
        """Newest activity first. `since` / `until` bound `updated_at` (the incident's last activity)."""
        sql, args = "SELECT * FROM incidents WHERE 1=1", list[Any]()
        for column, value in (("robot_id", robot_id), ("zone", zone), ("state", state),
                              ("criticality", criticality)):
            if value is not None:
                sql += f" AND {column}=?"
                args.append(value)
        # Stored times are UTC ISO text (`_ts`), so text order is time order.
        if since is not None:
            sql += " AND updated_at >= ?"
            args.append(_ts(since.astimezone(UTC)))
        if until is not None:
            sql += " AND updated_at <= ?"
            args.append(_ts(until.astimezone(UTC)))
        sql += " ORDER BY updated_at DESC, opened_at DESC LIMIT ?"
        args.append(limit)
        return [self._incident_row(r) for r in self._db.execute(sql, args)]

    # -- deliveries -------------------------------------------------------------------------------

    def add_delivery(self, row: DeliveryRow) -> bool:
        """Insert a pending delivery; False when its idempotency key exists already."""
        d = row.delivery
        cur = self._db.execute(
            "INSERT OR IGNORE INTO deliveries (delivery_id, decision_id, observation_id, incident_id, robot_id, "
            "channel, recipient, target, status, attempts, idempotency_key, last_error, priority, deadline, note, "
            "created_at, updated_at, next_attempt_at, retry_until, event_no, reminder, base_attempts) "
            "VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
            (
                d.delivery_id, row.decision_id, d.observation_id, d.incident_id, row.robot_id, d.channel.value,
                d.recipient.value, d.target, d.status.value, d.attempts, d.idempotency_key, d.last_error,
                row.priority, _ts(row.deadline), row.note.value, _ts(d.created_at), _ts(d.updated_at),
                _ts(row.next_attempt_at) if row.next_attempt_at else None,
                _ts(row.retry_until) if row.retry_until else None, row.event_no, row.reminder, row.base_attempts,
            ),
        )
        return cur.rowcount == 1

    def update_delivery(self, row: DeliveryRow) -> None:
        """Store a delivery's status, attempts, error and schedule as they are now."""
        d = row.delivery
        self._db.execute(
            "UPDATE deliveries SET status=?, attempts=?, last_error=?, updated_at=?, next_attempt_at=? "
            "WHERE delivery_id=?",
            (d.status.value, d.attempts, d.last_error, _ts(d.updated_at),
             _ts(row.next_attempt_at) if row.next_attempt_at else None, d.delivery_id),
        )

    def update_unfinished(self, row: DeliveryRow) -> bool:
        """As `update_delivery`, but only while the stored delivery is still pending or retrying (a
        retry must not overwrite a dead letter or a re-drive decided meanwhile). False when it was not."""
        d = row.delivery
        cur = self._db.execute(
            "UPDATE deliveries SET status=?, attempts=?, last_error=?, updated_at=?, next_attempt_at=? "
            "WHERE delivery_id=? AND status IN (?,?)",
            (d.status.value, d.attempts, d.last_error, _ts(d.updated_at),
             _ts(row.next_attempt_at) if row.next_attempt_at else None, d.delivery_id, *UNFINISHED_STATES),
        )
        return cur.rowcount == 1

    def redrive(self, row: DeliveryRow) -> bool:
        """Open a new retry window for a dead letter: pending, due now, attempts counted from here."""
        d = row.delivery
        cur = self._db.execute(
            "UPDATE deliveries SET status=?, last_error=?, updated_at=?, next_attempt_at=?, retry_until=?, "
            "base_attempts=? WHERE delivery_id=? AND status=?",
            (d.status.value, d.last_error, _ts(d.updated_at),
             _ts(row.next_attempt_at) if row.next_attempt_at else None,
             _ts(row.retry_until) if row.retry_until else None, row.base_attempts, d.delivery_id,
             DeliveryStatus.DEAD_LETTER.value),
        )
        return cur.rowcount == 1

    def record_attempt(self, delivery_id: str, attempt: int, at: datetime, error: str | None) -> None:
        self._db.execute(
            "INSERT INTO attempts VALUES (?,?,?,?,?)", (delivery_id, attempt, _ts(at), int(error is None), error)
        )

    def incident_attempts(self, incident_id: str) -> dict[str, list[dict[str, Any]]]:
        """Every attempt at the deliveries of an incident, by delivery id, in order."""
        rows = self._db.execute(
            "SELECT a.delivery_id, a.attempt, a.at, a.ok, a.error FROM attempts a "
            "JOIN deliveries d ON d.delivery_id = a.delivery_id WHERE d.incident_id=? "
            "ORDER BY a.at, a.attempt, a.rowid", (incident_id,))
        found: dict[str, list[dict[str, Any]]] = {}
        for r in rows:
            found.setdefault(r["delivery_id"], []).append(
                {"attempt": r["attempt"], "at": r["at"], "ok": r["ok"], "error": r["error"]})
        return found

    def attempts(self, delivery_id: str) -> list[dict[str, Any]]:
        rows = self._db.execute(
            "SELECT attempt, at, ok, error FROM attempts WHERE delivery_id=? ORDER BY attempt, rowid", (delivery_id,)
        )
        return [dict(r) for r in rows]

    def _delivery_row(self, r: sqlite3.Row) -> DeliveryRow:
        d = Delivery(
            delivery_id=r["delivery_id"], observation_id=r["observation_id"], incident_id=r["incident_id"],
            channel=Channel(r["channel"]), recipient=Recipient(r["recipient"]), target=r["target"],
            status=DeliveryStatus(r["status"]), attempts=r["attempts"], idempotency_key=r["idempotency_key"],
            last_error=r["last_error"], created_at=_dt(r["created_at"]), updated_at=_dt(r["updated_at"]),
        )
        note = Note(r["note"]) if r["note"] in Note.__members__.values() else Note.ANNOUNCE
        return DeliveryRow(d, r["decision_id"], r["robot_id"], r["priority"], _dt(r["deadline"]), note,
                           reminder=r["reminder"], event_no=r["event_no"] or 0,
                           next_attempt_at=_opt_dt(r["next_attempt_at"]), retry_until=_opt_dt(r["retry_until"]),
                           base_attempts=r["base_attempts"])

    def delivery(self, delivery_id: str) -> DeliveryRow | None:
        r = self._db.execute("SELECT * FROM deliveries WHERE delivery_id=?", (delivery_id,)).fetchone()
        return self._delivery_row(r) if r else None

    def unfinished_deliveries(self) -> list[DeliveryRow]:
        rows = self._db.execute(
            "SELECT * FROM deliveries WHERE status IN (?,?) ORDER BY priority DESC, created_at, rowid",
            UNFINISHED_STATES,
        )
        return [self._delivery_row(r) for r in rows]

    def unfinished_for_incidents(self, incident_ids: Iterable[str]) -> list[DeliveryRow]:
        """The pending or retrying deliveries filed under these incidents."""
        ids = list(incident_ids)
        if not ids:
            return []
        marks = ",".join("?" * len(ids))
        rows = self._db.execute(
            f"SELECT * FROM deliveries WHERE status IN (?,?) AND incident_id IN ({marks}) ORDER BY created_at",
            (*UNFINISHED_STATES, *ids),
        )
        return [self._delivery_row(r) for r in rows]

    def unfinished_in_zone(self, robot_id: str, zone: str, channels: Iterable[Channel]) -> list[DeliveryRow]:
        """The pending or retrying deliveries on these channels for one robot's zone (by their decision)."""
        names = [c.value for c in channels]
        if not names:
            return []
        marks = ",".join("?" * len(names))
        rows = self._db.execute(
            "SELECT d.* FROM deliveries d JOIN decisions c ON c.decision_id = d.decision_id "
            f"WHERE d.status IN (?,?) AND d.robot_id=? AND c.zone=? AND d.channel IN ({marks}) ORDER BY d.created_at",
            (*UNFINISHED_STATES, robot_id, zone, *names),
        )
        return [self._delivery_row(r) for r in rows]

    def deliveries(
        self, *, incident_id: str | None = None, observation_id: str | None = None
    ) -> list[DeliveryRow]:
        if incident_id is not None:
            rows = self._db.execute(
                "SELECT * FROM deliveries WHERE incident_id=? ORDER BY created_at", (incident_id,)
            )
        else:
            rows = self._db.execute(
                "SELECT * FROM deliveries WHERE observation_id=? ORDER BY created_at", (observation_id,)
            )
        return [self._delivery_row(r) for r in rows]

    def all_deliveries(self) -> list[DeliveryRow]:
        return [self._delivery_row(r) for r in self._db.execute("SELECT * FROM deliveries ORDER BY created_at")]

    # -- silences ---------------------------------------------------------------------------------

    def save_silence(self, silence_id: str, doc: str, ends_at: datetime) -> None:
        self._db.execute("INSERT OR REPLACE INTO silences VALUES (?,?,?)", (silence_id, doc, _ts(ends_at)))

    def silences(self) -> list[str]:
        return [r["doc"] for r in self._db.execute("SELECT doc FROM silences ORDER BY ends_at")]

    def silence(self, silence_id: str) -> str | None:
        row = self._db.execute("SELECT doc FROM silences WHERE silence_id=?", (silence_id,)).fetchone()
        return str(row["doc"]) if row else None

    def delete_silence(self, silence_id: str) -> bool:
        return self._db.execute("DELETE FROM silences WHERE silence_id=?", (silence_id,)).rowcount == 1

    # -- T_max watches ----------------------------------------------------------------------------

    WATCH_DOC = frozenset({"context", "captured_at", "caption", "latency", "triage_announced",
                           "fallback_criticality", "fallback_incident"})

    def save_watch(self, w: Watch) -> None:
        self._db.execute(
            "INSERT OR REPLACE INTO watches VALUES (?,?,?,?,?,?,?)",
            (
                w.observation_id, w.robot_id, w.zone, _ts(w.deadline), w.state.value,
                w.model_dump_json(include=set(self.WATCH_DOC)),
                w.triage.model_dump_json() if w.triage is not None else None,
            ),
        )

    def _watch(self, r: sqlite3.Row) -> Watch:
        doc = json.loads(r["doc"])
        triage = json.loads(r["triage"]) if r["triage"] else None
        return Watch.model_validate({**doc, "observation_id": r["observation_id"], "robot_id": r["robot_id"],
                                     "zone": r["zone"], "deadline": r["deadline"], "state": r["state"],
                                     "triage": triage})

    def watch(self, observation_id: str) -> Watch | None:
        r = self._db.execute("SELECT * FROM watches WHERE observation_id=?", (observation_id,)).fetchone()
        return self._watch(r) if r else None

    def forget_watches(self, before: datetime) -> int:
        """Drop settled T_max watches whose deadline is long past (they only matter for late answers)."""
        return self._db.execute("DELETE FROM watches WHERE state != 'waiting' AND deadline < ?",
                                (_ts(before),)).rowcount

    def waiting_watches(self) -> list[Watch]:
        return [self._watch(r) for r in self._db.execute("SELECT * FROM watches WHERE state='waiting'")]

    def latest_decision(self, incident_id: str) -> tuple[str, Decision] | None:
        row = self._db.execute(
            "SELECT decision_id, doc FROM decisions WHERE incident_id=? ORDER BY created_at DESC, rowid DESC LIMIT 1",
            (incident_id,),
        ).fetchone()
        return (row["decision_id"], Decision.model_validate_json(row["doc"])) if row else None
