"""The value the admission stages pass along (`Plan`: what one decision will do) and what they read
(`Admission`: the store — incidents, zone alarms — the configured channels, silences)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import datetime
from enum import StrEnum
from typing import Literal

from services.dispatcher.oncall import Oncall
from services.dispatcher.persistence import TimeRules
from services.dispatcher.quiet import QuietHours
from services.dispatcher.records import DeliveryRow, IncidentRow, Note
from services.dispatcher.retry import GiveUp
from services.dispatcher.store import Store
from shared import metrics
from shared.contracts import (
    Channel,
    Decision,
    Delivery,
    Disarm,
    IncidentEvent,
    Recipient,
    Silence,
    Suppression,
    SuppressionReason,
)
from shared.policy import Level


class PlanKind(StrEnum):
    """What the decision does to its incident (the history entry's `kind`)."""

    NEW = "new"
    UPDATE = "update"
    RESOLVED = "resolved"


@dataclass
class Retirement:
    """A pending delivery this decision makes moot, and why: it is dead-lettered when the plan is stored."""

    row: DeliveryRow
    reason: GiveUp
    detail: str


@dataclass(frozen=True)
class Targeted:
    """A delivery to a target of its own (an on-call contact; whoever was told, for "resolved"), with
    the tag that makes its idempotency key its own (`oncall:2.0`, `resolved.1`)."""

    channel: Channel
    recipient: Recipient
    target: str
    tag: str


@dataclass
class Plan:
    """What one decision will do: which incident it touches and which deliveries it makes."""

    decision: Decision
    now: datetime
    incident: IncidentRow | None = None
    kind: PlanKind = PlanKind.NEW
    announce: bool = True
    late_after: Level | None = None  # the fallback's k when this assessment arrived after T_max
    # The incident this observation's High triage already announced (hybrid): its final answer
    # confirms that announcement rather than repeating it, so no cooldown is filed against itself.
    announced_by_triage: str | None = None
    confirms_triage: bool = False
    supersede: str | None = None  # the T_max fallback's placeholder incident a late assessment replaces
    note: Note = Note.ANNOUNCE
    reminder: int = 0
    routes: list[tuple[Channel, Recipient]] = field(default_factory=list)
    targeted: list[Targeted] = field(default_factory=list)
    escalated_by_time: bool = False  # the decision was raised a level because the incident stayed or worsened
    suppressed: list[Suppression] = field(default_factory=list)
    resolved: list[IncidentRow] = field(default_factory=list)  # other incidents it closes
    cleared: list[str] = field(default_factory=list)  # incidents closed because the zone reports no hazard
    retire: list[Retirement] = field(default_factory=list)
    entry: IncidentEvent | None = None  # the history entry this decision added to its incident
    alarm_on: bool | None = None  # the zone's alarm state this decision routes (stored with it), if any

    def delivery(self, channel: Channel, recipient: Recipient, target: str, decision_id: str, deadline: datetime,
                 retry_until: datetime, tag: str = "") -> DeliveryRow:
        """A pending delivery of this plan. Its idempotency key is derived from (incident, observation,
        history entry, channel) and keeps the format receivers deduplicate on:
        `<incident>:<observation>:e<n>:<channel>`, `:renotify:<k>` added for reminders, and
        `zone-<robot>-<zone>` in place of the incident for a reset with nothing open; a targeted delivery
        adds its tag (`:oncall:<step>.<n>`, `:resolved.<n>`)."""
        d = self.decision
        scope = self.incident.incident.incident_id if self.incident else f"zone-{d.robot_id}-{d.zone}"
        event_no = len(self.incident.incident.history) - 1 if self.incident else 0
        suffix = f":{Note.RENOTIFY.value}:{self.reminder}" if self.note is Note.RENOTIFY else ""
        suffix += f":{tag}" if tag else ""
        target = target.replace("<robot>", d.robot_id)  # a robot channel's key template → this robot's key
        delivery = Delivery(observation_id=d.observation_id, incident_id=self.incident.incident.incident_id
                            if self.incident else None, channel=channel, recipient=recipient, target=target[:500],
                            idempotency_key=f"{scope}:{d.observation_id}:e{event_no}:{channel.value}{suffix}",
                            created_at=self.now, updated_at=self.now)
        return DeliveryRow(delivery, decision_id, d.robot_id, d.criticality.rank, deadline, self.note,
                           reminder=self.reminder, event_no=event_no, retry_until=retry_until)

    def suppress(self, reason: SuppressionReason, detail: str, channel: Channel | None = None,
                 recipient: Recipient | None = None) -> None:
        self.suppressed.append(Suppression(at=self.now, reason=reason, observation_id=self.decision.observation_id,
                                           channel=channel, recipient=recipient, detail=detail[:500]))
        metrics.SUPPRESSIONS.labels(reason=reason.value).inc()


def _no_disarms() -> list[Disarm]:
    return []


@dataclass
class Admission:
    store: Store
    cooldown_s: float
    enabled: frozenset[Channel]
    silences: Callable[[], list[Silence]]
    rules: TimeRules | None = None  # persistence windows and worsening (None: incidents do not escalate by time)
    quiet: QuietHours = field(default_factory=QuietHours)
    disarms: Callable[[], list[Disarm]] = _no_disarms
    oncall: Oncall | None = None


Stage = Callable[[Plan, Admission], Plan]

_ENTRY_KIND: dict[PlanKind, Literal["new", "update", "resolved"]] = {
    PlanKind.NEW: "new", PlanKind.UPDATE: "update", PlanKind.RESOLVED: "resolved"}


def event_of(plan: Plan, kind: PlanKind, announced: bool, message: str | None = None) -> IncidentEvent:
    d = plan.decision
    return IncidentEvent(at=plan.now, kind=_ENTRY_KIND[kind], observation_id=d.observation_id,
                         source=d.source, criticality=d.criticality, risk_score=d.risk_score,
                         message=(message if message is not None else d.message)[:600], announced=announced)
