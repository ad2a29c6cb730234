"""Issue #10, finding 4: the decision reaches the edge and the caller whatever the router does.

The four-process layout (router + `sayso serve` edge, perception, reasoner, dispatcher). Images and
`dispatch: true` assessments reach the dispatcher just as the router is SIGKILLed for 4 s, and it is
started again on the same port. The decision broadcast is a plain put that zenoh drops meanwhile; afterwards every
observation document must reach `decided` (none stays `perceived` with `decision: null`) and every
assessment must answer `filed` with its incident (none `unconfirmed` with `incident_id: null`).
"""

from __future__ import annotations

import asyncio
import sqlite3
import time
from pathlib import Path
from typing import Any

import httpx
import pytest

from tests.conftest import RouterProcess
from tests.e2e.conftest import ServeFactory
from tests.e2e.test_edge_to_scene import frame_jpeg, models_loaded

pytestmark = pytest.mark.slow

ROUNDS = 6
OUTAGE_S = 4.0


async def post_observation(client: httpx.AsyncClient, seed: int) -> str:
    form = {"robot_id": "rover-9", "zone": f"hall-{seed}", "location_type": "corridor", "people_count": "3",
            "caption": "a knife lying on the floor of a busy corridor"}
    r = await client.post("/v1/observations", data=form, files={"image": ("f.jpg", frame_jpeg(seed), "image/jpeg")})
    assert r.status_code == 202, r.text
    observation_id: str = r.json()["observation_id"]
    return observation_id


async def post_assessment(client: httpx.AsyncClient, n: int) -> httpx.Response:
    body = {"robot_id": f"rover-{n % 3}", "zone": f"ward-{n}", "location_type": "corridor", "people_count": 2,
            "caption": "a person lying motionless on the floor", "dispatch": True}
    return await client.post("/v1/assessments", json=body)


async def test_decisions_reach_edge_and_caller_across_a_router_sigkill(
        router: RouterProcess, serve: ServeFactory, tiny_models: Path, tmp_path: Path) -> None:
    db = tmp_path / "sayso.db"
    serve("dispatcher", router.endpoint, db_path=str(db), tts="none")
    reasoner = serve("reasoner", router.endpoint, reasoner="rules")
    serve("perception", router.endpoint, captioner=str(tiny_models / "captioner"))
    edge = serve("edge", router.endpoint, cam_model=str(tiny_models / "cam"))
    await models_loaded(edge)
    async with httpx.AsyncClient(base_url=edge.base_url, timeout=60) as e, \
            httpx.AsyncClient(base_url=reasoner.base_url, timeout=60) as r:
        deadline = time.monotonic() + 30  # the whole path is up
        while (await post_assessment(r, 99)).headers.get("x-sayso-dispatch") != "filed":
            assert time.monotonic() < deadline, "the pipeline never came up"

        # The worst moment for a router to die: the dispatcher has the work and is storing it. Hold its
        # SQLite write lock (its commit waits, busy_timeout 5 s) so every item is in its hands when the
        # router is SIGKILLed; it then stores, broadcasts and acknowledges into the void.
        lock = sqlite3.connect(db, isolation_level=None, timeout=10)
        lock.execute("BEGIN IMMEDIATE")
        observing = [asyncio.create_task(post_observation(e, n)) for n in range(ROUNDS)]
        assessing = [asyncio.create_task(post_assessment(r, n)) for n in range(ROUNDS)]
        observation_ids = await asyncio.gather(*observing)
        await asyncio.sleep(1.0)  # every item has crossed edge → perception → reasoner → dispatcher
        await asyncio.to_thread(router.kill)
        await asyncio.sleep(0.3)
        lock.execute("COMMIT")
        lock.close()
        await asyncio.sleep(OUTAGE_S)
        await asyncio.to_thread(router.start)
        answers = await asyncio.gather(*assessing)

        for answer in answers:
            assert answer.status_code == 200, answer.text
            assert answer.headers["x-sayso-dispatch"] == "filed", "an assessment answered without its incident"
            assert answer.json()["incident_id"] is not None
        docs: dict[str, Any] = {}
        deadline = time.monotonic() + 25  # T_max is 20 s: every observation is decided by then, one way or another
        while True:
            docs = {i: (await e.get(f"/v1/observations/{i}")).json() for i in observation_ids}
            stuck = [i for i, d in docs.items() if d["status"] != "decided"]
            if not stuck or time.monotonic() > deadline:
                break
            await asyncio.sleep(0.5)
    assert not stuck, f"{len(stuck)} documents never got their decision: {[docs[i]['status'] for i in stuck]}"
    for doc in docs.values():
        assert doc["decision"] is not None and doc["decision"]["incident_id"] is not None
        assert doc["deliveries"], "the document shows the decision's deliveries too"
