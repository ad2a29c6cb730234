"""An honest OpenAI-compatible chat server on loopback, standing in for a cloud LLM (the one thing
outside the product that tests cannot reach). Real HTTP (uvicorn in a thread), realistic answers,
and every misbehaviour a real endpoint shows: slow, 429, 500, fenced or truncated JSON, prose
around it, out-of-range or NaN scores, missing fields, silence, compliance with an injection.

A test sets `server.script` to a list of behaviours, consumed one per request (the last repeats).
"""

from __future__ import annotations

import asyncio
import json
import threading
import time
from typing import Any

import uvicorn
from fastapi import FastAPI, Request
from fastapi.responses import JSONResponse, Response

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
            behaviour = self._next()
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

    def stop(self) -> None:
        if self._loop is not None:
            self._loop.call_soon_threadsafe(self.release.set)
        if self._server is not None:
            self._server.should_exit = True
        if self._thread is not None:
            self._thread.join(10)
