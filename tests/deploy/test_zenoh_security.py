"""The zenoh TLS + access-control templates of docs/operations.md work as documented, on zenoh 1.10.

Certificates come from deploy/zenoh/make-certs.sh; the router runs deploy/zenoh/router-tls-acl.json5 and
the clients deploy/zenoh/client-tls.json5 through Sayso's own `BusConfig(config_file=...)` (what
SAYSO_ZENOH_CONFIG_FILE does), only with the certificate paths and the port pointed at a temp dir.
All on 127.0.0.1, multicast scouting off.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from shared.bus import BusConfig, open_session
from tests.conftest import free_port

zenoh = pytest.importorskip("zenoh")

REPO = Path(__file__).resolve().parents[2]
ZENOH_DIR = REPO / "deploy/zenoh"
pytestmark = pytest.mark.skipif(shutil.which("openssl") is None, reason="openssl is needed to make certificates")


def render(template: str, replacements: dict[str, str], out: Path) -> Path:
    text = (ZENOH_DIR / template).read_text()
    for old, new in replacements.items():
        assert old in text, f"{template} no longer contains {old!r}; update this test"
        text = text.replace(old, new)
    out.write_text(text)
    return out


@pytest.fixture(scope="module")
def certs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("tls")
    done = subprocess.run(["bash", str(ZENOH_DIR / "make-certs.sh"), str(out), "localhost,127.0.0.1",
                           "robot-1", "robot-2"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    return out


@pytest.fixture(scope="module")
def router(certs: Path) -> Iterator[str]:
    port = free_port()
    config = render("router-tls-acl.json5", {"/etc/zenoh/tls/": f"{certs}/",
                                             "tls/0.0.0.0:7447": f"tls/127.0.0.1:{port}"},
                    certs / "router.json5")
    session = zenoh.open(zenoh.Config.from_file(str(config)))
    yield f"tls/localhost:{port}"
    session.close()


def client(certs: Path, identity: str, endpoint: str) -> Any:
    """A Sayso bus session with the client template and the certificates of `identity`."""
    folder = certs / "services" if identity == "sayso-services" else certs / "robots" / identity
    config = render("client-tls.json5", {"/etc/sayso/tls/": f"{folder}/"}, folder / "zenoh-client.json5")
    return open_session(BusConfig(mode="client", connect=[endpoint], config_file=str(config)))


class Inbox:
    """Keys of the samples a subscriber got, with a wait for the n-th (zenoh calls from its threads)."""

    def __init__(self) -> None:
        self.keys: list[str] = []
        self._changed = threading.Condition()

    def __call__(self, sample: Any) -> None:
        with self._changed:
            self.keys.append(str(sample.key_expr))
            self._changed.notify_all()

    def wait_for(self, count: int, timeout: float = 5.0) -> bool:
        with self._changed:
            return self._changed.wait_for(lambda: len(self.keys) >= count, timeout)


def test_certificates_are_issued_per_identity(certs: Path) -> None:
    for folder in (certs / "services", certs / "robots/robot-1", certs / "robots/robot-2"):
        assert {p.name for p in folder.iterdir()} >= {"ca.pem", "client.pem", "client-key.pem"}
        assert (folder / "client-key.pem").stat().st_mode & 0o077 == 0  # keys readable by the owner only
    assert (certs / ".gitignore").read_text().startswith("*")


def until_matched(entity: Any, timeout: float = 5.0) -> None:
    """Wait until zenoh has propagated a matching subscriber / queryable to this sender.

    Declarations travel asynchronously; a put sent before they arrive is dropped by design.
    """
    matched = threading.Event()

    def on_status(status: Any) -> None:
        if status.matching:
            matched.set()

    listener = entity.declare_matching_listener(on_status)
    try:
        if not entity.matching_status.matching:
            assert matched.wait(timeout), f"nothing matched {entity.key_expr} within {timeout}s"
    finally:
        listener.undeclare()


def test_a_robot_publishes_only_as_itself(certs: Path, router: str) -> None:
    services = client(certs, "sayso-services", router)
    robot = client(certs, "robot-1", router)
    try:
        inbox = Inbox()
        services.declare_subscriber("sayso/*/observation", inbox)
        own = robot.declare_publisher("sayso/robot-1/observation")
        spoofed = robot.declare_publisher("sayso/robot-2/observation")
        until_matched(own)
        spoofed.put(b"spoofed")
        own.put(b"own")  # same link, in order: had the spoofed one passed, it would be first
        assert inbox.wait_for(1)
        assert inbox.keys == ["sayso/robot-1/observation"]
    finally:
        robot.close()
        services.close()


def test_a_robot_receives_and_acknowledges_only_its_own_alerts(certs: Path, router: str) -> None:
    services = client(certs, "sayso-services", router)
    robot = client(certs, "robot-1", router)
    try:
        # The edge declares wildcard handlers (sayso/*/...); the ACL narrows what reaches them.
        inbox = Inbox()
        robot.declare_subscriber("sayso/*/decision", inbox)
        robot.declare_queryable("sayso/*/alert/speech", lambda q: q.reply(q.key_expr, b"ack"))
        acks = {}
        for rid in ("robot-1", "robot-2"):
            querier = services.declare_querier(f"sayso/{rid}/alert/speech", timeout=2.0)
            until_matched(querier)  # the router knows the wildcard queryable for both robots
            acks[rid] = [r.ok.payload.to_bytes() for r in querier.get() if r.ok]
            querier.undeclare()
        assert acks == {"robot-1": [b"ack"], "robot-2": []}
        theirs = services.declare_publisher("sayso/robot-2/decision")
        mine = services.declare_publisher("sayso/robot-1/decision")
        until_matched(mine)
        until_matched(theirs)
        theirs.put(b"not yours")
        mine.put(b"yours")
        mine.put(b"again")  # two of robot-1's, in order after robot-2's: had that one come through, it is first
        assert inbox.wait_for(2)
        assert inbox.keys == ["sayso/robot-1/decision", "sayso/robot-1/decision"]
    finally:
        robot.close()
        services.close()


def test_a_robot_learns_the_perception_replicas_and_hands_off_to_the_owner_only_as_itself(
        certs: Path, router: str) -> None:
    services = client(certs, "sayso-services", router)
    robot = client(certs, "robot-1", router)
    try:
        token = services.liveliness().declare_token("sayso/@replicas/perception/p1")
        services.declare_queryable("sayso/*/observation/replica/p1", lambda q: q.reply(q.key_expr, b"ack"))
        deadline = time.monotonic() + 5
        while True:  # the token propagates through the router
            members = [str(r.ok.key_expr) for r in robot.liveliness().get("sayso/@replicas/perception/*", timeout=1)
                       if r.ok]
            if members or time.monotonic() > deadline:
                break
        assert members == ["sayso/@replicas/perception/p1"]
        acks = {}
        for rid in ("robot-1", "robot-2"):
            querier = robot.declare_querier(f"sayso/{rid}/observation/replica/p1", timeout=2.0)
            if rid == "robot-1":
                until_matched(querier)
            acks[rid] = [r.ok.payload.to_bytes() for r in querier.get() if r.ok]
            querier.undeclare()
        assert acks == {"robot-1": [b"ack"], "robot-2": []}
        token.undeclare()
    finally:
        robot.close()
        services.close()


def test_a_client_without_a_certificate_is_refused(certs: Path, router: str) -> None:
    config = zenoh.Config()
    config.insert_json5("mode", '"client"')
    config.insert_json5("connect/endpoints", json.dumps([router]))
    config.insert_json5("connect/timeout_ms", "1000")
    config.insert_json5("scouting/multicast/enabled", "false")
    config.insert_json5("transport/link/tls/root_ca_certificate", json.dumps(str(certs / "ca.pem")))
    with pytest.raises(zenoh.ZError):
        zenoh.open(config)
