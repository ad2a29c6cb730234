"""Outboxes written by earlier versions open at the current one. Schema 1 (`data/schema_v1.sql`, copied
from it): `deliveries` gains its schedule columns, the old `renotify:N` notes and `e<N>` keys are read into
their fields, and what was pending is resumed and sent with the same idempotency keys. Schemas 3 and 4
gain the leases, the one-open-incident index and (5) the `disarms` table, keeping every row."""

from __future__ import annotations

import json
import sqlite3
from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import pytest

from services.dispatcher.records import Note, WatchState
from services.dispatcher.store import SCHEMA_VERSION, Store
from shared.contracts import Disarm
from shared.decide import make_decision
from shared.settings import Settings
from tests.dispatcher.conftest import DATA, Running, medium
from tests.dispatcher.harness import Receiver, Robot, until

T = "2026-01-01T11:59:00+00:00"


def _v1_outbox(path: Path) -> tuple[str, str]:
    """A schema-1 file with one decision, its incident, two unfinished webhook deliveries (an
    announcement and a second reminder) and a T_max watch, as the previous version wrote them."""
    event = medium(robot="r1", zone="hall")
    decision = make_decision(event)
    decision.incident_id = "inc1"
    doc = json.loads(decision.model_dump_json())
    doc.pop("suppressed")  # the previous version's decision documents have no such field
    incident = {"incident_id": "inc1", "robot_id": "r1", "zone": "hall", "hazard": "spill", "criticality": "Medium",
                "state": "open", "opened_at": T, "updated_at": T, "history": [], "suppressed": []}
    db = sqlite3.connect(path)
    db.executescript((DATA / "schema_v1.sql").read_text())
    db.execute("INSERT INTO decisions VALUES (?,?,?,?,?,?,?,?,?,?)",
               ("dec1", decision.observation_id, "r1", "hall", "spill", "Medium", "inc1", T, json.dumps(doc), None))
    db.execute("INSERT INTO incidents VALUES (?,?,?,?,?,?,?,?,?,?,?,?)",
               ("inc1", "r1", "hall", "spill", "Medium", "open", T, T, T, T, 2, json.dumps(incident)))
    obs = decision.observation_id
    announce, reminder = f"inc1:{obs}:e0:webhook", f"inc1:{obs}:e3:webhook:renotify:2"
    for delivery_id, key, note, status in (("d1", announce, "announce", "pending"),
                                           ("d2", reminder, "renotify:2", "retrying")):
        db.execute("INSERT INTO deliveries VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
                   (delivery_id, "dec1", obs, "inc1", "r1", "webhook", "remote", "http://x/hook", status, 1, key,
                    "answered 503", 1, T, note, T, T))
    watch = {"context": {"location_type": "corridor", "zone": "hall", "people_count": 0, "vulnerable_present": False},
             "captured_at": T, "caption": "a wet floor", "latency": {"camera_s": 0.5}, "fallback_criticality": "Medium",
             "fallback_incident": "inc1"}
    db.execute("INSERT INTO watches VALUES (?,?,?,?,?,?,?)", ("obs9", "r1", "hall", T, "fallback", json.dumps(watch),
                                                              None))
    db.commit()
    db.close()
    return announce, reminder


def test_a_version_1_outbox_is_migrated_on_open(tmp_path: Path) -> None:
    path = tmp_path / "sayso.db"
    announce, reminder = _v1_outbox(path)
    store = Store(path)
    try:
        columns = {r[1] for r in store._db.execute("PRAGMA table_info(deliveries)")}
        assert {"next_attempt_at", "retry_until", "event_no", "reminder", "base_attempts"} <= columns
        assert store._db.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION
        rows = {r.delivery.idempotency_key: r for r in store.unfinished_deliveries()}
        assert rows[announce].note is Note.ANNOUNCE and rows[announce].reminder == 0 and rows[announce].event_no == 0
        assert rows[reminder].note is Note.RENOTIFY and rows[reminder].reminder == 2 and rows[reminder].event_no == 3
        assert rows[reminder].retry_until is None and rows[reminder].delivery.attempts == 1
        watch = store.watch("obs9")
        assert watch is not None and watch.state is WatchState.FALLBACK and watch.caption == "a wet floor"
        assert watch.fallback_incident == "inc1" and watch.captured_at == datetime(2026, 1, 1, 11, 59, tzinfo=UTC)
        found = store.decision("dec1")
        assert found is not None and found[0].suppressed == []
    finally:
        store.close()
    Store(path).close()  # opening a migrated file again changes nothing


