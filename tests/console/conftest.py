"""The console's fixtures: the dispatcher's real parts (tests/dispatcher/conftest.py: a zenoh peer, a
robot serving the nearby channels, SMTP and HTTP receivers, a virtual clock), and the app they make."""

from __future__ import annotations

from collections.abc import AsyncIterator, Callable
from typing import Any

import httpx
import pytest

from shared.http import build_app
from shared.settings import Settings
from tests.dispatcher.conftest import (  # noqa: F401  (fixtures, by name)
    Running,
    bus,
    clock,
    coordination,
    make_dispatcher,
    robot,
    settings,
    smtp,
    webhook,
)
from tests.dispatcher.harness import Robot

TOKEN = "s3cret-console-token"


@pytest.fixture
async def make_console(make_dispatcher: Callable[..., Any], settings: Settings, robot: Robot  # noqa: F811
                       ) -> AsyncIterator[Callable[..., Any]]:
    """make_console(**settings) → (Running, an httpx client on the app) with those settings changed."""
    clients: list[httpx.AsyncClient] = []

    async def make(**changes: Any) -> tuple[Running, httpx.AsyncClient]:
        running: Running = await make_dispatcher(settings.model_copy(update=changes))
        app = build_app([running.component], running.dispatcher.settings)
        client = httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://console.test",
                                   follow_redirects=False)
        clients.append(client)
        return running, client

    yield make
    for c in clients:
        await c.aclose()
