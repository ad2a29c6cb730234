"""The reasoner component: bus worker, `POST /v1/assessments`, readiness (LLM, vision model, semantic model)."""

from __future__ import annotations

import asyncio
import contextlib
import logging

from fastapi import APIRouter

from services.reasoner.api import build_router
from services.reasoner.engine import BEST_LOCAL, ConfigError, Engine, default_mode
from services.reasoner.llm.client import safe_url
from services.reasoner.worker import SceneWorker
from shared.bus import Bus
from shared.http import Problem
from shared.settings import Settings

log = logging.getLogger("sayso.reasoner")

PROBE_EVERY_S = 30.0


class ReasonerComponent:
    name = "reasoner"

    def __init__(self, settings: Settings, bus: Bus) -> None:
        self.settings = settings
        self.bus = bus
        self.config_problem: str | None = None
        try:
            self.engine = Engine.from_settings(settings)
        except ConfigError as exc:
            # A misconfiguration must not silence the robot: answer locally and say so in /readyz.
            self.config_problem = f"{exc}; answering with {BEST_LOCAL} meanwhile"
            log.error("%s", self.config_problem)
            self.engine = Engine(BEST_LOCAL)
        self.worker = SceneWorker(bus, self.engine, settings)
        self._probe: asyncio.Task[None] | None = None

    def router(self) -> APIRouter:
        return build_router(self)

    async def start(self) -> None:
        self.worker.register()
        if self.engine.uses_semantic or self.engine.uses_backstop:
            self.engine.semantic.start_loading()
        if self.engine.clients():
            self._probe = asyncio.get_running_loop().create_task(self._probe_loop())
        log.info("reasoner up: mode %s (requested %s)", self.engine.mode, default_mode(self.settings))

    async def _probe_loop(self) -> None:
        await self.engine.start()  # a local GGUF loads here, off the event loop; remote: nothing to do
        while True:
            for client in self.engine.clients():  # the LLM, and a separate vision model if there is one
                problem = await client.probe()
                if problem:
                    log.warning("%s", problem)
            await asyncio.sleep(PROBE_EVERY_S)

    async def stop(self) -> None:
        if self._probe is not None:
            self._probe.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._probe
        await self.worker.stop()
        await self.engine.aclose()

    def problems(self) -> list[Problem]:
        found = []
        if self.config_problem:
            found.append(Problem(self.name, self.config_problem))
        if self.engine.uses_semantic and (status := self.engine.semantic.status()):
            found.append(Problem(self.name, status))
        elif self.engine.uses_backstop and self.engine.semantic.error:  # loading is not a fault: rules answer
            found.append(Problem(self.name, f"semantic backstop unavailable ({self.engine.semantic.error}); "
                                            "rules answer alone"))
        for llm in self.engine.clients():
            if llm.last_error:
                found.append(Problem(self.name, f"{llm.last_error}; decisions come from {BEST_LOCAL} until it "
                                                f"answers (endpoint {safe_url(llm.endpoint)})"))
        if self.engine.vision_problem:
            found.append(Problem(self.name, f"vision unavailable: {self.engine.vision_problem}; the model reads "
                                            "captions only"))
        return found


def create_component(settings: Settings, bus: Bus) -> ReasonerComponent:
    return ReasonerComponent(settings, bus)
