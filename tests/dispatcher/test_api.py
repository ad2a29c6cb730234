"""The HTTP API over the real app: incidents, ack, CAP, silences, SSE and readiness."""

from __future__ import annotations

import asyncio
import contextlib
import json
from collections.abc import AsyncIterator, Callable, MutableMapping
from typing import Any

import httpx
import pytest
import xmlschema
from fastapi import FastAPI

from shared.contracts import Channel, SuppressionReason
from shared.http import build_app
from shared.settings import Settings
from tests.dispatcher.conftest import DATA, Running, assessment, low, medium
from tests.dispatcher.harness import Robot, served, until


@pytest.fixture
async def client(running: Running) -> AsyncIterator[httpx.AsyncClient]:
    app = build_app([running.component], running.dispatcher.settings)
    async with httpx.AsyncClient(transport=httpx.ASGITransport(app=app), base_url="http://t") as c:
        c.app = app  # type: ignore[attr-defined]
        yield c


async def test_incidents_list_filter_get_and_ack(running: Running, robot: Robot, client: httpx.AsyncClient) -> None:
    a = await running.dispatcher.accept(medium(clock=running.clock))
    await running.advance(1)
    b = await running.dispatcher.accept(low(zone="lobby", robot="r2", clock=running.clock))
    assert a and b
    body = (await client.get("/v1/incidents")).json()
    assert [i["incident_id"] for i in body["incidents"]] == [b.incident_id, a.incident_id]  # newest first
    only = (await client.get("/v1/incidents", params={"robot_id": "r2"})).json()["incidents"]
    assert [i["incident_id"] for i in only] == [b.incident_id]
    assert (await client.get("/v1/incidents", params={"zone": "nowhere"})).json() == {"incidents": []}
    doc = (await client.get(f"/v1/incidents/{a.incident_id}")).json()
    assert doc["state"] == "open" and doc["history"][0]["kind"] == "new" and doc["history"][0]["source"] == "llm"
    assert {d["channel"] for d in doc["deliveries"]} >= {"speech", "webhook", "email"}
    assert all(d["idempotency_key"] for d in doc["deliveries"])

    acked = await client.post(f"/v1/incidents/{a.incident_id}/ack")
    assert acked.status_code == 200 and acked.json()["state"] == "acknowledged"
    assert (await client.get("/v1/incidents", params={"state": "acknowledged"})).json()["incidents"][0][
        "incident_id"] == a.incident_id


async def test_bad_input_is_rejected_with_a_sentence(running: Running, client: httpx.AsyncClient) -> None:
    r = await client.get("/v1/incidents/nope")
    assert r.status_code == 404 and "GET /v1/incidents" in r.json()["detail"]
    r = await client.get("/v1/incidents", params={"robot_id": "a*b"})
    assert r.status_code == 400 and r.json()["field"] == "robot_id"
    r = await client.get("/v1/incidents", params={"state": "burning"})  # a value outside the choices: 400
    assert r.status_code == 400 and r.json()["field"] == "state" and "open" in r.json()["detail"]
    r = await client.get("/v1/incidents", params={"limit": "lots"})  # not a number at all: schema, 422
    assert r.status_code == 422 and r.json()["field"] == "limit"
    r = await client.post("/v1/incidents/missing/ack")
    assert r.status_code == 404


async def test_ack_of_resolved_is_409(running: Running, robot: Robot, client: httpx.AsyncClient) -> None:
    from shared.policy import Feasibility, Level, TimeSensitivity

    d = await running.dispatcher.accept(medium(clock=running.clock))
    await running.dispatcher.accept(assessment(hazard="none", rho=0.0, d=Level.LOW, tau=TimeSensitivity.SOON,
                                               phi=Feasibility.ROBOT, clock=running.clock, message="Clear."))
    assert d is not None
    r = await client.post(f"/v1/incidents/{d.incident_id}/ack")
    assert r.status_code == 409 and "resolved" in r.json()["detail"]


async def test_cap_route_serves_valid_cap(running: Running, robot: Robot, client: httpx.AsyncClient) -> None:
    d = await running.dispatcher.accept(assessment(clock=running.clock))
    assert d is not None
    r = await client.get(f"/v1/incidents/{d.incident_id}/cap")
    assert r.status_code == 200 and r.headers["content-type"].startswith("application/cap+xml")
    xmlschema.XMLSchema(str(DATA / "CAP-v1.2.xsd")).validate(r.text)


