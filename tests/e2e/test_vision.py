"""Issue 18's "done when", through the whole pipeline in one process (as `sayso up` builds it): with
SAYSO_LLM_VISION=true and an OpenAI-compatible endpoint (the loopback test server, which checks what
arrives), a real photo posted with no caption and no captioner is decided by the multimodal model
(`source: vlm`) within the budget; the endpoint received the frame and the salient crop as images, and
the observation document says which images were sent (sizes, never bytes)."""

from __future__ import annotations

import importlib.util
import io
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest
from PIL import Image

from services.edge_capture.backbones import packaged_available
from tests.e2e.conftest import InProcess
from tests.reasoner.fake_llm import FakeLLM

pytestmark = pytest.mark.skipif(not packaged_available() or importlib.util.find_spec("skimage") is None,
                                reason="needs the cam extra and scikit-image (scripts/setup.sh --dev)")

CUP = {"hazard": "none", "criticality_level": "Low", "time_sensitivity": "Near Future", "feasibility": "Robot",
       "risk_score": 1, "message": "I see a cup of coffee on a table. Is everything all right here?",
       "rationale": "a cup of espresso on its saucer is no hazard"}
T_MAX_S = 8.0


def photo(name: str) -> bytes:
    spec = importlib.util.find_spec("skimage")
    assert spec is not None and spec.submodule_search_locations
    buf = io.BytesIO()
    Image.open(Path(next(iter(spec.submodule_search_locations))) / "data" / name).convert("RGB").save(buf, "JPEG")
    return buf.getvalue()


@pytest.fixture(scope="module")
def vlm_server() -> Iterator[FakeLLM]:
    server = FakeLLM()
    server.start()
    yield server
    server.stop()


Up = Callable[..., Any]


@pytest.fixture
def up(in_process: InProcess) -> Up:
    """up(**settings) → a client of the four services in this process, T_max 8 s, no LLM retries."""
    async def start(**overrides: Any) -> httpx.AsyncClient:
        _, client = await in_process(**{"t_max_s": T_MAX_S, "llm_max_retries": 0, **overrides})
        return client

    return start


async def test_an_uncaptioned_photo_is_decided_by_the_vlm_which_saw_the_frame_and_the_crop(
        up: Up, vlm_server: FakeLLM) -> None:
    vlm_server.reset("good")
    vlm_server.answer = dict(CUP)
    vlm_server.expect_images = 2
    client = await up(llm_base_url=vlm_server.base_url, llm_model="gemini-2.0-flash", llm_vision=True)
    started = time.perf_counter()
    r = await client.post("/v1/observations", params={"wait": "true"},
                          data={"robot_id": "r-vision", "zone": "hall-1", "location_type": "corridor",
                                "people_count": "0", "vulnerable_present": "false"},
                          files={"image": ("coffee.jpg", photo("coffee.png"), "image/jpeg")})
    elapsed = time.perf_counter() - started
    assert r.status_code == 200, r.text
    doc = r.json()
    decision = doc["decision"]
    assert doc["status"] == "decided" and decision["source"] == "vlm", vlm_server.problems
    assert decision["hazard"] == "none" and not decision["alarm"]
    assert decision["latency"]["llm_s"] is not None and decision["latency"]["total_s"] < T_MAX_S
    assert elapsed < T_MAX_S  # within the budget, not the T_max fallback
    # What the endpoint received: one request, the frame and the crop, checked by the server itself.
    assert vlm_server.problems == [] and len(vlm_server.requests) == 1
    frame, crop = vlm_server.inspections[0].images
    assert (frame.width, frame.height) == (600, 400)  # coffee.png is 600x400: within 768, kept at its size
    assert crop.width < 600 and crop.height <= 400  # where Grad-CAM points (the cup), with a margin
    data = vlm_server.inspections[0].scene
    assert data is not None and data["caption"] is None
    assert data["environment"] == {"location_type": "corridor", "zone": "hall-1", "people_count": 0,
                                   "vulnerable_present": False}
    assert "espresso" in (data["attention_summary"] or "")  # the Grad-CAM summary goes along
    # The document records which images were sent: sizes, never bytes.
    sent = [(i["role"], i["width"], i["height"], i["bytes"]) for i in doc["images_sent"]]
    assert sent == [("frame", 600, 400, frame.bytes), ("crop", crop.width, crop.height, crop.bytes)]
    assert decision["images_sent"] == doc["images_sent"]
    assert "decides on the images" in doc["scene"]["caption_error"]


async def test_a_dead_vision_endpoint_still_decides_at_once_from_the_hints(up: Up, tmp_path: Path) -> None:
    from tests.conftest import free_port

    client = await up(llm_base_url=f"http://127.0.0.1:{free_port()}/v1", llm_vision=True)
    r = await client.post("/v1/observations", params={"wait": "true"},
                          data={"robot_id": "r-vision", "zone": "hall-2", "location_type": "corridor",
                                "people_count": "0", "vulnerable_present": "false"},
                          files={"image": ("chelsea.jpg", photo("chelsea.png"), "image/jpeg")})
    assert r.status_code == 200, r.text
    decision = r.json()["decision"]
    assert decision["source"] == "baseline" and "LLM unavailable" in decision["rationale"]
    assert decision["latency"]["total_s"] < T_MAX_S  # the hints' answer, not the T_max fallback


async def test_vlm_mode_skips_blip_the_papers_5_s_path(up: Up, vlm_server: FakeLLM, tiny_models: Path) -> None:
    """The paper's Gemini configuration: a captioner is there, but in `vlm` mode BLIP is skipped for the
    frame (SAYSO_CAPTION_SKIP_FOR_VLM unset); the model reads the images alone."""
    vlm_server.reset("good")
    vlm_server.answer = dict(CUP)
    vlm_server.expect_images = 2
    client = await up(llm_base_url=vlm_server.base_url, reasoner="vlm", captioner=str(tiny_models / "captioner"))
    r = await client.post("/v1/observations", params={"wait": "true"},
                          data={"robot_id": "r-vision", "zone": "hall-3", "location_type": "corridor",
                                "people_count": "0", "vulnerable_present": "false"},
                          files={"image": ("coffee.jpg", photo("coffee.png"), "image/jpeg")})
    assert r.status_code == 200, r.text
    doc = r.json()
    assert doc["decision"]["source"] == "vlm" and vlm_server.problems == []
    assert doc["scene"]["caption"] is None and "SAYSO_CAPTION_SKIP_FOR_VLM" in doc["scene"]["caption_error"]
    assert doc["latency"]["caption_s"] is None  # the captioning stage did not run
    assert [i["role"] for i in doc["images_sent"]] == ["frame", "crop"]
