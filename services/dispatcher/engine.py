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
from collections.abc import Callable
from datetime import datetime
from typing import Any

import httpx

from services.dispatcher.channels.base import Notifier
from services.dispatcher.channels.speech import EspeakSynth
from services.dispatcher.clock import Clock, RealClock
from services.dispatcher.events import EventHub
from services.dispatcher.fallback import fallback_event, fallback_phrases
from services.dispatcher.frames import FrameCache
from services.dispatcher.notifiers import Deps, build_notifiers, build_synth
from services.dispatcher.pipeline import RENOTIFY, admit, build_sender
from services.dispatcher.records import (
    STATE_CHANNELS,
    DeliveryRow,
    IncidentRow,
    Note,
    TriageAnnouncement,
    Watch,
    WatchState,
)
from services.dispatcher.retry import GiveUp, RetryPolicy
from services.dispatcher.scheduler import Discipline, Scheduler
from services.dispatcher.sending import give_up
from services.dispatcher.stages.plan import Admission, AlarmMemory, Plan, PlanKind, event_of
from services.dispatcher.store import Store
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
    Hazard,
    IncidentNote,
    IncidentState,
    NoteKind,
    Observation,
    Silence,
    Source,
    Suppression,
    SuppressionReason,
)
from shared.decide import make_decision
from shared.ids import new_id
from shared.keys import Topic, key, robot_of
from shared.policy import Level
from shared.settings import Settings

log = logging.getLogger("sayso.dispatcher")

