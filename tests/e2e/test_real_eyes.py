"""The whole pipeline in one process (as `sayso up` builds it), on real photos, with the packaged
EfficientNet-Lite0 and no captioner weights: a decision at once from the object hints, never a blind
T_max wait; and, with the captioner held busy, a newer frame superseding a queued one without a blind
alarm for it."""

from __future__ import annotations

import asyncio
import importlib.util
import io
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from PIL import Image

from services.edge_capture.backbones import packaged_available
from tests.e2e.conftest import InProcess

pytestmark = pytest.mark.skipif(not packaged_available() or importlib.util.find_spec("skimage") is None,
                                reason="needs the cam extra and scikit-image (scripts/setup.sh --dev)")


def photo(name: str) -> bytes:
    spec = importlib.util.find_spec("skimage")
    assert spec is not None and spec.submodule_search_locations
    path = Path(next(iter(spec.submodule_search_locations))) / "data" / name
    buf = io.BytesIO()
    Image.open(path).convert("RGB").save(buf, "JPEG", quality=90)
    return buf.getvalue()


Up = Callable[..., Any]


@pytest.fixture
def up(in_process: InProcess) -> Up:
    """up(**settings) → (app, client): the four services on one in-process bus, the rules reasoner."""
    return lambda **overrides: in_process(**{"reasoner": "rules", "cooldown_s": 120.0, **overrides})


def form(robot: str, zone: str, location: str = "corridor", people: int = 1) -> dict[str, str]:
    return {"robot_id": robot, "zone": zone, "location_type": location, "people_count": str(people),
            "vulnerable_present": "false"}


async def test_a_real_photo_without_caption_is_decided_at_once_with_its_real_labels(up: Up) -> None:
    _, client = await up()
    started = time.perf_counter()
    r = await client.post("/v1/observations", params={"wait": "true"}, data=form("r-eyes", "hall-1"),
                          files={"image": ("chelsea.jpg", photo("chelsea.png"), "image/jpeg")})
    elapsed = time.perf_counter() - started
    assert r.status_code == 200, r.text
    doc = r.json()
    assert doc["status"] == "decided" and r.headers["X-Sayso-Wait"] == "decided"
    decision = doc["decision"]
    assert decision["source"] == "baseline"  # the object-level decision, not the T_max fallback
    assert decision["criticality"] == "Low" and not decision["alarm"]
    assert "Egyptian cat" in decision["rationale"]
    assert elapsed < 10.0  # T_max is 20 s; the benchmark measures the real figure (docs/benchmarks.md)
    summary = doc["heatmap_summary"]
    assert [o["label"] for o in summary["objects"]][:1] == ["Egyptian cat"] and len(summary["objects"]) == 3
    assert summary["objects"][0]["p"] > 0.5
    assert doc["scene"]["caption"] is None and "no captioner is loaded" in doc["scene"]["caption_error"]
    assert doc["warnings"] == []


async def test_an_unknown_location_type_is_accepted_with_a_warning(up: Up) -> None:
    _, client = await up()
    r = await client.post("/v1/observations", params={"wait": "true"}, data=form("r-eyes", "z9", "zorblax"),
                          files={"image": ("coffee.jpg", photo("coffee.png"), "image/jpeg")})
    assert r.status_code == 200, r.text
    doc = r.json()
    [warning] = doc["warnings"]
    assert "location_type 'zorblax' names no place type Sayso knows" in warning
    assert "is not one I know: read as an ordinary place" in doc["decision"]["rationale"]
    assert doc["heatmap_summary"]["objects"][0]["label"] == "espresso"


async def test_a_superseded_frame_is_answered_by_the_newer_reading_not_a_blind_alarm(
    up: Up, tiny_models: Path
) -> None:
    app, client = await up(captioner=str(tiny_models / "captioner"), t_max_s=4.0)
    perception = app.state.components["perception"]
    assert perception.captioner.ready
    gate, entered = threading.Event(), threading.Event()
    run = perception.batcher._run_batch

    def held(images: list[Any]) -> list[str]:  # BLIP busy: a test-held state, not a race
        entered.set()
        gate.wait(20)
        return list(run(images))

    perception.batcher._run_batch = held
    image = photo("chelsea.png")
    try:
        ids = []
        for i in range(3):  # the first is captioned (held), the second queues, the third supersedes it
            r = await client.post("/v1/observations", data=form("r-behind", "hall-2"),
                                  files={"image": (f"f{i}.jpg", image, "image/jpeg")})
            assert r.status_code == 202, r.text
            ids.append(r.json()["observation_id"])
            if i == 0:
                assert await asyncio.to_thread(entered.wait, 10)
            else:
                await asyncio.sleep(0.3)  # the hand-off reaches perception
    finally:
        gate.set()
    docs = {}
    deadline = time.monotonic() + 15
    while time.monotonic() < deadline and len(docs) < 3:
        for oid in ids:
            doc = (await client.get(f"/v1/observations/{oid}")).json()
            if doc["status"] == "decided":
                docs[oid] = doc
        await asyncio.sleep(0.1)
    assert len(docs) == 3, "every frame is decided"
    covered, newer = docs[ids[1]], docs[ids[2]]
    assert covered["superseded_by"] == ids[2]
    assert any("took this frame's place" in w for w in covered["warnings"])
    assert covered["scene"]["caption"] == newer["scene"]["caption"]
    for doc in docs.values():
        assert doc["decision"]["source"] != "fallback"  # no blind alarm at T_max for the superseded frame
    assert covered["decision"]["hazard"] == newer["decision"]["hazard"]
    status = (await client.get("/v1/perception/status")).json()
    assert status["observations"]["superseded"] == 1
    await asyncio.sleep(4.5)  # past T_max: still no fallback for any of them
    for oid in ids:
        assert (await client.get(f"/v1/observations/{oid}")).json()["decision"]["source"] != "fallback"
