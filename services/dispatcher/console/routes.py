"""`/console`: the operator console, served by the dispatcher (and by `sayso up` on the same port).

Server-rendered pages (Jinja2), small plain JavaScript modules that refresh parts of a page when the
event stream says something changed, and HTML forms for every action (they work without script too).
Everything is served from this package: no external asset, so it works on a site that is offline.

Access (`session.py`): pages need the session cookie when SAYSO_API_TOKEN is set (else the login
page); actions are POSTs with a CSRF token, refused from other sites; SAYSO_CONSOLE_READONLY renders no
action and refuses every action POST (a wall screen).
"""

# No `from __future__ import annotations` here: FastAPI reads these dependencies' annotations at run time.

import hashlib
import logging
from collections.abc import Callable
from datetime import UTC, datetime, timedelta
from importlib import resources
from typing import Annotated, Any
from urllib.parse import quote, urlencode

from fastapi import APIRouter, Depends, Request, Response
from fastapi.responses import HTMLResponse, RedirectResponse
from jinja2 import Environment, PackageLoader, select_autoescape
from pydantic import ValidationError

from services.dispatcher import operator
from services.dispatcher.console import views
from services.dispatcher.console.session import LoginLocked, Session, Sessions, same_origin
from services.dispatcher.engine import Dispatcher
from services.dispatcher.routes_operator import image_response
from shared.contracts import (
    IncidentState,
    NoteRequest,
    OperatorAction,
    SilenceRequest,
    TestAlertRequest,
    known_hazards,
)
from shared.http import bounded, rate_limit
from shared.ids import InvalidId, check_id

log = logging.getLogger("sayso.console")

PREFIX = "/console"
STATIC = resources.files("services.dispatcher.console") / "static"
STATIC_FILES = {p.name: p.read_bytes() for p in STATIC.iterdir() if p.name.endswith((".css", ".js"))}
STATIC_TYPES = {".css": "text/css; charset=utf-8", ".js": "text/javascript; charset=utf-8"}
STATIC_VERSION = {name: hashlib.sha256(data).hexdigest()[:12] for name, data in STATIC_FILES.items()}

# Pages hold incident data: never cached, never framed, nothing loaded from anywhere else.
PAGE_HEADERS = {
    "Cache-Control": "no-store",
    "Content-Security-Policy": "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
                               "connect-src 'self'; form-action 'self'; frame-ancestors 'none'; base-uri 'none'",
    "X-Frame-Options": "DENY",
    "X-Content-Type-Options": "nosniff",
    "Referrer-Policy": "same-origin",
}
DONE = {  # what a redirect after an action says (a fixed set: nothing from the request is reflected)
    "ack": "Acknowledged.", "resolve": "Resolved.", "note": "Note added.", "silence": "Silence created.",
    "expire": "Silence expired.", "logout": "Logged out.",
}
DURATIONS = [("15 minutes", 15), ("1 hour", 60), ("4 hours", 240), ("8 hours", 480), ("24 hours", 1440)]

env = Environment(loader=PackageLoader("services.dispatcher.console", "templates"),
                  autoescape=select_autoescape(["html"]), trim_blocks=True, lstrip_blocks=True)


def _static_url(name: str) -> str:
    return f"{PREFIX}/static/{name}?v={STATIC_VERSION[name]}"


def _ago(value: datetime | None, now: datetime) -> str:
    if value is None:
        return "—"
    seconds = max(0.0, (now - value).total_seconds())
    for unit, size in (("d", 86400), ("h", 3600), ("min", 60)):
        if seconds >= size:
            return f"{seconds / size:.0f} {unit} ago"
    return f"{seconds:.0f} s ago"


def _utc(value: datetime | None) -> str:
    return value.astimezone(UTC).strftime("%Y-%m-%d %H:%M:%S UTC") if value else "—"


env.globals.update(static=_static_url, ago=_ago, utc=_utc, levels=views.LEVELS, states=list(IncidentState),
                   since_options=list(views.SINCE), durations=DURATIONS, quote=quote)


class NeedLogin(Exception):
    pass


