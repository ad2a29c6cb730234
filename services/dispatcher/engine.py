"""The dispatcher: assessments in, decisions, incidents and deliveries out.

`on_assessment` (the bus handler) applies the policy via `shared.decide.make_decision`, runs the
admission stages and stores the decision with its pending deliveries before it returns, so the
upstream acknowledgement means "stored". `on_observation` starts each observation's T_max clock;
when it runs out, the fallback decision is delivered with `source: fallback`. A sweeper
re-notifies unacknowledged High incidents and resolves those not seen for a while.
"""

from __future__ import annotations

import asyncio
import logging
import time
from datetime import datetime, timedelta
from typing import Any

import httpx

from services.dispatcher.channels.base import Notifier
from services.dispatcher.channels.coordination import ApiNotifier, CapNotifier
from services.dispatcher.channels.email import EmailNotifier
from services.dispatcher.channels.robot import TOPICS, RobotNotifier
from services.dispatcher.channels.speech import EspeakSynth
from services.dispatcher.channels.webhook import WebhookNotifier
from services.dispatcher.clock import Clock, RealClock
from services.dispatcher.events import EventHub
from services.dispatcher.pipeline import (
    Admission,
    Plan,
    admit,
    build_sender,
    deadline_for,
    event_of,
    new_delivery,
    silence_stage,
)
from services.dispatcher.scheduler import Discipline, Scheduler
from services.dispatcher.store import DeliveryRow, IncidentRow, Store, Watch
from shared import metrics
from shared.bus import Bus, Urgency
from shared.contracts import (
    CHANNELS_BY_RECIPIENT,
    UNKNOWN_HAZARD,
    Assessment,
    AssessmentEvent,
    Channel,
    Context,
    Decision,
    DeliveryStatus,
    Hazard,
    IncidentState,
    Latency,
    Observation,
    Recipient,
    Silence,
    Source,
    Suppression,
    SuppressionReason,
)
from shared.decide import make_decision
from shared.ids import new_id
from shared.keys import Topic, key, robot_of
from shared.policy import Feasibility, Level, TimeSensitivity
from shared.settings import Settings

log = logging.getLogger("sayso.dispatcher")

# ρ used for a fallback built from "the last known k" (inside that k's band of Eq. 8).
RISK_FOR_LEVEL = {Level.LOW: 4.0, Level.MEDIUM: 6.0, Level.HIGH: 8.0}
# Pre-formulated fallback alerts (the paper's "conservative pre-formulated alert"): fixed wording,
# so their speech is rendered once at start-up and the fallback never waits for synthesis.
UNKNOWN_MESSAGE = "Sayso could not assess in time what the robot sees here. Please check this area."
LAST_KNOWN_MESSAGE = (
    "Sayso could not assess this scene in time. The last alert here was {level}. Please check this area."
)


def fallback_phrases() -> list[tuple[str, float]]:
    """(text, tone) of every pre-formulated fallback alert; tone = γ of its decision (Eq. 10)."""
    phrases = [(UNKNOWN_MESSAGE, RISK_FOR_LEVEL[Level.MEDIUM])]
    phrases += [(LAST_KNOWN_MESSAGE.format(level=k.value), RISK_FOR_LEVEL[k]) for k in Level]
    return phrases


def build_synth(settings: Settings) -> tuple[EspeakSynth | None, list[str]]:
    if settings.tts != "espeak-ng":
        return None, []
    synth = EspeakSynth(settings.tts_voice)
    if not synth.available():
        return None, ["speech: espeak-ng is not installed; speech alerts carry text only (SAYSO_TTS=none)"]
    return synth, []