async def test_silences_mute_with_expiry(running: Running, robot: Robot, client: httpx.AsyncClient) -> None:
    assert (await client.post("/v1/silences", json={"duration_s": 60})).status_code == 400  # no matcher
    assert (await client.post("/v1/silences", json={"zone": "corridor-2f"})).status_code == 400  # no expiry
    bad_zone = await client.post("/v1/silences", json={"zone": "a/b", "duration_s": 5})
    assert bad_zone.status_code == 400 and bad_zone.json()["field"] == "zone"
    assert (await client.post("/v1/silences", json={"zone": "lobby", "duration_s": 5, "x": 1})).status_code == 422
    assert (await client.post("/v1/silences", content=b"{not json", headers={"content-type": "application/json"})
            ).status_code == 422
    past = {"zone": "corridor-2f", "ends_at": "2020-01-01T00:00:00Z"}
    assert (await client.post("/v1/silences", json=past)).status_code == 400
    dragons = await client.post("/v1/silences", json={"hazard": "dragons", "duration_s": 5})
    assert dragons.status_code == 400 and dragons.json()["field"] == "hazard"
    assert (await client.get("/v1/silences")).json() == {"silences": []}  # rejected requests changed nothing

    r = await client.post("/v1/silences", json={"zone": "corridor-2f", "hazard": "spill", "duration_s": 600,
                                                "comment": "cleaning crew on it"})
    assert r.status_code == 201
    silence = r.json()
    d = await running.dispatcher.accept(medium(clock=running.clock))
    assert d is not None and d.incident_id
    row = running.dispatcher.store.incident(d.incident_id)
    assert row is not None
    assert {s.reason for s in row.incident.suppressed} == {SuppressionReason.SILENCED}
    assert "cleaning crew" in row.incident.suppressed[0].detail
    assert [r.delivery.channel for r in running.dispatcher.store.deliveries(incident_id=d.incident_id)] == [
        Channel.NAV]
    other = await running.dispatcher.accept(medium(hazard="obstruction", clock=running.clock))
    assert other is not None
    assert len(running.dispatcher.store.deliveries(incident_id=other.incident_id)) > 1  # not matched

    await running.advance(601)  # expired: the next one after the cooldown goes out
    assert (await client.get("/v1/silences")).json() == {"silences": []}
    again = await running.dispatcher.accept(medium(clock=running.clock))
    assert again is not None and len(running.dispatcher.store.deliveries(incident_id=d.incident_id)) > 1

    r2 = await client.post("/v1/silences", json={"robot_id": "r1", "duration_s": 60})
    sid = r2.json()["silence_id"]
    assert (await client.delete(f"/v1/silences/{sid}")).status_code == 204
    assert (await client.delete(f"/v1/silences/{sid}")).status_code == 404
    assert silence["silence_id"] != sid


async def _sse_events(app: FastAPI, want: int, trigger: Any) -> list[tuple[str, dict[str, Any]]]:
    """Drive the ASGI app directly so the stream runs on this loop; disconnect after `want` events."""
    chunks: list[bytes] = []
    done = asyncio.Event()
    disconnect = asyncio.Event()

    async def receive() -> MutableMapping[str, Any]:
        await disconnect.wait()
        return {"type": "http.disconnect"}

    async def send(message: MutableMapping[str, Any]) -> None:
        if message["type"] == "http.response.body":
            chunks.append(message.get("body", b""))
            if b"".join(chunks).count(b"event: ") >= want:
                done.set()

    scope = {"type": "http", "method": "GET", "path": "/v1/events", "raw_path": b"/v1/events",
             "query_string": b"", "headers": [], "client": ("127.0.0.1", 1), "server": ("t", 80),
             "scheme": "http", "http_version": "1.1", "root_path": "", "app": app}
    task = asyncio.create_task(app(scope, receive, send))
    await until(lambda: bool(chunks), what="stream open")
    await trigger()
    await asyncio.wait_for(done.wait(), 10)
    disconnect.set()
    await asyncio.wait_for(task, 5)
    events = []
    for block in b"".join(chunks).decode().split("\n\n"):
        lines = dict(line.split(": ", 1) for line in block.splitlines() if not line.startswith(":"))
        if "event" in lines:
            events.append((lines["event"], json.loads(lines["data"])))
    return events


async def test_events_stream_decisions_incidents_deliveries(running: Running, robot: Robot,
                                                            client: httpx.AsyncClient) -> None:
    async def trigger() -> None:
        await running.dispatcher.accept(low(clock=running.clock))

    events = await _sse_events(client.app, 6, trigger)  # type: ignore[attr-defined]
    kinds = [k for k, _ in events]
    assert kinds[0] == "decision" and "incident" in kinds and "delivery" in kinds
    assert events[0][1]["criticality"] == "Low"
    assert any(k == "incident" and d["kind"] == "new" for k, d in events)


