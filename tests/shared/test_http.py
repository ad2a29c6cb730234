"""The shared HTTP guards and health routes, on a real uvicorn server on loopback."""

from __future__ import annotations

import asyncio
import threading
from collections.abc import Iterator

import httpx
import pytest
import uvicorn
from fastapi import APIRouter
from pydantic import BaseModel

from shared.http import GUARDED, ApiError, Problem, RateLimiter, build_app
from shared.settings import Settings
from tests.conftest import free_port


class Echo(BaseModel):
    n: int


class SlowComponent:
    """A minimal component: one guarded route that can be held open, and a configurable problem."""

    name = "probe"

    def __init__(self) -> None:
        self.release = threading.Event()
        self.problem: Problem | None = None
        self.started = False

    def router(self) -> APIRouter:
        r = APIRouter(dependencies=GUARDED)

        @r.post("/v1/echo")
        async def echo(body: Echo) -> dict[str, int]:
            if body.n < 0:
                raise ApiError(400, "n must be zero or more; send a non-negative integer.", field="n")
            while not self.release.is_set() and body.n == 99:
                await asyncio.sleep(0.01)
            return {"n": body.n}

        return r

    async def start(self) -> None:
        self.started = True

    async def stop(self) -> None:
        pass

    def problems(self) -> list[Problem]:
        return [self.problem] if self.problem else []


def serve(settings: Settings, component: SlowComponent) -> Iterator[str]:
    port = free_port()
    server = uvicorn.Server(uvicorn.Config(build_app([component], settings), host="127.0.0.1", port=port,
                                           log_level="warning"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    while not server.started:
        threading.Event().wait(0.02)
    yield f"http://127.0.0.1:{port}"
    component.release.set()
    server.should_exit = True
    thread.join(10)


@pytest.fixture
def component() -> SlowComponent:
    return SlowComponent()


@pytest.fixture
def guarded(component: SlowComponent) -> Iterator[str]:
    yield from serve(Settings(api_token="s3cret", rate_limit_per_s=1000, rate_limit_burst=1000, max_inflight=1),
                     component)


def test_token_required_except_health_and_metrics(guarded: str, component: SlowComponent) -> None:
    with httpx.Client(base_url=guarded) as c:
        assert c.get("/healthz").status_code == 200
        assert c.get("/readyz").status_code == 200
        metrics = c.get("/metrics", follow_redirects=False)
        assert metrics.status_code == 200 and "sayso_" in metrics.text
        assert c.get("/metrics/", follow_redirects=False).status_code == 404  # never a redirect
        missing = c.post("/v1/echo", json={"n": 1})
        assert missing.status_code == 401 and "Bearer" in missing.json()["detail"]
        wrong = c.post("/v1/echo", json={"n": 1}, headers={"Authorization": "Bearer nope"})
        assert wrong.status_code == 401 and "s3cret" not in wrong.text
        ok = c.post("/v1/echo", json={"n": 1}, headers={"Authorization": "Bearer s3cret"})
        assert ok.status_code == 200 and ok.json() == {"n": 1}
    assert component.started


def test_errors_are_json_sentences_naming_the_field(guarded: str) -> None:
    auth = {"Authorization": "Bearer s3cret"}
    with httpx.Client(base_url=guarded, headers=auth) as c:
        bad = c.post("/v1/echo", json={"n": -1})
        assert bad.status_code == 400 and bad.json()["field"] == "n"
        schema = c.post("/v1/echo", json={"n": "many"})
        assert schema.status_code == 422 and "n" in schema.json()["detail"]
        missing = c.get("/v1/nothing-here")
        assert missing.status_code == 404 and "/v1/nothing-here" in missing.json()["detail"]
        wrong_method = c.get("/v1/echo")  # a route that exists, with a method it does not take
        assert wrong_method.status_code == 405
        assert wrong_method.json()["detail"] == "GET /v1/echo is not allowed; use POST."


def test_inflight_bound_answers_503_not_an_endless_queue(guarded: str, component: SlowComponent) -> None:
    auth = {"Authorization": "Bearer s3cret"}

    async def run() -> tuple[int, int]:
        async with httpx.AsyncClient(base_url=guarded, headers=auth, timeout=10) as c:
            slow = asyncio.create_task(c.post("/v1/echo", json={"n": 99}))
            await asyncio.sleep(0.3)
            second = await c.post("/v1/echo", json={"n": 2})
            component.release.set()
            return (await slow).status_code, second.status_code

    first, second = asyncio.run(run())
    assert (first, second) == (200, 503)


def test_rate_limit_answers_429_with_retry_after(component: SlowComponent) -> None:
    for base in serve(Settings(rate_limit_per_s=0.5, rate_limit_burst=2), component):
        with httpx.Client(base_url=base) as c:
            codes = [c.post("/v1/echo", json={"n": 1}).status_code for _ in range(3)]
            assert codes == [200, 200, 429]
            limited = c.post("/v1/echo", json={"n": 1})
            assert limited.status_code == 429 and int(limited.headers["Retry-After"]) >= 1


def test_readyz_reports_degraded_and_fatal(component: SlowComponent) -> None:
    for base in serve(Settings(), component):
        with httpx.Client(base_url=base) as c:
            component.problem = Problem("probe", "captioner weights missing: set SAYSO_CAPTIONER")
            degraded = c.get("/readyz")
            assert degraded.status_code == 200 and degraded.json()["status"] == "degraded"
            assert "SAYSO_CAPTIONER" in degraded.json()["degraded"][0]["detail"]
            component.problem = Problem("probe", "bus down", fatal=True)
            assert c.get("/readyz").status_code == 503


def test_token_bucket_refills() -> None:
    limiter = RateLimiter(rate_per_s=1.0, burst=1)
    assert limiter.allow("a", now=0.0) == 0.0
    assert limiter.allow("a", now=0.1) > 0
    assert limiter.allow("b", now=0.1) == 0.0  # per client
    assert limiter.allow("a", now=1.2) == 0.0
