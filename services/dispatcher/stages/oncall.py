"""On-call chains (`services.dispatcher.oncall`): the oncall stage starts the chain of each recipient
group an announcement reached (after muting) at one of the chain's levels — once per incident — by
recording it in the incident (`Incident.oncall`, with its first step's due time). The steps themselves
are taken by `Dispatcher.oncall_steps` when due: at once for a step due at the start, by the sweeper
after that, each through the muting stages. `stop_chains` ends them (an acknowledgement, a resolution)."""

from __future__ import annotations

from typing import Literal

from services.dispatcher.records import Note
from services.dispatcher.stages.plan import Admission, Plan, PlanKind
from services.dispatcher.timing import plus_seconds
from shared.contracts import Incident, IncidentState, OncallProgress


def oncall_stage(plan: Plan, ctx: Admission) -> Plan:
    if (ctx.oncall is None or not ctx.oncall.chains or plan.incident is None or not plan.announce
            or plan.kind is PlanKind.RESOLVED or plan.note not in (Note.ANNOUNCE, Note.FALLBACK)):
        return plan
    inc = plan.incident.incident
    if inc.state is not IncidentState.OPEN:
        return plan
    started = {p.chain for p in inc.oncall}
    reached = {recipient for _, recipient in plan.routes}
    for chain in ctx.oncall.starting(plan.decision.criticality, reached):
        if chain.group.value not in started:
            inc.oncall.append(OncallProgress(chain=chain.group.value, started_at=plan.now,
                                             next_step_at=plus_seconds(plan.now, chain.steps[0].after_s)))
    return plan


def stop_chains(incident: Incident, why: Literal["acknowledged", "resolved"]) -> None:
    for progress in incident.oncall:
        if progress.stopped is None:
            progress.stopped, progress.next_step_at = why, None
