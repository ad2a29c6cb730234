"""`POST /v1/assessments` and `/readyz`, through the real app factory and an in-process bus."""

from __future__ import annotations

from collections.abc import AsyncIterator
from pathlib import Path

import httpx
import pytest

from services.reasoner.service import create_component
from shared import topology
from shared.bus import Bus
from shared.http import build_app
from shared.settings import Settings
from tests.reasoner.fake_llm import FakeLLM
from tests.reasoner.test_worker import Inbox

BODY = {"robot_id": "r1", "zone": "corridor-2f", "location_type": "corridor",
        "caption": "a person holding a knife near other people", "people_count": 2}


async def client_for(settings: Settings, bus: Bus) -> AsyncIterator[httpx.AsyncClient]:
    component = create_component(settings, bus)
    app = build_app([component], settings)
    await topology.start(component, bus)
    transport = httpx.ASGITransport(app=app)
    async with httpx.AsyncClient(transport=transport, base_url="http://reasoner") as c:
        yield c
    await component.stop()


@pytest.fixture
async def api(bus: Bus) -> AsyncIterator[httpx.AsyncClient]:
    async for c in client_for(Settings(reasoner="rules"), bus):
        yield c


async def test_assessment_returns_the_decision_document(api: httpx.AsyncClient) -> None:
    r = await api.post("/v1/assessments", json=BODY)
    assert r.status_code == 200, r.text
    d = r.json()
    assert d["hazard"] == "sharp_object" and d["criticality"] == "High" and d["alarm"] is True
    assert d["recipients"] == ["nearby", "remote", "coordination"] and d["character"] == "urgent"
    assert d["source"] == "rules" and d["zone"] == "corridor-2f" and d["hazard_detected"] is True
    assert set(d["latency"]) == {"camera_s", "heatmap_s", "caption_s", "llm_s", "comm_s", "total_s"}
    assert d["latency"]["llm_s"] is not None and d["latency"]["camera_s"] is None


async def test_same_object_in_a_kitchen_is_calm(api: httpx.AsyncClient) -> None:
    body = {**BODY, "location_type": "kitchen", "zone": "kitchen-1f",
            "caption": "a knife next to a cutting board with bread"}
    d = (await api.post("/v1/assessments", json=body)).json()
    assert d["criticality"] == "Low" and d["alarm"] is False and d["character"] == "inquiry"


async def test_without_dispatch_nothing_is_sent_with_it_the_dispatcher_gets_it(bus: Bus) -> None:
    inbox = Inbox(bus)
    async for api in client_for(Settings(reasoner="rules"), bus):
        assert (await api.post("/v1/assessments", json=BODY)).status_code == 200
        assert inbox.events == []
        r = await api.post("/v1/assessments", json={**BODY, "dispatch": True})
        assert r.status_code == 200
        assert len(inbox.events) == 1 and inbox.events[0].dispatch and inbox.events[0].final
        assert inbox.events[0].observation_id == r.json()["observation_id"]


# INTERFACES.md: "400 bad field ... 422 schema". A value that breaks its field's rule is 400, as the
# edge answers for the same field; a body of the wrong shape (wrong JSON type, missing or unknown
# field, not JSON) is 422.
@pytest.mark.parametrize(("patch", "status", "field"), [
    ({"robot_id": "r/*"}, 400, "robot_id"),
    ({"robot_id": "robot one"}, 400, "robot_id"),
    ({"zone": ""}, 400, "zone"),
    ({"caption": ""}, 400, "caption"),
    ({"people_count": -1}, 400, "people_count"),
    ({"location_type": "kitchen; DROP"}, 400, "location_type"),
    ({"caption": "\u200b\u200b\x00"}, 400, "caption"),
    ({"extra": 1}, 422, "extra"),
    ({"people_count": "many"}, 422, "people_count"),
    ({"robot_id": 7}, 422, "robot_id"),
    ({"vulnerable_present": "perhaps"}, 422, "vulnerable_present"),
])
async def test_bad_requests_say_what_to_fix(api: httpx.AsyncClient, patch: dict[str, object], status: int,
                                             field: str) -> None:
    r = await api.post("/v1/assessments", json={**BODY, **patch})
    assert r.status_code == status, r.text
    body = r.json()
    assert body["field"] == field and field in body["detail"]
    assert "fix" in body["detail"].lower() or "send" in body["detail"].lower()  # says how to fix it


