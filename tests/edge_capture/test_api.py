"""The edge's REST routes on a real app and a real in-process zenoh peer."""

from __future__ import annotations

import asyncio
import io
import time
from collections.abc import AsyncIterator
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import pytest
from PIL import Image

from services.edge_capture.tiny import TINY_LABELS
from shared.contracts import Latency, ObservationDocument
from tests.edge_capture.conftest import Downstream, EdgeFactory, EdgeHarness, encode, eventually, scene_image

LABELS = {n.split(",")[0] for n in TINY_LABELS}


async def test_post_publishes_an_observation_with_heatmap_and_timings(make_edge: EdgeFactory,
                                                                      jpeg_bytes: bytes) -> None:
    down = Downstream(decide=False)
    edge = await make_edge(bus_handlers=down.register)
    resp = await edge.post(jpeg_bytes, filename="whatever.bin")
    assert resp.status_code == 202, resp.text
    oid = resp.json()["observation_id"]
    assert resp.headers["location"] == f"/v1/observations/{oid}"
    await asyncio.wait_for(down.arrived.wait(), 10)
    obs = down.observations[0]
    assert obs.observation_id == oid and obs.robot_id == "r1"
    assert obs.context.zone == "kitchen-1" and obs.context.people_count == 2
    assert Image.open(io.BytesIO(obs.image)).size == (320, 240) and obs.image_format == "jpeg"
    assert obs.overlay_jpeg and Image.open(io.BytesIO(obs.overlay_jpeg)).format == "JPEG"
    summary = obs.heatmap_summary
    assert summary is not None and summary.peak and 0 < summary.salient_share <= 1
    assert {x.label for x in summary.top_labels} <= LABELS and len(summary.top_labels) == 3
    assert obs.latency.camera_s is not None and obs.latency.camera_s > 0
    assert obs.latency.heatmap_s is not None and obs.latency.heatmap_s > 0

    doc = ObservationDocument.model_validate((await edge.client.get(f"/v1/observations/{oid}")).json())
    assert doc.status == "received" and doc.heatmap_summary == summary and doc.error is None
    assert doc.latency.heatmap_s == obs.latency.heatmap_s


async def test_wait_returns_the_decided_document(make_edge: EdgeFactory, jpeg_bytes: bytes) -> None:
    down = Downstream()
    edge = await make_edge(bus_handlers=down.register, t_max_s=10)
    resp = await edge.post(jpeg_bytes, params={"wait": "true"}, zone="corridor-2", location_type="corridor")
    assert resp.status_code == 200, resp.text
    assert resp.headers["x-sayso-wait"] == "decided"
    doc = ObservationDocument.model_validate(resp.json())
    assert doc.status == "decided" and doc.zone == "corridor-2"
    assert doc.decision is not None and doc.decision.criticality == "High" and doc.decision.alarm
    assert doc.scene.caption == "a knife on a corridor floor" and doc.scene.region_caption == "a knife"
    assert doc.heatmap_summary is not None
    assert doc.latency.camera_s and doc.latency.heatmap_s and doc.latency.caption_s == 0.03
    assert doc.latency.total_s is not None and doc.latency.total_s >= doc.latency.heatmap_s
    # The delivery update may land just after the decision; the document picks it up.
    deliveries = await _deliveries(edge, doc.observation_id)
    assert deliveries == [{"channel": "email", "recipient": "remote", "status": "delivered", "attempts": 1}]
    final = await edge.client.get(f"/v1/observations/{doc.observation_id}")
    assert final.json()["status"] == "decided"
    # Once delivered, the document's latency has T_comm (stored → first delivery) and a total with it.
    latency = Latency.model_validate(final.json()["latency"])
    assert latency.comm_s == pytest.approx(0.25)
    decided_total = final.json()["decision"]["latency"]["total_s"]
    assert decided_total is not None and latency.total_s == pytest.approx(decided_total + 0.25)


async def _deliveries(edge: EdgeHarness, oid: str) -> list[dict[str, object]]:
    async def check() -> list[dict[str, object]]:
        body = (await edge.client.get(f"/v1/observations/{oid}")).json()
        deliveries: list[dict[str, object]] = body["deliveries"]
        return deliveries

    found: list[dict[str, object]] = await eventually(check)
    return found


async def test_wait_times_out_with_the_document_as_it_is(make_edge: EdgeFactory, jpeg_bytes: bytes) -> None:
    down = Downstream(decide=False)
    edge = await make_edge(bus_handlers=down.register, t_max_s=0.3)
    resp = await edge.post(jpeg_bytes, params={"wait": "true"})
    assert resp.status_code == 200
    assert resp.headers["x-sayso-wait"] == "timeout"
    assert resp.json()["status"] in ("received", "perceived") and resp.json()["decision"] is None


