"""The dispatcher core: assessments in, decisions, incidents and deliveries out.

`on_assessment` (the bus handler) applies the policy via `shared.decide.make_decision`, runs the
admission pipeline and stores the decision with its pending deliveries before it returns, so the
upstream acknowledgement means "stored". The T_max clock (`tmax.py`) starts at each observation and
hands it to `fallback` when it runs out; the sweeper (`sweeper.py`) picks incidents to resolve or
re-notify; the scheduler's workers send (`sending.py`). Every handler here is total: no value a
contract accepts makes it raise (a raising handler would have its hand-off retried for ever).
"""

from __future__ import annotations

import asyncio
import logging
import math
import random
import time
from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager, contextmanager
from dataclasses import dataclass
from datetime import datetime
from typing import Any, TypeVar

import httpx

from services.dispatcher.channels.base import Notifier
from services.dispatcher.channels.speech import EspeakSynth
from services.dispatcher.claims import Claims
from services.dispatcher.clock import Clock, RealClock
from services.dispatcher.events import EventHub
from services.dispatcher.fallback import fallback_event, spoken_phrases
from services.dispatcher.frames import FrameCache
from services.dispatcher.notifiers import Deps, build_notifiers, build_synth
from services.dispatcher.oncall import load_oncall
from services.dispatcher.persistence import load_rules
from services.dispatcher.pipeline import RENOTIFY, TARGETED, admit, build_sender
from services.dispatcher.quiet import load_quiet_hours
from services.dispatcher.records import (
    STATE_CHANNELS,
    DeliveryRow,
    IncidentRow,
    Note,
    TriageAnnouncement,
    Watch,
    WatchState,
)
from services.dispatcher.replies import Meaning, asked_by, escalation, understand
from services.dispatcher.retry import GiveUp, RetryPolicy
from services.dispatcher.scheduler import Discipline, Scheduler
from services.dispatcher.sending import give_up, notifier_for
from services.dispatcher.stages.oncall import stop_chains
from services.dispatcher.stages.plan import Admission, Plan, PlanKind, Targeted, event_of
from services.dispatcher.stages.together import NEARBY, one_voice
from services.dispatcher.store import Store, open_store
from services.dispatcher.sweeper import Sweeper
from services.dispatcher.timing import delivery_deadline, plus_seconds, seconds_between
from services.dispatcher.tmax import TmaxClock
from shared import metrics
from shared.bus import Bus, Urgency
from shared.contracts import (
    AssessmentEvent,
    Channel,
    Decision,
    Delivery,
    DeliveryStatus,
    Disarm,
    Hazard,
    IncidentNote,
    IncidentState,
    NoteKind,
    Observation,
    OncallProgress,
    Recipient,
    Reply,
    Silence,
    Source,
    Suppression,
    SuppressionReason,
)
from shared.decide import finding_decision, make_decision
from shared.ids import new_id
from shared.keys import Topic, key, robot_of
from shared.policy import Level
from shared.settings import Settings

log = logging.getLogger("sayso.dispatcher")

# A capture-to-decision time above this is a broken measurement (an edge reporting 1e308 s), not a
# latency: kept in the decision as reported, but not added to sayso_total_seconds.
MAX_PLAUSIBLE_S = 86400.0

Row = TypeVar("Row")


def _open(row: IncidentRow) -> bool:
    return row.incident.state is IncidentState.OPEN


def _minutes(seconds: float) -> str:
    return f"{seconds / 60:g} min" if seconds >= 60 else f"{seconds:g}s"


@dataclass
class Dispatched:
    """One decision as stored (committed with its transaction), for what follows the commit."""

    decision: Decision
    plans: list[Plan]  # one per finding, the frame's own first
    rows: list[DeliveryRow]
    retired: list[DeliveryRow]


