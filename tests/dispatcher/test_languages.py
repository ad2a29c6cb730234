"""A Spanish site (issue #16 item 6): the robot speaks Spanish with espeak-ng's Spanish voice, the mail
(a real aiosmtpd server) is in Spanish, and the CAP alert says `es-ES`; the T_max fallback speaks the
zone's language; an unknown language is refused with a sentence."""

from __future__ import annotations

import subprocess
import xml.etree.ElementTree as ET
from typing import Any

import pytest
import xmlschema
from pydantic import ValidationError

from services.dispatcher.cap import build_cap
from services.dispatcher.channels.speech import rate_wpm, volume
from shared.settings import Settings
from tests.dispatcher.conftest import DATA, Running, assessment, observation
from tests.dispatcher.harness import Robot, SmtpServer, until

NS = {"cap": "urn:oasis:names:tc:emergency:cap:1.2"}
SPANISH = "Salga de vestíbulo ahora por la salida segura más cercana. No use los ascensores."


def espeak(text: str, voice: str, tone: float) -> bytes:
    cmd = ["espeak-ng", "--stdin", "--stdout", "-v", voice, "-s", str(rate_wpm(tone)), "-a", str(volume(tone))]
    return subprocess.run(cmd, input=text.encode(), capture_output=True, check=True).stdout


def test_espeak_ng_has_the_four_voices() -> None:
    for code in ("en", "es", "fr", "de"):
        listed = subprocess.run(["espeak-ng", f"--voices={code}"], capture_output=True, text=True, check=True).stdout
        assert any(line.split()[1] == code for line in listed.splitlines()[1:]), listed


async def test_a_spanish_site_speaks_mails_and_caps_in_spanish(make_dispatcher: Any, settings: Settings,
                                                              robot: Robot, smtp: SmtpServer) -> None:
    running: Running = await make_dispatcher(settings.model_copy(update={"language": "es"}))
    event = assessment(hazard="fire_smoke", rho=9.5, zone="vestibulo", clock=running.clock, message=SPANISH)
    event.language = "es"
    d = await running.dispatcher.accept(event)
    assert d is not None and d.language == "es" and d.incident_id
    await running.sent()
    await until(lambda: len(robot.speech) == 1 and len(smtp.messages) >= 2, what="speech and mail")
    spoken = robot.speech[0]
    assert spoken.text == SPANISH + " Se está avisando al personal y a los servicios de emergencia."
    # the WAV is espeak-ng's Spanish voice reading it, not the English one
    assert spoken.wav == espeak(spoken.text, "es", spoken.tone) != espeak(spoken.text, "en", spoken.tone)
    mail = next(m for m in smtp.messages if "oncall" in str(m["To"]))
    assert str(mail["Subject"]) == "[Alto] fuego o humo en vestibulo — Sayso"
    assert str(mail["Content-Language"]) == "es-ES"
    body = mail.get_body(("plain",))
    assert body is not None
    text = body.get_content()
    assert text.startswith(SPANISH) and "Zona: vestibulo" in text and "Peligro: fuego o humo" in text
    assert "Criticidad: Alto" in text
    row = running.dispatcher.store.incident(d.incident_id)
    assert row is not None
    xml = build_cap(row.incident, d, sender="sayso@site")
    xmlschema.XMLSchema(str(DATA / "CAP-v1.2.xsd")).validate(xml)
    root = ET.fromstring(xml)
    assert root.findtext("cap:info/cap:language", namespaces=NS) == "es-ES"
    assert root.findtext("cap:info/cap:headline", namespaces=NS) == "[Alto] fuego o humo en vestibulo"
    assert root.findtext("cap:info/cap:description", namespaces=NS).startswith(SPANISH)  # type: ignore[union-attr]


async def test_the_fallback_speaks_the_zones_language(make_dispatcher: Any, settings: Settings,
                                                      robot: Robot) -> None:
    running: Running = await make_dispatcher(settings.model_copy(update={"zone_languages": "salle=fr"}))
    obs = observation(zone="salle")
    await running.dispatcher.on_observation(obs, f"sayso/{obs.robot_id}/observation")
    await running.drive(25, until=lambda: len(robot.speech) >= 1, what="the fallback's speech")
    assert robot.speech[0].text.startswith("Sayso n'a pas pu évaluer à temps")
    assert robot.speech[0].wav == espeak(robot.speech[0].text, "fr", robot.speech[0].tone)


@pytest.mark.parametrize(("setting", "value", "says"), [
    ("language", "it", "'it' is not a language Sayso speaks; choose one of en, es, fr, de"),
    ("zone_languages", "lobby=klingon", "'klingon' is not a language Sayso speaks"),
    ("zone_languages", "lobby", "is not ZONE=LANGUAGE"),
])
def test_an_unknown_language_is_refused_with_a_sentence(setting: str, value: str, says: str) -> None:
    with pytest.raises(ValidationError, match=says):
        Settings(**{setting: value})
