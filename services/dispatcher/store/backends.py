"""The two databases behind `Store`: SQLite (embedded, one dispatcher per file) and PostgreSQL (psycopg 3, any
number of dispatchers). Each gives a connection that runs the store's SQL (written once, with `?`
placeholders and `ON CONFLICT` upserts, which both dialects read), explicit transactions, a
transaction-level lock by name, the claim of unfinished deliveries, and its own migration.

Both are synchronous, called from the dispatcher's event loop: a statement on local SQLite takes
microseconds, one on PostgreSQL over loopback ≈ 0.1 ms (measured in docs/benchmarks.md, "store"), and the
store's API — which the engine, the stages and the console call — stays one synchronous API on both.
PostgreSQL statements are bounded (statement and lock timeouts), so an unreachable server costs a failed
hand-off that the bus retries, never a loop stuck for good.
"""

from __future__ import annotations

import logging
import sqlite3
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Protocol
from urllib.parse import urlsplit, urlunsplit

from services.dispatcher.store.schema import ADDED_DELIVERY_COLUMNS, ONE_ACTIVE_INCIDENT, SCHEMA_VERSION, statements

log = logging.getLogger("sayso.dispatcher.store")

UNFINISHED_SQL = "('pending', 'retrying')"


class Cursor(Protocol):
    @property
    def rowcount(self) -> int: ...

    def fetchone(self) -> Any: ...

    def fetchall(self) -> list[Any]: ...

    def __iter__(self) -> Any: ...


class Backend(Protocol):
    dialect: str
    exclusive: bool  # one dispatcher per database: at start it takes over every claim (SQLite)
    location: str  # for logs and /readyz: a path, or the URL without its password

    def execute(self, sql: str, args: Sequence[Any] = ()) -> Cursor: ...

    def begin(self) -> None: ...

    def commit(self) -> None: ...

    def rollback(self) -> None: ...

    def lock(self, scope: str) -> None: ...

    def claim(self, replica: str, now: str, until: str, limit: int, steal: bool) -> list[Any]: ...

    def close(self) -> None: ...


# -- SQLite ---------------------------------------------------------------------------------------


