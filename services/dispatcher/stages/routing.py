"""Routing: the decision's recipients (Eq. 13) → channels; the alarm only when Eq. 12 says so;
navigation for every detected hazard (Algorithm 1); only channels this deployment has configured."""

from __future__ import annotations

from services.dispatcher.stages.plan import Admission, Plan, PlanKind
from shared.contracts import CHANNELS_BY_RECIPIENT, Channel, Recipient


def route_stage(plan: Plan, ctx: Admission) -> Plan:
    if plan.kind is PlanKind.RESOLVED or not plan.announce:
        plan.routes = [r for r in plan.routes if r[0] in ctx.enabled]  # the zone reset, if any
        return plan
    d = plan.decision
    routes = [(ch, rcp) for rcp in d.recipients for ch in CHANNELS_BY_RECIPIENT[rcp]
              if ch is not Channel.ALARM or d.alarm]
    routes.append((Channel.NAV, Recipient.NEARBY))
    plan.routes = [r for r in routes if r[0] in ctx.enabled]
    return plan


def renotify_route_stage(plan: Plan, ctx: Admission) -> Plan:
    """A reminder for an unacknowledged High goes to remote and coordination, not the loudspeaker."""
    plan.routes = [(ch, rcp) for rcp in (Recipient.REMOTE, Recipient.COORDINATION)
                   for ch in CHANNELS_BY_RECIPIENT[rcp] if ch in ctx.enabled]
    return plan
