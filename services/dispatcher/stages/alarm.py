"""The alarm stage: Algorithm 1 resets the zone's alarm on every "no hazard". The reset is routed
unless this process already knows the alarm there is off, so a robot reporting a clear zone every
frame costs nothing; an alarm that goes out marks the zone's alarm as on."""

from __future__ import annotations

from services.dispatcher.stages.plan import Admission, Plan
from shared.contracts import Channel, Hazard, Recipient


def alarm_stage(plan: Plan, ctx: Admission) -> Plan:
    d = plan.decision
    zone = (d.robot_id, d.zone)
    routed = {c for c, _ in plan.routes}
    if d.hazard == Hazard.NONE:
        known_off = ctx.alarm.off.get(zone) is True
        if Channel.ALARM not in routed and not known_off and Channel.ALARM in ctx.enabled:
            plan.routes.append((Channel.ALARM, Recipient.NEARBY))
        ctx.alarm.off[zone] = True
    elif Channel.ALARM in routed:
        ctx.alarm.off[zone] = False
    return plan
