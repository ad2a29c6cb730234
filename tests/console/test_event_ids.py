"""Event ids and `Last-Event-ID`: a client that reconnects gets what it missed, or a `resync` when the
hub cannot continue from its id; the console's stream pings so its script can see a dead connection."""

from __future__ import annotations

import asyncio
import json
from collections.abc import Callable
from typing import Any

import httpx

from services.dispatcher.events import EventHub
from shared.http import build_app
from tests.dispatcher.conftest import low
from tests.dispatcher.harness import served


def parse(text: str) -> list[dict[str, str]]:
    blocks = []
    for block in text.split("\n\n"):
        fields = dict(line.split(": ", 1) for line in block.splitlines() if line and not line.startswith(":"))
        if "event" in fields:
            blocks.append(fields)
    return blocks


async def read(hub: EventHub, last_event_id: str | None, want: int, *, ping: bool = False) -> list[dict[str, str]]:
    q = hub.subscribe(last_event_id)
    assert q is not None
    text = ""
    stream = hub.stream(q, ping=ping)
    try:
        while len(parse(text)) < want:
            text += await asyncio.wait_for(anext(stream), 5)
    finally:
        await stream.aclose()
    return parse(text)


async def test_a_reconnecting_client_gets_exactly_what_it_missed() -> None:
    hub = EventHub(replay=10)
    for n in range(3):
        hub.publish("incident", {"n": n})
    seen = [(e["id"], json.loads(e["data"])["n"]) for e in await read(hub, f"{hub.epoch}-1", 2)]
    assert seen == [(f"{hub.epoch}-2", 1), (f"{hub.epoch}-3", 2)]
    assert await read(hub, hub.last_id, 0) == []


async def test_an_id_the_hub_cannot_continue_from_gets_a_resync() -> None:
    hub = EventHub(replay=3)
    for n in range(6):
        hub.publish("delivery", {"n": n})
    too_old = await read(hub, f"{hub.epoch}-1", 1)
    assert too_old[0]["event"] == "resync" and "dropped" in json.loads(too_old[0]["data"])["reason"]
    assert "id" not in too_old[0]  # a resync is no event to resume from
    other_process = await read(hub, "1a2b3c-4", 1)
    assert other_process[0]["event"] == "resync" and "restarted" in json.loads(other_process[0]["data"])["reason"]
    assert (await read(hub, "garbage", 1))[0]["event"] == "resync"
    hub.publish("incident", {"n": 6})  # after a resync the stream goes on live
    q = hub.subscribe(f"{hub.epoch}-6")
    assert q is not None and q.get_nowait()[1:] == ("incident", {"n": 6})


async def test_the_console_stream_pings_and_the_api_stream_keeps_comments() -> None:
    hub = EventHub(keepalive_s=0.05)
    pings = await read(hub, None, 1, ping=True)
    assert pings[0]["event"] == "ping"
    q = hub.subscribe()
    assert q is not None
    stream = hub.stream(q)
    head = await anext(stream)
    assert head.startswith(": connected") and "retry: " in head
    assert (await asyncio.wait_for(anext(stream), 2)) == ": keepalive\n\n"
    await stream.aclose()


async def test_get_v1_events_replays_after_last_event_id_over_http(make_console: Callable[..., Any]) -> None:
    running, _ = await make_console()
    hub = running.dispatcher.events
    await running.dispatcher.accept(low(clock=running.clock))
    await running.sent()
    published = hub.last_id
    app = build_app([running.component], running.dispatcher.settings)
    async with served(app) as base, httpx.AsyncClient(base_url=base, timeout=10) as c:
        before = int(published.rsplit("-", 1)[1])
        async with c.stream("GET", "/v1/events", headers={"Last-Event-ID": f"{hub.epoch}-{before - 2}"}) as r:
            assert r.status_code == 200
            text = ""
            async for chunk in r.aiter_text():
                text += chunk
                if len(parse(text)) >= 2:
                    break
        ids = [e["id"] for e in parse(text)]
        assert ids == [f"{hub.epoch}-{before - 1}", published]
        async with c.stream("GET", "/console/events", headers={"Last-Event-ID": published}) as r:
            assert r.status_code == 200  # no token configured: the open console streams too
            hub.publish("incident", {"incident_id": "x"})
            text = ""
            async for chunk in r.aiter_text():
                text += chunk
                if parse(text):
                    break
        assert [(e["event"], json.loads(e["data"])) for e in parse(text)] == [("incident", {"incident_id": "x"})]