async def test_client_caption_flows_through(make_edge: EdgeFactory, jpeg_bytes: bytes) -> None:
    down = Downstream(decide=False)
    edge = await make_edge(bus_handlers=down.register)
    resp = await edge.post(jpeg_bytes, caption="  a mop bucket in the hallway  ")
    assert resp.status_code == 202
    await asyncio.wait_for(down.arrived.wait(), 10)
    assert down.observations[0].caption == "a mop bucket in the hallway"
    doc = (await edge.client.get(f"/v1/observations/{resp.json()['observation_id']}")).json()
    assert doc["scene"]["caption"] == "a mop bucket in the hallway"


async def test_unacknowledged_observation_keeps_retrying_then_gets_through(make_edge: EdgeFactory,
                                                                            jpeg_bytes: bytes) -> None:
    edge = await make_edge(ack_timeout_s=0.1)  # nobody serves observations yet
    oid = (await edge.post(jpeg_bytes)).json()["observation_id"]

    async def says_retrying() -> bool:
        doc = (await edge.client.get(f"/v1/observations/{oid}")).json()
        return doc["status"] == "received" and "still retrying" in (doc["error"] or "")

    await eventually(says_retrying)
    assert edge.component.pipeline.pending == 1
    down = Downstream(decide=False)
    down.register(edge.bus)  # perception comes up late
    await asyncio.wait_for(down.arrived.wait(), 10)
    assert down.observations[0].observation_id == oid
    await eventually(lambda: edge.component.pipeline.pending == 0)
    doc = (await edge.client.get(f"/v1/observations/{oid}")).json()
    assert doc["error"] is None and doc["status"] == "received"


async def test_observation_fails_after_the_handoff_deadline(make_edge: EdgeFactory, jpeg_bytes: bytes) -> None:
    edge = await make_edge(ack_timeout_s=0.05, edge_handoff_s=0.4, t_max_s=5)
    resp = await edge.post(jpeg_bytes, params={"wait": "true"})
    assert resp.status_code == 200 and resp.headers["x-sayso-wait"] == "failed"
    doc = resp.json()
    assert doc["status"] == "failed" and "SAYSO_EDGE_HANDOFF_S" in doc["error"]


async def test_pending_handoffs_are_bounded(make_edge: EdgeFactory, jpeg_bytes: bytes) -> None:
    edge = await make_edge(ack_timeout_s=0.1, edge_pending_max=1)
    assert (await edge.post(jpeg_bytes)).status_code == 202
    resp = await edge.post(jpeg_bytes)
    assert resp.status_code == 503 and "SAYSO_EDGE_PENDING_MAX" in resp.json()["detail"]
    assert resp.headers["retry-after"]


async def test_degraded_without_weights_still_serves_captions(make_edge: EdgeFactory, jpeg_bytes: bytes,
                                                             tmp_path: Path) -> None:
    down = Downstream(decide=False)
    edge = await make_edge(bus_handlers=down.register, cam_model=str(tmp_path / "no-such-model"))
    ready = await edge.client.get("/readyz")
    assert ready.status_code == 200 and ready.json()["status"] == "degraded"
    detail = ready.json()["degraded"][0]["detail"]
    assert "no-such-model" in detail and "SAYSO_CAM_MODEL" in detail and "sayso models tiny" in detail
    metrics = (await edge.client.get("/metrics")).text
    assert 'sayso_model_ready{model="cam"} 0.0' in metrics
    resp = await edge.post(jpeg_bytes, caption="a person lying on the floor")
    assert resp.status_code == 202
    await asyncio.wait_for(down.arrived.wait(), 10)
    obs = down.observations[0]
    assert obs.caption == "a person lying on the floor" and obs.heatmap_summary is None
    assert obs.latency.heatmap_s is None and obs.overlay_jpeg is None
    assert (await edge.client.get("/healthz")).status_code == 200


async def test_ready_model_sets_the_gauge(make_edge: EdgeFactory) -> None:
    edge = await make_edge()
    assert (await edge.client.get("/readyz")).json()["status"] == "ready"
    assert 'sayso_model_ready{model="cam"} 1.0' in (await edge.client.get("/metrics")).text