def build_notifiers(
    settings: Settings, bus: Bus, clock: Clock, http: httpx.AsyncClient, synth: EspeakSynth | None
) -> tuple[dict[Channel, Notifier], list[str]]:
    """The channels that can work with these settings, and a sentence for each one that cannot."""
    skipped: list[str] = []
    notifiers: dict[Channel, Notifier] = {
        ch: RobotNotifier(bus, ch, clock=clock, deadline_s=settings.delivery_timeout_s,
                          nav_avoid_s=settings.nav_avoid_s, synth=synth if ch is Channel.SPEECH else None)
        for ch in TOPICS
    }
    timeout = settings.delivery_timeout_s
    if not settings.smtp_host:
        skipped.append("email: SAYSO_SMTP_HOST not set")
    elif not settings.email_remote_to:
        skipped.append("email: SAYSO_EMAIL_REMOTE_TO not set")
    else:
        notifiers[Channel.EMAIL] = EmailNotifier(settings, settings.email_remote_to)
    if settings.webhook_remote_url:
        notifiers[Channel.WEBHOOK] = WebhookNotifier(http, settings.webhook_remote_url, timeout,
                                                     secret=settings.webhook_secret)
    else:
        skipped.append("webhook: SAYSO_WEBHOOK_REMOTE_URL not set")
    if settings.coordination_url:
        notifiers[Channel.API] = ApiNotifier(http, settings.coordination_url, timeout)
    else:
        skipped.append("api: SAYSO_COORDINATION_URL not set")
    cap_email = (EmailNotifier(settings, settings.email_coordination_to, with_cap=True)
                 if settings.smtp_host and settings.email_coordination_to else None)
    if settings.coordination_url or cap_email:
        notifiers[Channel.CAP] = CapNotifier(http, settings.coordination_url, cap_email, timeout)
    else:
        skipped.append("cap: neither SAYSO_COORDINATION_URL nor SMTP with SAYSO_EMAIL_COORDINATION_TO set")
    return notifiers, skipped


