"""The retire stage: pending deliveries this decision makes moot, dead-lettered (with the reason) in
the same transaction that stores it.

- Those of incidents it resolves because the zone reports no hazard: their message is about a hazard
  that is gone (the decision's own reset deliveries are made after this, so they are not among them).
- Older alarm, light and navigation states for the robot's zone that its own routes replace: only the
  newest state may reach the robot, or a late retry could switch an alarm off under an open incident.
- For a re-notification: the earlier reminders of the incident still waiting on the same channels
  (after an outage, one "not yet acknowledged" mail, not one per `SAYSO_RENOTIFY_S` missed).
"""

from __future__ import annotations

from services.dispatcher.records import STATE_CHANNELS, Note
from services.dispatcher.retry import GiveUp
from services.dispatcher.stages.plan import Admission, Plan, Retirement


def retire_stage(plan: Plan, ctx: Admission) -> Plan:
    d = plan.decision
    seen: set[str] = set()
    for row in ctx.store.unfinished_for_incidents(plan.cleared):
        seen.add(row.delivery.delivery_id)
        plan.retire.append(Retirement(row, GiveUp.RESOLVED, f"not sent: incident {row.delivery.incident_id} was "
                                      f"resolved first (zone {d.zone} reports no hazard)"))
    states = {ch for ch, _ in plan.routes if ch in STATE_CHANNELS}
    for row in ctx.store.unfinished_in_zone(d.robot_id, d.zone, states):
        if row.delivery.delivery_id not in seen:
            plan.retire.append(Retirement(row, GiveUp.SUPERSEDED, f"superseded by a newer {row.delivery.channel.value} "
                                          f"state for zone {d.zone} (observation {d.observation_id})"))
    return plan


def retire_reminders_stage(plan: Plan, ctx: Admission) -> Plan:
    if plan.incident is None:
        return plan
    channels = {ch for ch, _ in plan.routes}
    for row in ctx.store.unfinished_for_incidents([plan.incident.incident.incident_id]):
        if row.note is Note.RENOTIFY and row.delivery.channel in channels:
            plan.retire.append(Retirement(row, GiveUp.SUPERSEDED, f"superseded by reminder {plan.reminder} "
                                          "of the same unacknowledged incident"))
    return plan
