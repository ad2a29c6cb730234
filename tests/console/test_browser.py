"""The console in a real browser (Debian's chromium, driven by Playwright, no browser download) against a
real `sayso up` with a token set: tiny models (a real Grad-CAM overlay), real HTTP, SQLite and espeak-ng.

A wrong token gets the login page; a High arrives and appears in the open list within 2 s without a
reload; the incident page shows the overlay and the timeline; an acknowledgement with a comment moves
it and the API shows the comment; a silence made on the page suppresses the next Low in its zone (the
API says why); the read-only console (a second server, `sayso serve dispatcher` on a copy of the
outbox) has no buttons, and says so when its server goes away. Screenshots go to
SAYSO_CONSOLE_SCREENSHOTS (docs/console.md shows them) or the test's temporary folder.
"""

from __future__ import annotations

import os
import shutil
import sqlite3
import subprocess
import sys
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import httpx
import pytest

from shared.procs import free_port, stop_process
from tests.conftest import REPO
from tests.e2e.conftest import tiny_models  # noqa: F401  (a fixture, by name)

pytestmark = pytest.mark.slow
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
TOKEN = "console-browser-token"
BEARER = {"Authorization": f"Bearer {TOKEN}"}
EXAMPLES = REPO / "services" / "demo_data"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]
DESKTOP = {"width": 1366, "height": 768}
PHONE = {"width": 390, "height": 844}

if not Path(CHROMIUM).exists():  # scripts/test.sh installs it; CI must never pass by skipping these
    if os.environ.get("CI"):
        raise RuntimeError("chromium is not installed: scripts/test.sh installs it with apt (as root)")
    pytest.skip("chromium is not installed (apt-get install chromium; scripts/test.sh does it as root)",
                allow_module_level=True)
sync_api = pytest.importorskip("playwright.sync_api")


@dataclass
class Server:
    base: str
    proc: subprocess.Popen[bytes]
    db: Path
    log: Path

    def tail(self) -> str:
        return self.log.read_text(errors="replace")[-3000:]


def _env(tmp: Path, **settings: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("SAYSO_")}
    env.update({"HF_HUB_OFFLINE": "1", "TRANSFORMERS_OFFLINE": "1", "SAYSO_LOG_LEVEL": "WARNING",
                "SAYSO_API_TOKEN": TOKEN, "SAYSO_DB_PATH": str(tmp / "sayso.db")})
    env.update({f"SAYSO_{k.upper()}": v for k, v in settings.items()})
    return env


def _start(args: list[str], env: dict[str, str], log: Path, db: Path, ready: Any) -> Server:
    port = free_port()
    with log.open("wb") as out:
        proc = subprocess.Popen([sys.executable, "-m", "services.cli", *args, "--host", "127.0.0.1", "--port",
                                 str(port)], cwd=REPO, env=env, stdout=out, stderr=subprocess.STDOUT)
    server = Server(f"http://127.0.0.1:{port}", proc, db, log)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        assert proc.poll() is None, server.tail()
        try:
            r = httpx.get(f"{server.base}/readyz", timeout=2)
            if r.status_code == 200 and ready(r.json()):
                return server
        except httpx.HTTPError:
            pass
        time.sleep(0.2)
    stop_process(proc)
    raise AssertionError(f"not ready: {server.tail()}")


@pytest.fixture(scope="module")
def up(tiny_models: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:  # noqa: F811
    tmp = tmp_path_factory.mktemp("console-up")
    env = _env(tmp, captioner=str(tiny_models / "captioner"), cam_model=str(tiny_models / "cam"))

    def models_loaded(ready: dict[str, Any]) -> bool:  # the overlay needs the CAM model
        return not [p for p in ready.get("degraded", []) if p["component"] in ("edge", "perception")]

    server = _start(["up"], env, tmp / "up.log", tmp / "sayso.db", models_loaded)
    yield server
    stop_process(server.proc)


@pytest.fixture(scope="module")
def shots(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = Path(os.environ.get("SAYSO_CONSOLE_SCREENSHOTS") or tmp_path_factory.mktemp("screenshots"))
    folder.mkdir(parents=True, exist_ok=True)
    return folder


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=ARGS)
        yield b
        b.close()


@pytest.fixture
def page(browser: Any) -> Iterator[Any]:
    # A fresh profile per test: no cookie or storage carried over (Playwright's context is one).
    context = browser.new_context(viewport=DESKTOP, user_agent=None)
    p = context.new_page()
    p.set_default_timeout(10_000)
    errors: list[str] = []
    p.on("pageerror", lambda e: errors.append(str(e)))
    yield p
    context.close()
    assert errors == [], errors  # no script error on any page


def submit(server: Server, image: str, *, robot: str, zone: str, location: str, caption: str,
           people: int = 0) -> str:
    data = {"robot_id": robot, "zone": zone, "location_type": location, "people_count": str(people),
            "caption": caption}
    r = httpx.post(f"{server.base}/v1/observations", data=data, headers=BEARER, timeout=10,
                   files={"image": (image, (EXAMPLES / image).read_bytes(), "image/jpeg")})
    assert r.status_code == 202, r.text
    observation_id: str = r.json()["observation_id"]
    return observation_id


def incidents(server: Server, **params: str) -> list[dict[str, Any]]:
    r = httpx.get(f"{server.base}/v1/incidents", params=params, headers=BEARER, timeout=5)
    assert r.status_code == 200, r.text
    found: list[dict[str, Any]] = r.json()["incidents"]
    return found


def wait_for(condition: Any, timeout: float = 15.0, what: str = "condition") -> Any:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}")


