"""Dead messages: what this process's bus gave up on, kept where an operator can look.

A message that an acknowledged hand-off brought here is dead when its handler raised for it
SAYSO_BUS_HANDLER_ATTEMPTS times (or ran past SAYSO_BUS_HANDLER_TIMEOUT_S that often), or when it
could not be decoded as its contract (`invalid`). Either way the sender is answered for good — the
message is acknowledged as dead, or rejected — so nothing on the bus is retried forever, and the
message itself is kept here with the error: in a small SQLite table (SAYSO_BUS_DEAD_PATH, beside
SAYSO_DB_PATH by default), opened on the first dead message only, bounded to the newest
`MAX_ROWS`. When the file cannot be written the store keeps the newest ones in memory and says so.

`read_dead_messages()` (or sqlite3) lists them; `/readyz` names the count and the latest; the metrics
`sayso_bus_dead_messages_total{topic,reason}` count them.
"""

from __future__ import annotations

import logging
import sqlite3
import threading
from collections import deque
from dataclasses import dataclass, replace
from datetime import UTC, datetime
from pathlib import Path

log = logging.getLogger("sayso.bus")

MAX_ROWS = 1000
MAX_BLOB_BYTES = 256 * 1024  # an image bigger than this is recorded by its size only

SCHEMA = """
CREATE TABLE IF NOT EXISTS dead_messages (
    id INTEGER PRIMARY KEY AUTOINCREMENT,
    at TEXT NOT NULL,
    reason TEXT NOT NULL,
    key TEXT NOT NULL,
    msg_id TEXT NOT NULL,
    attempts INTEGER NOT NULL,
    error TEXT NOT NULL,
    payload BLOB,
    attachment BLOB,
    attachment_bytes INTEGER NOT NULL DEFAULT 0
);
"""


@dataclass(frozen=True)
class DeadMessage:
    key: str
    msg_id: str
    reason: str  # "handler_failed" | "invalid"
    error: str
    attempts: int
    payload: bytes
    attachment: bytes | None = None
    at: datetime | None = None

    def summary(self) -> str:
        return f"{self.reason} on {self.key} after {self.attempts} attempt(s): {self.error[:200]}"


class DeadMessages:
    """The dead messages of one process: durable when a path is given, bounded either way."""

    def __init__(self, path: Path | None) -> None:
        self.path = path
        self.count = 0  # since this process started
        self.latest: DeadMessage | None = None
        self.problem: str | None = None  # the file could not be written
        self._memory: deque[DeadMessage] = deque(maxlen=100)
        self._db: sqlite3.Connection | None = None
        self._lock = threading.Lock()

    def add(self, dead: DeadMessage) -> None:
        dead = dead if dead.at is not None else replace(dead, at=datetime.now(UTC))
        with self._lock:
            self.count += 1
            self.latest = dead
            self._memory.append(dead)
            db = self._open()
            if db is None:
                return
            try:
                keep = dead.attachment if dead.attachment is not None and len(dead.attachment) <= MAX_BLOB_BYTES \
                    else None
                assert dead.at is not None
                db.execute(
                    "INSERT INTO dead_messages (at, reason, key, msg_id, attempts, error, payload, attachment, "
                    "attachment_bytes) VALUES (?,?,?,?,?,?,?,?,?)",
                    (dead.at.isoformat(), dead.reason, dead.key, dead.msg_id, dead.attempts, dead.error,
                     dead.payload, keep, len(dead.attachment or b"")),
                )
                db.execute("DELETE FROM dead_messages WHERE id <= (SELECT MAX(id) FROM dead_messages) - ?",
                           (MAX_ROWS,))
            except sqlite3.Error as exc:
                self._give_up_on_file(exc)

    def recent(self, limit: int = 50) -> list[DeadMessage]:
        """The newest first: from the file when there is one, else from memory."""
        with self._lock:
            db = self._open(create=False)
            if db is None:
                return list(reversed(self._memory))[:limit]
            rows = db.execute(
                "SELECT at, reason, key, msg_id, attempts, error, payload, attachment FROM dead_messages "
                "ORDER BY id DESC LIMIT ?", (limit,)).fetchall()
        return [DeadMessage(key=r[2], msg_id=r[3], reason=r[1], error=r[5], attempts=r[4], payload=r[6] or b"",
                            attachment=r[7], at=datetime.fromisoformat(r[0])) for r in rows]

    def close(self) -> None:
        with self._lock:
            if self._db is not None:
                self._db.close()
                self._db = None

    def _open(self, *, create: bool = True) -> sqlite3.Connection | None:
        if self._db is not None or self.path is None or self.problem is not None:
            return self._db
        if not create and not self.path.exists():
            return None
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            db = sqlite3.connect(str(self.path), isolation_level=None, check_same_thread=False)
            db.execute("PRAGMA journal_mode=WAL")
            db.execute("PRAGMA busy_timeout=2000")
            db.executescript(SCHEMA)
        except (OSError, sqlite3.Error) as exc:
            self._give_up_on_file(exc)
            return None
        self._db = db
        return db

    def _give_up_on_file(self, exc: Exception) -> None:
        self.problem = (f"dead messages cannot be written to {self.path} ({exc}); the newest "
                        f"{self._memory.maxlen} are kept in memory only (set SAYSO_BUS_DEAD_PATH to a writable file)")
        log.error("%s", self.problem)
        if self._db is not None:
            self._db.close()
            self._db = None


def read_dead_messages(path: Path, limit: int = 50) -> list[DeadMessage]:
    """For `sayso dead-messages`: the newest dead messages in a file another process wrote."""
    if not path.exists():
        return []
    store = DeadMessages(path)
    try:
        return store.recent(limit)
    finally:
        store.close()