async def test_token_guards_every_route_but_health(make_edge: EdgeFactory, jpeg_bytes: bytes) -> None:
    edge = await make_edge(api_token="s3cret")
    assert (await edge.post(jpeg_bytes)).status_code == 401
    wrong = await edge.post(jpeg_bytes, headers={"Authorization": "Bearer nope"})
    assert wrong.status_code == 401 and "s3cret" not in wrong.text
    assert (await edge.client.get("/v1/observations/abc")).status_code == 401
    assert (await edge.client.get("/v1/robots/r1/alerts")).status_code == 401
    for path in ("/healthz", "/readyz", "/metrics"):
        assert (await edge.client.get(path)).status_code == 200
    ok = await edge.post(jpeg_bytes, headers={"Authorization": "Bearer s3cret"})
    assert ok.status_code == 202
    got = await edge.client.get(f"/v1/observations/{ok.json()['observation_id']}",
                                headers={"Authorization": "Bearer s3cret"})
    assert got.status_code == 200


async def test_rate_limit_answers_429(make_edge: EdgeFactory) -> None:
    edge = await make_edge(rate_limit_per_s=0.5, rate_limit_burst=2)
    codes = [(await edge.client.get("/v1/robots/r1/alerts")).status_code for _ in range(3)]
    assert codes[:2] == [200, 200] and codes[2] == 429


async def test_inflight_bound_answers_503(make_edge: EdgeFactory, jpeg_bytes: bytes) -> None:
    down = Downstream(decide=False)
    edge = await make_edge(bus_handlers=down.register, max_inflight=1, t_max_s=1.0)
    waiting = asyncio.create_task(edge.post(jpeg_bytes, params={"wait": "true"}))
    await asyncio.wait_for(down.arrived.wait(), 10)  # the first request now holds the only slot
    busy = await edge.client.get("/v1/robots/r1/alerts")
    assert busy.status_code == 503 and busy.headers["retry-after"]
    assert (await waiting).headers["x-sayso-wait"] == "timeout"
    assert (await edge.client.get("/v1/robots/r1/alerts")).status_code == 200


async def test_png_upload_is_republished_as_jpeg(make_edge: EdgeFactory) -> None:
    down = Downstream(decide=False)
    edge = await make_edge(bus_handlers=down.register)
    resp = await edge.post(encode(scene_image(2000, 1000), "PNG"), filename="frame.jpg")
    assert resp.status_code == 202
    await asyncio.wait_for(down.arrived.wait(), 10)
    obs = down.observations[0]
    assert obs.image_format == "jpeg" and (obs.width, obs.height) == (1280, 640)
    assert Image.open(io.BytesIO(obs.image)).format == "JPEG"


class DispatchingDownstream(Downstream):
    """Answers like the dispatcher does: the decision names its deliveries, each published `pending`
    first and `delivered` a little later (or never, with `stuck`)."""

    def __init__(self, *, delivered_after_s: float = 0.3, stuck: bool = False) -> None:
        super().__init__()
        self.delivered_after_s = delivered_after_s
        self.stuck = stuck

    async def answer(self, obs: Any) -> None:
        from shared.contracts import (
            Assessment,
            AssessmentEvent,
            Channel,
            Delivery,
            DeliveryStatus,
            Feasibility,
            Level,
            Recipient,
            Scene,
            Source,
            TimeSensitivity,
        )
        from shared.decide import make_decision
        from shared.keys import Topic, key

        assert self.bus is not None
        latency = obs.latency.model_copy(update={"caption_s": 0.02})
        self.bus.publish(key(obs.robot_id, Topic.SCENE), Scene(
            observation_id=obs.observation_id, robot_id=obs.robot_id, context=obs.context,
            captured_at=obs.captured_at, caption="a knife on the floor", latency=latency))
        event = AssessmentEvent(
            observation_id=obs.observation_id, robot_id=obs.robot_id, context=obs.context,
            captured_at=obs.captured_at, source=Source.RULES, caption="a knife on the floor",
            assessment=Assessment(hazard="sharp_object", criticality_level=Level.MEDIUM,
                                  time_sensitivity=TimeSensitivity.SOON, feasibility=Feasibility.POC,
                                  risk_score=6.0, message="A knife is on the floor. Please keep clear."),
            latency=latency.model_copy(update={"llm_s": 0.01}))
        stored = datetime.now(UTC)
        deliveries = [Delivery(observation_id=obs.observation_id, channel=ch, recipient=rcp,
                               idempotency_key=f"{obs.observation_id}:{ch.value}", created_at=stored,
                               updated_at=stored)
                      for ch, rcp in ((Channel.SPEECH, Recipient.NEARBY), (Channel.EMAIL, Recipient.REMOTE))]
        decision = make_decision(event)
        decision.delivery_ids = [d.delivery_id for d in deliveries]
        self.bus.publish(key(obs.robot_id, Topic.DECISION), decision)
        for d in deliveries:
            self.bus.publish(key(obs.robot_id, Topic.DELIVERY), d)
        if self.stuck:
            return
        await asyncio.sleep(self.delivered_after_s)
        speech, email = deliveries
        done = datetime.now(UTC)
        self.bus.publish(key(obs.robot_id, Topic.DELIVERY), speech.model_copy(update={
            "status": DeliveryStatus.DELIVERED, "attempts": 1, "updated_at": done}))
        self.bus.publish(key(obs.robot_id, Topic.DELIVERY), email.model_copy(update={
            "status": DeliveryStatus.RETRYING, "attempts": 1, "updated_at": done,
            "last_error": "mail server unreachable"}))