class SqliteBackend:
    """WAL, synchronous=NORMAL (SAYSO_DB_SYNC_FULL: FULL); BEGIN IMMEDIATE serialises every writer of the
    file, so `lock` has nothing to add. `PRAGMA user_version` is the schema version."""

    dialect = "sqlite"
    exclusive = True

    def __init__(self, path: Path | str, *, sync_full: bool = False) -> None:
        if str(path) != ":memory:":
            Path(path).parent.mkdir(parents=True, exist_ok=True)
        self.location = str(path)
        self._db = sqlite3.connect(self.location, isolation_level=None, check_same_thread=False)
        self._db.row_factory = sqlite3.Row
        self._db.execute("PRAGMA journal_mode=WAL")
        self._db.execute(f"PRAGMA synchronous={'FULL' if sync_full else 'NORMAL'}")
        self._db.execute("PRAGMA busy_timeout=5000")
        self._migrate()

    def execute(self, sql: str, args: Sequence[Any] = ()) -> Cursor:
        return self._db.execute(sql, tuple(args))

    def begin(self) -> None:
        self._db.execute("BEGIN IMMEDIATE")

    def commit(self) -> None:
        self._db.execute("COMMIT")

    def rollback(self) -> None:
        self._db.execute("ROLLBACK")

    def lock(self, scope: str) -> None:
        return None  # BEGIN IMMEDIATE holds the file's one write lock already

    def claim(self, replica: str, now: str, until: str, limit: int, steal: bool) -> list[Any]:
        free = "claimed_by IS NULL OR claimed_by != ?" if steal else \
            "claimed_by IS NULL OR claim_until IS NULL OR (claim_until < ? AND claimed_by != ?)"
        args: tuple[Any, ...] = (replica,) if steal else (now, replica)
        return self._db.execute(
            f"UPDATE deliveries SET claimed_by=?, claim_until=? WHERE delivery_id IN (SELECT delivery_id FROM "
            f"deliveries WHERE status IN {UNFINISHED_SQL} AND ({free}) ORDER BY priority DESC, created_at LIMIT ?) "
            "RETURNING *", (replica, until, *args, limit)).fetchall()

    def close(self) -> None:
        self._db.close()

    @property
    def journal_mode(self) -> str:
        return str(self._db.execute("PRAGMA journal_mode").fetchone()[0])

    def _migrate(self) -> None:
        """Create the tables, or bring a file from an earlier version up to SCHEMA_VERSION (additive)."""
        version = int(self._db.execute("PRAGMA user_version").fetchone()[0])
        if version >= SCHEMA_VERSION:
            if self._db.execute("SELECT 1 FROM sqlite_master WHERE name='incidents_one_active'").fetchone() is None:
                self._one_active_incident()  # left out at migration (two open incidents for one key then)
            return
        self._db.execute("BEGIN IMMEDIATE")
        try:
            have = {r["name"] for r in self._db.execute("PRAGMA table_info(deliveries)")}
            if have:  # an older file: add the schedule, the structured note and the lease to `deliveries`
                for column, decl in ADDED_DELIVERY_COLUMNS.items():
                    if column not in have:
                        self._db.execute(f"ALTER TABLE deliveries ADD COLUMN {column} {decl}")
                if version < 2:
                    self._upgrade_notes()
            for statement in statements(self.dialect):
                if statement == ONE_ACTIVE_INCIDENT:
                    self._one_active_incident()
                else:
                    self._db.execute(statement)
            self._db.execute(f"PRAGMA user_version={SCHEMA_VERSION}")
        except BaseException:
            self._db.execute("ROLLBACK")
            raise
        self._db.execute("COMMIT")

    def _one_active_incident(self) -> None:
        """The unique index, unless a file from before version 4 holds two open incidents for one key: then
        the file still opens (one dispatcher per SQLite file, and admission's write lock keeps the rule),
        and the log says which key to resolve by hand for the index to be added on a later open."""
        try:
            self._db.execute(ONE_ACTIVE_INCIDENT)
        except sqlite3.IntegrityError:
            twice = self._db.execute(
                "SELECT robot_id, zone, hazard FROM incidents WHERE state IN ('open', 'acknowledged') "
                "GROUP BY robot_id, zone, hazard HAVING COUNT(*) > 1").fetchall()
            log.warning("%s holds %d key(s) with more than one open incident (e.g. %s); the one-open-incident "
                        "index is not added until they are resolved", self.location, len(twice),
                        "/".join(twice[0]) if twice else "?")

    def _upgrade_notes(self) -> None:
        """Version 1 wrote `renotify:N` notes and kept the history entry only in the key (`...:e<N>:...`)."""
        from services.dispatcher.store.outbox import event_no_of

        self._db.execute("UPDATE deliveries SET reminder = CAST(substr(note, 10) AS INTEGER), note = 'renotify' "
                         "WHERE note LIKE 'renotify:%'")
        legacy = self._db.execute("SELECT delivery_id, idempotency_key FROM deliveries WHERE event_no IS NULL")
        for r in legacy.fetchall():
            self._db.execute("UPDATE deliveries SET event_no=? WHERE delivery_id=?",
                             (event_no_of(r["idempotency_key"]), r["delivery_id"]))


# -- PostgreSQL -----------------------------------------------------------------------------------

# Every dispatcher migrates under this advisory lock, so two starting together do not race the DDL.
_MIGRATION_LOCK = 7_315_013


def safe_url(url: str) -> str:
    """The URL without its password, for logs and /readyz."""
    parts = urlsplit(url)
    if parts.password is None:
        return url
    host = parts.hostname or ""
    netloc = f"{parts.username}:***@{host}" + (f":{parts.port}" if parts.port else "")
    return urlunsplit((parts.scheme, netloc, parts.path, parts.query, parts.fragment))


