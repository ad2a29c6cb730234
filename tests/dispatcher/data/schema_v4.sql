-- The outbox at schema 4 (issue 13, before issue 16's `disarms`), as main's store/schema.py wrote it for SQLite.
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
    claim_until TEXT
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
    error TEXT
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
    frame BLOB
);
CREATE TABLE IF NOT EXISTS zone_alarms (
    robot_id TEXT NOT NULL,
    zone TEXT NOT NULL,
    alarm_on INTEGER NOT NULL,
    updated_at TEXT NOT NULL,
    PRIMARY KEY (robot_id, zone)
);
CREATE UNIQUE INDEX IF NOT EXISTS incidents_one_active ON incidents (robot_id, zone, hazard) WHERE state IN ('open', 'acknowledged');
PRAGMA user_version=4;
