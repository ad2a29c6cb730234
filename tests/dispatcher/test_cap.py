"""CAP 1.2: valid against the OASIS schema; τ → urgency, k → severity, φ → responseType, hazard →
category/event, ρ as a parameter, updates as msgType Update with references."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest
import xmlschema

from services.dispatcher.cap import build_cap
from shared.contracts import Channel, DeliveryStatus
from shared.policy import Feasibility, Level, TimeSensitivity
from tests.dispatcher.conftest import DATA, Running, assessment, medium
from tests.dispatcher.harness import Receiver, Robot, SmtpServer

NS = {"cap": "urn:oasis:names:tc:emergency:cap:1.2"}


@pytest.fixture(scope="module")
def schema() -> xmlschema.XMLSchema:
    return xmlschema.XMLSchema(str(DATA / "CAP-v1.2.xsd"))


def _field(root: ET.Element, path: str) -> str:
    el = root.find(path, NS)
    assert el is not None, path
    return el.text or ""


def _params(root: ET.Element) -> dict[str, str]:
    return {_field(p, "cap:valueName"): _field(p, "cap:value") for p in root.findall("cap:info/cap:parameter", NS)}


async def test_new_incident_is_an_alert_with_the_mapping(running: Running, robot: Robot,
                                                         schema: xmlschema.XMLSchema) -> None:
    d = await running.dispatcher.accept(assessment(hazard="fire_smoke", rho=9.5, clock=running.clock))
    assert d is not None and d.incident_id
    row = running.dispatcher.store.incident(d.incident_id)
    assert row is not None
    xml = build_cap(row.incident, d, sender="sayso@site")
    schema.validate(xml)
    root = ET.fromstring(xml)
    assert _field(root, "cap:msgType") == "Alert" and root.find("cap:references", NS) is None
    assert _field(root, "cap:info/cap:urgency") == "Immediate"
    assert _field(root, "cap:info/cap:severity") == "Severe"
    assert _field(root, "cap:info/cap:responseType") == "Execute"
    assert _field(root, "cap:info/cap:category") == "Fire"
    assert _field(root, "cap:info/cap:event") == "fire smoke"
    assert _params(root)["risk_score"] == "9.5"
    assert _field(root, "cap:info/cap:area/cap:areaDesc").startswith("zone corridor-2f")


@pytest.mark.parametrize(
    ("tau", "urgency", "phi", "response", "level", "rho", "severity"),
    [
        (TimeSensitivity.SOON, "Expected", Feasibility.POC, "Assess", Level.MEDIUM, 6.0, "Moderate"),
        (TimeSensitivity.NEAR_FUTURE, "Future", Feasibility.ROBOT, "Monitor", Level.LOW, 2.0, "Minor"),
    ],
)
async def test_mapping_of_the_other_values(running: Running, robot: Robot, schema: xmlschema.XMLSchema,
                                           tau: TimeSensitivity, urgency: str, phi: Feasibility, response: str,
                                           level: Level, rho: float, severity: str) -> None:
    d = await running.dispatcher.accept(assessment(hazard="trash", rho=rho, d=level, tau=tau, phi=phi,
                                                   clock=running.clock))
    assert d is not None and d.incident_id
    row = running.dispatcher.store.incident(d.incident_id)
    assert row is not None
    xml = build_cap(row.incident, d, sender="sayso@site")
    schema.validate(xml)
    root = ET.fromstring(xml)
    assert _field(root, "cap:info/cap:urgency") == urgency
    assert _field(root, "cap:info/cap:responseType") == response
    assert _field(root, "cap:info/cap:severity") == severity
    assert _field(root, "cap:info/cap:category") == "Env"


async def test_escalation_is_an_update_referencing_the_first(running: Running, robot: Robot,
                                                             schema: xmlschema.XMLSchema) -> None:
    first = await running.dispatcher.accept(medium(clock=running.clock))
    await running.advance(5)
    up = await running.dispatcher.accept(assessment(hazard="spill", clock=running.clock))
    assert first is not None and up is not None and up.incident_id == first.incident_id
    assert up.incident_id
    row = running.dispatcher.store.incident(up.incident_id)
    assert row is not None
    xml = build_cap(row.incident, up, sender="sayso@site")
    schema.validate(xml)
    root = ET.fromstring(xml)
    assert _field(root, "cap:msgType") == "Update"
    refs = _field(root, "cap:references").split()
    assert refs == [f"sayso@site,sayso-{up.incident_id}-0,2026-01-01T12:00:00+00:00"]
    assert _field(root, "cap:identifier") == f"sayso-{up.incident_id}-1"
    assert _field(root, "cap:info/cap:severity") == "Severe"


async def test_resolved_incident_is_all_clear(running: Running, robot: Robot, schema: xmlschema.XMLSchema) -> None:
    d = await running.dispatcher.accept(medium(clock=running.clock))
    await running.dispatcher.accept(assessment(hazard="none", rho=0.0, d=Level.LOW, tau=TimeSensitivity.NEAR_FUTURE,
                                               phi=Feasibility.ROBOT, clock=running.clock, message="Clear."))
    assert d is not None and d.incident_id
    row = running.dispatcher.store.incident(d.incident_id)
    assert row is not None
    xml = build_cap(row.incident, d, sender="sayso@site")
    schema.validate(xml)
    root = ET.fromstring(xml)
    assert _field(root, "cap:msgType") == "Update"
    assert _field(root, "cap:info/cap:responseType") == "AllClear"
    assert _field(root, "cap:info/cap:urgency") == "Past"


async def test_the_cap_post_and_the_cap_mail_are_two_deliveries(running: Running, robot: Robot,
                                                                coordination: Receiver, smtp: SmtpServer) -> None:
    """Finding 6: one CapNotifier posted and mailed, so each failed mail re-posted (16 duplicate POSTs in
    one outage) and an incident said `cap: dead_letter` although its POST had arrived. Now each is a
    delivery with its own key and status: the POST goes once while the mail server is down."""
    smtp.down()
    d = await running.dispatcher.accept(assessment(clock=running.clock))
    assert d is not None and d.incident_id
    await running.drive(30)  # half a minute of mail outage, several mail attempts
    rows = {r.delivery.channel: r for r in running.dispatcher.store.deliveries(incident_id=d.incident_id)}
    cap, mail = rows[Channel.CAP], rows[Channel.CAP_EMAIL]
    assert cap.delivery.status is DeliveryStatus.DELIVERED and cap.delivery.attempts == 1
    assert mail.delivery.status is DeliveryStatus.RETRYING and mail.delivery.attempts >= 3
    assert cap.delivery.idempotency_key.endswith(":cap") and mail.delivery.idempotency_key.endswith(":cap_email")
    posts = [r for r in coordination.requests if r.content_type.startswith("application/cap+xml")]
    assert len(posts) == 1 and posts[0].key == cap.delivery.idempotency_key
    smtp.up()
    await running.drive(60, lambda: any(m["To"] == "security@example.org" for m in smtp.messages),
                        what="the CAP mail once the server is back")
    (mailed,) = [m for m in smtp.messages if m["To"] == "security@example.org"]
    attached = [a for a in mailed.iter_attachments() if a.get_content_type() == "application/cap+xml"]
    assert len(attached) == 1 and attached[0].get_content().decode() == posts[0].body.decode()  # the same document
    assert len([r for r in coordination.requests if r.content_type.startswith("application/cap+xml")]) == 1
    doc = running.dispatcher.incident_document(running.dispatcher.store.incident(d.incident_id))  # type: ignore[arg-type]
    assert {x["channel"]: x["status"] for x in doc["deliveries"]}["cap"] == "delivered"
