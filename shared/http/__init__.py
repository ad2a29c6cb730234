"""HTTP plumbing every service shares, by concern:

- `errors`: `ApiError`, the one error body (`ErrorBody`) and its OpenAPI responses, the 400/422 split;
- `bodies`: request bodies limited as they stream in (413);
- `auth`: the bearer token and the limit on failed authentications per address (401, 429);
- `limits`: the rate limit, the in-flight bound and criticality-aware admission (429, 503);
- `deps`: Annotated dependencies — settings, token, validated ids;
- `app`: components, readiness and the app factory.

Everything is importable from `shared.http` as before the split.
"""

from shared.http.app import AUTHENTICATED, GUARDED, STREAMING, Component, Problem, build_app
from shared.http.auth import SettingsDep, TokenDep, require_token, settings_of, token_required
from shared.http.bodies import BODY_LIMIT_SCOPE_KEY, BodyLimit, BodyLimitMiddleware, BodyTooLarge, limited_route
from shared.http.deps import check_captured_at, checked_id
from shared.http.errors import (
    ApiError,
    ErrorBody,
    error_body,
    error_responses,
    install_error_handlers,
    is_schema_error,
    validation_error,
)
from shared.http.limits import Admission, RateLimiter, TokenBuckets, admitted, bounded, client_address, rate_limit

__all__ = [
    "AUTHENTICATED",
    "BODY_LIMIT_SCOPE_KEY",
    "GUARDED",
    "STREAMING",
    "Admission",
    "ApiError",
    "BodyLimit",
    "BodyLimitMiddleware",
    "BodyTooLarge",
    "Component",
    "ErrorBody",
    "Problem",
    "RateLimiter",
    "SettingsDep",
    "TokenBuckets",
    "TokenDep",
    "admitted",
    "bounded",
    "build_app",
    "check_captured_at",
    "checked_id",
    "client_address",
    "error_body",
    "error_responses",
    "install_error_handlers",
    "is_schema_error",
    "limited_route",
    "rate_limit",
    "require_token",
    "settings_of",
    "token_required",
    "validation_error",
]
