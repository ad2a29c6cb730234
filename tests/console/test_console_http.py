"""The console over HTTP against the real app and dispatcher (real zenoh peer, robot, SMTP, receivers):
access (login page for a wrong token, the shared failed-auth limit, cookie flags), CSRF on every
action, read-only mode, the pictures behind the same auth, and what actions change in the API."""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any

import httpx
from pydantic import SecretStr

from services.dispatcher.console.session import SESSION_COOKIE
from shared.contracts import Context, Observation, SuppressionReason
from shared.keys import Topic
from tests.console.conftest import TOKEN
from tests.dispatcher.conftest import assessment, low, medium
from tests.dispatcher.harness import Robot

JPEG = bytes.fromhex("ffd8ffe000104a464946") + b"frame-bytes" * 20 + bytes.fromhex("ffd9")
OVERLAY = bytes.fromhex("ffd8ffe000104a464946") + b"overlay-bytes" * 20 + bytes.fromhex("ffd9")
BEARER = {"Authorization": f"Bearer {TOKEN}"}


def csrf_of(html: str) -> str:
    found = re.search(r'name="csrf" value="([^"]+)"', html)
    assert found, "the page has no CSRF field"
    return found.group(1)


async def login(client: httpx.AsyncClient, token: str = TOKEN) -> httpx.Response:
    return await client.post("/console/login", data={"token": token, "next": "/console"})


async def test_a_wrong_token_gets_the_login_page_and_no_data(make_console: Callable[..., Any]) -> None:
    running, c = await make_console(api_token=SecretStr(TOKEN))
    d = await running.dispatcher.accept(medium(hazard="spill", zone="lobby", clock=running.clock))
    assert d is not None and d.incident_id
    first = await c.get("/console")
    assert first.status_code == 303 and first.headers["location"] == "/console/login?next=/console"
    page = await c.get(first.headers["location"])
    assert page.status_code == 200 and 'name="token"' in page.text and "lobby" not in page.text
    wrong = await login(c, "not-the-token")
    assert wrong.status_code == 401 and "That token is wrong" in wrong.text and 'name="token"' in wrong.text
    assert SESSION_COOKIE not in wrong.headers.get("set-cookie", "")
    for path in ("/console", f"/console/incidents/{d.incident_id}", "/console/rows", "/console/silences",
                 f"/console/incidents/{d.incident_id}/live"):
        r = await c.get(path)
        assert "lobby" not in r.text and r.status_code in (303, 401), path
    assert (await c.get(f"/console/incidents/{d.incident_id}/frame")).status_code == 401
    assert (await c.get("/console/events")).status_code == 401
    c.cookies.set(SESSION_COOKIE, "1700000000.AAAAAAAAAAAAAAAAAAAAAAAA.forged", domain="console.test")
    assert (await c.get("/console")).status_code == 303  # a forged cookie is no session

    ok = await login(c)
    assert ok.status_code == 303 and ok.headers["location"] == "/console"
    cookie = ok.headers["set-cookie"]
    assert cookie.startswith(f"{SESSION_COOKIE}=") and "HttpOnly" in cookie and "SameSite=strict" in cookie
    assert "Path=/console" in cookie and "Max-Age" not in cookie and "expires" not in cookie.lower()
    c.cookies.set(SESSION_COOKIE, ok.cookies[SESSION_COOKIE], domain="console.test")
    listed = await c.get("/console")
    assert listed.status_code == 200 and "lobby" in listed.text and d.incident_id in listed.text
    assert "default-src 'none'" in listed.headers["content-security-policy"]
    assert listed.headers["cache-control"] == "no-store"


async def test_failed_logins_go_through_the_per_address_auth_limit(make_console: Callable[..., Any]) -> None:
    _, c = await make_console(api_token=SecretStr(TOKEN), auth_failures_burst=2, auth_failures_per_s=0.01)
    assert (await login(c, "guess-1")).status_code == 401
    assert (await login(c, "guess-2")).status_code == 401
    locked = await login(c, TOKEN)  # even the right token, while locked out: it is not even compared
    assert locked.status_code == 429 and locked.headers["retry-after"] and "Too many wrong tokens" in locked.text
    api = await c.get("/v1/incidents", headers=BEARER)  # the same bucket as the API's bearer failures
    assert api.status_code == 429


