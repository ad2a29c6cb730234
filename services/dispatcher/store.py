"""The durable outbox: decisions, incidents, deliveries, attempts, silences and T_max watches in
SQLite (WAL).

A decision and its pending deliveries are written in one transaction before the bus handler returns,
so the upstream acknowledgement means "stored". After a crash (kill -9) every delivery that is not
`delivered` or `dead_letter` is loaded again and sent with the same idempotency key.
WAL with synchronous=NORMAL survives a process crash; SAYSO_DB_SYNC_FULL adds fsync per commit for
power loss.
"""

from __future__ import annotations

import json
import sqlite3
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import Any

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
    updated_at TEXT NOT NULL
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
"""

OPEN_STATES = (IncidentState.OPEN.value, IncidentState.ACKNOWLEDGED.value)


@dataclass
class DeliveryRow:
    """A delivery plus what the worker needs to send it (not part of the public document)."""

    delivery: Delivery
    decision_id: str
    robot_id: str
    priority: int  # criticality rank: 2 High, 1 Medium, 0 Low
    deadline: datetime
    note: str  # "announce", "renotify:N", "reset", "fallback", ...


@dataclass
class IncidentRow:
    incident: Incident
    last_seen_at: datetime
    announced_at: datetime
    renotified: int


@dataclass
class Watch:
    """An observation whose T_max clock is running."""

    observation_id: str
    robot_id: str
    zone: str
    deadline: datetime
    state: str  # waiting | decided | fallback
    doc: dict[str, Any]  # context, captured_at, caption
    triage: dict[str, Any] | None


def _ts(value: datetime) -> str:
    return value.isoformat()


def _dt(value: str) -> datetime:
    return datetime.fromisoformat(value)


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
        self._db.executescript(SCHEMA)
        self._depth = 0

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
        self, *, robot_id: str | None, zone: str | None, state: str | None, limit: int
    ) -> list[IncidentRow]:
        sql, args = "SELECT * FROM incidents WHERE 1=1", list[Any]()
        for column, value in (("robot_id", robot_id), ("zone", zone), ("state", state)):
            if value is not None:
                sql += f" AND {column}=?"
                args.append(value)
        sql += " ORDER BY updated_at DESC, opened_at DESC LIMIT ?"
        args.append(limit)
        return [self._incident_row(r) for r in self._db.execute(sql, args)]

    # -- deliveries -------------------------------------------------------------------------------

    def add_delivery(self, row: DeliveryRow) -> bool:
        """Insert a pending delivery; False when its idempotency key exists already."""
        d = row.delivery
        cur = self._db.execute(
            "INSERT OR IGNORE INTO deliveries VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
            (
                d.delivery_id, row.decision_id, d.observation_id, d.incident_id, row.robot_id, d.channel.value,
                d.recipient.value, d.target, d.status.value, d.attempts, d.idempotency_key, d.last_error,
                row.priority, _ts(row.deadline), row.note, _ts(d.created_at), _ts(d.updated_at),
            ),
        )
        return cur.rowcount == 1

    def update_delivery(self, d: Delivery) -> None:
        self._db.execute(
            "UPDATE deliveries SET status=?, attempts=?, last_error=?, updated_at=? WHERE delivery_id=?",
            (d.status.value, d.attempts, d.last_error, _ts(d.updated_at), d.delivery_id),
        )

    def record_attempt(self, delivery_id: str, attempt: int, at: datetime, error: str | None) -> None:
        self._db.execute(
            "INSERT INTO attempts VALUES (?,?,?,?,?)", (delivery_id, attempt, _ts(at), int(error is None), error)
        )

    def attempts(self, delivery_id: str) -> list[dict[str, Any]]:
        rows = self._db.execute(
            "SELECT attempt, at, ok, error FROM attempts WHERE delivery_id=? ORDER BY attempt", (delivery_id,)
        )
        return [dict(r) for r in rows]

    def _delivery_row(self, r: sqlite3.Row) -> DeliveryRow:
        d = Delivery(
            delivery_id=r["delivery_id"], observation_id=r["observation_id"], incident_id=r["incident_id"],
            channel=Channel(r["channel"]), recipient=Recipient(r["recipient"]), target=r["target"],
            status=DeliveryStatus(r["status"]), attempts=r["attempts"], idempotency_key=r["idempotency_key"],
            last_error=r["last_error"], created_at=_dt(r["created_at"]), updated_at=_dt(r["updated_at"]),
        )
        return DeliveryRow(d, r["decision_id"], r["robot_id"], r["priority"], _dt(r["deadline"]), r["note"])

    def unfinished_deliveries(self) -> list[DeliveryRow]:
        rows = self._db.execute(
            "SELECT * FROM deliveries WHERE status IN (?,?) ORDER BY priority DESC, created_at, rowid",
            (DeliveryStatus.PENDING.value, DeliveryStatus.RETRYING.value),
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

    def save_watch(self, w: Watch) -> None:
        self._db.execute(
            "INSERT OR REPLACE INTO watches VALUES (?,?,?,?,?,?,?)",
            (
                w.observation_id, w.robot_id, w.zone, _ts(w.deadline), w.state, json.dumps(w.doc),
                json.dumps(w.triage) if w.triage is not None else None,
            ),
        )

    def _watch(self, r: sqlite3.Row) -> Watch:
        triage = json.loads(r["triage"]) if r["triage"] else None
        return Watch(r["observation_id"], r["robot_id"], r["zone"], _dt(r["deadline"]), r["state"],
                     json.loads(r["doc"]), triage)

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
