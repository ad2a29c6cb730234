"""What the dispatcher keeps about its work, beside the public documents: a delivery with its schedule,
an incident with its timers, and an observation's T_max watch. The store reads and writes these; the
stages and the engine pass them around. None of them is part of the public contract."""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime
from enum import StrEnum

from pydantic import BaseModel, ConfigDict, Field

from shared.contracts import AssessmentEvent, Channel, Context, Delivery, DeliveryStatus, Incident, Latency
from shared.policy import Level


class Note(StrEnum):
    """Why a delivery is sent. Renotifications carry their number in `DeliveryRow.reminder`."""

    ANNOUNCE = "announce"
    RESET = "reset"  # Algorithm 1's else branch: alarm off, light cleared, navigation may return
    FALLBACK = "fallback"
    RENOTIFY = "renotify"
    ONCALL = "oncall"  # a step of an on-call escalation chain: `DeliveryRow.reminder` is the step number
    RESOLVED = "resolved"  # "resolved" to whoever was told about an incident not seen for its window


# Deliveries addressed to a target of their own (an on-call contact, whoever was told), not the channel's
# configured default.
TARGETED_NOTES = frozenset({Note.ONCALL, Note.RESOLVED})


# Nearby channels that carry the zone's *state* rather than a message: only the newest one for a
# (robot, zone) matters, so a newer one supersedes an older one still waiting to be sent, and each
# robot's lane for them has one worker (sent in order).
STATE_CHANNELS = frozenset({Channel.ALARM, Channel.VISUAL, Channel.NAV})

UNFINISHED = (DeliveryStatus.PENDING, DeliveryStatus.RETRYING)


@dataclass
class DeliveryRow:
    """A delivery plus what the worker needs to send it and when (not part of the public document)."""

    delivery: Delivery
    decision_id: str
    robot_id: str
    priority: int  # criticality rank: 2 High, 1 Medium, 0 Low
    deadline: datetime  # the T_max deadline: orders deliveries of equal criticality
    note: Note = Note.ANNOUNCE
    reminder: int = 0  # the re-notification number, or the on-call step (0 for a first announcement)
    event_no: int = 0  # the incident history entry it announces (the `e<N>` of its idempotency key)
    next_attempt_at: datetime | None = None  # None: as soon as a worker is free
    retry_until: datetime | None = None  # the end of its retry window; None: created_at + the channel's
    base_attempts: int = 0  # attempts made before the current window (a re-drive opens a new one)
    claimed_by: str | None = None  # the dispatcher (replica id) that sends it, while its lease lasts
    claim_until: datetime | None = None

    @property
    def attempts_in_window(self) -> int:
        return self.delivery.attempts - self.base_attempts


@dataclass
class IncidentRow:
    incident: Incident
    last_seen_at: datetime
    announced_at: datetime
    renotified: int


class WatchState(StrEnum):
    WAITING = "waiting"
    DECIDED = "decided"
    FALLBACK = "fallback"


class TriageAnnouncement(BaseModel):
    """What a High triage already announced for an observation: its final answer files as the same."""

    incident_id: str | None = None
    delivery_ids: list[str] = []


class Watch(BaseModel):
    """An observation whose T_max clock runs (or ran): what the fallback needs if no answer comes."""

    model_config = ConfigDict(extra="ignore")  # tolerant of documents written by other versions

    observation_id: str
    robot_id: str
    zone: str
    deadline: datetime
    state: WatchState = WatchState.WAITING
    context: Context
    captured_at: datetime
    caption: str = ""
    latency: Latency = Field(default_factory=Latency)
    triage: AssessmentEvent | None = None  # a held lower triage: the fallback's material
    triage_announced: TriageAnnouncement | None = None
    fallback_criticality: Level | None = None  # set once the fallback went out
    fallback_incident: str | None = None
    final_decided: bool = False  # a final answer was dispatched: a repeat of it (a replica change) is not