async def test_missing_field_and_malformed_body_are_422(api: httpx.AsyncClient) -> None:
    missing = await api.post("/v1/assessments", json={k: v for k, v in BODY.items() if k != "caption"})
    assert missing.status_code == 422 and missing.json()["field"] == "caption"
    assert "missing" in missing.json()["detail"]
    broken = await api.post("/v1/assessments", content=b'{"robot_id": ', headers={"content-type": "application/json"})
    assert broken.status_code == 422 and "JSON" in broken.json()["detail"]
    listed = await api.post("/v1/assessments", json=[BODY])
    assert listed.status_code == 422


async def test_same_bad_id_is_400_here_and_at_the_edge_route_shape(api: httpx.AsyncClient) -> None:
    """The edge answers 400 for robot_id 'robot one' (tests/edge_capture/test_bad_input.py); so does this."""
    r = await api.post("/v1/assessments", json={**BODY, "robot_id": "robot one"})
    assert r.status_code == 400 and r.json()["error"] == "bad_request" and r.json()["field"] == "robot_id"


async def test_oversized_body_is_413_before_it_is_parsed(api: httpx.AsyncClient) -> None:
    r = await api.post("/v1/assessments", json={**BODY, "caption": "a knife " * 100_000})
    assert r.status_code == 413, r.text
    assert r.json()["error"] == "too_large" and "bytes" in r.json()["detail"]


async def test_dispatch_without_a_dispatcher_is_503_not_a_silent_loss(bus: Bus) -> None:
    async for api in client_for(Settings(reasoner="rules", t_max_s=0.5), bus):
        r = await api.post("/v1/assessments", json={**BODY, "dispatch": True})
        assert r.status_code == 503 and "dispatcher" in r.json()["detail"]


async def test_readyz_names_an_unreachable_llm(bus: Bus) -> None:
    from tests.conftest import free_port

    settings = Settings(llm_base_url=f"http://127.0.0.1:{free_port()}/v1", llm_api_key="sk-hidden",
                        llm_max_retries=0, t_max_s=2)
    async for api in client_for(settings, bus):
        component_probe = None
        for _ in range(50):
            body = (await api.get("/readyz")).json()
            if body["degraded"]:
                component_probe = body
                break
            import asyncio
            await asyncio.sleep(0.05)
        assert component_probe is not None
        detail = component_probe["degraded"][0]["detail"]
        assert "LLM unreachable" in detail and "sk-hidden" not in detail
        # the API still answers, from the local triage
        d = (await api.post("/v1/assessments", json=BODY)).json()
        assert d["criticality"] == "High" and d["source"] == "rules"


async def test_hybrid_api_answers_from_the_rule_that_decided(bus: Bus, fake_llm: FakeLLM) -> None:
    async for api in client_for(Settings(llm_base_url=fake_llm.base_url), bus):
        d = (await api.post("/v1/assessments", json={**BODY, "caption": "a person lying on the floor"})).json()
        assert d["source"] == "rules" and d["hazard"] == "person_down" and d["alarm"] is True
        assert fake_llm.requests == []  # a rule cue decided: hybrid does not ask the LLM


async def test_misconfigured_llm_mode_degrades_to_rules(bus: Bus) -> None:
    async for api in client_for(Settings(reasoner="llm"), bus):
        body = (await api.get("/readyz")).json()
        assert "SAYSO_LLM_BASE_URL" in body["degraded"][0]["detail"]
        assert (await api.post("/v1/assessments", json=BODY)).json()["source"] == "rules"


async def test_dispatch_returns_the_incident_the_dispatcher_filed_it_under(bus: Bus, tmp_path: Path) -> None:
    """With a real dispatcher on the bus, the answer names the incident, as GET /v1/incidents does."""
    from services.dispatcher.service import DispatcherComponent

    dispatcher = DispatcherComponent(Settings(db_path=tmp_path / "d.db", tts="none"), bus)
    await topology.start(dispatcher, bus)
    try:
        async for api in client_for(Settings(reasoner="rules"), bus):
            r = await api.post("/v1/assessments", json={**BODY, "dispatch": True})
            assert r.status_code == 200, r.text
            d = r.json()
            assert r.headers["x-sayso-dispatch"] == "filed"
            assert d["incident_id"] is not None
            row = dispatcher.dispatcher.store.incident(d["incident_id"])
            assert row is not None and row.incident.history[-1].observation_id == d["observation_id"]
            filed = {x.delivery.delivery_id for x in dispatcher.dispatcher.store.deliveries(
                observation_id=d["observation_id"])}
            assert d["delivery_ids"] and set(d["delivery_ids"]) == filed
            # The same zone again folds into the same incident, and the answer says so.
            again = (await api.post("/v1/assessments", json={**BODY, "dispatch": True})).json()
            assert again["incident_id"] == d["incident_id"]
            # Without dispatch nothing is filed.
            local = await api.post("/v1/assessments", json=BODY)
            assert local.json()["incident_id"] is None and local.headers["x-sayso-dispatch"] == "off"
    finally:
        await dispatcher.stop()