def build_console_router(ready: Callable[[], Dispatcher]) -> APIRouter:
    # Pages and actions take a request slot and a rate-limit token like any route; the stream only the
    # rate limit (as GET /v1/events); static files neither (they hold no data).
    pages = APIRouter(prefix=PREFIX, include_in_schema=False, dependencies=[Depends(rate_limit), Depends(bounded)])
    stream = APIRouter(prefix=PREFIX, include_in_schema=False, dependencies=[Depends(rate_limit)])
    assets = APIRouter(prefix=PREFIX, include_in_schema=False)
    DispatcherDep = Annotated[Dispatcher, Depends(ready)]
    holder: dict[str, Sessions] = {}

    def sessions(d: Dispatcher) -> Sessions:
        if "s" not in holder:
            holder["s"] = Sessions(d.settings)
        return holder["s"]

    def render(request: Request, d: Dispatcher, template: str, session: Session | None, *, status: int = 200,
               **context: Any) -> HTMLResponse:
        now = d.clock.now()
        context.setdefault("nav", "silences" if template == "silences.html" else "incidents")
        html = env.get_template(template).render(
            request=request, session=session, readonly=d.settings.console_readonly, now=now,
            protected=sessions(d).protected, **context)
        response = HTMLResponse(html, status_code=status, headers=PAGE_HEADERS)
        if session is not None:
            sessions(d).keep_csrf_cookie(request, response, session)
        return response

    def login_page(request: Request, d: Dispatcher, *, status: int = 200, error: str | None = None,
                   next_path: str | None = None, headers: dict[str, str] | None = None) -> HTMLResponse:
        response = render(request, d, "login.html", None, status=status, error=error,
                          next_path=_safe_next(next_path or request.url.path), title="Log in")
        response.headers.update(headers or {})
        return response

    def gate(request: Request, d: Dispatcher) -> Session:
        session = sessions(d).current(request)
        if session is None:
            raise NeedLogin
        return session

    def needs_login(request: Request, d: Dispatcher) -> Response:
        """A page without a valid session: the login page (a GET is sent there to come back after)."""
        if request.method == "GET" and not request.url.path.endswith(("/rows", "/live", "/frame", "/overlay")):
            target = request.url.path + (f"?{request.url.query}" if request.url.query else "")
            return RedirectResponse(f"{PREFIX}/login?next={quote(target)}", status_code=303,
                                    headers={"Cache-Control": "no-store"})
        response = login_page(request, d, status=401, error="Your session has ended; log in again.")
        sessions(d).clear(response)
        return response

    async def action(request: Request, d: Dispatcher) -> tuple[Session, dict[str, str]]:
        """The session and form of an action POST, or NeedLogin / Refused (403) when it may not run."""
        session = gate(request, d)
        if d.settings.console_readonly:
            raise operator.Refused(403, "This console is read-only (SAYSO_CONSOLE_READONLY): it shows, it does "
                                        "not act. Use a console without that setting, or the API.")
        form = {k: v for k, v in (await request.form()).items() if isinstance(v, str)}
        if not same_origin(request) or not sessions(d).csrf_ok(session, form.get("csrf", "")):
            raise operator.Refused(403, "This form is out of date or came from another site (its CSRF token "
                                        "does not match this session). Reload the page and try again.")
        return session, form

    def refused_page(request: Request, d: Dispatcher, session: Session | None, exc: operator.Refused,
                     back: str) -> HTMLResponse:
        return render(request, d, "error.html", session, status=exc.status, message=exc.message, back=back,
                      title="Not done")

    # -- login -----------------------------------------------------------------------------------------

    @pages.get("/login")
    async def login_form(request: Request, d: DispatcherDep, next: str = PREFIX) -> Response:
        if not sessions(d).protected or sessions(d).current(request) is not None:
            return RedirectResponse(_safe_next(next), status_code=303)
        return login_page(request, d, next_path=next)

    @pages.post("/login")
    async def login(request: Request, d: DispatcherDep) -> Response:
        form = {k: v for k, v in (await request.form()).items() if isinstance(v, str)}
        next_path = _safe_next(form.get("next"))
        if not sessions(d).protected:
            return RedirectResponse(next_path, status_code=303)
        if not same_origin(request):
            return login_page(request, d, status=403, next_path=next_path,
                              error="That login came from another site; open this console directly.")
        try:
            cookie = sessions(d).login(request, form.get("token", ""))
        except LoginLocked as exc:
            return login_page(request, d, status=429, next_path=next_path,
                              headers={"Retry-After": str(exc.retry_after)},
                              error=f"Too many wrong tokens from this address; try again in {exc.retry_after} s.")
        if cookie is None:
            return login_page(request, d, status=401, next_path=next_path,
                              error="That token is wrong. Use the value of SAYSO_API_TOKEN.")
        response = RedirectResponse(next_path, status_code=303)
        sessions(d).set_session(request, response, cookie)
        return response

    @pages.post("/logout")
    async def logout(request: Request, d: DispatcherDep) -> Response:
        response = RedirectResponse(f"{PREFIX}/login" if sessions(d).protected else f"{PREFIX}?done=logout",
                                    status_code=303)
        sessions(d).clear(response)
        return response

    # -- the incident list ----------------------------------------------------------------------------

    def list_context(request: Request, d: Dispatcher) -> dict[str, Any]:
        filters = views.Filters.parse(dict(request.query_params))
        now = d.clock.now()
        since = filters.since_time(now)
        rows = d.store.list_incidents(robot_id=filters.robot_id, zone=filters.zone,
                                      state=filters.state.value if filters.state else None,
                                      criticality=filters.level.value if filters.level else None,
                                      since=since, until=None, limit=views.LIST_LIMIT)
        listed = views.list_rows(rows)
        return {"filters": filters, "rows": listed, "limit": views.LIST_LIMIT,
                "open_count": sum(1 for r in listed if r.open), "zones": d.store.zones()}

    @pages.get("")
    async def incident_list(request: Request, d: DispatcherDep) -> Response:
        try:
            session = gate(request, d)
        except NeedLogin:
            return needs_login(request, d)
        context = list_context(request, d)
        return render(request, d, "list.html", session, title="Incidents", done=DONE.get(request.query_params.get(
            "done", "")), **context)

    @pages.get("/rows")
    async def incident_rows(request: Request, d: DispatcherDep) -> Response:
        try:
            session = gate(request, d)
        except NeedLogin:
            return needs_login(request, d)
        return render(request, d, "_rows.html", session, **list_context(request, d))

    # -- one incident ---------------------------------------------------------------------------------

    def incident_context(d: Dispatcher, incident_id: str, observation: str | None) -> dict[str, Any]:
        row = operator.incident(d, incident_id)
        deliveries = [r.delivery for r in d.store.deliveries(incident_id=incident_id)]
        pictures = operator.pictures(d, incident_id)
        observed = pictures.observations()
        chosen = observation if observation in observed else pictures.default()
        decision = views.selected_decision(pictures.decisions, chosen or observation)
        seen = d.store.observations([decision.decision.observation_id] if decision else [])
        scene = seen.get(decision.decision.observation_id) if decision else None
        count, folded = views.sightings(row.incident)
        return {
            "incident": row.incident, "last_seen_at": row.last_seen_at, "sightings": count, "folded": folded,
            "timeline": views.timeline(row.incident, deliveries, d.store.incident_attempts(incident_id)),
            "counts": views.delivery_counts(deliveries), "observed": observed, "chosen": chosen,
            "has_frame": chosen in pictures.frames, "has_overlay": chosen in pictures.overlays,
            "stored": decision, "scene": scene,
        }

    @pages.get("/incidents/{incident_id}")
    async def incident_page(request: Request, d: DispatcherDep, incident_id: str,
                            observation: str | None = None) -> Response:
        try:
            session = gate(request, d)
        except NeedLogin:
            return needs_login(request, d)
        try:
            context = incident_context(d, _id(incident_id, "incident_id"), observation)
        except operator.Refused as exc:
            return refused_page(request, d, session, exc, PREFIX)
        inc = context["incident"]
        return render(request, d, "incident.html", session, title=f"{inc.hazard} in {inc.zone}",
                      done=DONE.get(request.query_params.get("done", "")), back=_back(request),
                      hazards=sorted(known_hazards()), **context)

    @pages.get("/incidents/{incident_id}/live")
    async def incident_live(request: Request, d: DispatcherDep, incident_id: str,
                            observation: str | None = None) -> Response:
        try:
            session = gate(request, d)
            context = incident_context(d, _id(incident_id, "incident_id"), observation)
        except NeedLogin:
            return needs_login(request, d)
        except operator.Refused as exc:
            return refused_page(request, d, None, exc, PREFIX)
        return render(request, d, "_incident_live.html", session, **context)

    def picture(kind: operator.ImageKind) -> None:
        async def incident_picture(request: Request, d: DispatcherDep, incident_id: str,
                                   observation: str | None = None) -> Response:
            try:
                gate(request, d)
                oid = _id(observation, "observation") if observation else None
                return image_response(*operator.image(d, _id(incident_id, "incident_id"), kind, oid))
            except NeedLogin:
                return Response(status_code=401, headers={"Cache-Control": "no-store"})
            except operator.Refused as exc:
                return Response(exc.message, status_code=exc.status, media_type="text/plain; charset=utf-8")

        pages.add_api_route(f"/incidents/{{incident_id}}/{kind}", incident_picture, methods=["GET"],
                            name=f"console_{kind}")

    picture("frame")
    picture("overlay")

    # -- actions on an incident -----------------------------------------------------------------------

    def incident_action(name: str, do: Callable[[Dispatcher, str, dict[str, str]], object]) -> None:
        async def act(request: Request, d: DispatcherDep, incident_id: str) -> Response:
            back = f"{PREFIX}/incidents/{quote(incident_id)}"
            session: Session | None = None
            try:
                session, form = await action(request, d)
                do(d, _id(incident_id, "incident_id"), form)
            except NeedLogin:
                return needs_login(request, d)
            except operator.Refused as exc:
                return refused_page(request, d, session, exc, back)
            except ValidationError as exc:
                return refused_page(request, d, session, operator.Refused(400, _sentence(exc)), back)
            return RedirectResponse(f"{back}?done={name}", status_code=303)

        pages.add_api_route(f"/incidents/{{incident_id}}/{name}", act, methods=["POST"], name=f"console_{name}")

    def _author(form: dict[str, str]) -> str | None:
        return form.get("author", "").strip() or None

    incident_action("ack", lambda d, i, f: operator.acknowledge(
        d, i, OperatorAction(author=_author(f), comment=f.get("comment", "").strip())))
    incident_action("resolve", lambda d, i, f: operator.resolve(
        d, i, OperatorAction(author=_author(f), comment=f.get("comment", "").strip())))
    incident_action("note", lambda d, i, f: operator.add_note(
        d, i, NoteRequest(author=f.get("author", ""), comment=f.get("comment", ""))))

    # -- silences and tests ---------------------------------------------------------------------------

    def tools(request: Request, d: Dispatcher, session: Session, *, status: int = 200, **context: Any) -> Response:
        return render(request, d, "silences.html", session, status=status, title="Silences and tests",
                      silences=d.active_silences(), zones=d.store.zones(), hazards=sorted(known_hazards()),
                      done=DONE.get(request.query_params.get("done", "")), **context)

    @pages.get("/silences")
    async def silences_page(request: Request, d: DispatcherDep) -> Response:
        try:
            session = gate(request, d)
        except NeedLogin:
            return needs_login(request, d)
        return tools(request, d, session)

    @pages.post("/silences")
    async def create_silence(request: Request, d: DispatcherDep) -> Response:
        session: Session | None = None
        back = _safe_next(request.query_params.get("back"), f"{PREFIX}/silences")
        try:
            session, form = await action(request, d)
            operator.add_silence(d, _silence_request(form))
        except NeedLogin:
            return needs_login(request, d)
        except operator.Refused as exc:
            return refused_page(request, d, session, exc, back)
        except ValidationError as exc:
            return refused_page(request, d, session, operator.Refused(400, _sentence(exc)), back)
        sep = "&" if "?" in back else "?"
        return RedirectResponse(f"{back}{sep}done=silence", status_code=303)

    @pages.post("/silences/{silence_id}/expire")
    async def expire_silence(request: Request, d: DispatcherDep, silence_id: str) -> Response:
        session: Session | None = None
        back = f"{PREFIX}/silences"
        try:
            session, _ = await action(request, d)
            if not d.remove_silence(_id(silence_id, "silence_id")):
                raise operator.Refused(404, "That silence is no longer there (it expired or was removed).")
        except NeedLogin:
            return needs_login(request, d)
        except operator.Refused as exc:
            return refused_page(request, d, session, exc, back)
        return RedirectResponse(f"{back}?done=expire", status_code=303)

    @pages.post("/test-alert")
    async def test_alert(request: Request, d: DispatcherDep) -> Response:
        session: Session | None = None
        try:
            session, form = await action(request, d)
            result = await operator.send_test(d, TestAlertRequest(
                robot_id=form.get("robot_id", "").strip(), zone=form.get("zone", "").strip(),
                author=_author(form)))
        except NeedLogin:
            return needs_login(request, d)
        except operator.Refused as exc:
            return refused_page(request, d, session, exc, f"{PREFIX}/silences")
        except ValidationError as exc:
            return refused_page(request, d, session, operator.Refused(400, _sentence(exc)), f"{PREFIX}/silences")
        # Shown at once rather than redirected: the result is this request's, and sending again is a new test.
        return tools(request, d, session, test_result=result)

    # -- the event stream -----------------------------------------------------------------------------

    @stream.get("/events")
    async def events(request: Request, d: DispatcherDep) -> Response:
        """`GET /v1/events` for the console's session cookie (a browser's EventSource cannot send a bearer
        token): the same hub, the same ids and replay, with keepalives as `ping` events its script sees."""
        if sessions(d).current(request) is None:
            return Response("Log in first.", status_code=401, media_type="text/plain")
        subscriber = d.events.subscribe(request.headers.get("last-event-id"))
        if subscriber is None:
            return Response("Too many event streams are open (SAYSO_MAX_EVENT_STREAMS).", status_code=503,
                            headers={"Retry-After": "5"}, media_type="text/plain")
        return d.events.response(subscriber, ping=True)

    # -- static files ---------------------------------------------------------------------------------

    @assets.get("/static/{name}")
    async def static(name: str, v: str = "") -> Response:
        data = STATIC_FILES.get(name)
        if data is None:
            return Response("No such file.", status_code=404, media_type="text/plain")
        fresh = v == STATIC_VERSION[name]  # a versioned URL never changes content: cache it for good
        cache = "public, max-age=31536000, immutable" if fresh else "no-cache"
        return Response(data, media_type=STATIC_TYPES[name[name.rindex("."):]],
                        headers={"Cache-Control": cache, "X-Content-Type-Options": "nosniff"})

    outer = APIRouter()
    for part in (pages, stream, assets):
        outer.include_router(part)
    return outer