async def test_actions_need_the_session_csrf_token_and_change_nothing_without_it(
        make_console: Callable[..., Any]) -> None:
    running, c = await make_console(api_token=SecretStr(TOKEN))
    d = await running.dispatcher.accept(assessment(clock=running.clock))
    assert d is not None and d.incident_id
    c.cookies.set(SESSION_COOKIE, (await login(c)).cookies[SESSION_COOKIE], domain="console.test")
    page = await c.get(f"/console/incidents/{d.incident_id}")
    token = csrf_of(page.text)
    path = f"/console/incidents/{d.incident_id}/ack"
    form = {"author": "Ana", "comment": "on my way"}
    assert (await c.post(path, data=form)).status_code == 403
    assert (await c.post(path, data={**form, "csrf": token + "x"})).status_code == 403
    other_site = await c.post(path, data={**form, "csrf": token}, headers={"Origin": "https://evil.example"})
    assert other_site.status_code == 403 and "another site" in other_site.text
    doc = (await c.get(f"/v1/incidents/{d.incident_id}", headers=BEARER)).json()
    assert doc["state"] == "open" and doc["notes"] == []  # refused requests changed nothing

    done = await c.post(path, data={**form, "csrf": token}, headers={"Origin": "http://console.test"})
    assert done.status_code == 303 and done.headers["location"].endswith("?done=ack")
    doc = (await c.get(f"/v1/incidents/{d.incident_id}", headers=BEARER)).json()
    assert doc["state"] == "acknowledged"
    assert [(n["kind"], n["author"], n["comment"]) for n in doc["notes"]] == [("acknowledged", "Ana", "on my way")]
    bad = await c.post(f"/console/incidents/{d.incident_id}/note", data={"author": "", "comment": "x",
                                                                           "csrf": token})
    assert bad.status_code == 400 and "author" in bad.text


async def test_read_only_shows_no_action_and_refuses_every_action(make_console: Callable[..., Any]) -> None:
    running, c = await make_console(console_readonly=True)
    d = await running.dispatcher.accept(assessment(clock=running.clock))
    assert d is not None and d.incident_id
    page = await c.get(f"/console/incidents/{d.incident_id}")
    assert page.status_code == 200 and "Read-only" in page.text
    assert 'method="post"' not in page.text and "Acknowledge" not in page.text
    tools = await c.get("/console/silences")
    assert 'method="post"' not in tools.text and "Send test alert" not in tools.text
    token = page.cookies.get("sayso_csrf") or c.cookies.get("sayso_csrf")
    assert token  # the open console still sets its double-submit cookie
    r = await c.post(f"/console/incidents/{d.incident_id}/ack", data={"author": "A", "csrf": token})
    assert r.status_code == 403 and "read-only" in r.text
    assert (await c.get(f"/v1/incidents/{d.incident_id}")).json()["state"] == "open"


async def test_pictures_are_behind_the_same_auth(make_console: Callable[..., Any]) -> None:
    running, c = await make_console(api_token=SecretStr(TOKEN))
    dispatcher = running.dispatcher
    obs = Observation(robot_id="r1", context=Context(location_type="corridor", zone="corridor-2f"), image=JPEG)
    await dispatcher.on_observation(obs, "sayso/r1/observation")
    d = await dispatcher.accept(assessment(observation_id=obs.observation_id, overlay=OVERLAY, clock=running.clock))
    assert d is not None and d.incident_id
    api = f"/v1/incidents/{d.incident_id}"
    assert (await c.get(f"{api}/frame")).status_code == 401
    frame = await c.get(f"{api}/frame", headers=BEARER)
    assert frame.status_code == 200 and frame.content == JPEG and frame.headers["content-type"] == "image/jpeg"
    assert frame.headers["x-sayso-observation"] == obs.observation_id
    assert (await c.get(f"{api}/overlay", headers=BEARER)).content == OVERLAY
    missing = await c.get(f"{api}/frame", params={"observation_id": "someone-else"}, headers=BEARER)
    assert missing.status_code == 404 and missing.json()["field"] == "observation_id"

    console = f"/console/incidents/{d.incident_id}"
    assert (await c.get(f"{console}/overlay")).status_code == 401
    c.cookies.set(SESSION_COOKIE, (await login(c)).cookies[SESSION_COOKIE], domain="console.test")
    assert (await c.get(f"{console}/overlay", params={"observation": obs.observation_id})).content == OVERLAY
    page = await c.get(console)
    assert f"{console}/frame?observation={obs.observation_id}" in page.text
    assert f"{console}/overlay?observation={obs.observation_id}" in page.text


