"""The alarm stage: Algorithm 1 resets the zone's alarm on every "no hazard". The reset is routed
unless the store says the alarm there is off already, so a robot reporting a clear zone every frame
costs nothing; an alarm that goes out marks the zone's alarm as on. The state is in the store (written
with the decision), so every dispatcher on one database knows it, whichever routed the alarm."""

from __future__ import annotations

from services.dispatcher.stages.plan import Admission, Plan
from shared.contracts import Channel, Hazard, Recipient


def alarm_stage(plan: Plan, ctx: Admission) -> Plan:
    d = plan.decision
    zone = (d.robot_id, d.zone)
    routed = {c for c, _ in plan.routes}
    if d.hazard == Hazard.NONE:
        known_off = ctx.store.alarm_on(*zone) is False
        if Channel.ALARM not in routed and not known_off and Channel.ALARM in ctx.enabled:
            plan.routes.append((Channel.ALARM, Recipient.NEARBY))
        plan.alarm_on = False
    elif Channel.ALARM in routed:
        plan.alarm_on = True
    return plan
