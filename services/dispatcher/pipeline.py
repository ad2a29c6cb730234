"""The dispatcher's two pipelines, composed here and nowhere else (Alertmanager's `BuildPipeline`).

Admission runs inside the bus handler, before the upstream acknowledgement; it decides everything a
decision does — its incident, its routes, what is muted and why, what it says, what it makes moot:

    incident → supersede → route → inhibit → silence → alarm → ask → honesty → retire

A decision with several findings runs it once per finding, then `together.one_voice` gives the nearby
channels to one of them (the robot speaks one combined message).

A re-notification of an unacknowledged High runs a shorter chain: route to remote and coordination
→ silence → retire the earlier reminders still waiting. Sending runs in the scheduler's workers, one attempt at a time:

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
from services.dispatcher.stages.plan import Admission, Plan, Stage
from services.dispatcher.stages.retire import retire_reminders_stage, retire_stage
from services.dispatcher.stages.routing import renotify_route_stage, route_stage
from services.dispatcher.store import Store
from shared.contracts import Channel

ADMISSION: tuple[Stage, ...] = (incident_stage, supersede_stage, route_stage, inhibit_stage, silence_stage,
                                alarm_stage, ask_stage, honesty_stage, retire_stage)
RENOTIFY: tuple[Stage, ...] = (renotify_route_stage, silence_stage, retire_reminders_stage)


def admit(plan: Plan, ctx: Admission, stages: tuple[Stage, ...] = ADMISSION) -> Plan:
    for stage in stages:
        plan = stage(plan, ctx)
    return plan


def build_sender(store: Store, notifiers: dict[Channel, Notifier], clock: Clock, *, policy: RetryPolicy,
                 cap_sender: str, on_change: OnChange, replica: str | None = None) -> Send:
    return retry_stage(attempt_stage(notify_stage(store, notifiers, cap_sender)), store, clock, policy, on_change,
                       replica)