async def test_readyz_names_skipped_channels(running: Running, client: httpx.AsyncClient) -> None:
    r = await client.get("/readyz")
    assert r.status_code == 200
    # Every channel is configured in these tests: nothing degraded from the dispatcher.
    assert not [p for p in r.json()["degraded"] if p["component"] == "dispatcher"]


async def test_json_routes_limit_the_streamed_body(running: Running, client: httpx.AsyncClient) -> None:
    """SAYSO_MAX_BODY_BYTES holds for a body sent in chunks without a Content-Length, too."""
    limit = running.dispatcher.settings.max_body_bytes

    async def chunks() -> AsyncIterator[bytes]:
        yield b'{"zone": "lobby", "duration_s": 60, "comment": "'
        for _ in range(limit // 1024 + 4):
            yield b"x" * 1024
        yield b'"}'

    r = await client.post("/v1/silences", content=chunks(), headers={"content-type": "application/json"})
    assert r.status_code == 413, r.text
    assert r.json()["error"] == "too_large" and str(limit) in r.json()["detail"]
    assert "SAYSO_MAX_BODY_BYTES" in r.json()["detail"]
    declared = await client.post("/v1/silences", content=b"{}" + b" " * (limit + 1),
                                 headers={"content-type": "application/json"})
    assert declared.status_code == 413
    assert (await client.get("/v1/silences")).json() == {"silences": []}  # nothing was recorded
    ok = await client.post("/v1/silences", json={"zone": "lobby", "duration_s": 60, "comment": "short"})
    assert ok.status_code == 201


async def test_event_streams_do_not_hold_request_slots_and_have_their_own_cap(
        make_dispatcher: Callable[..., Any], settings: Settings, robot: Robot) -> None:
    running = await make_dispatcher(settings.model_copy(update={"max_inflight": 2, "max_event_streams": 3}))
    hub = running.dispatcher.events
    async with served(build_app([running.component], running.dispatcher.settings)) as base, \
            httpx.AsyncClient(base_url=base, timeout=10) as c, contextlib.AsyncExitStack() as streams:
        opened = []
        for _ in range(3):  # more streams than request slots
            r = await streams.enter_async_context(c.stream("GET", "/v1/events"))
            assert r.status_code == 200
            text = r.aiter_text()  # kept: a dropped iterator closes its response
            assert (await anext(text)).startswith(": connected")
            opened.append((r, text))
        assert hub.clients == 3
        # Every other route still answers: the streams hold none of the SAYSO_MAX_INFLIGHT slots.
        answers = await asyncio.gather(*[c.get("/v1/incidents") for _ in range(2)])
        assert [a.status_code for a in answers] == [200, 200]
        full = await c.get("/v1/events")
        assert full.status_code == 503 and "SAYSO_MAX_EVENT_STREAMS" in full.json()["detail"]
        assert full.headers["Retry-After"]
        await opened[0][0].aclose()  # a client leaves: its slot comes back
        await until(lambda: hub.clients == 2, what="slot given back")
        async with c.stream("GET", "/v1/events") as again:
            assert again.status_code == 200
    await until(lambda: hub.clients == 0, what="every slot given back")


async def test_repeat_ack_is_a_no_op(running: Running, robot: Robot, client: httpx.AsyncClient) -> None:
    d = await running.dispatcher.accept(medium(clock=running.clock))
    assert d is not None
    first = await client.post(f"/v1/incidents/{d.incident_id}/ack")
    assert first.status_code == 200 and first.json()["state"] == "acknowledged"
    seen: list[tuple[int, str, dict[str, Any]]] = []
    q = running.dispatcher.events.subscribe()
    assert q is not None
    await running.advance(30)
    again = await client.post(f"/v1/incidents/{d.incident_id}/ack")
    assert again.status_code == 200
    def unchanged(doc: dict[str, Any]) -> dict[str, Any]:  # deliveries move on by themselves
        return {k: v for k, v in doc.items() if k != "deliveries"}

    assert unchanged(again.json()) == unchanged(first.json())  # updated_at not bumped
    while not q.empty():
        seen.append(q.get_nowait())
    assert [k for _, k, _ in seen if k == "incident"] == []  # no second "acknowledged" event
    running.dispatcher.events.unsubscribe(q)


async def test_head_on_health_and_metrics(running: Running, client: httpx.AsyncClient) -> None:
    for path in ("/healthz", "/metrics", "/readyz"):
        r = await client.head(path)
        assert r.status_code == 200, (path, r.text)
        assert r.content == b""
