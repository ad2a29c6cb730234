"""Issue #13, "done when": every stage twice over one router, the dispatchers on one PostgreSQL.

A `sayso router`, two perception, two reasoner and two dispatcher replicas (`sayso serve`, each its own
process, the dispatchers on one PostgreSQL database) and an edge. 200 observations from 20 robots (each
robot in its own zone, a hazard in every frame, captions supplied so perception needs no model); midway
one replica of each kind is SIGKILLed, one after the other, while the webhook receiver is down so the
dispatchers hold retrying deliveries. Then every observation has its decision (exactly one final answer
each), there is one incident per (robot, zone, hazard), every delivery is delivered — the killed
dispatcher's by the survivor, once its lease ran out — and the receiver processed each idempotency key
once.
"""

from __future__ import annotations

import asyncio
import os
import signal
import time
from pathlib import Path

import httpx
import psycopg
import pytest

from tests.conftest import RouterProcess
from tests.dispatcher.harness import Receiver
from tests.e2e.conftest import ServiceProcess
from tests.e2e.test_edge_to_scene import frame_jpeg, models_loaded

pytestmark = pytest.mark.slow

ROBOTS = 20
PER_ROBOT = 10
CAPTION = "a knife lying on the floor of a busy corridor"


def start(name: str, router: RouterProcess, tmp_path: Path, n: int, **settings: str) -> ServiceProcess:
    env = {k: v for k, v in os.environ.items() if not k.startswith("SAYSO_")}
    env.update({"HF_HUB_OFFLINE": "1", "SAYSO_LOG_LEVEL": "WARNING", "SAYSO_ZENOH_MODE": "client",
                "SAYSO_ZENOH_CONNECT": router.endpoint, "SAYSO_REPLICA_ID": f"{name}-{n}"})
    env.update({f"SAYSO_{k.upper()}": v for k, v in settings.items()})
    return ServiceProcess(name, env, tmp_path / f"{name}-{n}.log")


async def post(client: httpx.AsyncClient, robot: int, seed: int) -> str:
    form = {"robot_id": f"robot-{robot}", "zone": f"zone-{robot}", "location_type": "corridor", "people_count": "3",
            "caption": CAPTION}
    r = await client.post("/v1/observations", data=form, files={"image": ("f.jpg", frame_jpeg(seed), "image/jpeg")})
    assert r.status_code == 202, r.text
    observation_id: str = r.json()["observation_id"]
    return observation_id


def query(url: str, sql: str) -> list[tuple[object, ...]]:
    with psycopg.connect(url) as db:
        return db.execute(sql).fetchall()


async def eventually(check: object, timeout: float, what: str) -> None:
    deadline = time.monotonic() + timeout
    while not check():  # type: ignore[operator]
        assert time.monotonic() < deadline, f"timed out after {timeout}s waiting for {what}"
        await asyncio.sleep(0.25)  # polling other processes' database rows: no event to wait on


