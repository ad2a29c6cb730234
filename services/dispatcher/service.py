"""The dispatcher as a `Component`: bus handlers, the engine and its routes."""

from __future__ import annotations

from fastapi import APIRouter

from services.dispatcher.api import build_router, readiness
from services.dispatcher.clock import Clock
from services.dispatcher.console import build_console_router
from services.dispatcher.engine import Dispatcher
from services.dispatcher.lookup import register_lookup
from shared.bus import Bus
from shared.contracts import AssessmentEvent, Observation
from shared.http import Problem
from shared.keys import Topic, all_robots
from shared.settings import Settings


class DispatcherComponent:
    name = "dispatcher"

    def __init__(self, settings: Settings, bus: Bus, clock: Clock | None = None) -> None:
        self.settings = settings
        self.bus = bus
        self.dispatcher = Dispatcher(settings, bus, clock=clock)

    def router(self) -> APIRouter:
        outer = APIRouter()
        outer.include_router(build_router(lambda: self.dispatcher))
        outer.include_router(build_console_router(readiness(lambda: self.dispatcher)))
        return outer

    async def start(self) -> None:
        await self.dispatcher.start()
        # The acknowledgement upstream is sent only after on_assessment has stored the decision.
        self.bus.serve(all_robots(Topic.ASSESSMENT), AssessmentEvent, self.dispatcher.on_assessment)
        self.bus.subscribe(all_robots(Topic.OBSERVATION), Observation, self.dispatcher.on_observation)
        # What the decision broadcast did not bring, the edge and the reasoner ask for (lookup.py).
        register_lookup(self.bus, lambda: self.dispatcher.store if self.dispatcher.started else None)

    async def stop(self) -> None:
        await self.dispatcher.stop()

    def problems(self) -> list[Problem]:
        if not self.dispatcher.started:
            return [Problem(self.name, f"outbox {self.settings.db_path} not open yet", fatal=True)]
        return [Problem(self.name, line) for line in self.dispatcher.skipped]


def create_component(settings: Settings, bus: Bus) -> DispatcherComponent:
    return DispatcherComponent(settings, bus)