def log_in(page: Any, server: Server, token: str = TOKEN, path: str = "/console") -> None:
    page.goto(server.base + path)
    page.fill("#token", token)
    page.click("form button[type=submit]")


def test_a_wrong_token_gets_the_login_page_not_data(up: Server, page: Any, shots: Path) -> None:
    submit(up, "s5_trash.jpg", robot="robot-w", zone="hall-w", location="corridor", caption="a trash bag in a hallway")
    wait_for(lambda: incidents(up, zone="hall-w"), what="the incident")
    page.goto(up.base + "/console")
    assert "/console/login" in page.url and page.locator("#token").is_visible()
    log_in(page, up, token="wrong-token")
    assert page.locator(".error").inner_text().startswith("That token is wrong")
    assert page.locator("table.incidents").count() == 0 and "hall-w" not in page.content()
    page.screenshot(path=str(shots / "login.png"))


def test_a_high_appears_in_the_open_list_within_2_s_without_reload(up: Server, page: Any, shots: Path) -> None:
    log_in(page, up)
    page.wait_for_selector("#live[data-state=live]")
    page.evaluate("window.__sameDocument = true")
    started = time.monotonic()
    submit(up, "s1_knife_corridor.jpg", robot="robot-1", zone="corridor-2f", location="corridor", people=2,
           caption="a person holding a knife near other people")
    row = page.locator("tr[data-incident]", has_text="corridor-2f")
    row.wait_for(timeout=2_000)
    took = time.monotonic() - started
    print(f"console: the High was in the open list {took * 1000:.0f} ms after it was submitted")
    assert took < 2.0, took
    assert page.evaluate("window.__sameDocument") is True  # updated in place, not reloaded
    assert "High" in row.locator("td").first.inner_text() and "open" in row.inner_text()
    for image, robot, zone, location, caption in (
            ("s3_person_down.jpg", "robot-2", "corridor-1f", "corridor", "a person lying on the floor"),
            ("s2_knife_kitchen.jpg", "robot-1", "kitchen-1f", "kitchen", "a knife next to a cutting board with bread"),
            ("s4_toy_gun.jpg", "robot-2", "playroom", "playroom", "a toy gun on a shelf with stuffed animals")):
        submit(up, image, robot=robot, zone=zone, location=location, caption=caption, people=1)
    page.locator("tr[data-incident]", has_text="playroom").wait_for()
    first = page.locator("tbody tr").first.inner_text()
    assert "High" in first  # open and most critical first
    page.wait_for_timeout(3200)  # let the arrival highlight fade before the picture
    page.screenshot(path=str(shots / "list.png"))


def test_the_incident_page_shows_the_overlay_and_the_timeline(up: Server, page: Any, shots: Path) -> None:
    log_in(page, up)
    page.locator("tr[data-incident]", has_text="corridor-2f").locator("a.row-link").click()
    page.wait_for_selector(".timeline")
    overlay = page.locator("img[src*='/overlay']")
    overlay.wait_for()
    wait_for(lambda: page.evaluate("(img) => img.complete && img.naturalWidth", overlay.element_handle()),
             what="the overlay image loaded")
    assert page.evaluate("(img) => img.naturalWidth", page.locator("img[src*='/frame']").element_handle()) > 0
    entries = page.locator(".timeline li.entry")
    assert entries.count() >= 3
    text = page.locator(".timeline").inner_text()
    assert "New incident: High" in text and "speech to nearby" in text and "not_configured" in text
    assert "a person holding a knife near other people" in page.locator(".assessment").inner_text()
    page.screenshot(path=str(shots / "incident.png"), full_page=True)


