"""An OpenAI-compatible `/v1/chat/completions` client for assessments (OpenAI, Gemini's compatible
endpoint, vLLM, Ollama, llama.cpp server), bounded by a deadline.

- Structured output: `response_format` with the Assessment's JSON schema; a server that rejects it
  (400 naming response_format) is asked again without it, and remembered, with tolerant parsing.
- Retries (tenacity): 429, 5xx and transport errors, exponential backoff with full jitter, honouring
  Retry-After, never sleeping past the deadline.
- One repair attempt: an unusable reply (malformed, truncated, NaN, risk 11, missing fields) is sent
  back with the validation error, once.
- The deadline is what is left of T_max: every request's timeout is cut to it, and the whole call
  runs under `asyncio.timeout`. Whatever happens, `assess` returns an Assessment or raises LLMError.
- Vision: `assess(scene, deadline, images)` sends the images (`vision.prepare`: bounded JPEGs) as
  `image_url` parts beside the same prompt, schema, repair, retries and deadline; a repair resends
  them. `sayso_llm_requests_total{mode}` says `vlm` for a call with images, `llm` for text only.
"""

from __future__ import annotations

import asyncio
import logging
import random
import time
from collections.abc import Sequence
from typing import Any
from urllib.parse import urlsplit

import httpx
from tenacity import AsyncRetrying, RetryCallState, retry_if_exception, stop_after_attempt

from services.reasoner.llm import prompt
from services.reasoner.llm.parsing import InvalidReply, parse_reply
from services.reasoner.llm.vision import ImagePart, prepare
from services.reasoner.scene import SceneInput
from shared import metrics
from shared.contracts import Assessment

log = logging.getLogger("sayso.reasoner.llm")


class LLMError(RuntimeError):
    """The LLM gave no valid assessment in time; the message says why (no secrets)."""


class RetryableStatus(Exception):
    def __init__(self, status: int, retry_after: float | None) -> None:
        super().__init__(f"HTTP {status}")
        self.status = status
        self.retry_after = retry_after


def _retryable(exc: BaseException) -> bool:
    return isinstance(exc, RetryableStatus | httpx.TransportError)


def _retry_after(response: httpx.Response) -> float | None:
    value = response.headers.get("retry-after")
    try:
        return max(0.0, float(value)) if value is not None else None
    except ValueError:
        return None


def safe_url(url: str) -> str:
    """scheme://host:port/path without credentials or query, for logs and /readyz."""
    parts = urlsplit(url)
    host = parts.hostname or ""
    port = f":{parts.port}" if parts.port else ""
    return f"{parts.scheme}://{host}{port}{parts.path}"