async def test_a_migrated_outbox_resumes_its_deliveries(tmp_path: Path, make_dispatcher: Callable[..., Any],
                                                        robot: Robot, webhook: Receiver) -> None:
    path = tmp_path / "sayso.db"
    announce, reminder = _v1_outbox(path)
    running: Running = await make_dispatcher(Settings(db_path=path, tts="none",
                                                      webhook_remote_url=f"{webhook.url}/hook"))
    await until(lambda: set(webhook.processed) == {announce, reminder}, what="both resumed")
    sent = webhook.processed[reminder].json()
    assert sent["kind"] == "renotify" and sent["reminder"] == 2 and sent["message"].startswith("Reminder 2")
    assert webhook.processed[announce].json()["kind"] == "announce"
    await running.sent()
    assert {r.delivery.status.value for r in running.dispatcher.store.all_deliveries()} == {"delivered"}


def _v3_outbox(path: Path, *, twice: bool = False) -> None:
    """A schema-3 file (`data/schema_v3.sql`, copied from the version before issue 13): an open incident,
    a pending delivery and an observation the console shows; with `twice`, a second open incident for
    the same key (which version 4's unique index refuses)."""
    event = medium(robot="r1", zone="hall")
    decision = make_decision(event)
    decision.incident_id = "inc1"
    incident = {"incident_id": "inc1", "robot_id": "r1", "zone": "hall", "hazard": "spill", "criticality": "Medium",
                "state": "open", "opened_at": T, "updated_at": T, "history": [], "suppressed": []}
    db = sqlite3.connect(path)
    db.executescript((DATA / "schema_v3.sql").read_text())
    db.execute("INSERT INTO decisions VALUES (?,?,?,?,?,?,?,?,?,?)",
               ("dec1", decision.observation_id, "r1", "hall", "spill", "Medium", "inc1", T,
                decision.model_dump_json(), b"\xff\xd8overlay"))
    for incident_id in ("inc1", "inc2") if twice else ("inc1",):
        db.execute("INSERT INTO incidents VALUES (?,?,?,?,?,?,?,?,?,?,?,?)",
                   (incident_id, "r1", "hall", "spill", "Medium", "open", T, T, T, T, 0,
                    json.dumps({**incident, "incident_id": incident_id})))
    db.execute("INSERT INTO deliveries VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
               ("d1", "dec1", decision.observation_id, "inc1", "r1", "webhook", "remote", "http://x/hook", "pending",
                0, f"inc1:{decision.observation_id}:e0:webhook", None, 1, T, "announce", T, T, T, None, 0, 0, 0))
    db.execute("INSERT INTO observations VALUES (?,?,?,?,?,?)",
               (decision.observation_id, "r1", T, "a wet floor", None, b"\xff\xd8frame"))
    db.commit()
    db.close()


def test_a_version_3_outbox_opens_with_leases_and_the_one_open_incident_rule(tmp_path: Path) -> None:
    path = tmp_path / "sayso.db"
    _v3_outbox(path)
    store = Store(path)
    try:
        assert store._db.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION
        columns = {r[1] for r in store._db.execute("PRAGMA table_info(deliveries)")}
        assert {"claimed_by", "claim_until"} <= columns
        [row] = store.unfinished_deliveries()
        assert row.claimed_by is None and row.delivery.idempotency_key.startswith("inc1:")
        seen = store.observations([row.delivery.observation_id])[row.delivery.observation_id]
        assert seen.caption == "a wet floor" and seen.has_frame and store.overlay(row.delivery.observation_id)
        assert [d.decision_id for d in store.incident_decisions("inc1")] == ["dec1"]
        assert store.alarm_on("r1", "hall") is None  # zone_alarms exists, empty
        with pytest.raises(sqlite3.IntegrityError):  # the index is there: a second open incident is refused
            store._db.execute("INSERT INTO incidents SELECT 'inc9', robot_id, zone, hazard, criticality, state, "
                              "opened_at, updated_at, last_seen_at, announced_at, renotified, doc FROM incidents")
    finally:
        store.close()
    Store(path).close()


def test_a_version_3_outbox_gains_the_disarms_table_too(tmp_path: Path) -> None:
    path = tmp_path / "sayso.db"
    _v3_outbox(path)
    store = Store(path)
    try:
        assert store.disarms() == []
        store.save_disarm(Disarm(disarm_id="d1", zone="hall", since=datetime(2026, 1, 1, tzinfo=UTC)))
        assert [d.zone for d in store.disarms()] == ["hall"]
    finally:
        store.close()


