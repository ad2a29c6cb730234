"""The shared HTTP guards and health routes, on a real uvicorn server on loopback."""

from __future__ import annotations

import asyncio
import threading
from collections.abc import Iterator

import httpx
import pytest
import uvicorn
from fastapi import APIRouter, Request
from pydantic import BaseModel, ConfigDict, Field

from shared.http import GUARDED, ApiError, BodyLimit, Problem, RateLimiter, build_app, is_schema_error, limited_route
from shared.settings import Settings
from tests.conftest import free_port


class Echo(BaseModel):
    n: int


class Named(BaseModel):
    model_config = ConfigDict(extra="forbid")  # as every contract in shared/contracts.py

    name: str = Field(pattern=r"^[a-z]+$")
    count: int = Field(0, ge=0)


class SlowComponent:
    """A minimal component: one guarded route that can be held open, and a configurable problem."""

    name = "probe"

    def __init__(self) -> None:
        self.release = threading.Event()
        self.problem: Problem | None = None
        self.started = False

    def router(self) -> APIRouter:
        r = APIRouter(dependencies=GUARDED)

        @r.post("/v1/named")
        async def named(body: Named) -> dict[str, str]:
            return {"name": body.name}

        @r.post("/v1/raw")
        async def raw(request: Request) -> dict[str, int]:
            return {"bytes": len(await request.body())}

        big = APIRouter(dependencies=GUARDED, route_class=limited_route(BodyLimit(200_000, "Upload less.", "blob")))

        @big.post("/v1/big")
        async def big_body(request: Request) -> dict[str, int]:
            return {"bytes": len(await request.body())}

        r.include_router(big)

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


def test_bad_value_is_400_and_wrong_shape_is_422(guarded: str) -> None:
    """INTERFACES.md: 400 bad field, 422 schema — the same split for every service's JSON routes."""
    auth = {"Authorization": "Bearer s3cret"}
    with httpx.Client(base_url=guarded, headers=auth) as c:
        for body, status, field in (
            ({"name": "two words"}, 400, "name"),  # breaks the pattern
            ({"name": "ok", "count": -1}, 400, "count"),  # out of range
            ({"name": 5}, 422, "name"),  # wrong JSON type
            ({"count": 1}, 422, "name"),  # required field missing
            ({"name": "ok", "colour": "red"}, 422, "colour"),  # unknown field
        ):
            r = c.post("/v1/named", json=body)
            assert r.status_code == status, (body, r.text)
            assert r.json()["field"] == field and field in r.json()["detail"]
            assert r.json()["detail"].startswith("Fix these fields")
        broken = c.post("/v1/named", content=b'{"name": "a"', headers={"content-type": "application/json"})
        assert broken.status_code == 422 and "JSON" in broken.json()["detail"]


def test_schema_error_types() -> None:
    assert is_schema_error("missing") and is_schema_error("int_parsing") and is_schema_error("string_type")
    assert not is_schema_error("string_pattern_mismatch") and not is_schema_error("greater_than_equal")
    assert not is_schema_error("enum") and not is_schema_error("value_error")


def _chunks(total: int, size: int = 4096) -> Iterator[bytes]:
    sent = 0
    while sent < total:
        n = min(size, total - sent)
        sent += n
        yield b"x" * n


def test_body_limit_counts_the_streamed_body_on_a_real_server(component: SlowComponent) -> None:
    """A chunked upload has no Content-Length; the limit holds anyway, on every route, with a sentence."""
    for base in serve(Settings(max_body_bytes=8192, rate_limit_per_s=1000, rate_limit_burst=1000), component):
        with httpx.Client(base_url=base, timeout=10) as c:
            streamed = c.post("/v1/raw", content=_chunks(50_000))
            assert "content-length" not in {k.lower() for k in streamed.request.headers}
            assert streamed.status_code == 413, streamed.text
            body = streamed.json()
            assert body["error"] == "too_large" and "8192" in body["detail"]
            assert "SAYSO_MAX_BODY_BYTES" in body["detail"]
            json_route = c.post("/v1/echo", content=_chunks(20_000), headers={"content-type": "application/json"})
            assert json_route.status_code == 413
            declared = c.post("/v1/raw", content=b"x" * 9000)
            assert declared.status_code == 413 and "9000 bytes" in declared.json()["detail"]
            assert c.post("/v1/raw", content=_chunks(8000)).json() == {"bytes": 8000}
            # A route with its own, larger limit takes more, and names its field and its advice.
            assert c.post("/v1/big", content=_chunks(150_000)).json() == {"bytes": 150_000}
            big = c.post("/v1/big", content=_chunks(300_000))
            assert big.status_code == 413 and big.json()["field"] == "blob" and "Upload less." in big.json()["detail"]
            assert c.get("/healthz").status_code == 200  # the server is fine afterwards


def test_rate_limit_is_per_client_address_even_with_one_shared_token(component: SlowComponent) -> None:
    """Every robot sends the one SAYSO_API_TOKEN; the bucket is the client's address, not the token."""
    auth = {"Authorization": "Bearer s3cret"}
    for base in serve(Settings(api_token="s3cret", rate_limit_per_s=0.5, rate_limit_burst=2), component):
        with httpx.Client(base_url=base, headers=auth) as a, \
                httpx.Client(base_url=base, headers=auth,
                             transport=httpx.HTTPTransport(local_address="127.0.0.2")) as b:
            assert [a.post("/v1/echo", json={"n": 1}).status_code for _ in range(2)] == [200, 200]
            limited = a.post("/v1/echo", json={"n": 1})
            assert limited.status_code == 429
            # The sentence and the header name the same wait, in whole seconds.
            retry_after = int(limited.headers["Retry-After"])
            assert retry_after >= 1 and f"retry in {retry_after} s" in limited.json()["detail"]
            assert b.post("/v1/echo", json={"n": 1}).status_code == 200  # another client, its own bucket


def test_schema_and_docs_need_the_token_when_one_is_set(guarded: str, component: SlowComponent) -> None:
    with httpx.Client(base_url=guarded) as c:
        assert c.get("/openapi.json").status_code == 401
        schema = c.get("/openapi.json", headers={"Authorization": "Bearer s3cret"})
        assert schema.status_code == 200 and "/v1/echo" in schema.json()["paths"]
        assert c.get("/docs").status_code == 404  # the browser page cannot send the token: off
        missing = c.get("/v1/nothing", headers={"Authorization": "Bearer s3cret"})
        assert "GET /openapi.json" in missing.json()["detail"]
    for base in serve(Settings(), component):  # no token: the pages are there
        with httpx.Client(base_url=base) as c:
            assert c.get("/docs").status_code == 200 and c.get("/openapi.json").status_code == 200


def test_json_sent_as_text_says_to_send_application_json(guarded: str) -> None:
    with httpx.Client(base_url=guarded, headers={"Authorization": "Bearer s3cret"}) as c:
        r = c.post("/v1/echo", content=b'{"n": 1}', headers={"content-type": "text/plain"})
        assert r.status_code == 422
        assert "application/json" in r.json()["detail"] and "text/plain" in r.json()["detail"]
        assert r.json()["field"] == "body"


def test_head_on_health_and_metrics(component: SlowComponent) -> None:
    for base in serve(Settings(), component):
        with httpx.Client(base_url=base) as c:
            for path in ("/healthz", "/metrics"):
                r = c.head(path)
                assert r.status_code == 200 and r.content == b"", path
