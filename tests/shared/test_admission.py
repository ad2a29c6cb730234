"""Criticality-aware admission (finding 5), failed-authentication limits (finding 7) and captured_at
at the edges (finding 3): real apps in process (TestClient), the gate on its own."""

from __future__ import annotations

import asyncio
from pathlib import Path
from types import SimpleNamespace

import pytest
from fastapi.testclient import TestClient
from prometheus_client import REGISTRY
from starlette.requests import Request

from services.cli import build_server_app
from shared.http.limits import Admission, Full, TokenBuckets, admitted
from shared.policy import Level
from shared.settings import Settings

HIGH = {"robot_id": "r1", "zone": "z1", "location_type": "corridor", "people_count": 3,
        "caption": "a man holding a knife running at people in the corridor"}
LOW = {"robot_id": "r1", "zone": "z1", "location_type": "office", "people_count": 0,
       "caption": "a coffee cup on a desk"}


def sample(name: str, **labels: str) -> float:
    return REGISTRY.get_sample_value(name, labels) or 0.0


def reasoner(tmp_path: Path, **settings: object) -> TestClient:
    s = Settings(db_path=tmp_path / "d.db", tts="none", reasoner="rules", **settings)  # type: ignore[arg-type]
    return TestClient(build_server_app(["reasoner"], s))


async def test_gate_sheds_lows_first_and_serves_highs_ahead() -> None:
    gate = Admission(capacity=3, reserved=1)
    await gate.acquire(Level.LOW)
    await gate.acquire(None)
    with pytest.raises(Full):
        await gate.acquire(Level.LOW)  # the Low share (2) is used up: shed at once
    await gate.acquire(Level.HIGH)  # the reserved slot
    waiting_medium = asyncio.create_task(gate.acquire(Level.MEDIUM))
    waiting_high = asyncio.create_task(gate.acquire(Level.HIGH))
    await asyncio.sleep(0)
    assert gate.waiting == 2  # never refused: they wait
    with pytest.raises(Full):
        await gate.acquire(Level.LOW)  # nobody jumps ahead of a waiting High
    gate.release()
    await asyncio.sleep(0)
    assert waiting_high.done() and not waiting_medium.done()  # the High came later and went first
    gate.release()
    await asyncio.sleep(0)
    assert waiting_medium.done() and gate.in_use == 3


async def test_an_admitted_low_gives_way_while_a_high_holds_a_slot() -> None:
    gate = Admission(capacity=4, reserved=1)
    await gate.acquire(Level.HIGH)
    await gate.acquire(Level.LOW)
    low = asyncio.create_task(gate.give_way(max_s=30))
    await asyncio.sleep(0.05)
    assert not low.done()  # the High is still in progress: the Low waits
    gate.release(Level.HIGH)
    await asyncio.wait_for(low, 1)  # and goes as soon as the High is out, long before its bound
    assert gate.highs == 0 and gate.in_use == 1
    await asyncio.wait_for(gate.give_way(max_s=30), 0.1)  # no High in progress: no wait at all


async def test_a_low_gives_way_for_at_most_its_bound() -> None:
    gate = Admission(capacity=4, reserved=1)
    await gate.acquire(Level.HIGH)  # a High that never finishes
    loop = asyncio.get_running_loop()
    began = loop.time()
    await asyncio.wait_for(gate.give_way(max_s=0.2), 5)
    assert 0.15 <= loop.time() - began < 5


async def test_a_low_giving_way_holds_no_slot_a_high_needs() -> None:
    gate = Admission(capacity=2, reserved=1)
    state = SimpleNamespace(rate_limiter=TokenBuckets(1000, 1000), admission=gate)
    request = Request({"type": "http", "app": SimpleNamespace(state=state), "client": ("10.0.0.1", 1), "headers": []})
    await gate.acquire(Level.HIGH)  # a High in progress

    async def low() -> None:
        async with admitted(request, Level.LOW):
            pass

    waiting_low = asyncio.create_task(low())
    await asyncio.sleep(0.05)
    assert not waiting_low.done() and gate.in_use == 1  # giving way, without a slot
    await asyncio.wait_for(gate.acquire(Level.HIGH), 0.5)  # so the next High takes the free one at once
    gate.release(Level.HIGH)
    gate.release(Level.HIGH)
    await asyncio.wait_for(waiting_low, 1)
    assert gate.in_use == 0 and gate.highs == 0


def test_rate_limit_refuses_lows_never_highs(tmp_path: Path) -> None:
    with reasoner(tmp_path, rate_limit_per_s=0.01, rate_limit_burst=1) as c:
        assert c.post("/v1/assessments", json=LOW).status_code == 200
        refused = c.post("/v1/assessments", json=LOW)
        assert refused.status_code == 429 and refused.headers["Retry-After"]
        before = sample("sayso_admission_total", level="High", outcome="over_rate_admitted")
        for _ in range(3):
            high = c.post("/v1/assessments", json=HIGH)
            assert high.status_code == 200 and high.json()["criticality"] == "High"
        assert sample("sayso_admission_total", level="High", outcome="over_rate_admitted") == before + 3
        assert sample("sayso_admission_total", level="Low", outcome="shed_rate") >= 1


def test_failed_authentication_is_limited_per_address(tmp_path: Path) -> None:
    with reasoner(tmp_path, api_token="s3cret", auth_failures_burst=3, auth_failures_per_s=0.01) as c:
        for _ in range(3):
            assert c.post("/v1/assessments", json=LOW, headers={"Authorization": "Bearer guess"}).status_code == 401
        locked = c.post("/v1/assessments", json=LOW, headers={"Authorization": "Bearer guess"})
        assert locked.status_code == 429 and int(locked.headers["Retry-After"]) >= 1
        assert "failed authentications" in locked.json()["detail"]
        # Locked out, the right token is not even looked at: a guess cannot be told from the answer.
        right = c.post("/v1/assessments", json=LOW, headers={"Authorization": "Bearer s3cret"})
        assert right.status_code == 429
        assert c.get("/healthz").status_code == 200  # health stays open


@pytest.mark.parametrize("captured_at", ["9999-12-31T23:59:59+00:00", "2999-01-01T00:00:00Z"])
def test_far_future_captured_at_is_400_at_assessments(tmp_path: Path, captured_at: str) -> None:
    with reasoner(tmp_path) as c:
        r = c.post("/v1/assessments", json={**HIGH, "captured_at": captured_at, "dispatch": True})
        assert r.status_code == 400 and r.json()["field"] == "captured_at"
        assert "SAYSO_MAX_CLOCK_AHEAD_S" in r.json()["detail"]
        past = c.post("/v1/assessments", json={**LOW, "captured_at": "2001-01-01T00:00:00Z"})
        assert past.status_code == 200  # a past one is kept
        assert past.json()["captured_at"].startswith("2001-01-01")


def test_far_future_captured_at_is_400_at_observations(tmp_path: Path) -> None:
    s = Settings(db_path=tmp_path / "d.db", tts="none", cam_model=str(tmp_path / "none"))
    with TestClient(build_server_app(["edge"], s)) as c:
        r = c.post("/v1/observations", data={"robot_id": "r1", "zone": "z1", "location_type": "corridor",
                                             "captured_at": "9999-12-31T23:59:59+00:00"},
                   files={"image": ("f.jpg", b"\xff\xd8not-decoded", "image/jpeg")})
        assert r.status_code == 400 and r.json()["field"] == "captured_at"