# -- helpers ----------------------------------------------------------------------------------------


def _id(value: str, name: str) -> str:
    try:
        return check_id(value, name)
    except InvalidId as exc:
        raise operator.Refused(400, f"{exc}.", name) from exc


def _safe_next(value: str | None, default: str = PREFIX) -> str:
    """Only a path of this console (never another site: `//host` or a scheme) may be a redirect target."""
    if not value or not value.startswith(PREFIX) or value.startswith("//") or "\\" in value or "://" in value:
        return default
    return value


def _back(request: Request) -> str:
    """The list with the filters the operator came from (kept in the incident page's links)."""
    keep = {k: v for k, v in request.query_params.items() if k in ("robot_id", "zone", "level", "state", "since")}
    return PREFIX + (f"?{urlencode(keep)}" if keep else "")


def _sentence(exc: ValidationError) -> str:
    parts = []
    for err in exc.errors():
        where = ".".join(str(x) for x in err.get("loc", ())) or "form"
        parts.append(f"{where}: {err.get('msg', 'invalid')}")
    return "; ".join(parts) + ". Nothing was changed."


def _silence_request(form: dict[str, str]) -> SilenceRequest:
    """The silence form: matchers (empty means any), and either minutes or an end time. The end time comes
    from a datetime-local field in the browser's time zone, whose offset the page's script adds
    (`tz_offset`, minutes west of UTC as JavaScript gives it); without script it is read as UTC."""
    matchers = {k: form.get(k, "").strip() or None for k in ("robot_id", "zone", "hazard")}
    comment = form.get("comment", "").strip()
    author = form.get("author", "").strip()
    if author:
        comment = f"{comment} ({author})" if comment else f"by {author}"
    until = form.get("until", "").strip()
    if until:
        try:
            local = datetime.fromisoformat(until)
        except ValueError:
            raise operator.Refused(400, f"until {until[:40]!r} is not a date and time.", "until") from None
        offset = form.get("tz_offset", "0").strip()
        minutes = int(offset) if offset.lstrip("-").isdigit() and abs(int(offset)) <= 14 * 60 else 0
        ends_at = local.replace(tzinfo=UTC) + timedelta(minutes=minutes) if local.tzinfo is None else local
        return SilenceRequest(**matchers, ends_at=ends_at, comment=comment[:500])
    duration = form.get("duration_min", "").strip()
    if not duration.isdigit() or not 0 < int(duration) <= 30 * 1440:
        raise operator.Refused(400, "Give how long the silence lasts (whole minutes, up to 30 days) or when it "
                                    "ends.", "duration_min")
    return SilenceRequest(**matchers, duration_s=int(duration) * 60.0, comment=comment[:500])