async def test_frames_are_kept_for_announcements_not_for_folded_repeats(make_console: Callable[..., Any]) -> None:
    running, _ = await make_console()
    dispatcher = running.dispatcher
    ids = []
    for _ in range(2):  # the second is a repeat inside the cooldown: folded, not announced
        obs = Observation(robot_id="r1", context=Context(location_type="corridor", zone="corridor-2f"), image=JPEG)
        await dispatcher.on_observation(obs, "sayso/r1/observation")
        event = medium(observation_id=obs.observation_id, clock=running.clock)
        event.caption, event.region_caption = f"a wet floor {len(ids)}", "a puddle"
        d = await dispatcher.accept(event)
        assert d is not None
        ids.append(obs.observation_id)
        await running.advance(5)
    seen = dispatcher.store.observations(ids)
    assert seen[ids[0]].has_frame and not seen[ids[1]].has_frame
    assert [(seen[i].caption, seen[i].region_caption) for i in ids] == [("a wet floor 0", "a puddle"),
                                                                         ("a wet floor 1", "a puddle")]


async def test_api_ack_resolve_and_notes_keep_author_and_comment(make_console: Callable[..., Any]) -> None:
    running, c = await make_console()
    d = await running.dispatcher.accept(assessment(clock=running.clock))
    assert d is not None and d.incident_id
    base = f"/v1/incidents/{d.incident_id}"
    plain = await c.post(f"{base}/ack")  # no body, as before: still an acknowledgement
    assert plain.status_code == 200 and plain.json()["notes"][0]["author"] is None
    note = await c.post(f"{base}/notes", json={"author": "Ben", "comment": "  guard at the door  "})
    assert note.status_code == 201 and note.json()["notes"][-1] == {
        **note.json()["notes"][-1], "kind": "note", "author": "Ben", "comment": "guard at the door"}
    for bad in ({"author": "Ben"}, {"author": "a\nb", "comment": "x"}, {"author": "Ben", "comment": "   "}):
        r = await c.post(f"{base}/notes", json=bad)
        assert r.status_code in (400, 422), bad
    assert (await c.post("/v1/incidents/nope/notes", json={"author": "B", "comment": "x"})).status_code == 404
    resolved = await c.post(f"{base}/resolve", json={"author": "Ben", "comment": "knife taken away"})
    body = resolved.json()
    assert resolved.status_code == 200 and body["state"] == "resolved"
    assert body["notes"][-1]["kind"] == "resolved" and body["notes"][-1]["comment"] == "knife taken away"
    assert body["history"][-1]["kind"] == "resolved" and "Ben" in body["history"][-1]["message"]
    again = await c.post(f"{base}/resolve")
    assert again.status_code == 200 and len(again.json()["notes"]) == len(body["notes"])  # a no-op
    assert (await c.post(f"{base}/ack")).status_code == 409


async def test_resolving_retires_what_is_still_waiting_but_not_the_zone_state(
        make_console: Callable[..., Any], robot: Robot) -> None:
    running, c = await make_console()
    robot.offline = True  # nothing reaches the robot: its deliveries stay waiting
    d = await running.dispatcher.accept(assessment(clock=running.clock))
    assert d is not None and d.incident_id
    await running.sent()
    await c.post(f"/v1/incidents/{d.incident_id}/resolve", json={"author": "Ana"})
    rows = {r.delivery.channel.value: r.delivery for r in running.dispatcher.store.deliveries(
        incident_id=d.incident_id)}
    assert rows["speech"].status.value == "dead_letter" and "resolved by Ana" in (rows["speech"].last_error or "")
    assert rows["alarm"].status.value in ("pending", "retrying")  # the robot's state is the robot's to clear


async def test_a_silence_made_in_the_console_suppresses_the_next_low_in_its_zone(
        make_console: Callable[..., Any]) -> None:
    running, c = await make_console()
    page = await c.get("/console/silences")
    token = csrf_of(page.text)
    made = await c.post("/console/silences", data={"zone": "lobby", "duration_min": "30", "comment": "drill",
                                                   "author": "Ana", "csrf": token})
    assert made.status_code == 303
    silences = (await c.get("/v1/silences")).json()["silences"]
    assert [(s["zone"], s["robot_id"], s["hazard"]) for s in silences] == [("lobby", None, None)]
    d = await running.dispatcher.accept(low(zone="lobby", clock=running.clock))
    assert d is not None and d.incident_id
    doc = (await c.get(f"/v1/incidents/{d.incident_id}")).json()
    assert {s["reason"] for s in doc["suppressed"]} == {SuppressionReason.SILENCED.value}
    assert all("drill" in s["detail"] for s in doc["suppressed"])
    no_matcher = await c.post("/console/silences", data={"duration_min": "30", "csrf": token})
    assert no_matcher.status_code == 400 and "matcher" in no_matcher.text
    expired = await c.post(f"/console/silences/{silences[0]['silence_id']}/expire", data={"csrf": token})
    assert expired.status_code == 303 and (await c.get("/v1/silences")).json() == {"silences": []}


