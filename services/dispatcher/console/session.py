"""Console access: with SAYSO_API_TOKEN set, the token is asked for once and a signed session cookie
stands for it (HttpOnly, SameSite=Strict, Path=/console); every action is a POST that carries a CSRF
token tied to that session.

The cookie is `<issued>.<nonce>.<mac>`, the MAC an HMAC-SHA256 keyed by the API token, so it needs no
server-side state: it holds across restarts and replicas, and changing SAYSO_API_TOKEN ends every
session. It lasts SAYSO_CONSOLE_SESSION_S (and the browser session). The CSRF token is another HMAC of
the session's nonce, so a page on another site can neither read it nor compute it.

Without a token the console is open, as the API is, but actions still need a CSRF token: a random
`sayso_csrf` cookie (SameSite=Strict, so another site's forged form arrives without it) whose value the
page's forms repeat (the double-submit pattern).

A wrong token at the login counts against the address exactly as a wrong bearer token does
(SAYSO_AUTH_FAILURES_BURST, then SAYSO_AUTH_FAILURES_PER_S; locked out: 429 before the token is read).
A forged or stale cookie is not counted: it is no guess at the token (an HMAC cannot be guessed), it is
only not a session, and it leads to the login page.
"""

from __future__ import annotations

import hashlib
import hmac
import math
import secrets
import time
from dataclasses import dataclass

from fastapi import Request, Response

from shared import metrics
from shared.http.auth import token_required
from shared.http.limits import TokenBuckets, client_address
from shared.settings import Settings

SESSION_COOKIE = "sayso_session"
CSRF_COOKIE = "sayso_csrf"
COOKIE_PATH = "/console"


@dataclass(frozen=True)
class Session:
    nonce: str
    csrf: str
    authenticated: bool  # False only where no token is configured (an open console)


class LoginLocked(Exception):
    def __init__(self, retry_after: int) -> None:
        super().__init__(f"locked out for {retry_after} s")
        self.retry_after = retry_after


class Sessions:
    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        self.protected = token_required(settings)
        secret = settings.api_token.get_secret_value() if settings.api_token is not None else ""
        self._key = hashlib.sha256(b"sayso-console-session-v1|" + secret.encode()).digest()

    def _mac(self, purpose: str, text: str) -> str:
        return hmac.new(self._key, f"{purpose}.{text}".encode(), hashlib.sha256).hexdigest()

    # -- reading ------------------------------------------------------------------------------------

    def current(self, request: Request) -> Session | None:
        """The session this request carries; None when a token is needed and no valid session came."""
        if not self.protected:
            nonce = request.cookies.get(CSRF_COOKIE, "")
            if not _is_nonce(nonce):  # a first visit: the page's response sets the cookie (keep_csrf_cookie)
                nonce = getattr(request.state, "console_nonce", None) or secrets.token_urlsafe(24)
                request.state.console_nonce = nonce
            return Session(nonce, nonce, authenticated=False)
        issued_text, _, rest = request.cookies.get(SESSION_COOKIE, "").partition(".")
        nonce, _, mac = rest.partition(".")
        if not (issued_text.isdigit() and _is_nonce(nonce) and mac):
            return None
        if not hmac.compare_digest(mac, self._mac("session", f"{issued_text}.{nonce}")):
            return None
        if time.time() - int(issued_text) > self.settings.console_session_s:
            return None
        return Session(nonce, self._mac("csrf", nonce)[:40], authenticated=True)

    def csrf_ok(self, session: Session, given: str) -> bool:
        return bool(given) and hmac.compare_digest(given.encode(), session.csrf.encode())

    # -- writing ------------------------------------------------------------------------------------

    def login(self, request: Request, token: str) -> str | None:
        """Check a token typed at the login page: the cookie value of a new session, or None when wrong.
        Raises LoginLocked while this address has failed too often (before the token is compared)."""
        failures: TokenBuckets = request.app.state.auth_failures
        client = client_address(request)
        locked_for = failures.wait(client)
        if locked_for > 0:
            metrics.AUTH_FAILURES.labels(outcome="locked_out").inc()
            raise LoginLocked(max(1, math.ceil(locked_for)))
        expected = self.settings.api_token.get_secret_value() if self.settings.api_token is not None else ""
        if not token or not secrets.compare_digest(token.strip().encode(), expected.encode()):
            failures.take(client)
            metrics.AUTH_FAILURES.labels(outcome="wrong" if token else "missing").inc()
            return None
        issued, nonce = str(int(time.time())), secrets.token_urlsafe(24)
        return f"{issued}.{nonce}.{self._mac('session', f'{issued}.{nonce}')}"

    def set_session(self, request: Request, response: Response, value: str) -> None:
        # No Max-Age: a browser-session cookie; the server ends it after SAYSO_CONSOLE_SESSION_S anyway.
        response.set_cookie(SESSION_COOKIE, value, path=COOKIE_PATH, httponly=True, samesite="strict",
                            secure=request.url.scheme == "https")

    def clear(self, response: Response) -> None:
        response.delete_cookie(SESSION_COOKIE, path=COOKIE_PATH, httponly=True, samesite="strict")

    def keep_csrf_cookie(self, request: Request, response: Response, session: Session) -> None:
        """Without a token: make sure the browser holds the double-submit cookie the page's forms repeat."""
        if not self.protected and request.cookies.get(CSRF_COOKIE) != session.nonce:
            response.set_cookie(CSRF_COOKIE, session.nonce, path=COOKIE_PATH, httponly=True, samesite="strict",
                                secure=request.url.scheme == "https")


def _is_nonce(value: str) -> bool:
    return 16 <= len(value) <= 64 and all(c.isalnum() or c in "-_" for c in value)


def same_origin(request: Request) -> bool:
    """A POST from a page of this server. Browsers say where a request comes from (Sec-Fetch-Site, Origin);
    a request that says another site is refused whatever it carries (the CSRF token is the main guard)."""
    site = request.headers.get("sec-fetch-site")
    if site is not None and site not in ("same-origin", "none"):
        return False
    origin = request.headers.get("origin")
    if origin is None or origin == "null":
        return origin is None
    return origin.split("://", 1)[-1] == request.headers.get("host", "")
