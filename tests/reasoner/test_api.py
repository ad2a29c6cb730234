"""`POST /v1/assessments` and `/readyz`, through the real app factory and an in-process bus."""

from __future__ import annotations

from collections.abc import AsyncIterator

import httpx
import pytest

from services.reasoner.service import create_component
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
    await component.start()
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


@pytest.mark.parametrize(("patch", "status", "field"), [
    ({"robot_id": "r/*"}, 422, "robot_id"),
    ({"caption": ""}, 422, "caption"),
    ({"people_count": -1}, 422, "people_count"),
    ({"location_type": "kitchen; DROP"}, 422, "location_type"),
    ({"caption": "\u200b\u200b\x00"}, 400, "caption"),
    ({"extra": 1}, 422, "extra"),
])
async def test_bad_requests_say_what_to_fix(api: httpx.AsyncClient, patch: dict[str, object], status: int,
                                             field: str) -> None:
    r = await api.post("/v1/assessments", json={**BODY, **patch})
    assert r.status_code == status, r.text
    assert field in r.json()["detail"] or r.json().get("field") == field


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


async def test_hybrid_api_answers_with_the_llm(bus: Bus, fake_llm: FakeLLM) -> None:
    async for api in client_for(Settings(llm_base_url=fake_llm.base_url), bus):
        d = (await api.post("/v1/assessments", json={**BODY, "caption": "a person lying on the floor"})).json()
        assert d["source"] == "llm" and d["hazard"] == "person_down" and d["alarm"] is True


async def test_misconfigured_llm_mode_degrades_to_rules(bus: Bus) -> None:
    async for api in client_for(Settings(reasoner="llm"), bus):
        body = (await api.get("/readyz")).json()
        assert "SAYSO_LLM_BASE_URL" in body["degraded"][0]["detail"]
        assert (await api.post("/v1/assessments", json=BODY)).json()["source"] == "rules"
