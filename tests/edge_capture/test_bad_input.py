"""Every bad input of the issue through the real route: its 4xx, a sentence that says what to fix,
nothing on the bus, and the service answers the next good request."""

from __future__ import annotations

import asyncio
from typing import Any

import pytest

from tests.edge_capture.conftest import FORM, Downstream, EdgeFactory, EdgeHarness, encode, scene_image
from tests.edge_capture.test_intake import jpeg_claiming, png_claiming

_JPEG = encode(scene_image())


@pytest.fixture
async def edge(make_edge: EdgeFactory) -> tuple[EdgeHarness, Downstream]:
    down = Downstream(decide=False)
    harness = await make_edge(bus_handlers=down.register, max_image_bytes=300_000, max_image_pixels=4_000_000,
                              rate_limit_burst=1000, rate_limit_per_s=1000)
    return harness, down


async def _good_request_still_works(edge: EdgeHarness, down: Downstream) -> None:
    assert down.observations == [], "a rejected request reached the bus"
    assert len(edge.component.documents) == 0
    resp = await edge.post(_JPEG)
    assert resp.status_code == 202, resp.text
    await asyncio.wait_for(down.arrived.wait(), 10)
    assert [o.observation_id for o in down.observations] == [resp.json()["observation_id"]]


IMAGE_CASES: list[tuple[str, bytes, int, str]] = [
    ("zero-bytes", b"", 400, "empty"),
    ("truncated-jpeg", _JPEG[: len(_JPEG) // 2], 400, "truncated"),
    ("png-bomb-30000x30000", png_claiming(30000, 30000), 413, "SAYSO_MAX_IMAGE_PIXELS"),
    ("jpeg-bomb", jpeg_claiming(30000, 30000), 413, "Scale it down"),
    ("text-named-jpg", b"hello, I am a text file\n" * 10, 415, "JPEG or PNG"),
    ("one-pixel", encode(scene_image(1, 1), "PNG"), 400, "at least 16"),
    ("over-byte-limit", encode(scene_image(900, 700, seed=5), "PNG", compress_level=0), 413,
     "SAYSO_MAX_IMAGE_BYTES"),
]


@pytest.mark.parametrize(("name", "data", "status", "words"), IMAGE_CASES, ids=[c[0] for c in IMAGE_CASES])
async def test_bad_image(edge: tuple[EdgeHarness, Downstream], name: str, data: bytes, status: int,
                         words: str) -> None:
    harness, down = edge
    resp = await harness.post(data, filename="photo.jpg")
    assert resp.status_code == status, resp.text
    body = resp.json()
    assert words in body["detail"] and body["field"] == "image"
    await _good_request_still_works(harness, down)


VALID_ODD = [
    ("cmyk-jpeg", encode(scene_image(mode="CMYK"), "JPEG")),
    ("16-bit-png", encode(scene_image().convert("L").convert("I;16"), "PNG")),
    ("alpha-png", encode(scene_image(mode="RGBA"), "PNG")),
    ("palette-png", encode(scene_image(mode="P"), "PNG")),
]


@pytest.mark.parametrize(("name", "data"), VALID_ODD, ids=[c[0] for c in VALID_ODD])
async def test_odd_but_valid_images_are_accepted(edge: tuple[EdgeHarness, Downstream], name: str,
                                                 data: bytes) -> None:
    harness, down = edge
    resp = await harness.post(data, filename="x.png")
    assert resp.status_code == 202, resp.text
    await asyncio.wait_for(down.arrived.wait(), 10)
    assert down.observations[0].heatmap_summary is not None


FIELD_CASES: list[tuple[str, dict[str, Any], int, str]] = [
    ("robot-star", {"robot_id": "r*"}, 400, "robot_id"),
    ("robot-slash", {"robot_id": "r1/../r2"}, 400, "robot_id"),
    ("robot-dollar", {"robot_id": "$r1"}, 400, "robot_id"),
    ("zone-star", {"zone": "**"}, 400, "zone"),
    ("zone-empty", {"zone": ""}, 400, "zone"),  # sent, but empty: a bad value, as in a JSON body
    ("robot-space", {"robot_id": "robot one"}, 400, "robot_id"),
    ("robot-too-long", {"robot_id": "r" * 65}, 400, "robot_id"),
    ("location-type-bad", {"location_type": "kitchen;drop table"}, 400, "location_type"),
    ("people-negative", {"people_count": "-3"}, 400, "people_count"),
    ("people-not-int", {"people_count": "many"}, 422, "people_count"),
    ("people-empty", {"people_count": ""}, 400, "people_count"),  # would silently have been 0
    ("vulnerable-empty", {"vulnerable_present": ""}, 400, "vulnerable_present"),
    ("vulnerable-not-bool", {"vulnerable_present": "perhaps"}, 422, "vulnerable_present"),
    ("captured-at-garbage", {"captured_at": "yesterday"}, 400, "captured_at"),  # a string, not RFC 3339
    ("captured-at-naive", {"captured_at": "2026-05-01T12:00:00"}, 400, "captured_at"),
    ("caption-too-long", {"caption": "x" * 2001}, 400, "caption"),
]


@pytest.mark.parametrize(("name", "fields", "status", "field"), FIELD_CASES, ids=[c[0] for c in FIELD_CASES])
async def test_bad_field(edge: tuple[EdgeHarness, Downstream], name: str, fields: dict[str, Any], status: int,
                         field: str) -> None:
    harness, down = edge
    resp = await harness.post(_JPEG, **fields)
    assert resp.status_code == status, resp.text
    body = resp.json()
    assert body["field"] == field and field in body["detail"]
    await _good_request_still_works(harness, down)


@pytest.mark.parametrize("missing", ["robot_id", "zone", "location_type"])
async def test_missing_field_is_422(edge: tuple[EdgeHarness, Downstream], missing: str) -> None:
    harness, down = edge
    form = {k: v for k, v in FORM.items() if k != missing}
    resp = await harness.client.post("/v1/observations", data=form, files={"image": ("a.jpg", _JPEG)})
    assert resp.status_code == 422 and missing in resp.json()["detail"]
    await _good_request_still_works(harness, down)


async def test_missing_image_and_image_as_text(edge: tuple[EdgeHarness, Downstream]) -> None:
    harness, down = edge
    resp = await harness.client.post("/v1/observations", data=FORM)
    assert resp.status_code == 422 and "image" in resp.json()["detail"]
    resp = await harness.client.post("/v1/observations", data={**FORM, "image": "not a file"})
    assert resp.status_code == 422 and "image" in resp.json()["detail"]
    resp = await harness.client.post("/v1/observations", content=b"{}", headers={"content-type": "application/json"})
    assert resp.status_code == 422
    await _good_request_still_works(harness, down)


async def test_declared_oversize_body_is_refused_before_reading(edge: tuple[EdgeHarness, Downstream]) -> None:
    harness, down = edge
    resp = await harness.client.post("/v1/observations", content=b"x" * 10,
                                     headers={"content-length": "999999999",
                                              "content-type": "multipart/form-data; boundary=x"})
    assert resp.status_code == 413 and "SAYSO_MAX_IMAGE_BYTES" in resp.json()["detail"]
    await _good_request_still_works(harness, down)


@pytest.mark.parametrize(("path", "field"), [
    ("/v1/observations/abc*", "observation_id"),
    ("/v1/observations/a$b", "observation_id"),
    ("/v1/robots/r*/alerts", "robot_id"),
    ("/v1/robots/$x/alerts", "robot_id"),
])
async def test_bad_ids_in_paths(edge: tuple[EdgeHarness, Downstream], path: str, field: str) -> None:
    harness, down = edge
    resp = await harness.client.get(path)
    assert resp.status_code == 400 and resp.json()["field"] == field
    await _good_request_still_works(harness, down)


async def test_slash_in_an_id_does_not_reach_another_route(edge: tuple[EdgeHarness, Downstream]) -> None:
    harness, _ = edge
    assert (await harness.client.get("/v1/observations/a%2Fb")).status_code == 404
    unknown = await harness.client.get("/v1/observations/0123abcd")
    assert unknown.status_code == 404 and "SAYSO_EDGE_DOCUMENTS_MAX" in unknown.json()["detail"]


async def test_unknown_and_repeated_form_fields_are_422(edge: tuple[EdgeHarness, Downstream]) -> None:
    """As the JSON routes refuse an unknown field, the multipart route does; a field sent twice is refused
    rather than silently taking the last value."""
    harness, down = edge
    unknown = await harness.post(_JPEG, bogus="1")
    assert unknown.status_code == 422, unknown.text
    assert unknown.json()["field"] == "bogus" and "remove it" in unknown.json()["detail"]
    twice = await harness.client.post(
        "/v1/observations", data={**FORM, "zone": ["kitchen-1", "lobby"]},
        files={"image": ("frame.jpg", _JPEG, "image/jpeg")})
    assert twice.status_code == 422, twice.text
    assert twice.json()["field"] == "zone" and "more than once" in twice.json()["detail"]
    await _good_request_still_works(harness, down)


@pytest.mark.parametrize("content_type", ["multipart/form-data", "multipart/form-data; boundary=xyz"])
async def test_unreadable_multipart_says_how_to_send_it(edge: tuple[EdgeHarness, Downstream],
                                                        content_type: str) -> None:
    harness, down = edge
    r = await harness.client.post("/v1/observations", content=b"not multipart at all",
                                  headers={"content-type": content_type})
    assert r.status_code == 400, r.text
    detail = r.json()["detail"]
    assert "multipart/form-data" in detail and "-F image=@" in detail and "boundary" in detail
    await _good_request_still_works(harness, down)
