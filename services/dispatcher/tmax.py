"""The T_max clock (Eq. 14): each observation's deadline, from when the dispatcher sees it on the bus
minus what the edge measured before publishing; stored as a watch, so a restarted dispatcher re-arms
it; stopped by a final answer (or a High triage, which goes out at once); on expiry it hands the
observation to the dispatcher's fallback. A lower hybrid triage is held here as fallback material.

Several dispatchers on one database each see every observation and each arm its clock (the first
stores the watch); the fallback falls back only while the stored watch is still waiting, read under the
zone's lock (engine.py), so it fires once, and still fires when the dispatcher that stored it is gone."""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Awaitable, Callable

from services.dispatcher.clock import Clock
from services.dispatcher.records import TriageAnnouncement, Watch, WatchState
from services.dispatcher.store import Store
from services.dispatcher.timing import clock_deadline, plus_seconds
from shared.contracts import AssessmentEvent, Decision, Observation

log = logging.getLogger("sayso.dispatcher.tmax")


class TmaxClock:
    def __init__(self, store: Store, clock: Clock, t_max_s: float,
                 expired: Callable[[str], Awaitable[None]]) -> None:
        self.store = store
        self.clock = clock
        self.t_max_s = t_max_s
        self.expired = expired
        self._timers: dict[str, asyncio.Task[None]] = {}

    def start(self) -> None:
        for watch in self.store.waiting_watches():
            self._arm(watch)

    async def stop(self) -> None:
        timers = list(self._timers.values())
        for task in timers:
            task.cancel()
        await asyncio.gather(*timers, return_exceptions=True)
        self._timers.clear()

    def observe(self, obs: Observation) -> None:
        """Start the clock at capture: now, minus what the edge spent before publishing."""
        spent = (obs.latency.camera_s or 0.0) + (obs.latency.heatmap_s or 0.0)
        watch = Watch(observation_id=obs.observation_id, robot_id=obs.robot_id, zone=obs.context.zone,
                      deadline=clock_deadline(self.clock.now(), self.t_max_s, spent), context=obs.context,
                      captured_at=obs.captured_at, caption=obs.caption or "", latency=obs.latency)
        if not self.store.add_watch(watch):  # another dispatcher (or an early answer) stored it first
            stored = self.store.watch(obs.observation_id)
            if stored is None or stored.state is not WatchState.WAITING:
                return
            watch = stored
        self._arm(watch)

    def hold(self, event: AssessmentEvent, watch: Watch | None) -> None:
        """Keep a lower triage as fallback material until the final answer or T_max."""
        if watch is None:
            deadline = clock_deadline(self.clock.now(), self.t_max_s, event.latency.with_total().total_s)
            watch = Watch(observation_id=event.observation_id, robot_id=event.robot_id, zone=event.context.zone,
                          deadline=deadline, context=event.context, captured_at=event.captured_at,
                          caption=event.caption, latency=event.latency)
            self._arm(watch)
        if watch.state is WatchState.WAITING:  # decided or fell back already: a triage adds nothing
            watch.triage = event
            self.store.save_watch(watch)

    def remember_triage(self, event: AssessmentEvent, watch: Watch | None, decided: Decision) -> None:
        """A High triage went out at once: note its incident and deliveries under the observation, so
        the final answer for it is filed as the same announcement."""
        if watch is None:  # POST /v1/assessments: no observation, so no T_max clock was started
            watch = Watch(observation_id=event.observation_id, robot_id=event.robot_id, zone=event.context.zone,
                          deadline=plus_seconds(self.clock.now(), self.t_max_s), state=WatchState.DECIDED,
                          context=event.context, captured_at=event.captured_at, caption=event.caption,
                          latency=event.latency)
        watch.triage_announced = TriageAnnouncement(incident_id=decided.incident_id,
                                                    delivery_ids=list(decided.delivery_ids))
        self.store.save_watch(watch)

    def settle(self, watch: Watch | None, state: WatchState) -> None:
        """An answer came (inside its transaction): the stored clock stops; `disarm` the timer after the commit."""
        if watch is None:
            return
        if watch.state is WatchState.WAITING:
            watch.state = state
            self.store.save_watch(watch)

    def decided_final(self, event: AssessmentEvent, watch: Watch | None) -> None:
        """A final answer was dispatched for the observation: note it, so the same answer again (a replica
        change re-sent its scene) is not dispatched twice. Without a watch (no observation was seen, or not
        yet), one is stored, settled: an observation put that arrives after its answer starts no clock."""
        if watch is None:
            watch = Watch(observation_id=event.observation_id, robot_id=event.robot_id, zone=event.context.zone,
                          deadline=plus_seconds(self.clock.now(), self.t_max_s), state=WatchState.DECIDED,
                          context=event.context, captured_at=event.captured_at, caption=event.caption,
                          latency=event.latency)
        watch.final_decided = True
        self.store.save_watch(watch)

    def disarm(self, observation_id: str) -> None:
        """Stop this process's timer for an observation that is settled (unless the timer runs the fallback)."""
        timer = self._timers.pop(observation_id, None)
        if timer is not None and timer is not asyncio.current_task():
            timer.cancel()

    def _arm(self, watch: Watch) -> None:
        if watch.observation_id in self._timers:
            return

        async def expire() -> None:
            await self.clock.sleep_until(watch.deadline)
            self._timers.pop(watch.observation_id, None)
            try:
                await self.expired(watch.observation_id)
            except Exception:
                log.exception("T_max fallback for %s failed", watch.observation_id)

        self._timers[watch.observation_id] = asyncio.get_running_loop().create_task(expire())
