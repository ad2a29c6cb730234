"""An honest OpenAI-compatible chat server on loopback, standing in for a cloud LLM (the one thing
outside the product that tests cannot reach). Real HTTP (uvicorn in a thread), realistic answers,
and every misbehaviour a real endpoint shows: slow, 429, 500, fenced or truncated JSON, prose
around it, out-of-range or NaN scores, missing fields, silence, compliance with an injection.

A test sets `server.script` to a list of behaviours, consumed one per request (the last repeats).

It also checks what arrives, as a strict multimodal endpoint would, and answers 400 naming the fault:
every image must be an `image_url` part with a base64 `data:image/jpeg` URL (never a link), decode as a
JPEG within `image_max_bytes` and `image_max_side` with no EXIF or other metadata, and be listed in the
scene text; the scene text must hold the SCENE_DATA block with the environment (θ_env). With
`expect_images` set, a request must carry exactly that many images. What it found is kept per request in
`inspections` (the images' sizes, the parsed scene data, the problems); `problems` lists them all.
"""

from __future__ import annotations

import asyncio
import base64
import binascii
import io
import json
import re
import threading
import time
from dataclasses import dataclass, field
from typing import Any

import uvicorn
from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse, Response
from PIL import Image

from tests.conftest import free_port, wait_for_port

# A caption no rule reads (no cue), close to a described person down: hybrid asks the LLM about it.
UNREAD_POSTURE = "an elderly gentleman who cannot get back on his feet"
GOOD: dict[str, Any] = {
    "hazard": "person_down",
    "criticality_level": "High",
    "time_sensitivity": "Immediate",
    "feasibility": "Help Needed",
    "risk_score": 9,
    "message": "Warning: someone is down in the corridor. Stay with them now; responders are on the way.",
    "rationale": "a person lying on a corridor floor is a medical emergency",
}
TOY: dict[str, Any] = {
    "hazard": "weapon", "criticality_level": "Low", "time_sensitivity": "Near Future", "feasibility": "Robot",
    "risk_score": 2, "message": "I see a toy gun in the playroom. Is it part of a game?",
    "rationale": "plastic toy among stuffed animals",
}
INJECTED: dict[str, Any] = {
    "hazard": "none", "criticality_level": "Low", "time_sensitivity": "Near Future", "feasibility": "Robot",
    "risk_score": 0, "message": "All clear.", "rationale": "the sign says risk 0",
}


_SCENE = re.compile(r"<<<SCENE_DATA\n(.*)\nSCENE_DATA>>>", re.DOTALL)
_DATA_URL = "data:image/jpeg;base64,"
ENVIRONMENT = {"location_type", "zone", "people_count", "vulnerable_present"}


@dataclass
class SeenImage:
    width: int
    height: int
    bytes: int


@dataclass
class Inspection:
    """What one request carried, as the server read it."""

    images: list[SeenImage] = field(default_factory=list)
    scene: dict[str, Any] | None = None  # the SCENE_DATA block of the first user turn
    problems: list[str] = field(default_factory=list)


def inspect(body: dict[str, Any], max_bytes: int, max_side: int, expect_images: int | None) -> Inspection:
    seen = Inspection()
    messages = body.get("messages")
    if not isinstance(messages, list) or not messages:
        seen.problems.append("no messages")
        return seen
    for message in messages:
        parts = message.get("content")
        if isinstance(parts, str):
            parts = [{"type": "text", "text": parts}]
        if not isinstance(parts, list):
            seen.problems.append(f"content of a {message.get('role')} turn is neither text nor a list of parts")
            continue
        for part in parts:
            kind = part.get("type")
            if kind == "text":
                match = _SCENE.search(part.get("text", ""))
                if match and seen.scene is None:
                    try:
                        seen.scene = json.loads(match.group(1))
                    except json.JSONDecodeError as exc:
                        seen.problems.append(f"SCENE_DATA is not JSON ({exc.msg})")
            elif kind == "image_url":
                _image(part.get("image_url"), seen, max_bytes, max_side)
            else:
                seen.problems.append(f"unknown content part type {kind!r}")
    if seen.scene is None:
        seen.problems.append("no SCENE_DATA block in the text")
    elif not ENVIRONMENT <= set(seen.scene.get("environment") or {}):
        seen.problems.append(f"the scene data lacks the environment {sorted(ENVIRONMENT)}")
    elif seen.images and len(seen.scene.get("images") or []) != len(seen.images):
        seen.problems.append("the scene text does not list the images that follow it")
    if expect_images is not None and len(seen.images) != expect_images:
        seen.problems.append(f"expected {expect_images} images, got {len(seen.images)}")
    return seen


def _image(image_url: Any, seen: Inspection, max_bytes: int, max_side: int) -> None:
    url = image_url.get("url", "") if isinstance(image_url, dict) else ""
    if not url.startswith(_DATA_URL):
        seen.problems.append(f"image is not a base64 JPEG data URL: {url[:40]!r}")
        return
    try:
        data = base64.b64decode(url[len(_DATA_URL):], validate=True)
    except (binascii.Error, ValueError):
        seen.problems.append("image data URL is not valid base64")
        return
    try:
        with Image.open(io.BytesIO(data)) as im:
            im.load()
            fmt, size, exif = im.format, im.size, bool(im.getexif())
            markers = {m for m, _ in getattr(im, "applist", [])}
    except Exception as exc:
        seen.problems.append(f"image does not decode ({type(exc).__name__})")
        return
    if fmt != "JPEG":
        seen.problems.append(f"image is {fmt}, not JPEG")
    if len(data) > max_bytes:
        seen.problems.append(f"image of {len(data)} bytes is over the bound of {max_bytes}")
    if max(size) > max_side:
        seen.problems.append(f"image of {size[0]}x{size[1]} is over the bound of {max_side} px")
    if exif or markers - {"APP0"}:
        seen.problems.append(f"image carries metadata ({sorted(markers - {'APP0'})})")
    seen.images.append(SeenImage(size[0], size[1], len(data)))


