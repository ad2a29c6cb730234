"""The dispatcher as a `Component`: bus handlers, the engine and its routes."""

from __future__ import annotations

from fastapi import APIRouter

from services.dispatcher.api import build_router, readiness
from services.dispatcher.clock import Clock
from services.dispatcher.console import build_console_router
from services.dispatcher.engine import Dispatcher
from services.dispatcher.lookup import lookup_wiring
from services.dispatcher.store.backends import safe_url
from shared.bus import Bus
from shared.http import Problem
from shared.keys import Topic
from shared.settings import Settings
from shared.topology import HandOff, Subscription, Wire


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

    def wiring(self) -> list[Wire]:
        return [
            # The acknowledgement upstream is sent only after on_assessment has stored the decision.
            HandOff(Topic.ASSESSMENT, self.dispatcher.on_assessment),
            # Every dispatcher sees every observation: the T_max clock runs in each, fires once (store.py).
            Subscription(Topic.OBSERVATION, self.dispatcher.on_observation),
            # A robot's own speech-to-text answers its question here (a plain put, as any zenoh client can).
            Subscription(Topic.REPLY, self.dispatcher.on_reply),
            # What the decision broadcast did not bring, the edge and the reasoner ask for (lookup.py).
            *lookup_wiring(lambda: self.dispatcher.store if self.dispatcher.started else None),
        ]

    async def start(self) -> None:
        await self.dispatcher.start()

    async def stop(self) -> None:
        await self.dispatcher.stop()

    def problems(self) -> list[Problem]:
        if not self.dispatcher.started:
            url = self.settings.db_url
            where = safe_url(url.get_secret_value()) if url is not None else str(self.settings.db_path)
            return [Problem(self.name, f"outbox {where} not open yet", fatal=True)]
        # Disarmed zones and robots are said here too: notifications are off there.
        return [Problem(self.name, line) for line in self.dispatcher.skipped + self.dispatcher.disarmed_now()]


def create_component(settings: Settings, bus: Bus) -> DispatcherComponent:
    return DispatcherComponent(settings, bus)
