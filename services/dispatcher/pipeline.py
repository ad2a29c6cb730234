"""The dispatcher's two pipelines, composed here and nowhere else (Alertmanager's `BuildPipeline`).

Admission runs inside the bus handler, before the upstream acknowledgement; it decides everything a
decision does — its incident, its routes, what is muted and why, what it says, what it makes moot:

    escalate → incident → sighting → supersede → route → inhibit → silence → quiet hours → disarm
    → oncall → alarm → ask → honesty → retire

A decision with several findings runs it once per finding, then `together.one_voice` gives the nearby
channels to one of them (the robot speaks one combined message).

(escalate: the incident stayed past its window or worsens, so the decision is raised a level first;
oncall: the announcement starts an on-call chain.) A re-notification of an unacknowledged High runs a
shorter chain: route to remote and coordination → silence → quiet hours → disarm → retire the earlier
reminders still waiting. An on-call step and a "resolved" message go to their own targets through the
muting stages only: silence → quiet hours → disarm. Sending runs in the scheduler's workers, one attempt at a time:

    retry → attempt → notify
"""

from __future__ import annotations

from services.dispatcher.channels.base import Notifier
from services.dispatcher.clock import Clock
from services.dispatcher.retry import RetryPolicy
from services.dispatcher.sending import OnChange, Send, attempt_stage, notify_stage, retry_stage
from services.dispatcher.stages.alarm import alarm_stage
from services.dispatcher.stages.ask import ask_stage
from services.dispatcher.stages.honesty import honesty_stage
from services.dispatcher.stages.incident import incident_stage, supersede_stage
from services.dispatcher.stages.mute import inhibit_stage, silence_stage
from services.dispatcher.stages.oncall import oncall_stage
from services.dispatcher.stages.persistence import escalate_stage, sighting_stage
from services.dispatcher.stages.plan import Admission, Plan, Stage
from services.dispatcher.stages.quiet import disarm_stage, quiet_hours_stage
from services.dispatcher.stages.retire import retire_reminders_stage, retire_stage
from services.dispatcher.stages.routing import renotify_route_stage, route_stage
from services.dispatcher.store import Store
from shared.contracts import Channel

ADMISSION: tuple[Stage, ...] = (escalate_stage, incident_stage, sighting_stage, supersede_stage, route_stage,
                                inhibit_stage, silence_stage, quiet_hours_stage, disarm_stage, oncall_stage,
                                alarm_stage, ask_stage, honesty_stage, retire_stage)
RENOTIFY: tuple[Stage, ...] = (renotify_route_stage, silence_stage, quiet_hours_stage, disarm_stage,
                               retire_reminders_stage)
TARGETED: tuple[Stage, ...] = (silence_stage, quiet_hours_stage, disarm_stage)


def admit(plan: Plan, ctx: Admission, stages: tuple[Stage, ...] = ADMISSION) -> Plan:
    for stage in stages:
        plan = stage(plan, ctx)
    return plan


def build_sender(store: Store, notifiers: dict[Channel, Notifier], clock: Clock, *, policy: RetryPolicy,
                 cap_sender: str, on_change: OnChange, replica: str | None = None,
                 targeted: dict[tuple[Channel, str], Notifier] | None = None) -> Send:
    notify = notify_stage(store, notifiers, cap_sender, targeted or {})
    return retry_stage(attempt_stage(notify), store, clock, policy, on_change, replica)