def test_ack_with_a_comment_moves_it_and_the_api_shows_the_comment(up: Server, page: Any) -> None:
    log_in(page, up)
    page.locator("tr[data-incident]", has_text="corridor-1f").locator("a.row-link").click()
    page.get_by_text("Acknowledge", exact=True).first.click()
    page.fill("#ack-author", "Ana (security)")
    page.fill("#ack-comment", "On my way with the first-aid kit")
    page.locator("form[action$='/ack'] button[type=submit]").click()
    page.wait_for_selector(".flash")
    assert page.locator(".meta .state").inner_text() == "acknowledged"
    found = incidents(up, zone="corridor-1f")[0]
    assert found["state"] == "acknowledged"
    assert [(n["author"], n["comment"]) for n in found["notes"]] == [("Ana (security)",
                                                                      "On my way with the first-aid kit")]
    assert "On my way with the first-aid kit" in page.locator(".timeline").inner_text()
    page.goto(up.base + "/console?state=acknowledged")  # filters are in the URL: a shareable link
    assert page.locator("tr[data-incident]").count() == 1 and page.locator("#f-state").input_value() == "acknowledged"


def test_a_silence_made_on_the_page_suppresses_the_next_low_in_its_zone(up: Server, page: Any,
                                                                       shots: Path) -> None:
    log_in(page, up, path="/console/silences")
    page.fill("#s-zone", "lobby-s")
    page.fill("#s-duration", "30")
    page.fill("#s-author", "Ana")
    page.fill("#s-comment", "cleaning crew at work")
    page.get_by_role("button", name="Create silence").click()
    page.wait_for_selector(".flash")
    assert "lobby-s" in page.locator("table.silences").inner_text()
    page.screenshot(path=str(shots / "silences.png"), full_page=True)
    submit(up, "s5_trash.jpg", robot="robot-3", zone="lobby-s", location="corridor",
           caption="a trash bag and a mop in a hallway")
    found = wait_for(lambda: incidents(up, zone="lobby-s"), what="the Low's incident")[0]
    assert found["criticality"] == "Low"
    reasons = {s["reason"] for s in found["suppressed"]}
    assert reasons == {"silenced"} and all("cleaning crew at work" in s["detail"] for s in found["suppressed"])
    assert {d["channel"] for d in found["deliveries"]} <= {"nav"}  # nothing was said


def test_the_console_works_at_a_phone_width(up: Server, browser: Any, shots: Path) -> None:
    context = browser.new_context(viewport=PHONE, device_scale_factor=1, is_mobile=True, has_touch=True)
    try:
        page = context.new_page()
        log_in(page, up)
        page.wait_for_selector("#live[data-state=live]")
        width = page.evaluate("document.documentElement.scrollWidth")
        assert width <= PHONE["width"], f"the page scrolls sideways: {width}px"
        page.screenshot(path=str(shots / "list-phone.png"), full_page=True)
        page.locator("tr[data-incident]", has_text="corridor-2f").locator("a.row-link").click()
        page.wait_for_selector(".timeline")
        assert page.evaluate("document.documentElement.scrollWidth") <= PHONE["width"]
        page.screenshot(path=str(shots / "incident-phone.png"))
    finally:
        context.close()


def test_read_only_has_no_buttons_and_says_when_it_is_disconnected(up: Server, page: Any, shots: Path,
                                                                    tmp_path: Path) -> None:
    copy = tmp_path / "wall.db"
    with sqlite3.connect(up.db) as src, sqlite3.connect(copy) as dst:
        src.backup(dst)  # the wall screen's own server, on a copy of the outbox (safe beside WAL)
    env = _env(tmp_path, db_path=str(copy), console_readonly="true")
    wall = _start(["serve", "dispatcher"], env, tmp_path / "wall.log", copy, lambda ready: True)
    try:
        log_in(page, wall)
        page.wait_for_selector("#live[data-state=live]")
        assert page.locator(".readonly").inner_text() == "Read-only"
        assert page.locator("main form[method=post]").count() == 0
        assert page.locator("main button").all_inner_texts() == ["Filter"]  # a search, not an action
        page.locator("tr[data-incident]", has_text="corridor-2f").locator("a.row-link").click()
        page.wait_for_selector(".timeline")
        assert page.locator("main button, main form[method=post], .actions").count() == 0
        page.screenshot(path=str(shots / "incident-readonly.png"))
        stop_process(wall.proc)
        page.wait_for_selector("#live[data-state=down]", timeout=10_000)
        assert "Disconnected" in page.locator("#live").inner_text()
        page.screenshot(path=str(shots / "disconnected.png"))
    finally:
        stop_process(wall.proc)


def test_no_page_loads_anything_from_elsewhere(up: Server, browser: Any) -> None:
    context = browser.new_context(viewport=DESKTOP)
    requested: list[str] = []
    try:
        page = context.new_page()
        page.on("request", lambda r: requested.append(r.url))
        log_in(page, up)
        page.locator("a.row-link").first.click()
        page.wait_for_selector(".timeline")
        page.goto(up.base + "/console/silences")
        page.keyboard.press("Tab")  # the first stop is the skip link: the page is keyboard navigable
        assert page.evaluate("document.activeElement.className") == "skip"
    finally:
        context.close()
    outside = [u for u in requested if not u.startswith(up.base) and not u.startswith("data:")]
    assert outside == [] and requested