class RedriveRefused(Exception):
    """`POST /v1/deliveries/{id}/retry` cannot re-drive this delivery: the HTTP status and why."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status


class Dispatcher:
    def __init__(
        self, settings: Settings, bus: Bus, *, clock: Clock | None = None, discipline: Discipline = "priority",
        rng: random.Random | None = None,
    ) -> None:
        self.settings = settings
        self.bus = bus
        self.clock: Clock = clock or RealClock()
        self.events = EventHub(max_clients=settings.max_event_streams)
        self.discipline = discipline
        self.policy = RetryPolicy.from_settings(settings, rng)
        self._store: Store | None = None
        self._http: httpx.AsyncClient | None = None
        self.notifiers: dict[Channel, Notifier] = {}
        self.skipped: list[str] = []
        self.scheduler: Scheduler | None = None
        self.tmax: TmaxClock | None = None
        self.sweeper: Sweeper | None = None
        self.synth: EspeakSynth | None = None
        self._warming: asyncio.Task[None] | None = None
        self.replica = bus.replica_id  # whose leases this dispatcher's deliveries carry (claims.py)
        self.claims: Claims | None = None
        self.frames = FrameCache()  # frames of observations awaiting their decision (for the console)
        # The files of docs/incidents.md, read (and refused with a sentence, ConfigError) before anything starts.
        self.rules = load_rules(settings)
        self.quiet = load_quiet_hours(settings)
        self.oncall = load_oncall(settings, None)
        # decision_id → (monotonic time it was stored, seconds its stages took before): for T_comm
        # and T_total of Eq. 14, observed when the decision's first delivery is confirmed.
        self._first_delivery: dict[str, tuple[float, float | None]] = {}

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
        self._store = store = open_store(s)
        self._http = httpx.AsyncClient()
        self.synth, tts_problems = build_synth(s)
        self.notifiers, skipped = build_notifiers(Deps(s, self.bus, self.clock, self._http, self.synth))
        self.skipped = tts_problems + skipped
        self.oncall = load_oncall(s, self._http)
        send = build_sender(store, self.notifiers, self.clock, policy=self.policy, cap_sender=s.cap_sender,
                            on_change=self._changed, replica=self.replica, targeted=self.oncall.notifiers)
        self.scheduler = scheduler = Scheduler(
            send, self._shed, clock=self.clock, max_queued=s.queue_max, workers=s.dispatch_workers,
            workers_for=lambda ch: 1 if ch in STATE_CHANNELS else s.dispatch_workers, discipline=self.discipline)
        self.claims = Claims(store, self.clock, self.replica, s.db_lease_s, self._resume,
                             held=lambda: set(scheduler.queued_ids), drop=scheduler.discard)
        # What was stored and not finished: on SQLite all of it (one dispatcher per file), on PostgreSQL
        # what no live dispatcher holds; the rest comes as their leases run out.
        resumed = await self.claims.take(steal=store.exclusive)
        if resumed:
            log.info("resuming %d pending deliveries from %s", resumed, store.path)
        self.tmax = TmaxClock(store, self.clock, s.t_max_s, self.fallback)
        self.tmax.start()
        self.scheduler.start()
        self.claims.start()
        self.sweeper = Sweeper(self, self.clock, s)
        self.sweeper.start()
        if self.synth is not None:
            self._warming = asyncio.get_running_loop().create_task(self.synth.warm(
                spoken_phrases(s.languages.used())))

    async def _resume(self, pending: list[DeliveryRow]) -> None:
        """Deliveries claimed from the store (a restart, or a dispatcher that died): their schedule continues by
        time (a delivery due while nobody sent it is tried once now, then backs off as before)."""
        assert self.scheduler is not None
        now = self.clock.now()
        for row in pending:
            if not self.routable(row):
                self._give_up(row, GiveUp.UNROUTABLE, f"channel {row.delivery.channel.value} is no longer configured")
            elif now >= self.policy.window_end(row):
                self._give_up(row, GiveUp.WINDOW, "its retry window ended while the dispatcher was not running")
            else:
                await self.scheduler.push(row, due=row.next_attempt_at)

    def routable(self, row: DeliveryRow) -> bool:
        """A notifier can send this delivery (its channel's, or its own target's)."""
        return notifier_for(row, self.notifiers, self.oncall.notifiers) is not None

    async def stop(self) -> None:
        for part in (self.sweeper, self.tmax, self.claims):
            if part is not None:
                await part.stop()
        if self._warming is not None:
            self._warming.cancel()
            await asyncio.gather(self._warming, return_exceptions=True)
        if self.scheduler is not None:
            await self.scheduler.stop()
        if self._http is not None:
            await self._http.aclose()
        if self._store is not None:
            self._store.close()
            self._store = None

    # -- the zone's lock ---------------------------------------------------------------------------

    @contextmanager
    def _zone_locked(self, robot_id: str, zone: str) -> Iterator[None]:
        """One transaction holding the zone's lock: no other dispatcher's admission, sweep, fallback or
        operator change for the zone interleaves with what the body reads and writes."""
        with self.store.transaction():
            self.store.lock(robot_id, zone)
            yield

    @contextmanager
    def _still_due(self, robot_id: str, zone: str, reread: Callable[[], Row | None],
                   due: Callable[[Row], bool]) -> Iterator[Row | None]:
        """Done once, whichever dispatcher comes first: under the zone's lock (`_zone_locked`) the record is
        read again and yielded only if it is still `due`; else None (another dispatcher's sweep, an ack, a
        new sighting or an answer came first), and the caller does nothing. The body runs in the same
        transaction, so what it writes is decided on what it was given."""
        with self._zone_locked(robot_id, zone):
            fresh = reread()
            yield fresh if fresh is not None and due(fresh) else None

    def _incident_still_due(self, row: IncidentRow,
                            due: Callable[[IncidentRow], bool]) -> AbstractContextManager[IncidentRow | None]:
        """`_still_due` for an incident: the row as stored now, if `due` still holds of it."""
        incident_id = row.incident.incident_id
        return self._still_due(row.incident.robot_id, row.incident.zone, lambda: self.store.incident(incident_id), due)

    # -- bus handlers -----------------------------------------------------------------------------

    async def on_observation(self, obs: Observation, key_expr: str) -> None:
        if obs.image and obs.image_format == "jpeg":  # the edge publishes JPEG; another format is not kept
            self.frames.remember(obs.observation_id, obs.image)
        if self.started and self.tmax is not None:
            self.tmax.observe(obs)

    async def on_assessment(self, event: AssessmentEvent, key_expr: str) -> None:
        """Store the decision and its pending deliveries, then return (the bus then acknowledges)."""
        if robot_of(key_expr) != event.robot_id:
            log.warning("dropped assessment for robot %s published on %s", event.robot_id, key_expr)
            return
        await self.accept(event)

    async def accept(self, event: AssessmentEvent) -> Decision | None:
        """The dispatcher's entry point for one assessment (final or hybrid triage). One transaction under
        the lock of the robot's zone: the watch is read, the decision made and stored, all at once, so an
        answer and the T_max fallback of its observation (another dispatcher's, maybe) never cross."""
        assert self.tmax is not None
        if not event.dispatch:
            return None
        done: Dispatched | None = None
        with self._zone_locked(event.robot_id, event.context.zone):
            watch = self.store.watch(event.observation_id)
            if event.final and watch is not None and watch.final_decided:
                # The same answer again: a replica change made a second reasoner answer for the observation
                # (custody re-sent its scene). Acknowledged; a duplicate is never a second alert.
                log.info("a final assessment for %s was dispatched already; this repeat is ignored",
                         event.observation_id)
                return None
            if not event.final:
                if make_decision(event).criticality >= Level.HIGH:
                    self.tmax.settle(watch, WatchState.DECIDED)
                    done = self._decide(event)
                    self.tmax.remember_triage(event, watch, done.decision)
                else:
                    self.tmax.hold(event, watch)
            else:
                late_after: Level | None = None
                supersede: str | None = None
                if watch is not None and watch.state is WatchState.FALLBACK:
                    late_after, supersede = watch.fallback_criticality, watch.fallback_incident
                self.tmax.settle(watch, WatchState.DECIDED)
                triage = watch.triage_announced if watch is not None else None
                done = self._decide(event, late_after=late_after, supersede=supersede, triage=triage)
                self.tmax.decided_final(event, watch)
        if event.final or done is not None:
            self.tmax.disarm(event.observation_id)
        return await self._after(done) if done is not None else None

    # -- the T_max fallback -----------------------------------------------------------------------

    async def fallback(self, observation_id: str) -> None:
        """T_max passed for an observation: decide for it — once, whichever dispatcher's clock fires first
        (the watch is read again under the zone's lock, and only a waiting one falls back)."""
        def waiting(w: Watch) -> bool:
            return w.state is WatchState.WAITING

        seen = self.store.watch(observation_id)
        if seen is None or not waiting(seen):
            return
        with self._still_due(seen.robot_id, seen.zone, lambda: self.store.watch(observation_id), waiting) as watch:
            if watch is None:
                return  # answered, or another dispatcher fell back, meanwhile
            event, reason = fallback_event(watch, self.store, self.settings.languages.for_zone(watch.zone))
            # The clock started at capture (the deadline is capture + T_max): the fallback's latency is the
            # whole wait, not the few stages that ran before it (or the held triage's own latency).
            elapsed = self.settings.t_max_s + seconds_between(watch.deadline, self.clock.now())
            done = self._decide(event, source=Source.FALLBACK, note=Note.FALLBACK, watch=watch,
                                elapsed_s=max(0.0, elapsed))
        metrics.FALLBACKS.labels(reason=reason).inc()
        decision = await self._after(done)
        log.info("T_max passed for %s: fallback (%s) %s %s", observation_id, reason,
                 decision.criticality.value, decision.hazard)

    # -- decisions → incidents → deliveries ---------------------------------------------------------

    def _admission(self) -> Admission:
        return Admission(self.store, self.settings.cooldown_s, frozenset(self.notifiers), self.active_silences,
                         rules=self.rules, quiet=self.quiet, disarms=self.store.disarms, oncall=self.oncall)

    async def dispatch(
        self, event: AssessmentEvent, *, source: Source | None = None, note: Note = Note.ANNOUNCE,
        late_after: Level | None = None, supersede: str | None = None, watch: Watch | None = None,
        elapsed_s: float | None = None, triage: TriageAnnouncement | None = None,
    ) -> Decision:
        """Decide, store and announce one assessment (its own transaction, under its zone's lock)."""
        with self._zone_locked(event.robot_id, event.context.zone):
            done = self._decide(event, source=source, note=note, late_after=late_after, supersede=supersede,
                                watch=watch, elapsed_s=elapsed_s, triage=triage)
        return await self._after(done)

    def _decide(
        self, event: AssessmentEvent, *, source: Source | None = None, note: Note = Note.ANNOUNCE,
        late_after: Level | None = None, supersede: str | None = None, watch: Watch | None = None,
        elapsed_s: float | None = None, triage: TriageAnnouncement | None = None,
    ) -> Dispatched:
        """Inside the caller's transaction (holding the zone's lock): the policy, the admission stages
        and the stored decision with its pending deliveries, leased to this dispatcher."""
        now = self.clock.now()
        decision = make_decision(event, source=source)
        if elapsed_s is not None:  # T_total measured by the clock, not summed from stages (the fallback)
            decision.latency = decision.latency.model_copy(update={"total_s": round(elapsed_s, 6)})
        elif decision.latency.total_s is not None and not math.isfinite(decision.latency.total_s):
            # Stages of 1e308 s each sum to infinity: not a measurement, and not valid in a document.
            decision.latency = decision.latency.model_copy(update={"total_s": None})
        # One plan per finding (one for a scene with one hazard): its own incident and policy (Eq. 8-13).
        views = [decision] + [finding_decision(decision, f) for f in decision.findings if f.hazard != decision.hazard]
        plans = [admit(Plan(view, now, late_after=late_after, note=note, supersede=supersede if i == 0 else None,
                            announced_by_triage=triage.incident_id if triage else None), self._admission())
                 for i, view in enumerate(views)]
        decision = plans[0].decision  # raised a level when the incident stayed or worsens (escalate stage)
        speaker = one_voice(plans)  # the robot speaks once, the combined message (stages/together.py)
        for p in plans:
            if p.incident is not None:
                p.decision.incident_id = p.incident.incident.incident_id
                p.incident.incident.suppressed.extend(p.suppressed)
        plan = plans[0]
        by_hazard = {p.decision.hazard: p.decision.incident_id for p in plans}
        decision.findings = [f.model_copy(update={"incident_id": by_hazard.get(f.hazard)}) for f in decision.findings]
        decision.suppressed = [x for p in plans for x in p.suppressed][:64]
        decision_ids = [new_id() for _ in plans]
        rows: list[DeliveryRow] = []
        retired: list[DeliveryRow] = []
        with self.store.transaction():
            deadline = delivery_deadline(decision.captured_at, now, self.settings.t_max_s)
            for p, decision_id in zip(plans, decision_ids, strict=True):
                made, gone = self._store_plan(p, decision_id, deadline,
                                              nearby_decision=decision_ids[0] if p is speaker else None)
                p.decision.delivery_ids = [r.delivery.delivery_id for r in made]
                rows += made
                retired += gone
            # The decision names its deliveries, so an observer (the edge's ?wait=true) knows what to wait
            # for; a final answer that confirms its triage's announcement names the triage's.
            decision.delivery_ids = [r.delivery.delivery_id for r in rows][:64]
            if plan.confirms_triage and triage is not None:
                decision.delivery_ids = list(triage.delivery_ids)
            # The frame's own decision last: it is the one a lookup of the observation answers.
            for p, decision_id in reversed(list(zip(plans, decision_ids, strict=True))):
                self.store.add_decision(decision_id, p.decision, event.overlay_jpeg if p is plan else None, now)
                self._keep_observation(p, event)
            if watch is not None:
                watch.state = WatchState.FALLBACK
                watch.fallback_criticality, watch.fallback_incident = decision.criticality, decision.incident_id
                self.store.save_watch(watch)
        return Dispatched(decision, plans, rows, retired)

    async def _after(self, done: Dispatched) -> Decision:
        """Once committed: announce the decision and queue its deliveries."""
        decision, rows = done.decision, done.rows
        for decision_id in dict.fromkeys(r.decision_id for r in rows):  # one per finding with deliveries
            self._first_delivery[decision_id] = (time.monotonic(), decision.latency.total_s)
        while len(self._first_delivery) > 10_000:  # decisions whose deliveries all failed
            del self._first_delivery[next(iter(self._first_delivery))]
        self._announce(decision, done.plans)
        await self._queue(rows, done.retired)
        for plan in done.plans:  # each finding's incident walks its own chain
            if plan.incident is not None and plan.incident.incident.oncall:
                await self.oncall_steps(plan.incident, plan.now)  # a chain's first step due at once goes now
        return decision

    def _keep_observation(self, plan: Plan, event: AssessmentEvent) -> None:
        """For the console: the captions of every decision filed under an incident, and what the robot saw
        when the decision opened its incident or was announced (folded repeats keep no frame, so the
        store grows with announcements, not with the camera's frame rate)."""
        d = plan.decision
        if plan.incident is None or d.hazard == Hazard.NONE:
            return
        frame = self.frames.get(d.observation_id) if plan.kind is PlanKind.NEW or plan.announce else None
        self.store.save_observation(d.observation_id, d.robot_id, plan.now, caption=event.caption,
                                    region_caption=event.region_caption, frame=frame)

    def _store_plan(self, plan: Plan, decision_id: str, deadline: datetime, *, nearby_decision: str | None = None,
                    ) -> tuple[list[DeliveryRow], list[DeliveryRow]]:
        """Inside the caller's transaction: the incidents the plan touched, the deliveries it retires
        (dead-lettered) and the new ones (stored pending). Returns (new, retired). `nearby_decision`: the
        frame's decision, which the nearby channels render (the combined message of several findings)."""
        for touched in ([plan.incident] if plan.incident else []) + plan.resolved:
            self.store.save_incident(touched)
        if plan.alarm_on is not None:
            self.store.set_alarm(plan.decision.robot_id, plan.decision.zone, plan.alarm_on, plan.now)
        retired = [r.row for r in plan.retire if give_up(self.store, r.row, r.reason, r.detail, plan.now)]
        rows: list[DeliveryRow] = []
        lease = self.claims.until() if self.claims is not None else None
        aimed = [(channel, recipient, self.notifiers[channel].target(), "") for channel, recipient in plan.routes]
        aimed += [(t.channel, t.recipient, t.target, t.tag) for t in plan.targeted]
        for channel, recipient, target, tag in aimed:
            renders = nearby_decision if nearby_decision is not None and channel in NEARBY else decision_id
            row = plan.delivery(channel, recipient, target, renders, deadline, tag=tag,
                                retry_until=plus_seconds(plan.now, self.settings.retry_window_s(channel.value)))
            row.claimed_by, row.claim_until = self.replica, lease  # this dispatcher sends what it decided
            if self.store.add_delivery(row):
                rows.append(row)
        return rows, retired

    async def _queue(self, rows: list[DeliveryRow], retired: list[DeliveryRow]) -> None:
        assert self.scheduler is not None
        if retired:
            self.scheduler.discard({r.delivery.delivery_id for r in retired})
        for row in retired + rows:
            self._changed(row)
        for row in rows:
            await self.scheduler.push(row)

    def _announce(self, decision: Decision, plans: list[Plan]) -> None:
        metrics.DECISIONS.labels(criticality=decision.criticality.value, source=decision.source.value).inc()
        try:
            self.bus.publish(key(decision.robot_id, Topic.DECISION), decision,
                             Urgency.for_level(decision.criticality))
        except Exception as exc:  # observers are best effort; the outbox has it
            log.debug("could not publish decision %s: %s", decision.observation_id, exc)
        self.events.publish("decision", decision.model_dump(mode="json"))
        for plan in plans:
            self._announce_incidents(plan)

    def _announce_incidents(self, plan: Plan) -> None:
        changed = [plan.incident] if plan.incident and not plan.confirms_triage else []
        for touched in changed + plan.resolved:
            kind = touched.incident.history[-1].kind if touched.incident.history else plan.kind.value
            metrics.INCIDENTS.labels(kind=kind).inc()
            self.events.publish("incident", {"kind": kind, **touched.incident.model_dump(mode="json")})

    def _changed(self, row: DeliveryRow) -> None:
        d = row.delivery
        if d.status is DeliveryStatus.DELIVERED and row.decision_id in self._first_delivery:
            stored_at, before = self._first_delivery.pop(row.decision_id)
            comm = time.monotonic() - stored_at
            metrics.STAGE_SECONDS.labels(stage="comm").observe(comm)
            if before is not None and before <= MAX_PLAUSIBLE_S:  # one absurd value would swamp the sum
                metrics.TOTAL_SECONDS.observe(before + comm)
        try:
            self.bus.publish(key(row.robot_id, Topic.DELIVERY), d)
        except Exception as exc:
            log.debug("could not publish delivery %s: %s", d.delivery_id, exc)
        self.events.publish("delivery", d.model_dump(mode="json"))

    def _give_up(self, row: DeliveryRow, reason: GiveUp, detail: str) -> bool:
        if give_up(self.store, row, reason, detail, self.clock.now()):
            self._changed(row)
            return True
        return False

    def _shed(self, row: DeliveryRow) -> None:
        """Overload: this delivery is not sent. Say so in the delivery, the incident and a metric."""
        d = row.delivery
        with self.store.transaction():
            if not give_up(self.store, row, GiveUp.SHED,
                           "the delivery queue was full and this was the least urgent item", self.clock.now()):
                return
            inc = self.store.incident(d.incident_id) if d.incident_id else None
            if inc is not None:
                inc.incident.suppressed.append(Suppression(
                    at=d.updated_at, reason=SuppressionReason.SHED, observation_id=d.observation_id,
                    channel=d.channel, detail=f"queue full ({self.settings.queue_max}); least urgent shed first"))
                self.store.save_incident(inc)
        metrics.SUPPRESSIONS.labels(reason=SuppressionReason.SHED.value).inc()
        self._changed(row)

    # -- re-driving a dead letter -------------------------------------------------------------------

    async def redrive(self, delivery_id: str) -> Delivery:
        """Send a dead-lettered delivery again, with the same idempotency key, in a new retry window."""
        row = self.store.delivery(delivery_id)
        if row is None:
            raise RedriveRefused(404, f"No delivery {delivery_id!r}; an incident's deliveries are listed in "
                                      "GET /v1/incidents/{id}.")
        d = row.delivery
        if d.status is not DeliveryStatus.DEAD_LETTER:
            raise RedriveRefused(409, f"Delivery {delivery_id} is {d.status.value}, not dead_letter; only a "
                                      "dead-lettered delivery can be re-driven (a pending or retrying one is "
                                      "retried by itself).")
        if not self.routable(row):
            raise RedriveRefused(409, f"Delivery {delivery_id} is for channel {d.channel.value}, which is not "
                                      "configured now (see GET /readyz); configure it, restart, then retry.")
        now = self.clock.now()
        d.status, d.last_error, d.updated_at = DeliveryStatus.PENDING, None, now
        row.next_attempt_at, row.base_attempts = now, d.attempts
        row.retry_until = plus_seconds(now, self.policy.window_s(row))
        row.claimed_by, row.claim_until = self.replica, self.claims.until(now) if self.claims else None
        if not self.store.redrive(row):
            raise RedriveRefused(409, f"Delivery {delivery_id} changed while it was being re-driven; "
                                      "look at it again (GET /v1/incidents/{id}).")
        metrics.REDRIVES.labels(channel=d.channel.value).inc()
        log.info("delivery %s (%s) on %s re-driven", delivery_id, d.idempotency_key, d.channel.value)
        self._changed(row)
        assert self.scheduler is not None
        await self.scheduler.push(row)
        return d

    # -- acknowledgement, re-notification, resolution -----------------------------------------------

    def acknowledge(self, row: IncidentRow, author: str | None = None, comment: str = "") -> IncidentRow:
        """Someone has it: no more reminders, and the ones still waiting to be sent (an outage) are
        not sent, since "not yet acknowledged" is no longer true."""
        def change(r: IncidentRow, now: datetime) -> None:
            r.incident.state = IncidentState.ACKNOWLEDGED
            r.incident.notes.append(IncidentNote(at=now, kind=NoteKind.ACKNOWLEDGED, author=author, comment=comment))
            stop_chains(r.incident, "acknowledged")  # an acknowledgement stops every on-call chain

        return self._operator_change(row, "acknowledged", change, lambda r: r.note in (Note.RENOTIFY, Note.ONCALL),
                                     GiveUp.ACKNOWLEDGED, "not sent: the incident was acknowledged first")

    def resolve(self, row: IncidentRow, author: str | None = None, comment: str = "") -> IncidentRow:
        """An operator closes the incident: what is still waiting to be said about it (a reminder, an
        announcement held up by an outage) is not sent. The zone's alarm, light and navigation state
        stay as the robot last reported them: only the robot's own "no hazard" resets them."""
        who = f" by {author}" if author else ""

        def change(r: IncidentRow, now: datetime) -> None:
            found = self.store.latest_decision(r.incident.incident_id)
            r.incident.state = IncidentState.RESOLVED
            if found is not None:
                r.incident.history.append(event_of(Plan(found[1], now), PlanKind.RESOLVED, False,
                                                   f"resolved{who} from the console or the API"
                                                   + (f": {comment}" if comment else "")))
            r.incident.notes.append(IncidentNote(at=now, kind=NoteKind.RESOLVED, author=author, comment=comment))
            stop_chains(r.incident, "resolved")

        return self._operator_change(row, "resolved", change, lambda r: r.delivery.channel not in STATE_CHANNELS,
                                     GiveUp.RESOLVED, f"not sent: the incident was resolved{who} first")

    def add_note(self, row: IncidentRow, author: str, comment: str) -> IncidentRow:
        def change(r: IncidentRow, now: datetime) -> None:
            r.incident.notes.append(IncidentNote(at=now, kind=NoteKind.NOTE, author=author, comment=comment))

        return self._operator_change(row, "note", change, lambda r: False, GiveUp.RESOLVED, "")

    def _operator_change(self, row: IncidentRow, kind: str, change: Callable[[IncidentRow, datetime], None],
                         moot: Callable[[DeliveryRow], bool], reason: GiveUp, detail: str) -> IncidentRow:
        """Apply an operator's change to the incident as it is now (under its zone's lock, so another
        dispatcher's admission or sweep cannot interleave), store it and dead-letter the pending deliveries
        it makes moot, in one transaction; then announce it on the event stream."""
        with self._incident_still_due(row, lambda r: True) as fresh:
            row = fresh or row
            row.incident.updated_at = now = self.clock.now()
            change(row, now)
            self.store.save_incident(row)
            waiting = [r for r in self.store.unfinished_for_incidents([row.incident.incident_id]) if moot(r)]
            retired = [r for r in waiting if give_up(self.store, r, reason, detail, now)]
        if retired and self.scheduler is not None:
            self.scheduler.discard({r.delivery.delivery_id for r in retired})
        for r in retired:
            self._changed(r)
        self.events.publish("incident", {"kind": kind, **row.incident.model_dump(mode="json")})
        metrics.INCIDENTS.labels(kind=kind).inc()
        return row

    # -- the robot asks and listens ------------------------------------------------------------------

    async def reply(self, row: IncidentRow, text: str, source: str) -> Meaning:
        """A reply to the robot's question, recorded as said in the incident's notes. Help ("help", "no")
        escalates one level through the policy; fine ("yes", "I'm fine") resolves, but never a High the
        scene showed; anything else, an instruction-like text included, is only recorded."""
        meaning = understand(text)
        metrics.REPLIES.labels(meaning=meaning).inc()

        def record(r: IncidentRow, now: datetime) -> None:
            r.incident.notes.append(IncidentNote(at=now, kind=NoteKind.REPLY, author=source, comment=text))

        if meaning == "fine" and row.incident.criticality < Level.HIGH:
            found = self.store.latest_decision(row.incident.incident_id)
            resolved: list[IncidentRow] = []

            def resolve(r: IncidentRow, now: datetime) -> None:
                record(r, now)
                if r.incident.criticality >= Level.HIGH:  # escalated meanwhile: a reply never lowers a High
                    return
                r.incident.state = IncidentState.RESOLVED
                resolved.append(r)
                if found is not None:
                    r.incident.history.append(event_of(Plan(found[1], now), PlanKind.RESOLVED, False,
                                                       f"resolved by a reply ({source}): {text!r}"[:600]))

            # Only a resolution makes the pending messages moot (not a reply kept on an escalated incident).
            self._operator_change(row, "resolved", resolve,
                                  lambda d: bool(resolved) and d.delivery.channel not in STATE_CHANNELS,
                                  GiveUp.RESOLVED, "not sent: the person answered that they are all right")
            return meaning
        row = self._operator_change(row, "reply", record, lambda r: False, GiveUp.RESOLVED, "")
        if meaning == "help":
            await self.escalate(row, f"a reply asked for help ({source}): {text!r}")
        return meaning

    async def escalate(self, row: IncidentRow, why: str) -> Decision | None:
        """One level up from the incident's highest so far, decided by the same policy code and admitted
        like any assessment (an escalation is always announced); None when it is High already."""
        found = self.store.latest_decision(row.incident.incident_id)
        if found is None:
            return None
        latest = found[1]
        if row.incident.criticality > latest.criticality:  # a later, lower sighting: escalate from the highest
            latest = latest.model_copy(update={"criticality": row.incident.criticality})
        event = escalation(latest, why, self.clock.now())
        if event is None:
            return None
        log.info("incident %s escalated to %s: %s", row.incident.incident_id,
                 event.assessment.criticality_level.value, why)
        return await self.dispatch(event)

    async def on_reply(self, reply: Reply, key_expr: str) -> None:
        """A robot's speech-to-text on `sayso/<robot>/reply`: the reply to its latest question (or to the
        incident it names, when that is the robot's own and still open)."""
        robot = robot_of(key_expr)
        if reply.incident_id is not None:
            row = self.store.incident(reply.incident_id)
            if row is None or row.incident.robot_id != robot or row.incident.state is IncidentState.RESOLVED:
                log.warning("reply on %s for incident %s ignored: not an open incident of robot %s", key_expr,
                            reply.incident_id, robot)
                return
        else:
            row = asked_by(self.store.active_incidents(robot_id=robot, zone=reply.zone))
            if row is None:
                log.info("reply on %s ignored: robot %s asked no question that is still open", key_expr, robot)
                return
        await self.reply(row, reply.text, reply.source)

    async def reply_timeout(self, row: IncidentRow, now: datetime) -> None:
        """Nobody answered the robot's question in time: recorded, then escalated as a call for help."""
        waited = self.settings.reply_timeout_s

        def record(r: IncidentRow, at: datetime) -> None:
            r.incident.notes.append(IncidentNote(at=at, kind=NoteKind.REPLY, author="timeout",
                                                 comment=f"no answer for {waited:g} s"))

        row = self._operator_change(row, "reply", record, lambda r: False, GiveUp.RESOLVED, "")
        await self.escalate(row, f"no answer to the robot's question for {waited:g} s")

    async def sweep(self) -> None:
        assert self.sweeper is not None
        await self.sweeper.sweep()

    async def resolve_stale(self, row: IncidentRow, now: datetime) -> None:
        """Not seen for its hazard's window: resolved, its on-call chains stopped, and "resolved" sent to
        whoever was told about it, in the recipient groups the persistence file names. Under the zone's
        lock, on the incident as re-read there: another dispatcher's sweep (or a new sighting) may have
        come first, so it acts only on what is still due, and "resolved" goes out once."""
        window = self.rules.window(row.incident.hazard).resolve_after_s

        def stale(r: IncidentRow) -> bool:
            return r.incident.state is not IncidentState.RESOLVED and seconds_between(r.last_seen_at, now) >= window

        with self._incident_still_due(row, stale) as fresh:
            if fresh is None:
                return
            row = fresh
            found = self.store.latest_decision(row.incident.incident_id)
            if found is None:
                return
            decision_id, decision = found
            row.incident.state, row.incident.updated_at = IncidentState.RESOLVED, now
            stop_chains(row.incident, "resolved")
            plan = Plan(decision, now, incident=row, kind=PlanKind.RESOLVED, note=Note.RESOLVED)
            seen = row.last_seen_at.strftime("%H:%M")
            entry = plan.entry = event_of(plan, PlanKind.RESOLVED, False,
                                          f"not seen for {_minutes(window)} (last seen {seen} UTC)")
            row.incident.history.append(entry)
            plan.targeted = self._told(row)
            plan = admit(plan, self._admission(), TARGETED)
            entry.announced = bool(plan.targeted)
            row.incident.suppressed.extend(plan.suppressed)
            rows, retired = self._store_plan(plan, decision_id, plus_seconds(now, self.settings.t_max_s))
        metrics.INCIDENTS.labels(kind="resolved").inc()
        self.events.publish("incident", {"kind": "resolved", **row.incident.model_dump(mode="json")})
        await self._queue(rows, retired)

    def _told(self, row: IncidentRow) -> list[Targeted]:
        """Each (channel, target) that was told about the incident — a delivered announcement, reminder or
        on-call step, not the zone's alarm, light or navigation state — in the groups that hear "resolved"."""
        told: dict[tuple[Channel, str], Recipient] = {}
        for r in self.store.deliveries(incident_id=row.incident.incident_id):
            d = r.delivery
            if (d.status is DeliveryStatus.DELIVERED and d.channel not in STATE_CHANNELS
                    and r.note in (Note.ANNOUNCE, Note.FALLBACK, Note.RENOTIFY, Note.ONCALL)
                    and d.recipient in self.rules.resolved_to):
                told.setdefault((d.channel, d.target), d.recipient)
        return [Targeted(channel, recipient, target, f"resolved.{i}")
                for i, ((channel, target), recipient) in enumerate(told.items())]

    async def oncall_steps(self, row: IncidentRow, now: datetime) -> None:
        """Take every on-call step now due for this open, unacknowledged incident: its history says which
        step went to whom; its deliveries are stored with the step. Each step is its own transaction under
        the zone's lock, on the incident as re-read there, so of two dispatchers sweeping one database only
        the first takes a step: the other finds it taken (or the chain stopped by an ack) and does nothing."""
        while True:
            with self._incident_still_due(row, _open) as fresh:
                if fresh is None:
                    return
                row = fresh
                progress = next((p for p in row.incident.oncall if p.stopped is None
                                 and p.next_step_at is not None and p.next_step_at <= now), None)
                if progress is None:
                    return
                taken = self._oncall_step(row, progress, now)
            if taken is not None:
                metrics.INCIDENTS.labels(kind="oncall").inc()
                self.events.publish("incident", {"kind": "oncall", **row.incident.model_dump(mode="json")})
                await self._queue(*taken)

    def _oncall_step(self, row: IncidentRow, progress: OncallProgress,
                     now: datetime) -> tuple[list[DeliveryRow], list[DeliveryRow]] | None:
        """Inside the caller's transaction (holding the zone's lock): one step of a chain, stored with its
        deliveries; None when the chain has nothing left to take (it is marked finished)."""
        inc = row.incident
        chain = self.oncall.chains.get(Recipient(progress.chain))
        found = self.store.latest_decision(inc.incident_id)
        if chain is None or found is None or progress.steps_done >= len(chain.steps):
            progress.stopped, progress.next_step_at = "finished", None  # the chain left the file, or is done
            self.store.save_incident(row)
            return None
        decision_id, decision = found
        step = chain.steps[progress.steps_done]
        progress.steps_done += 1
        more = progress.steps_done < len(chain.steps)
        progress.next_step_at = plus_seconds(progress.started_at, chain.steps[progress.steps_done].after_s) \
            if more else None
        progress.stopped = None if more else "finished"
        plan = Plan(decision, now, incident=row, kind=PlanKind.UPDATE, note=Note.ONCALL, reminder=step.number)
        plan.targeted = [Targeted(t.channel, chain.group, t.target, f"oncall:{step.number}.{i}")
                         for i, t in enumerate(step.targets)]
        waited = seconds_between(progress.started_at, now)
        to = ", ".join(f"{t.channel.value} {t.target}" for t in step.targets)
        entry = plan.entry = event_of(plan, PlanKind.UPDATE, True, f"on-call step {step.number} of "
                                                                    f"{len(chain.steps)} ({chain.group.value}), "
                                                                    f"unacknowledged for {waited:.0f}s: {to}")
        inc.history.append(entry)
        inc.updated_at = now
        plan = admit(plan, self._admission(), TARGETED)
        entry.announced = bool(plan.targeted)
        inc.suppressed.extend(plan.suppressed)
        return self._store_plan(plan, decision_id, plus_seconds(now, self.settings.t_max_s))

    async def renotify(self, row: IncidentRow, now: datetime) -> None:
        """An unacknowledged High: remind remote and coordination again, numbered, until acknowledged."""
        def unreminded(r: IncidentRow) -> bool:
            return _open(r) and seconds_between(r.announced_at, now) >= self.settings.renotify_s

        # Once, whichever dispatcher's sweep comes first: the other finds it announced just now.
        with self._incident_still_due(row, unreminded) as fresh:
            if fresh is None:
                return
            row = fresh
            found = self.store.latest_decision(row.incident.incident_id)
            if found is None:
                return
            decision_id, decision = found
            row.renotified += 1
            row.announced_at = now
            plan = Plan(decision, now, incident=row, kind=PlanKind.UPDATE, note=Note.RENOTIFY,
                        reminder=row.renotified)
            waited = seconds_between(row.incident.opened_at, now)
            plan.entry = event_of(plan, PlanKind.UPDATE, True, f"re-notified ({row.renotified}): unacknowledged "
                                                                 f"for {waited:.0f}s")
            row.incident.history.append(plan.entry)
            row.incident.updated_at = now
            plan = admit(plan, self._admission(), RENOTIFY)
            row.incident.suppressed.extend(plan.suppressed)
            rows, retired = self._store_plan(plan, decision_id, plus_seconds(now, self.settings.t_max_s))
        metrics.INCIDENTS.labels(kind="renotify").inc()
        self.events.publish("incident", {"kind": "renotify", **row.incident.model_dump(mode="json")})
        await self._queue(rows, retired)

    # -- disarm ----------------------------------------------------------------------------------

    def disarm(self, robot_id: str | None, zone: str | None, author: str | None, comment: str) -> Disarm:
        """Notifications off for a zone or a robot (detection and incidents go on); the same scope
        again returns the switch already on."""
        for existing in self.store.disarms():
            if existing.zone == zone and existing.robot_id == robot_id:
                return existing
        disarm = Disarm(disarm_id=new_id(), robot_id=robot_id, zone=zone, since=self.clock.now(), author=author,
                        comment=comment)
        self.store.save_disarm(disarm)
        log.warning("notifications disarmed for %s%s", disarm.scope, f" by {author}" if author else "")
        self.events.publish("disarm", disarm.model_dump(mode="json"))
        return disarm

    def rearm(self, disarm_id: str) -> bool:
        if not self.store.delete_disarm(disarm_id):
            return False
        log.warning("notifications re-armed (%s)", disarm_id)
        self.events.publish("disarm", {"disarm_id": disarm_id, "rearmed": True})
        return True

    def disarmed_now(self) -> list[str]:
        """Sentences for /readyz: the zones and robots whose notifications are switched off. (Quiet hours
        are expected, every night: they are not a degradation, and are in each decision's `suppressed`.)"""
        return [f"notifications disarmed for {d.scope} since {d.since.isoformat(timespec='seconds')}"
                + (f" by {d.author}" if d.author else "") + f" (DELETE /v1/disarms/{d.disarm_id} re-arms)"
                for d in self.store.disarms()]

    def quiet_now(self) -> list[str]:
        """The quiet-hours schedules in force now, in words."""
        return [f"{s.describe()} in {', '.join(sorted(s.zones)) or 'every zone'}: "
                f"{', '.join(sorted(c.value for c in s.channels))} muted for "
                f"{', '.join(lv.value for lv in sorted(s.levels))}" for s in self.quiet.active(self.clock.now())]

    # -- silences ---------------------------------------------------------------------------------

    def active_silences(self) -> list[Silence]:
        """From the store, so a silence set through any dispatcher's API mutes every dispatcher at once."""
        now = self.clock.now()
        silences = (Silence.model_validate_json(doc) for doc in self.store.silences())
        return [s for s in silences if s.ends_at > now]

    def add_silence(self, silence: Silence) -> None:
        self.store.save_silence(silence.silence_id, silence.model_dump_json(), silence.ends_at)

    def remove_silence(self, silence_id: str) -> bool:
        return self.store.delete_silence(silence_id)

    # -- documents --------------------------------------------------------------------------------

    def incident_document(self, row: IncidentRow) -> dict[str, Any]:
        inc = row.incident.model_copy(update={
            "deliveries": [r.delivery for r in self.store.deliveries(incident_id=row.incident.incident_id)],
            "last_seen_at": row.last_seen_at})
        return inc.model_dump(mode="json")