class PostgresBackend:
    """One psycopg 3 connection in autocommit mode, with explicit BEGIN/COMMIT; `lock` is
    `pg_advisory_xact_lock` (held until the transaction ends); due work is claimed with
    `FOR UPDATE SKIP LOCKED`, so two dispatchers never claim the same delivery. A connection lost between
    transactions is opened again on the next statement."""

    dialect = "postgresql"
    exclusive = False

    def __init__(self, url: str, *, statement_timeout_s: float = 10.0, lock_timeout_s: float = 5.0) -> None:
        self.url = url
        self.location = safe_url(url)
        self._options = (f"-c statement_timeout={int(statement_timeout_s * 1000)} "
                         f"-c lock_timeout={int(lock_timeout_s * 1000)} "
                         "-c idle_in_transaction_session_timeout=60000")
        self._in_tx = False
        self._sql_cache: dict[str, str] = {}
        self._db = self._connect()
        self._migrate()

    def _connect(self) -> Any:
        try:
            import psycopg
            from psycopg.rows import dict_row
        except ImportError as exc:  # pragma: no cover - psycopg is a core dependency
            raise RuntimeError("SAYSO_DB_URL is a PostgreSQL URL but psycopg is not installed "
                               "(pip install 'psycopg[binary]')") from exc
        try:
            return psycopg.connect(self.url, autocommit=True, row_factory=dict_row, connect_timeout=5,
                                   options=self._options, keepalives=1, keepalives_idle=10, keepalives_interval=5,
                                   keepalives_count=3)
        except psycopg.OperationalError as exc:
            raise RuntimeError(f"cannot connect to PostgreSQL at {self.location}: {str(exc).strip()}") from exc

    def _sql(self, sql: str) -> str:
        converted = self._sql_cache.get(sql)
        if converted is None:
            converted = self._sql_cache[sql] = sql.replace("%", "%%").replace("?", "%s")
        return converted

    def execute(self, sql: str, args: Sequence[Any] = ()) -> Cursor:
        if not self._in_tx and (self._db.closed or self._db.broken):
            log.warning("the PostgreSQL connection to %s was lost; connecting again", self.location)
            self._db = self._connect()
        cursor: Cursor = self._db.execute(self._sql(sql), tuple(args) or None, prepare=None)
        return cursor

    def begin(self) -> None:
        self.execute("BEGIN")
        self._in_tx = True

    def commit(self) -> None:
        try:
            self._db.execute("COMMIT")
        finally:
            self._in_tx = False

    def rollback(self) -> None:
        try:
            if not self._db.closed:
                self._db.execute("ROLLBACK")
        finally:
            self._in_tx = False

    def lock(self, scope: str) -> None:
        self.execute("SELECT pg_advisory_xact_lock(hashtextextended(?, 0))", (scope,))

    def claim(self, replica: str, now: str, until: str, limit: int, steal: bool) -> list[Any]:
        free = "claimed_by IS NULL OR claimed_by != ?" if steal else \
            "claimed_by IS NULL OR claim_until IS NULL OR (claim_until < ? AND claimed_by != ?)"
        args: tuple[Any, ...] = (replica,) if steal else (now, replica)
        return self.execute(
            f"UPDATE deliveries SET claimed_by=?, claim_until=? WHERE delivery_id IN (SELECT delivery_id FROM "
            f"deliveries WHERE status IN {UNFINISHED_SQL} AND ({free}) ORDER BY priority DESC, created_at LIMIT ? "
            "FOR UPDATE SKIP LOCKED) RETURNING *", (replica, until, *args, limit)).fetchall()

    def close(self) -> None:
        self._db.close()

    @property
    def journal_mode(self) -> str:
        return "postgresql"

    def _migrate(self) -> None:
        self.begin()
        try:
            self.execute("SELECT pg_advisory_xact_lock(?)", (_MIGRATION_LOCK,))
            self.execute("CREATE TABLE IF NOT EXISTS sayso_meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)")
            row = self.execute("SELECT value FROM sayso_meta WHERE key='schema_version'").fetchone()
            if row is None or int(row["value"]) < SCHEMA_VERSION:
                for statement in statements(self.dialect):
                    self.execute(statement)
                self.execute("INSERT INTO sayso_meta (key, value) VALUES ('schema_version', ?) "
                             "ON CONFLICT (key) DO UPDATE SET value = excluded.value", (str(SCHEMA_VERSION),))
        except BaseException:
            self.rollback()
            raise
        self.commit()


def open_backend(location: Path | str, *, sync_full: bool = False) -> Backend:
    """`postgresql://...` (or `postgres://`): PostgreSQL; anything else: a SQLite file path."""
    text = str(location)
    if text.startswith(("postgresql://", "postgres://")):
        return PostgresBackend(text)
    return SqliteBackend(location, sync_full=sync_full)
