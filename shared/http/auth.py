"""The bearer token (SAYSO_API_TOKEN), and a limit on failed authentications per client address.

Every client shares the one token, so a guess costs nothing but time: each address may fail
SAYSO_AUTH_FAILURES_BURST times, then one more time every 1/SAYSO_AUTH_FAILURES_PER_S seconds.
Past that, its requests are answered 429 with Retry-After *before* the token is looked at, so a
right guess cannot be told from a wrong one while the address is locked out.
"""

from __future__ import annotations

import math
import secrets
from typing import Annotated

from fastapi import Depends, Request

from shared import metrics
from shared.http.errors import ApiError
from shared.http.limits import TokenBuckets, client_address
from shared.settings import Settings


async def settings_of(request: Request) -> Settings:
    settings: Settings = request.app.state.settings
    return settings


SettingsDep = Annotated[Settings, Depends(settings_of)]


def token_required(settings: Settings) -> bool:
    return settings.api_token is not None and bool(settings.api_token.get_secret_value())


async def require_token(request: Request, settings: SettingsDep) -> str | None:
    """When SAYSO_API_TOKEN is set, every guarded route needs `Authorization: Bearer <token>`."""
    expected = settings.api_token
    if expected is None or not token_required(settings):
        return None
    failures: TokenBuckets = request.app.state.auth_failures
    client = client_address(request)
    locked_for = failures.wait(client)
    if locked_for > 0:
        retry_after = max(1, math.ceil(locked_for))
        metrics.AUTH_FAILURES.labels(outcome="locked_out").inc()
        raise ApiError(429, f"Too many failed authentications from this address (SAYSO_AUTH_FAILURES_BURST, then "
                            f"SAYSO_AUTH_FAILURES_PER_S); retry in {retry_after} s with the right bearer token.",
                       headers={"Retry-After": str(retry_after)})
    header = request.headers.get("authorization", "")
    scheme, _, given = header.partition(" ")
    if scheme.lower() != "bearer" or not given:
        failures.take(client)
        metrics.AUTH_FAILURES.labels(outcome="missing").inc()
        raise ApiError(401, "This server needs a bearer token: send 'Authorization: Bearer <SAYSO_API_TOKEN>'.",
                       headers={"WWW-Authenticate": "Bearer"})
    if not secrets.compare_digest(given.strip().encode(), expected.get_secret_value().encode()):
        failures.take(client)
        metrics.AUTH_FAILURES.labels(outcome="wrong").inc()
        raise ApiError(401, "The bearer token is wrong; use the value of SAYSO_API_TOKEN.",
                       headers={"WWW-Authenticate": "Bearer"})
    return given


TokenDep = Annotated[str | None, Depends(require_token)]