async def test_wait_returns_once_the_decisions_deliveries_have_settled(make_edge: EdgeFactory,
                                                                        jpeg_bytes: bytes) -> None:
    down = DispatchingDownstream(delivered_after_s=0.3)
    edge = await make_edge(bus_handlers=down.register, t_max_s=10)
    resp = await edge.post(jpeg_bytes, params={"wait": "true"})
    assert resp.status_code == 200, resp.text
    assert resp.headers["x-sayso-wait"] == "decided" and resp.headers["x-sayso-deliveries"] == "settled"
    doc = resp.json()
    by_channel = {d["channel"]: d for d in doc["deliveries"]}
    assert by_channel["speech"]["status"] == "delivered" and by_channel["email"]["status"] == "retrying"
    assert by_channel["email"]["attempts"] == 1
    # T_comm: decision stored → first confirmed delivery, and the total includes it.
    assert doc["latency"]["comm_s"] is not None and doc["latency"]["comm_s"] >= 0.25
    assert doc["latency"]["total_s"] >= doc["latency"]["comm_s"]


async def test_wait_for_deliveries_is_bounded(make_edge: EdgeFactory, jpeg_bytes: bytes) -> None:
    down = DispatchingDownstream(stuck=True)
    edge = await make_edge(bus_handlers=down.register, t_max_s=10, edge_wait_deliveries_s=0.3)
    t0 = time.monotonic()
    resp = await edge.post(jpeg_bytes, params={"wait": "true"})
    assert time.monotonic() - t0 < 5
    assert resp.headers["x-sayso-wait"] == "decided" and resp.headers["x-sayso-deliveries"] == "pending"
    doc = resp.json()
    assert doc["decision"] is not None and doc["latency"]["comm_s"] is None
    assert {d["status"] for d in doc["deliveries"]} <= {"pending"}


async def test_chunked_upload_over_the_limit_is_413(make_edge: EdgeFactory, jpeg_bytes: bytes) -> None:
    """No Content-Length (Transfer-Encoding: chunked): the bytes are counted as they arrive."""
    down = Downstream(decide=False)
    edge = await make_edge(bus_handlers=down.register, max_image_bytes=20_000)
    boundary = "sayso-test-boundary"
    padding_chunks = 4000  # 4 MB in a part the route ignores: only the streamed byte count can stop it
    sent = 0

    async def body() -> AsyncIterator[bytes]:
        nonlocal sent
        for name, value in (("robot_id", "r1"), ("zone", "kitchen-1"), ("location_type", "kitchen")):
            yield (f'--{boundary}\r\nContent-Disposition: form-data; name="{name}"\r\n\r\n{value}\r\n').encode()
        yield (f'--{boundary}\r\nContent-Disposition: form-data; name="image"; filename="ok.jpg"\r\n'
               "Content-Type: image/jpeg\r\n\r\n").encode() + jpeg_bytes + b"\r\n"
        yield (f'--{boundary}\r\nContent-Disposition: form-data; name="padding"; filename="pad.bin"\r\n'
               "Content-Type: application/octet-stream\r\n\r\n").encode()
        for _ in range(padding_chunks):
            sent += 1
            yield b"\0" * 1024
        yield f"\r\n--{boundary}--\r\n".encode()

    resp = await edge.client.post("/v1/observations", content=body(),
                                  headers={"content-type": f"multipart/form-data; boundary={boundary}"})
    assert resp.status_code == 413, resp.text
    assert resp.json()["field"] == "image" and "SAYSO_MAX_IMAGE_BYTES" in resp.json()["detail"]
    assert sent < padding_chunks // 10  # reading stopped at the limit; the rest was never pulled
    assert len(edge.component.documents) == 0 and down.observations == []  # nothing recorded or sent
    ok = await edge.post(jpeg_bytes)
    assert ok.status_code == 202
