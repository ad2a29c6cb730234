"""Interchangeable replicas of a stage, on the zenoh mesh: membership, ownership, custody.

- **Membership**: each replica of a stage holds a liveliness token `sayso/@replicas/<stage>/<replica_id>`
  for as long as its session lives. A sender watches `sayso/@replicas/<stage>/*` (with history, seeded by a
  liveliness get) and so knows the live replicas; a replica that dies (kill -9, a lost link) loses its token
  as soon as its router sees the session go.
- **Ownership**: rendezvous (highest-random-weight) hashing of the robot id over the live replicas. Every
  sender computes the same owner from the same members, a robot's frames stay with one replica (in order,
  batched with other robots'), a joiner takes about 1/n of the robots and nothing else moves, a leaver's
  robots spread over the others.
- **Custody**: a hand-off acknowledged by a replica stays with its sender until the put that shows the work
  is done downstream (the topology's `settled_by`: the scene for an observation, the decision for a scene),
  or until `custody_s`. When the replica holding it loses its token first, the sender hands it to the new
  owner — so what a dead replica had accepted but not finished is not lost. A replica that finished just
  before dying can so see its work done twice (a duplicate caption); receivers downstream are idempotent on
  `observation_id`, so it never becomes a duplicate alert.

Pure bookkeeping: the bus (shared/bus.py) declares the zenoh entities and sends.
"""

from __future__ import annotations

import hashlib
import os
import re
import socket
import time
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any

from shared.keys import PREFIX

REPLICAS_PREFIX = f"{PREFIX}/@replicas"
# A hand-off addressed to one replica: `<key>/replica/<replica_id>` (a plain chunk, so a robot's ACL rule
# `sayso/<robot>/**` covers it; the verbatim `@replicas` chunk is only for the liveliness tokens).
REPLICA_CHUNK = "replica"
_UNSAFE = re.compile(r"[^A-Za-z0-9_-]")


def new_replica_id() -> str:
    """`<host>-<pid>-<random>`, safe as one key chunk: unique per process start (a restart is a new replica)."""
    host = _UNSAFE.sub("-", socket.gethostname())[:32] or "host"
    return f"{host}-{os.getpid()}-{os.urandom(3).hex()}"


def check_replica_id(value: str) -> str:
    if not value or len(value) > 64 or _UNSAFE.search(value):
        raise ValueError(f"replica id {value!r}: use 1 to 64 of A-Z a-z 0-9 _ -")
    return value


def token_key(stage: str, replica_id: str) -> str:
    return f"{REPLICAS_PREFIX}/{stage}/{replica_id}"


def members_pattern(stage: str) -> str:
    return f"{REPLICAS_PREFIX}/{stage}/*"


def replica_of_token(key: str) -> str:
    return key.rsplit("/", 1)[-1]


def addressed(key_or_pattern: str, replica_id: str) -> str:
    """The key (or pattern) of a hand-off addressed to one replica."""
    return f"{key_or_pattern}/{REPLICA_CHUNK}/{replica_id}"


def unaddressed(key: str) -> str:
    """The pipeline key of a replica-addressed query: `sayso/r1/observation/replica/X` → `sayso/r1/observation`."""
    head, sep, _ = key.rpartition(f"/{REPLICA_CHUNK}/")
    return head if sep else key


def _weight(replica_id: str, robot_id: str) -> int:
    digest = hashlib.blake2b(f"{replica_id}\x00{robot_id}".encode(), digest_size=8).digest()
    return int.from_bytes(digest, "big")


def owner(members: frozenset[str] | set[str], robot_id: str) -> str | None:
    """Rendezvous hashing: the member with the highest weight for this robot (None when there is none)."""
    if not members:
        return None
    return max(members, key=lambda m: (_weight(m, robot_id), m))


@dataclass
class Held:
    """A hand-off acknowledged by `holder`, kept until settled downstream or expired."""

    key: str
    payload: bytes
    attachment: bytes | None
    urgency: Any
    holder: str
    since: float = field(default_factory=time.monotonic)


class Custody:
    """What one sender holds for one stage, by observation id; bounded (the oldest is let go first)."""

    def __init__(self, keep_s: float, limit: int = 1024) -> None:
        self.keep_s = keep_s
        self.limit = limit
        self._held: OrderedDict[str, Held] = OrderedDict()
        # Settled before it was held: the receiver's work can finish (and its put arrive) before its
        # acknowledgement does.
        self._settled: OrderedDict[str, None] = OrderedDict()

    def __len__(self) -> int:
        return len(self._held)

    def hold(self, item_id: str, held: Held) -> None:
        self.expire(held.since)
        if item_id in self._settled:
            return
        self._held.pop(item_id, None)
        self._held[item_id] = held
        while len(self._held) > self.limit:
            self._held.popitem(last=False)

    def settle(self, item_id: str) -> bool:
        self._settled[item_id] = None
        if len(self._settled) > 4 * self.limit:
            self._settled.popitem(last=False)
        return self._held.pop(item_id, None) is not None

    def expire(self, now: float | None = None) -> int:
        now = time.monotonic() if now is None else now
        gone = 0
        while self._held:  # oldest first: stop at the first one still within keep_s
            item_id, held = next(iter(self._held.items()))
            if now - held.since <= self.keep_s:
                break
            del self._held[item_id]
            gone += 1
        return gone

    def held_by(self, replica_id: str) -> list[tuple[str, Held]]:
        """Take what a lost replica held: the caller hands each to the new owner."""
        self.expire()
        taken = [(i, h) for i, h in self._held.items() if h.holder == replica_id]
        for item_id, _ in taken:
            del self._held[item_id]
        return taken


def payload_id(payload: bytes, field_name: str = "observation_id") -> str | None:
    """The id a settling put names (its JSON payload's field), without validating the whole contract."""
    import json

    try:
        value = json.loads(payload).get(field_name)
    except (ValueError, AttributeError):
        return None
    return value if isinstance(value, str) else None