async def test_dispatch_answer_that_never_comes_is_bounded_and_said(bus: Bus,
                                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    """A receiver that acknowledges but never publishes the filed decision: the route answers within
    DISPATCHER_ANSWER_S with incident_id null and X-Sayso-Dispatch: unconfirmed, rather than hang."""
    import time

    from services.reasoner import api as reasoner_api

    monkeypatch.setattr(reasoner_api, "DISPATCHER_ANSWER_S", 0.3)
    inbox = Inbox(bus)
    async for api in client_for(Settings(reasoner="rules"), bus):
        t0 = time.monotonic()
        r = await api.post("/v1/assessments", json={**BODY, "dispatch": True})
        elapsed = time.monotonic() - t0
        assert r.status_code == 200 and r.headers["x-sayso-dispatch"] == "unconfirmed"
        assert r.json()["incident_id"] is None and r.json()["criticality"] == "High"
        assert 0.3 <= elapsed < 3.0
        assert len(inbox.events) == 1  # it was handed off, once


async def test_hybrid_final_after_a_dispatched_high_triage_carries_its_deliveries(
        bus: Bus, tmp_path: Path, fake_llm: FakeLLM) -> None:
    """Hybrid: a High that a rule decided is the final answer at once, dispatched once, and the filed
    decision names its deliveries and files no cooldown against itself."""
    from services.dispatcher.service import DispatcherComponent

    dispatcher = DispatcherComponent(Settings(db_path=tmp_path / "d.db", tts="none"), bus)
    await topology.start(dispatcher, bus)
    store = dispatcher.dispatcher.store
    try:
        async for api in client_for(Settings(reasoner="hybrid", llm_base_url=fake_llm.base_url), bus):
            r = await api.post("/v1/assessments", json={**BODY, "caption": "a person lying on the floor",
                                                        "dispatch": True})
            assert r.status_code == 200, r.text
            d = r.json()
            assert d["source"] == "rules" and d["criticality"] == "High"
            assert r.headers["x-sayso-dispatch"] == "filed"
            oid = d["observation_id"]
            made = store.deliveries(observation_id=oid)
            sources = {found[0].source.value for row in made if (found := store.decision(row.decision_id))}
            assert made and sources == {"rules"}  # the triage's deliveries, made once
            assert sorted(d["delivery_ids"]) == sorted(row.delivery.delivery_id for row in made)
            row = store.incident(d["incident_id"])
            assert row is not None
            assert [e.kind for e in row.incident.history if e.observation_id == oid] == ["new"]
            # No cooldown filed against itself (the only suppressions: no remote or coordination channel
            # is configured in this test, which the triage's announcement records as `not_configured`).
            assert {s.reason.value for s in row.incident.suppressed if s.observation_id == oid} <= {"not_configured"}
    finally:
        await dispatcher.stop()


@pytest.mark.parametrize("value", ["yes", "true", 1])
async def test_dispatch_is_a_strict_bool(api: httpx.AsyncClient, value: object) -> None:
    """"yes" must not dispatch by accident: only JSON true or false."""
    r = await api.post("/v1/assessments", json={**BODY, "dispatch": value})
    assert r.status_code == 422, r.text
    assert r.json()["field"] == "dispatch"


def test_admission_triage_is_kept_per_caption_and_context() -> None:
    from services.reasoner.api import _TRIAGED, triage_level
    from services.reasoner.scene import SceneInput
    from shared.contracts import Context
    from shared.policy import Level

    caption = "a person holding a knife near other people"
    kitchen = SceneInput.build(caption, Context(zone="k1", location_type="kitchen", people_count=2))
    corridor = SceneInput.build(caption, Context(zone="c1", location_type="corridor", people_count=2))
    assert triage_level(kitchen) is Level.LOW
    assert triage_level(corridor) is Level.HIGH  # the same caption elsewhere: its own entry, not the kitchen's
    assert (caption, corridor.context.model_dump_json()) in _TRIAGED
    assert [triage_level(kitchen), triage_level(corridor)] == [Level.LOW, Level.HIGH]  # from the cache, the same
