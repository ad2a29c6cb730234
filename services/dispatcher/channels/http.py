"""One HTTP POST with an Idempotency-Key, and what its outcome means for the retry stage."""

from __future__ import annotations

from urllib.parse import urlsplit

import httpx

from services.dispatcher.channels.base import NotifyError


def safe_url(url: str) -> str:
    """scheme://host:port/path: what a delivery's target, its errors and the logs may show. User:password
    and the query string (`?token=...`) are secrets and stay out of documents and logs."""
    parts = urlsplit(url)
    host = parts.hostname or ""
    port = f":{parts.port}" if parts.port else ""
    return f"{parts.scheme}://{host}{port}{parts.path}"


async def post(
    client: httpx.AsyncClient, url: str, *, key: str, content: bytes, content_type: str, timeout_s: float,
    headers: dict[str, str] | None = None,
) -> None:
    try:
        resp = await client.post(
            url, content=content, timeout=timeout_s,
            headers={"Content-Type": content_type, "Idempotency-Key": key, "User-Agent": "sayso-dispatcher/1",
                     **(headers or {})},
        )
    except httpx.HTTPError as exc:
        detail = str(exc).replace(url, safe_url(url))
        raise NotifyError(f"{safe_url(url)} unreachable: {type(exc).__name__} {detail}", recoverable=True) from exc
    if resp.is_success:
        return
    # 408/425/429 and 5xx may pass on a later try; any other 4xx will not.
    recoverable = resp.status_code >= 500 or resp.status_code in (408, 425, 429)
    raise NotifyError(f"{safe_url(url)} answered {resp.status_code}: {resp.text[:200]}", recoverable=recoverable)