class LLMClient:
    def __init__(
        self,
        base_url: str,
        model: str,
        *,
        api_key: str | None = None,
        request_timeout_s: float = 15.0,
        max_retries: int = 3,
        structured: bool = True,
        backoff_s: float = 0.25,
        backoff_max_s: float = 4.0,
        transport: httpx.AsyncBaseTransport | None = None,
        image_max_side: int = 768,
        image_max_bytes: int = 256 * 1024,
    ) -> None:
        self.base_url = base_url.rstrip("/")
        self.model = model
        self.request_timeout_s = request_timeout_s
        self.max_retries = max_retries
        self.structured = structured
        self.backoff_s = backoff_s
        self.backoff_max_s = backoff_max_s
        self.image_max_side = image_max_side
        self.image_max_bytes = image_max_bytes
        headers = {"Authorization": f"Bearer {api_key}"} if api_key else {}
        self._http = httpx.AsyncClient(headers=headers, transport=transport)
        self.extra_body: dict[str, Any] = {}  # server-specific sampling options (the local llama.cpp server)
        self.last_error: str | None = None  # for /readyz
        self.last_ok_at: float | None = None

    @property
    def endpoint(self) -> str:
        return f"{self.base_url}/chat/completions"

    async def aclose(self) -> None:
        await self._http.aclose()

    # -- readiness ----------------------------------------------------------------------------------

    async def probe(self, timeout_s: float = 2.0) -> str | None:
        """GET /models: None when the server answers (any status below 500), else a sentence."""
        try:
            response = await self._http.get(f"{self.base_url}/models", timeout=timeout_s)
        except httpx.HTTPError as exc:
            self.last_error = f"LLM unreachable at {safe_url(self.base_url)} ({type(exc).__name__})"
            return self.last_error
        if response.status_code >= 500:
            self.last_error = f"LLM at {safe_url(self.base_url)} answers HTTP {response.status_code}"
            return self.last_error
        self.last_error = None
        return None

    # -- assessment ---------------------------------------------------------------------------------

    def images_for(self, scene: SceneInput) -> list[ImagePart]:
        """The scene's images as this client sends them: within its bound, frame first."""
        return prepare(scene.images, self.image_max_side, self.image_max_bytes)

    async def assess(self, scene: SceneInput, deadline_s: float, images: Sequence[ImagePart] = ()) -> Assessment:
        """An Assessment from the LLM within `deadline_s` seconds, or LLMError. With `images` (from
        `images_for`), a multimodal request: the same prompt and schema, with the images after the text."""
        mode = "vlm" if images else "llm"
        if deadline_s <= 0:
            self._count("no_budget", mode)
            raise LLMError("no time left in the T_max budget for the LLM")
        ends = time.monotonic() + deadline_s
        try:
            async with asyncio.timeout(deadline_s):
                result = await self._assess(scene, ends, images, mode)
        except TimeoutError as exc:
            self._count("timeout", mode)
            raise LLMError(f"the LLM did not answer within {deadline_s:.1f} s") from exc
        except LLMError:
            raise
        except (httpx.HTTPError, RetryableStatus) as exc:
            self._count("error", mode)
            raise LLMError(f"the LLM request failed ({type(exc).__name__}: {exc})") from exc
        self._count("ok", mode)
        self.last_ok_at, self.last_error = time.monotonic(), None
        return result

    def _count(self, outcome: str, mode: str) -> None:
        metrics.LLM_REQUESTS.labels(outcome=outcome, mode=mode).inc()

    async def _assess(self, scene: SceneInput, ends: float, images: Sequence[ImagePart], mode: str) -> Assessment:
        conversation = prompt.messages(scene, images)
        content = await self._complete(conversation, ends, mode)
        try:
            return parse_reply(content)
        except InvalidReply as first:
            self._count("invalid", mode)
            log.info("LLM reply unusable (%s); asking once for a repair", first)
            # The images stay in the conversation: the API is stateless, and the model must still see
            # what it is correcting its answer about.
            repair = [*conversation, {"role": "assistant", "content": (content or "")[:4000]},
                      {"role": "user", "content": prompt.REPAIR.format(error=str(first)[:500])}]
            content = await self._complete(repair, ends, mode)
            try:
                assessment = parse_reply(content)
            except InvalidReply as second:
                self._count("invalid", mode)
                raise LLMError(f"the LLM reply was unusable twice: {second}") from second
            self._count("repaired", mode)
            return assessment

    def _wait(self, state: RetryCallState, ends: float) -> float:
        """Full-jitter exponential backoff, at least Retry-After, never past the deadline."""
        cap = min(self.backoff_max_s, self.backoff_s * 2 ** (state.attempt_number - 1))
        wait = random.uniform(0, cap)
        exc = state.outcome.exception() if state.outcome else None
        if isinstance(exc, RetryableStatus) and exc.retry_after is not None:
            wait = max(wait, exc.retry_after)
        left = ends - time.monotonic()
        if wait >= left:
            raise LLMError(f"no time left to retry after {exc} (deadline in {max(left, 0):.1f} s)")
        return wait

    async def _complete(self, conversation: list[dict[str, Any]], ends: float, mode: str) -> str | None:
        retrying = AsyncRetrying(
            retry=retry_if_exception(_retryable),
            stop=stop_after_attempt(self.max_retries + 1),
            wait=lambda state: self._wait(state, ends),
            reraise=True,
        )
        async for attempt in retrying:
            with attempt:
                if attempt.retry_state.attempt_number > 1:
                    self._count("retry", mode)
                return await self._post(conversation, ends, mode)
        raise LLMError("unreachable")  # pragma: no cover - AsyncRetrying returns or raises

    def response_format(self) -> dict[str, Any]:
        return prompt.response_format()

    async def _post(self, conversation: list[dict[str, Any]], ends: float, mode: str) -> str | None:
        body: dict[str, Any] = {"model": self.model, "messages": conversation, "temperature": 0,
                                "max_tokens": prompt.MAX_TOKENS, **self.extra_body}
        if self.structured:
            body["response_format"] = self.response_format()
        timeout = max(0.05, min(self.request_timeout_s, ends - time.monotonic()))
        response = await self._http.post(self.endpoint, json=body, timeout=timeout)
        if response.status_code == 400 and self.structured and "response_format" in response.text:
            log.info("LLM server rejects response_format; using prompt-only JSON from now on")
            self.structured = False
            return await self._post(conversation, ends, mode)
        if response.status_code == 429 or response.status_code >= 500:
            raise RetryableStatus(response.status_code, _retry_after(response))
        if response.status_code >= 400:
            self._count("rejected", mode)
            hint = (" (a request with images: is the model multimodal? SAYSO_LLM_VISION needs one that reads "
                    "images, or set SAYSO_LLM_VISION_MODEL to one)") if mode == "vlm" else ""
            raise LLMError(f"the LLM rejected the request with HTTP {response.status_code}{hint}")
        try:
            data = response.json()
            content = data["choices"][0]["message"].get("content")
        except (ValueError, KeyError, IndexError, TypeError, AttributeError):
            raise InvalidReplyResponse("the response is not an OpenAI chat completion") from None
        return content if isinstance(content, str) else None


class InvalidReplyResponse(LLMError):
    pass