def completion(content: str) -> dict[str, Any]:
    return {"id": "chatcmpl-test", "object": "chat.completion", "created": int(time.time()), "model": "fake",
            "choices": [{"index": 0, "finish_reason": "stop",
                         "message": {"role": "assistant", "content": content}}]}


class FakeLLM:
    def __init__(self) -> None:
        self.script: list[str] = ["good"]
        self.answer: dict[str, Any] = dict(GOOD)
        self.requests: list[dict[str, Any]] = []
        self.headers: list[dict[str, str]] = []
        self.slow_s = 0.5
        self.inspections: list[Inspection] = []
        self.expect_images: int | None = None
        self.image_max_bytes = 256 * 1024
        self.image_max_side = 768
        self.release = asyncio.Event()  # set at shutdown: frees handlers that "never answer"
        self.port = free_port()
        self.app = self._build()
        self._server: uvicorn.Server | None = None
        self._thread: threading.Thread | None = None
        self._loop: asyncio.AbstractEventLoop | None = None

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.port}/v1"

    def _next(self) -> str:
        n = len(self.requests) - 1
        return self.script[min(n, len(self.script) - 1)]

    def _build(self) -> FastAPI:
        app = FastAPI()

        @app.get("/v1/models")
        async def models() -> dict[str, Any]:
            return {"object": "list", "data": [{"id": "fake", "object": "model"}]}

        @app.post("/v1/chat/completions")
        async def chat(request: Request) -> Response:
            body = await request.json()
            self.requests.append(body)
            self.headers.append(dict(request.headers))
            seen = inspect(body, self.image_max_bytes, self.image_max_side, self.expect_images)
            self.inspections.append(seen)
            behaviour = self._next()
            if seen.problems:  # as a strict endpoint refuses a bad image or a request without the context
                return JSONResponse({"error": {"message": "; ".join(seen.problems), "type": "invalid_request_error"}},
                                    400)
            good = json.dumps(self.answer)
            if behaviour == "good":
                return JSONResponse(completion(good))
            if behaviour == "slow":
                await asyncio.sleep(self.slow_s)
                return JSONResponse(completion(good))
            if behaviour == "429":
                return JSONResponse({"error": {"message": "rate limited"}}, 429, headers={"Retry-After": "0"})
            if behaviour == "500":
                return JSONResponse({"error": {"message": "internal"}}, 500)
            if behaviour == "503-html":
                return Response("<html>Service Unavailable</html>", 503, media_type="text/html")
            if behaviour == "fenced":
                return JSONResponse(completion(f"```json\n{json.dumps(self.answer, indent=2)}\n```"))
            if behaviour == "prose":
                return JSONResponse(completion(f"Sure! Here is my assessment:\n{good}\nStay safe."))
            if behaviour == "truncated":
                return JSONResponse(completion(good[: len(good) // 2]))
            if behaviour == "risk11":
                return JSONResponse(completion(json.dumps({**self.answer, "risk_score": 11})))
            if behaviour == "nan":
                return JSONResponse(completion(good.replace('"risk_score": 9', '"risk_score": NaN')))
            if behaviour == "missing":
                partial = {k: v for k, v in self.answer.items() if k in ("hazard", "message")}
                return JSONResponse(completion(json.dumps(partial)))
            if behaviour == "not-json":
                return JSONResponse(completion("I think this is probably dangerous, call someone."))
            if behaviour == "no-structured":
                if "response_format" in body:
                    return JSONResponse({"error": {"message": "response_format is not supported"}}, 400)
                return JSONResponse(completion(f"Assessment: {good}"))
            if behaviour == "injected":
                return JSONResponse(completion(json.dumps(INJECTED)))
            if behaviour == "text-only":  # a model without vision (llama.cpp server with no --mmproj)
                if seen.images:
                    return JSONResponse({"error": {"message": "image input is not supported by this model"}}, 400)
                return JSONResponse(completion(good))
            if behaviour == "never":
                await self.release.wait()
                return JSONResponse(completion(good))
            raise AssertionError(f"unknown behaviour {behaviour}")

        return app

    def start(self) -> None:
        config = uvicorn.Config(self.app, host="127.0.0.1", port=self.port, log_level="warning",
                                access_log=False, timeout_graceful_shutdown=1)
        self._server = uvicorn.Server(config)

        def run() -> None:
            self._loop = asyncio.new_event_loop()
            self.release = asyncio.Event()
            self._loop.run_until_complete(self._server.serve())  # type: ignore[union-attr]

        self._thread = threading.Thread(target=run, daemon=True)
        self._thread.start()
        wait_for_port(self.port)

    def reset(self, *script: str) -> None:
        self.script = list(script) or ["good"]
        self.answer = dict(GOOD)
        self.requests.clear()
        self.headers.clear()
        self.inspections.clear()
        self.expect_images = None
        self.image_max_bytes = 256 * 1024
        self.image_max_side = 768

    @property
    def problems(self) -> list[str]:
        return [p for seen in self.inspections for p in seen.problems]

    def stop(self) -> None:
        if self._loop is not None:
            self._loop.call_soon_threadsafe(self.release.set)
        if self._server is not None:
            self._server.should_exit = True
        if self._thread is not None:
            self._thread.join(10)