def _v4_outbox(path: Path) -> str:
    """A schema-4 file (`data/schema_v4.sql`, main's schema before issue 16): an open incident, a pending
    delivery leased to a dispatcher, and the zone's alarm state. Returns the delivery's key."""
    event = medium(robot="r1", zone="hall")
    decision = make_decision(event)
    decision.incident_id = "inc1"
    incident = {"incident_id": "inc1", "robot_id": "r1", "zone": "hall", "hazard": "spill", "criticality": "Medium",
                "state": "open", "opened_at": T, "updated_at": T, "history": [], "suppressed": []}
    key = f"inc1:{decision.observation_id}:e0:webhook"
    db = sqlite3.connect(path)
    db.executescript((DATA / "schema_v4.sql").read_text())
    db.execute("INSERT INTO decisions VALUES (?,?,?,?,?,?,?,?,?,?)",
               ("dec1", decision.observation_id, "r1", "hall", "spill", "Medium", "inc1", T,
                decision.model_dump_json(), None))
    db.execute("INSERT INTO incidents VALUES (?,?,?,?,?,?,?,?,?,?,?,?)",
               ("inc1", "r1", "hall", "spill", "Medium", "open", T, T, T, T, 0, json.dumps(incident)))
    db.execute("INSERT INTO deliveries VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
               ("d1", "dec1", decision.observation_id, "inc1", "r1", "webhook", "remote", "http://x/hook", "pending",
                0, key, None, 1, T, "announce", T, T, T, None, 0, 0, 0, "replica-a", T))
    db.execute("INSERT INTO zone_alarms VALUES (?,?,?,?)", ("r1", "hall", 1, T))
    db.commit()
    db.close()
    return key


def test_a_version_4_outbox_opens_at_version_5_with_the_disarms_table(tmp_path: Path) -> None:
    path = tmp_path / "sayso.db"
    key = _v4_outbox(path)
    store = Store(path)
    try:
        assert store._db.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION == 5
        [row] = store.unfinished_deliveries()  # what version 4 stored is all there, lease included
        assert row.delivery.idempotency_key == key and row.claimed_by == "replica-a"
        assert store.alarm_on("r1", "hall") is True
        found = store.incident("inc1")
        assert found is not None and found.incident.sighting_count == 0 and found.incident.oncall == []
        assert store.disarms() == []
        store.save_disarm(Disarm(disarm_id="d1", robot_id="r1", since=datetime(2026, 1, 1, tzinfo=UTC)))
    finally:
        store.close()
    store = Store(path)  # opening a migrated file again keeps what it holds
    try:
        assert [d.robot_id for d in store.disarms()] == ["r1"]
    finally:
        store.close()


def test_a_postgresql_database_at_version_4_opens_at_version_5(pg_url: str) -> None:
    """The same step on PostgreSQL: a database main's schema 4 created (`data/schema_v4_postgresql.sql`)
    gains `disarms` and keeps its rows."""
    import psycopg

    text = (DATA / "schema_v4_postgresql.sql").read_text()
    with psycopg.connect(pg_url, autocommit=True) as db:
        for statement in text.split(";"):
            sql = "\n".join(line for line in statement.splitlines() if not line.startswith("--")).strip()
            if sql:
                db.execute(sql)
        db.execute("CREATE TABLE sayso_meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
        db.execute("INSERT INTO sayso_meta VALUES ('schema_version', '4')")
        db.execute("INSERT INTO silences VALUES ('s1', '{}', %s)", (T,))
    store = Store(pg_url)
    try:
        assert store.disarms() == []
        store.save_disarm(Disarm(disarm_id="d1", zone="hall", since=datetime(2026, 1, 1, tzinfo=UTC)))
        assert [d.zone for d in store.disarms()] == ["hall"]
        assert store.silences() == ["{}"]
    finally:
        store.close()
    with psycopg.connect(pg_url) as db:
        row = db.execute("SELECT value FROM sayso_meta WHERE key='schema_version'").fetchone()
        assert row is not None and int(row[0]) == SCHEMA_VERSION


def test_a_version_3_outbox_with_two_open_incidents_for_one_key_still_opens(tmp_path: Path,
                                                                           caplog: pytest.LogCaptureFixture) -> None:
    path = tmp_path / "sayso.db"
    _v3_outbox(path, twice=True)
    with caplog.at_level("WARNING", logger="sayso.dispatcher.store"):
        store = Store(path)
    try:
        assert store._db.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION
        assert "more than one open incident (e.g. r1/hall/spill)" in caplog.text
        assert len(store.active_incidents(robot_id="r1", zone="hall")) == 2
        store._db.execute("UPDATE incidents SET state='resolved' WHERE incident_id='inc2'")
    finally:
        store.close()
    store = Store(path)  # resolved by hand: the index is added on this open
    try:
        assert store._db.execute("SELECT 1 FROM sqlite_master WHERE name='incidents_one_active'").fetchone()
    finally:
        store.close()
