"""The outbox's tables, in the two dialects. Timestamps are ISO 8601 text in UTC on both backends, so the
same comparisons (`deadline < ?`, `claim_until < ?`) and the same code read them; ids are text.

Versions: 2, the delivery schedule and structured notes; 3 (issue 14), the `observations` table (what the
robot saw, for the console); 4 (issue 13), what several dispatchers on one database need: the lease of a
delivery (`claimed_by`, `claim_until`), the zone alarm state (`zone_alarms`, so every dispatcher knows an
alarm is already off), and one active incident per (robot, zone, hazard) as a unique partial index; 5 (issue
16), the `disarms` table (zones and robots whose notifications are switched off). Every
step is additive (`CREATE ... IF NOT EXISTS`, `ADD COLUMN` when missing), so a file of any earlier version
opens at the current one.
"""

from __future__ import annotations

SCHEMA_VERSION = 5

# Columns that versions 2 and 4 added to `deliveries` (an older SQLite file gets them with ALTER TABLE).
ADDED_DELIVERY_COLUMNS = {
    "next_attempt_at": "TEXT",
    "retry_until": "TEXT",
    "event_no": "INTEGER",
    "reminder": "INTEGER NOT NULL DEFAULT 0",
    "base_attempts": "INTEGER NOT NULL DEFAULT 0",
    "claimed_by": "TEXT",
    "claim_until": "TEXT",
}

# `{rowid}`: SQLite's implicit rowid; PostgreSQL gets an identity column of that name (insertion order).
# `{blob}`: BLOB / BYTEA.
_TABLES = """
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
    overlay {blob}{rowid}
);
CREATE INDEX IF NOT EXISTS decisions_zone ON decisions (robot_id, zone, created_at);
CREATE INDEX IF NOT EXISTS decisions_observation ON decisions (observation_id, created_at);
CREATE INDEX IF NOT EXISTS decisions_incident ON decisions (incident_id, created_at);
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
    base_attempts INTEGER NOT NULL DEFAULT 0,
    claimed_by TEXT,
    claim_until TEXT{rowid}
);
CREATE INDEX IF NOT EXISTS deliveries_status ON deliveries (status);
CREATE INDEX IF NOT EXISTS deliveries_incident ON deliveries (incident_id);
CREATE INDEX IF NOT EXISTS deliveries_observation ON deliveries (observation_id);
CREATE INDEX IF NOT EXISTS deliveries_claims ON deliveries (claimed_by, status);
CREATE TABLE IF NOT EXISTS attempts (
    delivery_id TEXT NOT NULL,
    attempt INTEGER NOT NULL,
    at TEXT NOT NULL,
    ok INTEGER NOT NULL,
    error TEXT{rowid}
);
CREATE INDEX IF NOT EXISTS attempts_delivery ON attempts (delivery_id);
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
    frame {blob}
);
CREATE TABLE IF NOT EXISTS zone_alarms (
    robot_id TEXT NOT NULL,
    zone TEXT NOT NULL,
    alarm_on INTEGER NOT NULL,
    updated_at TEXT NOT NULL,
    PRIMARY KEY (robot_id, zone)
);
CREATE TABLE IF NOT EXISTS disarms (
    disarm_id TEXT PRIMARY KEY,
    robot_id TEXT,
    zone TEXT,
    since TEXT NOT NULL,
    doc TEXT NOT NULL
);
"""

# Two dispatchers must never open two incidents for one key: the lock serialises them (store.lock), and
# this index makes the rule the database's, whatever a future code path does.
ONE_ACTIVE_INCIDENT = ("CREATE UNIQUE INDEX IF NOT EXISTS incidents_one_active ON incidents (robot_id, zone, hazard) "
                       "WHERE state IN ('open', 'acknowledged')")


def statements(dialect: str) -> list[str]:
    if dialect == "sqlite":
        text = _TABLES.format(blob="BLOB", rowid="")
    else:
        text = _TABLES.format(blob="BYTEA", rowid=",\n    rowid BIGINT GENERATED ALWAYS AS IDENTITY")
    return [s.strip() for s in text.split(";") if s.strip()] + [ONE_ACTIVE_INCIDENT]