class Dispatcher:
    def __init__(
        self, settings: Settings, bus: Bus, *, clock: Clock | None = None, discipline: Discipline = "priority"
    ) -> None:
        self.settings = settings
        self.bus = bus
        self.clock: Clock = clock or RealClock()
        self.events = EventHub(max_clients=settings.max_event_streams)
        self.discipline = discipline
        self._store: Store | None = None
        self._http: httpx.AsyncClient | None = None
        self.notifiers: dict[Channel, Notifier] = {}
        self.skipped: list[str] = []
        self.scheduler: Scheduler | None = None
        self._timers: dict[str, asyncio.Task[None]] = {}
        self._sweeper: asyncio.Task[None] | None = None
        self._silences: list[Silence] = []
        self.synth: EspeakSynth | None = None
        self._warming: asyncio.Task[None] | None = None
        # decision_id → (monotonic time it was stored, seconds its stages took before): for T_comm
        # and T_total of Eq. 14, observed when the decision's first delivery is confirmed.
        self._first_delivery: dict[str, tuple[float, float | None]] = {}
        self._alarm_off: dict[tuple[str, str], bool] = {}  # (robot, zone) → alarm known to be off

    # -- lifecycle --------------------------------------------------------------------------------

    @property
    def store(self) -> Store:
        if self._store is None:
            raise RuntimeError("the dispatcher has not started")
        return self._store

    @property
    def started(self) -> bool:
        return self._store is not None

    async def start(self) -> None:
        s = self.settings
        self._store = Store(s.db_path, sync_full=s.db_sync_full)
        self._http = httpx.AsyncClient()
        self.synth, tts_problems = build_synth(s)
        self.notifiers, self.skipped = build_notifiers(s, self.bus, self.clock, self._http, self.synth)
        self.skipped = tts_problems + self.skipped
        send = build_sender(self.store, self.notifiers, self.clock, attempts=s.delivery_attempts,
                            backoff_s=s.delivery_backoff_s, cap_sender=s.cap_sender, on_change=self._changed)
        self.scheduler = Scheduler(send, self._shed, max_queued=s.queue_max, workers=s.dispatch_workers,
                                   discipline=self.discipline)
        self._silences = [Silence.model_validate_json(doc) for doc in self.store.silences()]
        # Resume: everything the last process stored but did not finish, with the same keys.
        pending = self.store.unfinished_deliveries()
        for row in pending:
            if row.delivery.channel in self.notifiers:
                await self.scheduler.push(row)
            else:
                self._finish_unroutable(row)
        if pending:
            log.info("resuming %d pending deliveries from %s", len(pending), s.db_path)
        for watch in self.store.waiting_watches():
            self._arm(watch)
        self.scheduler.start()
        loop = asyncio.get_running_loop()
        self._sweeper = loop.create_task(self._sweep_forever())
        if self.synth is not None:
            self._warming = loop.create_task(self.synth.warm(fallback_phrases()))

    async def stop(self) -> None:
        background = [t for t in (self._sweeper, self._warming) if t is not None]
        for task in [*self._timers.values(), *background]:
            task.cancel()
        await asyncio.gather(*self._timers.values(), *background, return_exceptions=True)
        self._timers.clear()
        if self.scheduler is not None:
            await self.scheduler.stop()
        if self._http is not None:
            await self._http.aclose()
        if self._store is not None:
            self._store.close()
            self._store = None

    # -- bus handlers -----------------------------------------------------------------------------

    async def on_observation(self, obs: Observation, key_expr: str) -> None:
        """Start the T_max clock at capture: now, minus what the edge spent before publishing."""
        if not self.started or self.store.watch(obs.observation_id) is not None:
            return
        spent = (obs.latency.camera_s or 0.0) + (obs.latency.heatmap_s or 0.0)
        deadline = self.clock.now() + timedelta(seconds=self.settings.t_max_s - spent)
        watch = Watch(obs.observation_id, obs.robot_id, obs.context.zone, deadline, "waiting",
                      {"context": obs.context.model_dump(mode="json"), "captured_at": obs.captured_at.isoformat(),
                       "caption": obs.caption or "", "latency": obs.latency.model_dump(mode="json")}, None)
        self.store.save_watch(watch)
        self._arm(watch)

    async def on_assessment(self, event: AssessmentEvent, key_expr: str) -> None:
        """Store the decision and its pending deliveries, then return (the bus then acknowledges)."""
        if robot_of(key_expr) != event.robot_id:
            log.warning("dropped assessment for robot %s published on %s", event.robot_id, key_expr)
            return
        await self.accept(event)

    async def accept(self, event: AssessmentEvent) -> Decision | None:
        """The dispatcher's entry point for one assessment (final or hybrid triage)."""
        watch = self.store.watch(event.observation_id)
        if not event.dispatch:
            return None
        if not event.final:
            if make_decision(event).criticality >= Level.HIGH:
                self._settle_watch(watch, "decided")
                decided = await self._dispatch(event)
                self._remember_triage(event, watch, decided)
                return decided
            # Hold a lower triage as fallback material until the final answer or T_max.
            if watch is None:
                spent = event.latency.with_total().total_s or 0.0
                deadline = self.clock.now() + timedelta(seconds=max(0.0, self.settings.t_max_s - spent))
                watch = Watch(event.observation_id, event.robot_id, event.context.zone, deadline, "waiting",
                              {"context": event.context.model_dump(mode="json"),
                               "captured_at": event.captured_at.isoformat(), "caption": event.caption,
                               "latency": event.latency.model_dump(mode="json")}, None)
                self._arm(watch)
            if watch.state == "waiting":
                watch.triage = event.model_dump(mode="json")
                self.store.save_watch(watch)
                return None
            return None  # already decided or fell back: a triage adds nothing
        late_after: Level | None = None
        supersede: str | None = None
        if watch is not None and watch.state == "fallback":
            late_after = Level(watch.doc["fallback_criticality"])
            supersede = watch.doc.get("fallback_incident")
        self._settle_watch(watch, "decided")
        triage = watch.doc.get("triage_announced") if watch is not None else None
        return await self._dispatch(event, late_after=late_after, supersede=supersede, triage=triage)

    def _remember_triage(self, event: AssessmentEvent, watch: Watch | None, decided: Decision) -> None:
        """A High triage went out at once: note its incident and deliveries under the observation, so
        the final answer for it is filed as the same announcement (`_dispatch(triage=...)`)."""
        announced = {"incident_id": decided.incident_id, "delivery_ids": list(decided.delivery_ids)}
        if watch is None:  # POST /v1/assessments: no observation, so no T_max clock was started
            watch = Watch(event.observation_id, event.robot_id, event.context.zone,
                          self.clock.now() + timedelta(seconds=self.settings.t_max_s), "decided",
                          {"context": event.context.model_dump(mode="json"),
                           "captured_at": event.captured_at.isoformat(), "caption": event.caption,
                           "latency": event.latency.model_dump(mode="json")}, None)
        watch.doc["triage_announced"] = announced
        self.store.save_watch(watch)

    def _settle_watch(self, watch: Watch | None, state: str) -> None:
        if watch is None:
            return
        timer = self._timers.pop(watch.observation_id, None)
        if timer is not None and timer is not asyncio.current_task():
            timer.cancel()
        if watch.state == "waiting":
            watch.state = state
            self.store.save_watch(watch)

    # -- the T_max clock --------------------------------------------------------------------------

    def _arm(self, watch: Watch) -> None:
        if watch.observation_id in self._timers:
            return

        async def expire() -> None:
            await self.clock.sleep_until(watch.deadline)
            self._timers.pop(watch.observation_id, None)
            try:
                await self._fallback(watch.observation_id)
            except Exception:
                log.exception("T_max fallback for %s failed", watch.observation_id)

        self._timers[watch.observation_id] = asyncio.get_running_loop().create_task(expire())

    async def _fallback(self, observation_id: str) -> None:
        watch = self.store.watch(observation_id)
        if watch is None or watch.state != "waiting":
            return
        if watch.triage is not None:
            event, reason = AssessmentEvent.model_validate(watch.triage), "triage"
        else:
            event, reason = self._fallback_event(watch)
        metrics.FALLBACKS.labels(reason=reason).inc()
        # The clock started at capture (the deadline is capture + T_max): the fallback's latency is the
        # whole wait, not the few stages that ran before it (or the held triage's own latency).
        elapsed = self.settings.t_max_s + (self.clock.now() - watch.deadline).total_seconds()
        decision = await self._dispatch(event, source=Source.FALLBACK, note="fallback", watch=watch,
                                        elapsed_s=max(0.0, elapsed))
        log.info("T_max passed for %s: fallback (%s) %s %s", observation_id, reason,
                 decision.criticality.value, decision.hazard)

    def _fallback_event(self, watch: Watch) -> tuple[AssessmentEvent, str]:
        """No triage: the last known k for the robot and zone, else a Medium "could not assess"."""
        last = self.store.last_hazard_decision(watch.robot_id, watch.zone)
        if last is not None:
            level, tau, phi, reason = last.criticality, TimeSensitivity.SOON, Feasibility.POC, "last_known"
            message = LAST_KNOWN_MESSAGE.format(level=level.value)
        else:
            level, tau, phi, reason = Level.MEDIUM, TimeSensitivity.SOON, Feasibility.POC, "unknown"
            message = UNKNOWN_MESSAGE
        rationale = (f"T_max fallback: no assessment in time; last known k in zone {watch.zone} was "
                     f"{last.criticality.value} ({last.hazard})" if last else
                     "T_max fallback: no assessment in time and nothing known about this zone")
        event = AssessmentEvent(
            observation_id=watch.observation_id, robot_id=watch.robot_id,
            context=Context.model_validate(watch.doc["context"]),
            captured_at=datetime.fromisoformat(watch.doc["captured_at"]),
            assessment=Assessment(hazard=UNKNOWN_HAZARD, criticality_level=level, time_sensitivity=tau,
                                  feasibility=phi, risk_score=RISK_FOR_LEVEL[level], message=message,
                                  rationale=rationale),
            source=Source.FALLBACK, caption=watch.doc.get("caption", ""),
            latency=Latency.model_validate(watch.doc.get("latency", {})),
        )
        return event, reason

    # -- decisions → incidents → deliveries ---------------------------------------------------------

    def _admission(self) -> Admission:
        return Admission(self.store, self.settings.cooldown_s, frozenset(self.notifiers), self.active_silences)

    async def _dispatch(
        self, event: AssessmentEvent, *, source: Source | None = None, note: str = "announce",
        late_after: Level | None = None, supersede: str | None = None, watch: Watch | None = None,
        elapsed_s: float | None = None, triage: dict[str, Any] | None = None,
    ) -> Decision:
        now = self.clock.now()
        decision = make_decision(event, source=source)
        if elapsed_s is not None:  # T_total measured by the clock, not summed from stages (the fallback)
            decision.latency = decision.latency.model_copy(update={"total_s": round(elapsed_s, 6)})
        plan = admit(Plan(decision, now, late_after=late_after, note=note,
                          announced_by_triage=triage.get("incident_id") if triage else None), self._admission())
        self._track_alarm(plan)
        if plan.incident is not None:
            decision.incident_id = plan.incident.incident.incident_id
            plan.incident.incident.suppressed.extend(plan.suppressed)
        if supersede and plan.incident is not None and supersede != plan.incident.incident.incident_id:
            old = self.store.incident(supersede)
            if old is not None and old.incident.hazard == UNKNOWN_HAZARD and \
                    old.incident.state is not IncidentState.RESOLVED:
                old.incident.state, old.incident.updated_at = IncidentState.RESOLVED, now
                old.incident.history.append(event_of(plan, "resolved", False,
                                                     f"superseded by the late assessment: {decision.hazard}"))
                plan.resolved.append(old)
        decision_id = new_id()
        rows: list[DeliveryRow] = []
        event_no = len(plan.incident.incident.history) - 1 if plan.incident else 0
        deadline = deadline_for(decision, self.settings.t_max_s, now)
        with self.store.transaction():
            for touched in ([plan.incident] if plan.incident else []) + plan.resolved:
                self.store.save_incident(touched)
            for channel, recipient in plan.routes:
                row = new_delivery(plan, channel, recipient, self.notifiers[channel].target(), event_no,
                                   decision_id, deadline)
                if self.store.add_delivery(row):
                    rows.append(row)
            # The decision names its deliveries, so an observer (the edge's ?wait=true) knows what to wait for;
            # a final answer that confirms its triage's announcement names the triage's.
            decision.delivery_ids = [r.delivery.delivery_id for r in rows]
            if plan.confirms_triage and triage is not None:
                decision.delivery_ids = [str(i) for i in triage.get("delivery_ids", [])]
            self.store.add_decision(decision_id, decision, event.overlay_jpeg, now)
            if watch is not None:
                watch.state = "fallback"
                watch.doc["fallback_criticality"] = decision.criticality.value
                watch.doc["fallback_incident"] = decision.incident_id
                self.store.save_watch(watch)
        if rows:
            self._first_delivery[decision_id] = (time.monotonic(), decision.latency.total_s)
            if len(self._first_delivery) > 10_000:  # decisions whose deliveries all failed
                del self._first_delivery[next(iter(self._first_delivery))]
        self._announce(decision, plan, rows)
        assert self.scheduler is not None
        for row in rows:
            await self.scheduler.push(row)
        return decision

    def _track_alarm(self, plan: Plan) -> None:
        """Algorithm 1 resets the zone's alarm on every "no hazard": send the reset unless this process
        already knows the alarm there is off (so a robot reporting a clear zone each frame costs nothing)."""
        d = plan.decision
        zone = (d.robot_id, d.zone)
        routed = {c for c, _ in plan.routes}
        if d.hazard == Hazard.NONE:
            known_off = self._alarm_off.get(zone) is True
            if Channel.ALARM not in routed and not known_off and Channel.ALARM in self.notifiers:
                plan.routes.append((Channel.ALARM, Recipient.NEARBY))
            self._alarm_off[zone] = True
        elif Channel.ALARM in routed:
            self._alarm_off[zone] = False

    def _announce(self, decision: Decision, plan: Plan, rows: list[DeliveryRow]) -> None:
        metrics.DECISIONS.labels(criticality=decision.criticality.value, source=decision.source.value).inc()
        try:
            self.bus.publish(key(decision.robot_id, Topic.DECISION), decision,
                             Urgency.for_level(decision.criticality))
        except Exception as exc:  # observers are best effort; the outbox has it
            log.debug("could not publish decision %s: %s", decision.observation_id, exc)
        self.events.publish("decision", decision.model_dump(mode="json"))
        changed = [plan.incident] if plan.incident and not plan.confirms_triage else []
        for touched in changed + plan.resolved:
            kind = touched.incident.history[-1].kind if touched.incident.history else plan.kind
            metrics.INCIDENTS.labels(kind=kind).inc()
            self.events.publish("incident", {"kind": kind, **touched.incident.model_dump(mode="json")})
        for row in rows:
            self._changed(row)

    def _changed(self, row: DeliveryRow) -> None:
        d = row.delivery
        if d.status is DeliveryStatus.DELIVERED and row.decision_id in self._first_delivery:
            stored_at, before = self._first_delivery.pop(row.decision_id)
            comm = time.monotonic() - stored_at
            metrics.STAGE_SECONDS.labels(stage="comm").observe(comm)
            if before is not None:
                metrics.TOTAL_SECONDS.observe(before + comm)
        try:
            self.bus.publish(key(row.robot_id, Topic.DELIVERY), d)
        except Exception as exc:
            log.debug("could not publish delivery %s: %s", d.delivery_id, exc)
        self.events.publish("delivery", d.model_dump(mode="json"))

    def _shed(self, row: DeliveryRow) -> None:
        """Overload: this delivery is not sent. Say so in the delivery, the incident and a metric."""
        d = row.delivery
        d.status, d.updated_at = DeliveryStatus.DEAD_LETTER, self.clock.now()
        d.last_error = "shed: the delivery queue was full and this was the least urgent item"
        with self.store.transaction():
            self.store.update_delivery(d)
            inc = self.store.incident(d.incident_id) if d.incident_id else None
            if inc is not None:
                inc.incident.suppressed.append(Suppression(
                    at=d.updated_at, reason=SuppressionReason.SHED, observation_id=d.observation_id,
                    channel=d.channel, detail=f"queue full ({self.settings.queue_max}); least urgent shed first"))
                self.store.save_incident(inc)
        metrics.SUPPRESSIONS.labels(reason=SuppressionReason.SHED.value).inc()
        self._changed(row)

    def _finish_unroutable(self, row: DeliveryRow) -> None:
        d = row.delivery
        d.status, d.updated_at = DeliveryStatus.DEAD_LETTER, self.clock.now()
        d.last_error = f"channel {d.channel.value} is no longer configured"
        self.store.update_delivery(d)

    # -- acknowledgement, re-notification, resolution -----------------------------------------------

    def acknowledge(self, row: IncidentRow) -> IncidentRow:
        row.incident.state = IncidentState.ACKNOWLEDGED
        row.incident.updated_at = self.clock.now()
        self.store.save_incident(row)
        self.events.publish("incident", {"kind": "acknowledged", **row.incident.model_dump(mode="json")})
        metrics.INCIDENTS.labels(kind="acknowledged").inc()
        return row

    async def _sweep_forever(self) -> None:
        s = self.settings
        interval = min(max(min(s.renotify_s, s.resolve_after_s, 30.0) / 4, 0.05), 30.0)
        while True:
            await self.clock.sleep(interval)
            try:
                await self.sweep()
            except Exception:
                log.exception("incident sweep failed")

    async def sweep(self) -> None:
        now, s = self.clock.now(), self.settings
        # A late answer more than resolve_after_s after its deadline is treated as a fresh one.
        self.store.forget_watches(now - timedelta(seconds=s.resolve_after_s))
        for row in self.store.active_incidents():
            inc = row.incident
            if (now - row.last_seen_at).total_seconds() >= s.resolve_after_s:
                await self._resolve_stale(row, now)
            elif (inc.criticality is Level.HIGH and inc.state is IncidentState.OPEN
                  and (now - row.announced_at).total_seconds() >= s.renotify_s):
                await self._renotify(row, now)

    async def _resolve_stale(self, row: IncidentRow, now: datetime) -> None:
        found = self.store.latest_decision(row.incident.incident_id)
        if found is None:
            return
        _, decision = found
        plan = Plan(decision, now)
        row.incident.state, row.incident.updated_at = IncidentState.RESOLVED, now
        row.incident.history.append(event_of(plan, "resolved", False,
                                             f"not seen for {self.settings.resolve_after_s:g}s"))
        self.store.save_incident(row)
        metrics.INCIDENTS.labels(kind="resolved").inc()
        self.events.publish("incident", {"kind": "resolved", **row.incident.model_dump(mode="json")})

    async def _renotify(self, row: IncidentRow, now: datetime) -> None:
        """An unacknowledged High: remind remote and coordination again, numbered, until acknowledged."""
        found = self.store.latest_decision(row.incident.incident_id)
        if found is None:
            return
        decision_id, decision = found
        row.renotified += 1
        row.announced_at = now
        plan = Plan(decision, now, incident=row, kind="update", note=f"renotify:{row.renotified}")
        waited = (now - row.incident.opened_at).total_seconds()
        row.incident.history.append(event_of(plan, "update", True,
                                             f"re-notified ({row.renotified}): unacknowledged for {waited:.0f}s"))
        row.incident.updated_at = now
        plan.routes = [(ch, rcp) for rcp in (Recipient.REMOTE, Recipient.COORDINATION)
                       for ch in CHANNELS_BY_RECIPIENT[rcp] if ch in self.notifiers]
        plan = silence_stage(plan, self._admission())
        row.incident.suppressed.extend(plan.suppressed)
        event_no = len(row.incident.history) - 1
        rows: list[DeliveryRow] = []
        with self.store.transaction():
            self.store.save_incident(row)
            for channel, recipient in plan.routes:
                d = new_delivery(plan, channel, recipient, self.notifiers[channel].target(), event_no,
                                 decision_id, now + timedelta(seconds=self.settings.t_max_s))
                if self.store.add_delivery(d):
                    rows.append(d)
        metrics.INCIDENTS.labels(kind="renotify").inc()
        self.events.publish("incident", {"kind": "renotify", **row.incident.model_dump(mode="json")})
        for d in rows:
            self._changed(d)
            assert self.scheduler is not None
            await self.scheduler.push(d)

    # -- silences ---------------------------------------------------------------------------------

    def active_silences(self) -> list[Silence]:
        now = self.clock.now()
        return [s for s in self._silences if s.ends_at > now]

    def add_silence(self, silence: Silence) -> None:
        self.store.save_silence(silence.silence_id, silence.model_dump_json(), silence.ends_at)
        self._silences.append(silence)

    def remove_silence(self, silence_id: str) -> bool:
        self._silences = [s for s in self._silences if s.silence_id != silence_id]
        return self.store.delete_silence(silence_id)

    # -- documents --------------------------------------------------------------------------------

    def incident_document(self, row: IncidentRow) -> dict[str, Any]:
        inc = row.incident.model_copy(update={
            "deliveries": [r.delivery for r in self.store.deliveries(incident_id=row.incident.incident_id)]})
        return inc.model_dump(mode="json")