async def test_every_stage_twice_kill_one_of_each_midway(router: RouterProcess, pg_url: str, tiny_models: Path,
                                                        tmp_path: Path) -> None:
    hook = Receiver().start()
    hook.fail_next = 10**6  # down: the dispatchers hold retrying webhook deliveries when one is killed
    dispatch = {"db_url": pg_url, "tts": "none", "db_lease_s": "2", "t_max_s": "15", "delivery_backoff_s": "0.2",
                "delivery_backoff_max_s": "0.5", "webhook_remote_url": f"{hook.url}/hook"}
    services = [start("dispatcher", router, tmp_path, n, **dispatch) for n in range(2)]
    services += [start("reasoner", router, tmp_path, n, reasoner="rules") for n in range(2)]
    services += [start("perception", router, tmp_path, n, captioner=str(tmp_path / "no-model")) for n in range(2)]
    edge = start("edge", router, tmp_path, 0, cam_model=str(tiny_models / "cam"), rate_limit_per_s="1000",
                 rate_limit_burst="1000")
    services.append(edge)
    try:
        for service in services:
            await asyncio.to_thread(service.wait_healthy, 90)
        await models_loaded(edge)
        by_name = {s.log_path.stem: s for s in services}
        async with httpx.AsyncClient(base_url=edge.base_url, timeout=60) as client:
            # The path is up (each replica's token seen by its senders): one frame decided end to end.
            first = await post(client, 0, 999)
            await eventually(lambda: query(pg_url, f"SELECT count(*) FROM decisions WHERE observation_id='{first}'")
                             != [(0,)], 60, "the first decision")
            sent = [first]
            for seed in range(PER_ROBOT * ROBOTS // 2):
                sent.append(await post(client, seed % ROBOTS, seed))
            # Midway: one replica of each kind dies, one after the other, while frames keep coming.
            for name in ("perception-0", "reasoner-0", "dispatcher-0"):
                os.kill(by_name[name].proc.pid, signal.SIGKILL)
                for seed in range(len(sent) - 1, len(sent) - 1 + PER_ROBOT * ROBOTS // 6):
                    sent.append(await post(client, seed % ROBOTS, seed))
            while len(sent) < PER_ROBOT * ROBOTS + 1:
                seed = len(sent) - 1
                sent.append(await post(client, seed % ROBOTS, seed))
        assert len(set(sent)) == 201

        def decided() -> bool:
            return query(pg_url, "SELECT count(DISTINCT observation_id) FROM decisions") == [(201,)]

        await eventually(decided, 90, "a decision for every observation")
        hook.fail_next = 0  # the receiver is back: the survivor delivers what both dispatchers held

        def all_delivered() -> bool:
            return query(pg_url, "SELECT count(*) FROM deliveries WHERE status != 'delivered'") == [(0,)]

        await eventually(all_delivered, 60, "every delivery delivered")

        # Exactly one final answer per observation: a replica change may repeat a caption, never a decision.
        repeats = query(pg_url, "SELECT observation_id, count(*) FROM decisions WHERE doc NOT LIKE "
                                "'%\"source\":\"fallback\"%' GROUP BY observation_id HAVING count(*) > 1")
        assert repeats == []
        # One incident per (robot, zone, hazard): 20 robots, each its zone, the knife.
        incidents = query(pg_url, "SELECT robot_id, zone, hazard, count(*) FROM incidents GROUP BY 1, 2, 3")
        knives = {(r, z) for r, z, h, _ in incidents if h == "sharp_object"}
        assert knives == {(f"robot-{n}", f"zone-{n}") for n in range(ROBOTS)}
        assert all(count == 1 for *_, count in incidents), incidents
        # One delivery per idempotency key, and the receiver processed each once.
        keys = {k for (k,) in query(pg_url, "SELECT idempotency_key FROM deliveries WHERE channel='webhook'")}
        assert len(keys) == ROBOTS and set(hook.processed) == keys
        assert query(pg_url, "SELECT count(*), count(DISTINCT idempotency_key) FROM deliveries") == \
            [(len(query(pg_url, "SELECT 1 FROM deliveries")),) * 2]
        # The survivor took over what the killed dispatcher held (the webhook was down until after the kill).
        assert query(pg_url, "SELECT DISTINCT claimed_by FROM deliveries WHERE channel='webhook'") == \
            [("dispatcher-1",)]
        metrics = httpx.get(f"{by_name['dispatcher-1'].base_url}/metrics").text
        taken = [float(line.split()[-1]) for line in metrics.splitlines()
                 if line.startswith("sayso_delivery_takeovers_total ")]
        assert taken and taken[0] > 0
        fallbacks = query(pg_url, "SELECT count(*) FROM decisions WHERE doc LIKE '%\"source\":\"fallback\"%'")
        print(f"fallback decisions: {fallbacks[0][0]}; deliveries taken over: {taken[0]:g}; webhook requests "
              f"{len(hook.requests)} for {len(keys)} keys (the receiver was refusing until the end)")
    finally:
        for service in reversed(services):
            service.stop()
        hook.stop()
