"""The durable outbox: decisions, incidents, deliveries, attempts, silences, T_max watches and zone alarms,
in SQLite (the embedded default) or PostgreSQL (`SAYSO_DB_URL`, several dispatchers on one database). All
the dispatcher's SQL lives here, written once for both (backends.py runs it), behind narrow methods.

A decision and its pending deliveries are written in one transaction before the bus handler returns,
so the upstream acknowledgement means "stored". Each delivery carries its schedule (`next_attempt_at`,
`retry_until`) and its lease (`claimed_by`, `claim_until`: the dispatcher that sends it, until when),
so after a crash (kill -9) every delivery that is not `delivered` or `dead_letter` is claimed again —
by the restarted process, or by another dispatcher once the lease has run out — and its retries continue
by time, with the same idempotency key. Admission runs inside one transaction that first takes
`lock(robot, zone)`, so two dispatchers never open two incidents for one key (a unique partial index
makes it the database's rule too) and an observation's T_max fallback and its answer never cross.

Disarms: the zones and robots whose notifications are switched off (detection and incidents go on).

Observations: for each observation whose decision touched an incident, its captions, and the JPEG the
edge published when that decision opened or announced the incident (what the robot saw when it said
something), kept for the console beside the decision's Grad-CAM overlay.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from services.dispatcher.records import UNFINISHED, DeliveryRow, IncidentRow, Note, Watch
from services.dispatcher.store.backends import Backend, open_backend
from services.dispatcher.store.schema import SCHEMA_VERSION
from shared.contracts import (
    Channel,
    Decision,
    Delivery,
    DeliveryStatus,
    Disarm,
    Incident,
    IncidentState,
    Recipient,
)
from shared.policy import Level

__all__ = ["SCHEMA_VERSION", "SeenObservation", "Store", "StoredDecision", "event_no_of"]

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


def _upsert(table: str, key: str, columns: tuple[str, ...]) -> str:
    """INSERT, or UPDATE every other column when the key exists (both dialects read it)."""
    keys = {k.strip() for k in key.split(",")}
    sets = ", ".join(f"{c}=excluded.{c}" for c in columns if c not in keys)
    return (f"INSERT INTO {table} ({', '.join(columns)}) VALUES ({', '.join('?' * len(columns))}) "
            f"ON CONFLICT ({key}) DO UPDATE SET {sets}")


DECISION_COLUMNS = ("decision_id", "observation_id", "robot_id", "zone", "hazard", "criticality", "incident_id",
                    "created_at", "doc", "overlay")
INCIDENT_COLUMNS = ("incident_id", "robot_id", "zone", "hazard", "criticality", "state", "opened_at", "updated_at",
                    "last_seen_at", "announced_at", "renotified", "doc")
WATCH_COLUMNS = ("observation_id", "robot_id", "zone", "deadline", "state", "doc", "triage")
DELIVERY_COLUMNS = ("delivery_id", "decision_id", "observation_id", "incident_id", "robot_id", "channel", "recipient",
                    "target", "status", "attempts", "idempotency_key", "last_error", "priority", "deadline", "note",
                    "created_at", "updated_at", "next_attempt_at", "retry_until", "event_no", "reminder",
                    "base_attempts", "claimed_by", "claim_until")
SAVE_DECISION = _upsert("decisions", "decision_id", DECISION_COLUMNS)
SAVE_INCIDENT = _upsert("incidents", "incident_id", INCIDENT_COLUMNS)
SAVE_WATCH = _upsert("watches", "observation_id", WATCH_COLUMNS)


class Store:
    """`location`: a SQLite path, or a `postgresql://` URL (settings: SAYSO_DB_URL, else SAYSO_DB_PATH)."""

    def __init__(self, location: Path | str, *, sync_full: bool = False, backend: Backend | None = None) -> None:
        self._backend = backend or open_backend(location, sync_full=sync_full)
        self._db = self._backend
        self.path = self._backend.location
        self._depth = 0

    @property
    def dialect(self) -> str:
        return self._backend.dialect

    @property
    def exclusive(self) -> bool:
        """One dispatcher per database (SQLite): at start it takes over what a predecessor had claimed."""
        return self._backend.exclusive

    def close(self) -> None:
        self._db.close()

    @property
    def journal_mode(self) -> str:
        return str(getattr(self._backend, "journal_mode", self.dialect))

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
        self._backend.begin()
        self._depth = 1
        try:
            yield
        except BaseException:
            self._backend.rollback()
            raise
        else:
            self._backend.commit()
        finally:
            self._depth = 0

    def lock(self, *scope: str) -> None:
        """Inside a transaction: hold the lock named by `scope` (e.g. robot, zone) until it ends, so the
        dispatchers sharing this database take their turns on it (SQLite: the file's write lock does)."""
        if not self._depth:
            raise RuntimeError("store.lock() is for use inside store.transaction()")
        self._backend.lock("\x1f".join(scope))

    # -- decisions --------------------------------------------------------------------------------

    def add_decision(self, decision_id: str, decision: Decision, overlay: bytes | None, at: datetime) -> None:
        self._db.execute(
            SAVE_DECISION,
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
        # Columns qualified by the table: PostgreSQL finds a bare name in SET ambiguous (existing or excluded).
        self._db.execute(
            "INSERT INTO observations (observation_id, robot_id, created_at, caption, region_caption, frame) "
            "VALUES (?,?,?,?,?,?) ON CONFLICT (observation_id) DO UPDATE SET "
            "caption=COALESCE(observations.caption, excluded.caption), "
            "region_caption=COALESCE(observations.region_caption, excluded.region_caption), "
            "frame=COALESCE(observations.frame, excluded.frame)",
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
            "SELECT robot_id, zone, MAX(created_at) AS last_at FROM decisions GROUP BY robot_id, zone "
            "ORDER BY last_at DESC LIMIT ?", (limit,))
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
            SAVE_INCIDENT,
            (
                inc.incident_id, inc.robot_id, inc.zone, inc.hazard, inc.criticality.value, inc.state.value,
                _ts(inc.opened_at), _ts(inc.updated_at), _ts(row.last_seen_at), _ts(row.announced_at),
                row.renotified, doc,
            ),
        )

    def _incident_row(self, row: Any) -> IncidentRow:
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
            f"INSERT INTO deliveries ({', '.join(DELIVERY_COLUMNS)}) VALUES ({', '.join('?' * len(DELIVERY_COLUMNS))}) "
            "ON CONFLICT DO NOTHING",
            (
                d.delivery_id, row.decision_id, d.observation_id, d.incident_id, row.robot_id, d.channel.value,
                d.recipient.value, d.target, d.status.value, d.attempts, d.idempotency_key, d.last_error,
                row.priority, _ts(row.deadline), row.note.value, _ts(d.created_at), _ts(d.updated_at),
                _ts(row.next_attempt_at) if row.next_attempt_at else None,
                _ts(row.retry_until) if row.retry_until else None, row.event_no, row.reminder, row.base_attempts,
                row.claimed_by, _ts(row.claim_until) if row.claim_until else None,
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
            "base_attempts=?, claimed_by=?, claim_until=? WHERE delivery_id=? AND status=?",
            (d.status.value, d.last_error, _ts(d.updated_at),
             _ts(row.next_attempt_at) if row.next_attempt_at else None,
             _ts(row.retry_until) if row.retry_until else None, row.base_attempts, row.claimed_by,
             _ts(row.claim_until) if row.claim_until else None, d.delivery_id, DeliveryStatus.DEAD_LETTER.value),
        )
        return cur.rowcount == 1

    def record_attempt(self, delivery_id: str, attempt: int, at: datetime, error: str | None) -> None:
        self._db.execute("INSERT INTO attempts (delivery_id, attempt, at, ok, error) VALUES (?,?,?,?,?)",
                         (delivery_id, attempt, _ts(at), int(error is None), error))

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
        return [{k: r[k] for k in ("attempt", "at", "ok", "error")} for r in rows]

    def _delivery_row(self, r: Any) -> DeliveryRow:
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
                           base_attempts=r["base_attempts"], claimed_by=r["claimed_by"],
                           claim_until=_opt_dt(r["claim_until"]))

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
                "SELECT * FROM deliveries WHERE incident_id=? ORDER BY created_at, rowid", (incident_id,)
            )
        else:
            rows = self._db.execute(
                "SELECT * FROM deliveries WHERE observation_id=? ORDER BY created_at, rowid", (observation_id,)
            )
        return [self._delivery_row(r) for r in rows]

    def all_deliveries(self) -> list[DeliveryRow]:
        return [self._delivery_row(r) for r in self._db.execute("SELECT * FROM deliveries ORDER BY created_at, rowid")]

    # -- silences ---------------------------------------------------------------------------------

    def save_silence(self, silence_id: str, doc: str, ends_at: datetime) -> None:
        self._db.execute(_upsert("silences", "silence_id", ("silence_id", "doc", "ends_at")),
                         (silence_id, doc, _ts(ends_at)))

    def silences(self) -> list[str]:
        return [r["doc"] for r in self._db.execute("SELECT doc FROM silences ORDER BY ends_at")]

    def silence(self, silence_id: str) -> str | None:
        row = self._db.execute("SELECT doc FROM silences WHERE silence_id=?", (silence_id,)).fetchone()
        return str(row["doc"]) if row else None

    def delete_silence(self, silence_id: str) -> bool:
        return self._db.execute("DELETE FROM silences WHERE silence_id=?", (silence_id,)).rowcount == 1

    # -- disarms ----------------------------------------------------------------------------------

    def save_disarm(self, disarm: Disarm) -> None:
        self._db.execute(
            "INSERT INTO disarms (disarm_id, robot_id, zone, since, doc) VALUES (?,?,?,?,?) "
            "ON CONFLICT (disarm_id) DO UPDATE SET doc = excluded.doc",
            (disarm.disarm_id, disarm.robot_id, disarm.zone, _ts(disarm.since), disarm.model_dump_json()))

    def disarms(self) -> list[Disarm]:
        """Every zone and robot whose notifications are off, oldest first."""
        return [Disarm.model_validate_json(r["doc"])
                for r in self._db.execute("SELECT doc FROM disarms ORDER BY since, disarm_id")]

    def delete_disarm(self, disarm_id: str) -> bool:
        return self._db.execute("DELETE FROM disarms WHERE disarm_id=?", (disarm_id,)).rowcount == 1

    # -- T_max watches ----------------------------------------------------------------------------

    WATCH_DOC = frozenset({"context", "captured_at", "caption", "latency", "triage_announced",
                           "fallback_criticality", "fallback_incident", "final_decided"})

    def save_watch(self, w: Watch) -> None:
        self._db.execute(SAVE_WATCH, self._watch_values(w))

    def add_watch(self, w: Watch) -> bool:
        """Store a new watch unless the observation has one (another dispatcher saw it first): True when new."""
        cur = self._db.execute(f"INSERT INTO watches ({', '.join(WATCH_COLUMNS)}) VALUES (?,?,?,?,?,?,?) "
                               "ON CONFLICT DO NOTHING", self._watch_values(w))
        return cur.rowcount == 1

    def _watch_values(self, w: Watch) -> tuple[Any, ...]:
        return (w.observation_id, w.robot_id, w.zone, _ts(w.deadline), w.state.value,
                w.model_dump_json(include=set(self.WATCH_DOC)),
                w.triage.model_dump_json() if w.triage is not None else None)

    def _watch(self, r: Any) -> Watch:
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

    # -- leases: which dispatcher sends which delivery ------------------------------------------------

    def claim_unfinished(self, replica: str, now: datetime, until: datetime, *, limit: int = 10_000,
                         steal: bool = False) -> list[DeliveryRow]:
        """Lease to `replica` (until `until`) the unfinished deliveries nobody holds: never claimed, or their
        lease over. With `steal`, every one not already its own (a lone dispatcher restarting on its file)."""
        rows = self._backend.claim(replica, _ts(now), _ts(until), limit, steal)
        found = [self._delivery_row(r) for r in rows]
        found.sort(key=lambda r: (-r.priority, r.delivery.created_at))
        return found

    def renew_claims(self, replica: str, until: datetime) -> set[str]:
        """Extend `replica`'s leases on its unfinished deliveries; the ids it still holds."""
        rows = self._db.execute(
            "UPDATE deliveries SET claim_until=? WHERE claimed_by=? AND status IN (?,?) RETURNING delivery_id",
            (_ts(until), replica, *UNFINISHED_STATES))
        return {r["delivery_id"] for r in rows}

    def release_claims(self, replica: str) -> int:
        """`replica` stops: its unfinished deliveries are free for the others at once."""
        return self._db.execute("UPDATE deliveries SET claimed_by=NULL, claim_until=NULL WHERE claimed_by=? AND "
                                "status IN (?,?)", (replica, *UNFINISHED_STATES)).rowcount

    # -- zone alarms ------------------------------------------------------------------------------

    def alarm_on(self, robot_id: str, zone: str) -> bool | None:
        """The alarm state last routed to a robot's zone (None: never), by whichever dispatcher routed it."""
        row = self._db.execute("SELECT alarm_on FROM zone_alarms WHERE robot_id=? AND zone=?",
                               (robot_id, zone)).fetchone()
        return bool(row["alarm_on"]) if row else None

    def set_alarm(self, robot_id: str, zone: str, on: bool, at: datetime) -> None:
        self._db.execute(_upsert("zone_alarms", "robot_id, zone", ("robot_id", "zone", "alarm_on", "updated_at")),
                         (robot_id, zone, int(on), _ts(at)))