# A capture-to-decision time above this is a broken measurement (an edge reporting 1e308 s), not a
# latency: kept in the decision as reported, but not added to sayso_total_seconds.
MAX_PLAUSIBLE_S = 86400.0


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
        self._silences: list[Silence] = []
        self.synth: EspeakSynth | None = None
        self._warming: asyncio.Task[None] | None = None
        self.alarm = AlarmMemory()
        self.frames = FrameCache()  # frames of observations awaiting their decision (for the console)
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
        self._store = store = Store(s.db_path, sync_full=s.db_sync_full)
        self._http = httpx.AsyncClient()
        self.synth, tts_problems = build_synth(s)
        self.notifiers, skipped = build_notifiers(Deps(s, self.bus, self.clock, self._http, self.synth))
        self.skipped = tts_problems + skipped
        send = build_sender(store, self.notifiers, self.clock, policy=self.policy, cap_sender=s.cap_sender,
                            on_change=self._changed)
        self.scheduler = Scheduler(
            send, self._shed, clock=self.clock, max_queued=s.queue_max, workers=s.dispatch_workers,
            workers_for=lambda ch: 1 if ch in STATE_CHANNELS else s.dispatch_workers, discipline=self.discipline)
        self._silences = [Silence.model_validate_json(doc) for doc in store.silences()]
        await self._resume()
        self.tmax = TmaxClock(store, self.clock, s.t_max_s, self.fallback)
        self.tmax.start()
        self.scheduler.start()
        self.sweeper = Sweeper(self, self.clock, s)
        self.sweeper.start()
        if self.synth is not None:
            self._warming = asyncio.get_running_loop().create_task(self.synth.warm(fallback_phrases()))

    async def _resume(self) -> None:
        """Everything the last process stored but did not finish: its schedule continues by time (a
        delivery due while the process was down is tried once now, then backs off as before)."""
        assert self.scheduler is not None
        now, pending = self.clock.now(), self.store.unfinished_deliveries()
        for row in pending:
            if row.delivery.channel not in self.notifiers:
                self._give_up(row, GiveUp.UNROUTABLE, f"channel {row.delivery.channel.value} is no longer configured")
            elif now >= self.policy.window_end(row):
                self._give_up(row, GiveUp.WINDOW, "its retry window ended while the dispatcher was not running")
            else:
                await self.scheduler.push(row, due=row.next_attempt_at)
        if pending:
            log.info("resuming %d pending deliveries from %s", len(pending), self.settings.db_path)

    async def stop(self) -> None:
        for part in (self.sweeper, self.tmax):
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
        """The dispatcher's entry point for one assessment (final or hybrid triage)."""
        assert self.tmax is not None
        watch = self.store.watch(event.observation_id)
        if not event.dispatch:
            return None
        if not event.final:
            if make_decision(event).criticality >= Level.HIGH:
                self.tmax.settle(watch, WatchState.DECIDED)
                decided = await self.dispatch(event)
                self.tmax.remember_triage(event, watch, decided)
                return decided
            self.tmax.hold(event, watch)
            return None
        late_after: Level | None = None
        supersede: str | None = None
        if watch is not None and watch.state is WatchState.FALLBACK:
            late_after, supersede = watch.fallback_criticality, watch.fallback_incident
        self.tmax.settle(watch, WatchState.DECIDED)
        triage = watch.triage_announced if watch is not None else None
        return await self.dispatch(event, late_after=late_after, supersede=supersede, triage=triage)

    # -- the T_max fallback -----------------------------------------------------------------------

    async def fallback(self, observation_id: str) -> None:
        watch = self.store.watch(observation_id)
        if watch is None or watch.state is not WatchState.WAITING:
            return
        event, reason = fallback_event(watch, self.store)
        metrics.FALLBACKS.labels(reason=reason).inc()
        # The clock started at capture (the deadline is capture + T_max): the fallback's latency is the
        # whole wait, not the few stages that ran before it (or the held triage's own latency).
        elapsed = self.settings.t_max_s + seconds_between(watch.deadline, self.clock.now())
        decision = await self.dispatch(event, source=Source.FALLBACK, note=Note.FALLBACK, watch=watch,
                                       elapsed_s=max(0.0, elapsed))
        log.info("T_max passed for %s: fallback (%s) %s %s", observation_id, reason,
                 decision.criticality.value, decision.hazard)

    # -- decisions → incidents → deliveries ---------------------------------------------------------

    def _admission(self) -> Admission:
        return Admission(self.store, self.settings.cooldown_s, frozenset(self.notifiers), self.active_silences,
                         self.alarm)

    async def dispatch(
        self, event: AssessmentEvent, *, source: Source | None = None, note: Note = Note.ANNOUNCE,
        late_after: Level | None = None, supersede: str | None = None, watch: Watch | None = None,
        elapsed_s: float | None = None, triage: TriageAnnouncement | None = None,
    ) -> Decision:
        now = self.clock.now()
        decision = make_decision(event, source=source)
        if elapsed_s is not None:  # T_total measured by the clock, not summed from stages (the fallback)
            decision.latency = decision.latency.model_copy(update={"total_s": round(elapsed_s, 6)})
        elif decision.latency.total_s is not None and not math.isfinite(decision.latency.total_s):
            # Stages of 1e308 s each sum to infinity: not a measurement, and not valid in a document.
            decision.latency = decision.latency.model_copy(update={"total_s": None})
        plan = admit(Plan(decision, now, late_after=late_after, note=note, supersede=supersede,
                          announced_by_triage=triage.incident_id if triage else None), self._admission())
        if plan.incident is not None:
            decision.incident_id = plan.incident.incident.incident_id
            plan.incident.incident.suppressed.extend(plan.suppressed)
        decision.suppressed = list(plan.suppressed)
        decision_id = new_id()
        with self.store.transaction():
            rows, retired = self._store_plan(plan, decision_id, delivery_deadline(decision.captured_at, now,
                                                                                  self.settings.t_max_s))
            # The decision names its deliveries, so an observer (the edge's ?wait=true) knows what to wait
            # for; a final answer that confirms its triage's announcement names the triage's.
            decision.delivery_ids = [r.delivery.delivery_id for r in rows]
            if plan.confirms_triage and triage is not None:
                decision.delivery_ids = list(triage.delivery_ids)
            self.store.add_decision(decision_id, decision, event.overlay_jpeg, now)
            self._keep_observation(plan, event)
            if watch is not None:
                watch.state = WatchState.FALLBACK
                watch.fallback_criticality, watch.fallback_incident = decision.criticality, decision.incident_id
                self.store.save_watch(watch)
        if rows:
            self._first_delivery[decision_id] = (time.monotonic(), decision.latency.total_s)
            if len(self._first_delivery) > 10_000:  # decisions whose deliveries all failed
                del self._first_delivery[next(iter(self._first_delivery))]
        self._announce(decision, plan)
        await self._queue(rows, retired)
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

    def _store_plan(self, plan: Plan, decision_id: str, deadline: datetime) -> tuple[list[DeliveryRow],
                                                                                      list[DeliveryRow]]:
        """Inside the caller's transaction: the incidents the plan touched, the deliveries it retires
        (dead-lettered) and the new ones (stored pending). Returns (new, retired)."""
        for touched in ([plan.incident] if plan.incident else []) + plan.resolved:
            self.store.save_incident(touched)
        retired = [r.row for r in plan.retire if give_up(self.store, r.row, r.reason, r.detail, plan.now)]
        rows: list[DeliveryRow] = []
        for channel, recipient in plan.routes:
            row = plan.delivery(channel, recipient, self.notifiers[channel].target(), decision_id, deadline,
                                retry_until=plus_seconds(plan.now, self.settings.retry_window_s(channel.value)))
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

    def _announce(self, decision: Decision, plan: Plan) -> None:
        metrics.DECISIONS.labels(criticality=decision.criticality.value, source=decision.source.value).inc()
        try:
            self.bus.publish(key(decision.robot_id, Topic.DECISION), decision,
                             Urgency.for_level(decision.criticality))
        except Exception as exc:  # observers are best effort; the outbox has it
            log.debug("could not publish decision %s: %s", decision.observation_id, exc)
        self.events.publish("decision", decision.model_dump(mode="json"))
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
        if d.channel not in self.notifiers:
            raise RedriveRefused(409, f"Delivery {delivery_id} is for channel {d.channel.value}, which is not "
                                      "configured now (see GET /readyz); configure it, restart, then retry.")
        now = self.clock.now()
        d.status, d.last_error, d.updated_at = DeliveryStatus.PENDING, None, now
        row.next_attempt_at, row.base_attempts = now, d.attempts
        row.retry_until = plus_seconds(now, self.policy.window_s(row))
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
        row.incident.state = IncidentState.ACKNOWLEDGED
        row.incident.updated_at = now = self.clock.now()
        row.incident.notes.append(IncidentNote(at=now, kind=NoteKind.ACKNOWLEDGED, author=author, comment=comment))
        self._operator_change(row, "acknowledged", lambda r: r.note is Note.RENOTIFY, GiveUp.ACKNOWLEDGED,
                              "not sent: the incident was acknowledged first")
        return row

    def resolve(self, row: IncidentRow, author: str | None = None, comment: str = "") -> IncidentRow:
        """An operator closes the incident: what is still waiting to be said about it (a reminder, an
        announcement held up by an outage) is not sent. The zone's alarm, light and navigation state
        stay as the robot last reported them: only the robot's own "no hazard" resets them."""
        now = self.clock.now()
        found = self.store.latest_decision(row.incident.incident_id)
        row.incident.state, row.incident.updated_at = IncidentState.RESOLVED, now
        who = f" by {author}" if author else ""
        if found is not None:
            plan = Plan(found[1], now)
            row.incident.history.append(event_of(plan, PlanKind.RESOLVED, False, f"resolved{who} from the console "
                                                 "or the API" + (f": {comment}" if comment else "")))
        row.incident.notes.append(IncidentNote(at=now, kind=NoteKind.RESOLVED, author=author, comment=comment))
        self._operator_change(row, "resolved", lambda r: r.delivery.channel not in STATE_CHANNELS, GiveUp.RESOLVED,
                              f"not sent: the incident was resolved{who} first")
        return row

    def add_note(self, row: IncidentRow, author: str, comment: str) -> IncidentRow:
        row.incident.updated_at = now = self.clock.now()
        row.incident.notes.append(IncidentNote(at=now, kind=NoteKind.NOTE, author=author, comment=comment))
        self._operator_change(row, "note", lambda r: False, GiveUp.RESOLVED, "")
        return row

    def _operator_change(self, row: IncidentRow, kind: str, moot: Callable[[DeliveryRow], bool], reason: GiveUp,
                         detail: str) -> None:
        """Store an operator's change to an incident and dead-letter the pending deliveries it makes moot,
        in one transaction; then announce it on the event stream."""
        now = row.incident.updated_at
        with self.store.transaction():
            self.store.save_incident(row)
            waiting = [r for r in self.store.unfinished_for_incidents([row.incident.incident_id]) if moot(r)]
            retired = [r for r in waiting if give_up(self.store, r, reason, detail, now)]
        if retired and self.scheduler is not None:
            self.scheduler.discard({r.delivery.delivery_id for r in retired})
        for r in retired:
            self._changed(r)
        self.events.publish("incident", {"kind": kind, **row.incident.model_dump(mode="json")})
        metrics.INCIDENTS.labels(kind=kind).inc()

    async def sweep(self) -> None:
        assert self.sweeper is not None
        await self.sweeper.sweep()

    async def resolve_stale(self, row: IncidentRow, now: datetime) -> None:
        found = self.store.latest_decision(row.incident.incident_id)
        if found is None:
            return
        plan = Plan(found[1], now)
        row.incident.state, row.incident.updated_at = IncidentState.RESOLVED, now
        row.incident.history.append(event_of(plan, PlanKind.RESOLVED, False,
                                             f"not seen for {self.settings.resolve_after_s:g}s"))
        self.store.save_incident(row)
        metrics.INCIDENTS.labels(kind="resolved").inc()
        self.events.publish("incident", {"kind": "resolved", **row.incident.model_dump(mode="json")})

    async def renotify(self, row: IncidentRow, now: datetime) -> None:
        """An unacknowledged High: remind remote and coordination again, numbered, until acknowledged."""
        found = self.store.latest_decision(row.incident.incident_id)
        if found is None:
            return
        decision_id, decision = found
        row.renotified += 1
        row.announced_at = now
        plan = Plan(decision, now, incident=row, kind=PlanKind.UPDATE, note=Note.RENOTIFY, reminder=row.renotified)
        waited = seconds_between(row.incident.opened_at, now)
        plan.entry = event_of(plan, PlanKind.UPDATE, True, f"re-notified ({row.renotified}): unacknowledged for "
                                                             f"{waited:.0f}s")
        row.incident.history.append(plan.entry)
        row.incident.updated_at = now
        plan = admit(plan, self._admission(), RENOTIFY)
        row.incident.suppressed.extend(plan.suppressed)
        with self.store.transaction():
            rows, retired = self._store_plan(plan, decision_id, plus_seconds(now, self.settings.t_max_s))
        metrics.INCIDENTS.labels(kind="renotify").inc()
        self.events.publish("incident", {"kind": "renotify", **row.incident.model_dump(mode="json")})
        await self._queue(rows, retired)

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
            "deliveries": [r.delivery for r in self.store.deliveries(incident_id=row.incident.incident_id)],
            "last_seen_at": row.last_seen_at})
        return inc.model_dump(mode="json")
