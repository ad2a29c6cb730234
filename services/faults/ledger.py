"""The count of one fault, per idempotency key: what the dispatcher owed, and what arrived.

- **sent**: the deliveries the dispatcher stored for the fault's alerts (read from its outbox, the
  source of truth across a kill -9), each with its idempotency key — plus one for every alert that
  was accepted (202/200) but has no stored decision at all: that alert was lost before the outbox.
- **delivered**: the keys that reached their receiver and were accepted there at least once.
- **lost**: sent − delivered, once the fault is over and the receivers have had time to take what
  was waiting (a delivery still pending or dead-lettered then is lost).
- **duplicated**: every acceptance of a key after its first (a re-send after a success), and every
  extra key for the same alert on the same channel (a second delivery where one was due).
- **stuck**: accepted alerts whose document never reached `decided` (an observation left
  `perceived`, a `dispatch: true` answered `unconfirmed`) — counted by the scenario, which knows them.

Keys are matched to receivers by channel: webhook → the webhook receiver; api and cap → the
coordination receiver; email and cap_email → the SMTP server; speech, visual, alarm and nav → the
robot, by (observation, channel), since those messages carry no key of their own.
"""

from __future__ import annotations

import sqlite3
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from services.faults.receivers import Tally, nearby_key

NEARBY = frozenset({"speech", "visual", "alarm", "nav"})
FINAL_STATES = ("delivered", "dead_letter")


@dataclass(frozen=True)
class StoredDelivery:
    """One row of the dispatcher's outbox, as the ledger needs it."""

    key: str
    channel: str
    status: str
    observation_id: str
    note: str
    reminder: int
    event_no: int
    last_error: str | None


@dataclass
class Receivers:
    """Where each channel's deliveries arrive (None: that channel is not counted)."""

    webhook: Tally | None = None
    coordination: Tally | None = None
    smtp: Tally | None = None
    robot: Tally | None = None

    def for_channel(self, channel: str) -> Tally | None:
        if channel in NEARBY:
            return self.robot
        if channel == "webhook":
            return self.webhook
        if channel in ("api", "cap"):
            return self.coordination
        if channel in ("email", "cap_email"):
            return self.smtp
        return None


def receipt_key(row: StoredDelivery) -> str:
    """How the row's receiver counts it."""
    return nearby_key(row.observation_id, row.channel) if row.channel in NEARBY else row.key


def read_outbox(db_path: Path, observation_ids: Iterable[str]) -> list[StoredDelivery]:
    """The stored deliveries of these observations, read-only (the dispatcher may be running)."""
    ids = sorted(set(observation_ids))
    if not ids or not db_path.exists():
        return []
    db = sqlite3.connect(f"file:{db_path}?mode=ro", uri=True, timeout=10)
    try:
        rows: list[StoredDelivery] = []
        for start in range(0, len(ids), 500):
            chunk = ids[start:start + 500]
            marks = ",".join("?" * len(chunk))
            db.row_factory = sqlite3.Row
            cur = db.execute(f"SELECT * FROM deliveries WHERE observation_id IN ({marks})", chunk)
            for r in cur:  # `reminder` and `event_no` came with schema 2; an older outbox has neither
                have = r.keys()
                rows.append(StoredDelivery(
                    r["idempotency_key"], r["channel"], r["status"], r["observation_id"], r["note"],
                    r["reminder"] if "reminder" in have else 0, r["event_no"] or 0 if "event_no" in have else 0,
                    r["last_error"]))
        return rows
    finally:
        db.close()


def decided_observations(db_path: Path, observation_ids: Iterable[str]) -> set[str]:
    """Which of these observations have at least one stored decision."""
    ids = sorted(set(observation_ids))
    if not ids or not db_path.exists():
        return set()
    db = sqlite3.connect(f"file:{db_path}?mode=ro", uri=True, timeout=10)
    try:
        found: set[str] = set()
        for start in range(0, len(ids), 500):
            chunk = ids[start:start + 500]
            marks = ",".join("?" * len(chunk))
            found |= {r[0] for r in db.execute(
                f"SELECT DISTINCT observation_id FROM decisions WHERE observation_id IN ({marks})", chunk)}
        return found
    finally:
        db.close()


@dataclass
class Count:
    """One fault's figures (the bench's JSON), and what is behind each non-zero one."""

    sent: int = 0
    delivered: int = 0
    lost: int = 0
    duplicated: int = 0
    stuck: int = 0
    lost_keys: list[str] = field(default_factory=list)
    duplicated_keys: list[str] = field(default_factory=list)
    stuck_items: list[str] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)

    def figures(self) -> dict[str, int]:
        return {"sent": self.sent, "delivered": self.delivered, "lost": self.lost, "duplicated": self.duplicated,
                "stuck": self.stuck}

    @property
    def clean(self) -> bool:
        return self.lost == 0 and self.duplicated == 0 and self.stuck == 0

    def explain(self) -> str:
        """A sentence per problem, for a failing assertion or the bench's output."""
        parts = [f"sent {self.sent}, delivered {self.delivered}, lost {self.lost}, duplicated {self.duplicated}, "
                 f"stuck {self.stuck}"]
        if self.lost_keys:
            parts.append(f"lost: {self.lost_keys[:8]}")
        if self.duplicated_keys:
            parts.append(f"duplicated: {self.duplicated_keys[:8]}")
        if self.stuck_items:
            parts.append(f"stuck: {self.stuck_items[:8]}")
        return "; ".join(parts)


def unfinished(rows: list[StoredDelivery], receivers: Receivers) -> list[StoredDelivery]:
    """Rows on a counted channel that have not reached their receiver yet."""
    out = []
    for row in rows:
        tally = receivers.for_channel(row.channel)
        if tally is not None and tally.count(receipt_key(row)) == 0:
            out.append(row)
    return out


def count(rows: list[StoredDelivery], receivers: Receivers, *, accepted: Iterable[str],
          decided: set[str], stuck: Iterable[str] = ()) -> Count:
    """The ledger of one fault: `rows` from `read_outbox`, `accepted` the observation ids the system
    took (202 / 200), `decided` those with a stored decision, `stuck` the scenario's stuck documents."""
    result = Count()
    counted = [r for r in rows if receivers.for_channel(r.channel) is not None]
    result.sent = len(counted)
    for row in counted:
        tally = receivers.for_channel(row.channel)
        assert tally is not None
        times = tally.count(receipt_key(row))
        if times:
            result.delivered += 1
            if times > 1:
                result.duplicated += times - 1
                result.duplicated_keys.append(f"{row.key} ×{times}")
        else:
            result.lost += 1
            result.lost_keys.append(f"{row.key} ({row.status}: {(row.last_error or '')[:120]})")
    # A second key for the same alert on the same channel: a delivery made twice.
    same_alert = Counter((r.observation_id, r.channel, r.note, r.reminder) for r in counted if r.status == "delivered")
    for alert, n in same_alert.items():
        if n > 1:
            result.duplicated += n - 1
            result.duplicated_keys.append(f"{alert} has {n} delivered keys")
    never = sorted(set(accepted) - decided)
    result.sent += len(never)
    result.lost += len(never)
    result.lost_keys += [f"{i} (accepted, no decision stored)" for i in never]
    stuck_list = sorted(set(stuck))
    result.stuck = len(stuck_list)
    result.stuck_items = stuck_list
    return result
