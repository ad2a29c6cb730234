"""Quiet hours and disarm: two mute stages of their own (Alertmanager's time-interval mute stage).

- quiet hours: a schedule of the zone (`SAYSO_QUIET_HOURS_FILE`, `services.dispatcher.quiet`) mutes the
  channels it names for the levels it names while it is in force — never High on a nearby channel,
  never navigation;
- disarm: notifications are off for a zone or a robot (`POST /v1/disarms`): every message channel is
  muted; detection, decisions, incidents, sightings and navigation go on, and each muted channel is in
  the decision's and the incident's `suppressed` with reason `disarmed`.

Neither mutes the zone's reset (alarm off, light cleared, navigation back).
"""

from __future__ import annotations

from services.dispatcher.quiet import Schedule
from services.dispatcher.stages.mute import mutable, mute
from services.dispatcher.stages.plan import Admission, Plan
from shared.contracts import Channel, SuppressionReason


def quiet_hours_stage(plan: Plan, ctx: Admission) -> Plan:
    if not mutable(plan) or not ctx.quiet.schedules:
        return plan
    d = plan.decision
    channels = {c for c, _ in plan.routes} | {t.channel for t in plan.targeted}
    by: dict[Channel, Schedule] = {}
    for channel in channels:
        schedule = ctx.quiet.muting(d.zone, channel, d.criticality, plan.now)
        if schedule is not None:
            by[channel] = schedule
    for schedule in dict.fromkeys(by.values()):
        picked = {c for c, s in by.items() if s is schedule}
        mute(plan, SuppressionReason.QUIET_HOURS,
             f"{schedule.describe()} mutes {d.criticality.value} on this channel in zone {d.zone}", picked.__contains__)
    return plan


def disarm_stage(plan: Plan, ctx: Admission) -> Plan:
    if not mutable(plan):
        return plan
    d = plan.decision
    hit = next((x for x in ctx.disarms() if x.matches(d.robot_id, d.zone)), None)
    if hit is not None:
        who = f" by {hit.author}" if hit.author else ""
        why = f": {hit.comment}" if hit.comment else ""
        mute(plan, SuppressionReason.DISARMED,
             f"notifications disarmed for {hit.scope} since {hit.since.isoformat(timespec='seconds')}{who}{why}",
             lambda _channel: True)
    return plan