async def test_a_test_alert_reaches_the_zones_robot_and_opens_no_incident(
        make_console: Callable[..., Any], robot: Robot) -> None:
    _, c = await make_console()
    r = await c.post("/v1/test-alerts", json={"robot_id": "r7", "zone": "lobby", "author": "Ana"})
    assert r.status_code == 200 and r.json()["delivered"] is True, r.text
    assert [s.text for s in robot.speech if s.robot_id == "r7"] == [r.json()["text"]]
    assert "test" in r.json()["text"] and robot.alarm == [] and robot.visual == []
    assert (await c.get("/v1/incidents")).json() == {"incidents": []}
    robot.offline_robots.add("r8")
    failed = await c.post("/v1/test-alerts", json={"robot_id": "r8", "zone": "lobby"})
    assert failed.status_code == 200 and failed.json()["delivered"] is False and "r8" in failed.json()["error"]
    page = await c.get("/console/silences")
    shown = await c.post("/console/test-alert", data={"robot_id": "r7", "zone": "lobby", "csrf": csrf_of(page.text)})
    assert shown.status_code == 200 and "acknowledged the test" in shown.text
    assert (await c.post("/v1/test-alerts", json={"robot_id": "a/b", "zone": "z"})).status_code == 400


async def test_the_list_puts_open_and_critical_first_and_filters_by_the_url(
        make_console: Callable[..., Any]) -> None:
    running, c = await make_console()
    disp = running.dispatcher
    low_one = await disp.accept(low(zone="hall", clock=running.clock))
    await running.advance(1)
    high_one = await disp.accept(assessment(zone="lobby", clock=running.clock))
    await running.advance(1)
    mid_one = await disp.accept(medium(zone="kitchen", robot="r2", clock=running.clock))
    assert low_one and high_one and mid_one
    await c.post(f"/v1/incidents/{mid_one.incident_id}/resolve")
    html = (await c.get("/console")).text
    order = [m for m in re.findall(r'data-incident="([0-9a-f]+)"', html)]
    assert order == [high_one.incident_id, low_one.incident_id, mid_one.incident_id]
    only_high = (await c.get("/console", params={"level": "High"})).text
    assert re.findall(r'data-incident="([0-9a-f]+)"', only_high) == [high_one.incident_id]
    assert 'href="/console/incidents/' + high_one.incident_id + '?level=High"' in only_high  # filters travel
    by_robot = (await c.get("/console/rows", params={"robot_id": "r2", "state": "resolved"})).text
    assert re.findall(r'data-incident="([0-9a-f]+)"', by_robot) == [mid_one.incident_id]
    bad = await c.get("/console", params={"level": "Severe", "zone": "a/b"})
    assert bad.status_code == 200 and "level &#39;Severe&#39; is not one of" in bad.text and "left out" in bad.text
    api = (await c.get("/v1/incidents", params={"criticality": "Low"})).json()["incidents"]
    assert [i["incident_id"] for i in api] == [low_one.incident_id]
    await running.advance(1)
    later = running.clock.now().isoformat()
    await running.advance(10)
    await disp.accept(low(zone="hall", clock=running.clock))  # folded into the Low, which is active again
    recent = (await c.get("/v1/incidents", params={"since": later})).json()["incidents"]
    assert [i["incident_id"] for i in recent] == [low_one.incident_id]
    assert (await c.get("/v1/incidents", params={"since": "2026-01-01T00:00:00"})).status_code == 400
    assert "1 folded" in (await c.get("/console")).text


async def test_the_incident_page_shows_the_assessment_and_every_kind_of_timeline_entry(
        make_console: Callable[..., Any], robot: Robot) -> None:
    running, c = await make_console()
    robot.offline_topics.add(Topic.ALARM)  # a broken alarm: its delivery is retried
    d = await running.dispatcher.accept(assessment(clock=running.clock, message="Move away from the knife now."))
    assert d is not None and d.incident_id
    await running.sent()
    await c.post(f"/v1/incidents/{d.incident_id}/ack", json={"author": "Ana", "comment": "seen it"})
    html = (await c.get(f"/console/incidents/{d.incident_id}")).text
    for text in ("Move away from the knife now.", "(High, Immediate, Help Needed)", "9 / 10", "llm",
                 "New incident: High", "speech to nearby: delivered", "alarm to nearby: retrying",
                 "attempt 1", "did not acknowledge", "Acknowledged", "seen it", "Ana", "webhook to remote"):
        assert text in html, text
