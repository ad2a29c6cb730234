"""Honest messages (issue #11, item 6): a message names only what happens. "Staff have been
notified" only when a remote delivery was routed to a configured channel; with none configured the
decision's `suppressed` names each unrouted recipient with reason `not_configured`, and what is
spoken is the final message."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from services.dispatcher.fallback import UNKNOWN_MESSAGE, fallback_phrases
from services.dispatcher.stages.honesty import CLAIMS, MAX_MESSAGE, honest_message, strip_claims
from shared.contracts import Recipient, SuppressionReason
from shared.policy import Level
from shared.settings import Settings
from tests.dispatcher.conftest import Running, assessment, medium, observation
from tests.dispatcher.harness import Robot, until

# The phrasing families (the reasoner's templates of today, and what LLMs write), and what is left.
STRIPPED = [
    ("Warning: a sharp object in corridor 2f. Move away now and keep your distance. Security has been called.",
     "Warning: a sharp object in corridor 2f. Move away now and keep your distance."),
    ("Caution: a spill in kitchen. Please avoid the wet area and watch your step; cleaning staff have been notified.",
     "Caution: a spill in kitchen. Please avoid the wet area and watch your step."),
    ("Leave the area now and get to safety. Security and responders have been called.",
     "Leave the area now and get to safety."),
    ("Please stay calm and keep back; staff have been notified and are coming.", "Please stay calm and keep back."),
    ("Could this be collected when convenient? Maintenance will be informed.",
     "Could this be collected when convenient?"),
    ("Help is on the way. Stay where you are.", "Stay where you are."),
    ("Move away immediately, security has been notified!", "Move away immediately!"),
    ("Please keep clear and security has been called.", "Please keep clear."),
    ("I've alerted the security team. Please leave calmly.", "Please leave calmly."),
    ("Alerting staff now. Do not touch the bag.", "Do not touch the bag."),
    ("Emergency services are on their way; keep the exit clear.", "Keep the exit clear."),
    ("The fire brigade has been called — leave by the nearest exit.", "Leave by the nearest exit."),
    ("Responders have been alerted and will arrive soon. Leave now.", "Leave now."),
    ("Stay calm, security is on its way.", "Stay calm."),
    ("Staff will arrive shortly. Keep clear.", "Keep clear."),
    ("Security personnel have been dispatched to your location. Stay calm.", "Stay calm."),
    ("Please check it; staff have been notified.", "Please check it."),
    # "wait for responders" is only true when someone is told: out when no one is.
    ("Stay with them, do not move them, and wait for responders.", "Stay with them, do not move them."),
    ("Keep pressure on the wound until paramedics arrive.", "Keep pressure on the wound."),
    ("Please wait here for staff to arrive and do not touch it.", "Please do not touch it."),
]
KEPT = [  # no claim of notification in these: left as they are
    "A man is coming towards the door with a knife. Move away.",
    "Please let staff know if it is not.",
    "Is everything all right? I can call someone if you need help.",
    "Is the flame supervised? Please keep it away from anything that can burn.",
    "I noticed litter or waste in hall 3.",
]


@pytest.mark.parametrize(("message", "left"), STRIPPED)
def test_claims_of_notification_are_taken_out(message: str, left: str) -> None:
    assert strip_claims(message) == left


@pytest.mark.parametrize("message", KEPT)
def test_instructions_and_descriptions_stay(message: str) -> None:
    assert strip_claims(message) == message


def test_one_accurate_sentence_says_what_was_routed() -> None:
    msg = "Leave the area now. Security and responders have been called."
    assert honest_message(msg, remote=False, coordination=False, level=Level.HIGH) == "Leave the area now."
    assert honest_message(msg, remote=True, coordination=False, level=Level.HIGH) == \
        "Leave the area now. Staff are being notified."
    assert honest_message(msg, remote=False, coordination=True, level=Level.HIGH) == \
        "Leave the area now. Responders are being alerted."
    assert honest_message(msg, remote=True, coordination=True, level=Level.HIGH) == \
        "Leave the area now. Staff and responders are being notified."
    # Nothing instructive left: a plain instruction for the level, never an empty message.
    assert honest_message("Security has been notified.", remote=False, coordination=False, level=Level.HIGH) == \
        "Please move away from this area now."
    # "wait for responders" stays when someone is being told.
    assert honest_message("Stay with them and wait for responders.", remote=False, coordination=True,
                          level=Level.HIGH) == "Stay with them and wait for responders. Responders are being alerted."


@given(st.text(min_size=1, max_size=MAX_MESSAGE), st.booleans(), st.booleans(), st.sampled_from(list(Level)))
def test_the_final_message_is_valid_claim_free_and_stable(text: str, remote: bool, coordination: bool,
                                                          level: Level) -> None:
    out = honest_message(text, remote=remote, coordination=coordination, level=level)
    assert 1 <= len(out) <= MAX_MESSAGE and out.strip()
    body = strip_claims(out, waiting_is_claim=False)
    assert not any(p.search(body) for p in CLAIMS)  # only our own sentence claims anything
    assert honest_message(out, remote=remote, coordination=coordination, level=level) == out


@pytest.fixture
def nothing_remote(tmp_path: Path) -> Settings:
    """Only the robot's own channels: no SMTP, no webhook, no coordination endpoint."""
    return Settings(db_path=tmp_path / "d.db", tts="espeak-ng", t_max_s=20)


async def test_without_remote_channels_the_message_claims_nothing_and_says_why(
        make_dispatcher: Callable[..., Any], nothing_remote: Settings, robot: Robot) -> None:
    running: Running = await make_dispatcher(nothing_remote)
    d = await running.dispatcher.accept(assessment(
        clock=running.clock, message="Warning: a knife in corridor 2f. Move away now. Security has been called."))
    assert d is not None and d.criticality is Level.HIGH
    assert d.message == "Warning: a knife in corridor 2f. Move away now."
    unrouted = {s.recipient: s for s in d.suppressed if s.reason is SuppressionReason.NOT_CONFIGURED}
    assert set(unrouted) == {Recipient.REMOTE, Recipient.COORDINATION}
    assert "SAYSO_WEBHOOK_REMOTE_URL" in unrouted[Recipient.REMOTE].detail
    assert "SAYSO_COORDINATION_URL" in unrouted[Recipient.COORDINATION].detail
    assert d.incident_id
    row = running.dispatcher.store.incident(d.incident_id)
    assert row is not None and {s.reason for s in row.incident.suppressed} == {SuppressionReason.NOT_CONFIGURED}
    assert row.incident.history[0].message == d.message
    # Spoken and shown is the final message.
    await until(lambda: bool(robot.speech and robot.visual), what="nearby alerts")
    assert robot.speech[0].text == d.message and robot.visual[0].text == d.message
    stored = running.dispatcher.store.latest_decision(d.incident_id)
    assert stored is not None and stored[1].message == d.message and stored[1].suppressed == d.suppressed


async def test_with_a_webhook_only_staff_are_named(make_dispatcher: Callable[..., Any], nothing_remote: Settings,
                                                   robot: Robot) -> None:
    s = nothing_remote.model_copy(update={"webhook_remote_url": "http://127.0.0.1:9/hook"})
    running: Running = await make_dispatcher(s)
    d = await running.dispatcher.accept(medium(clock=running.clock, message="Caution: a spill. Staff have been told."))
    assert d is not None and d.message == "Caution: a spill. Staff are being notified."
    assert not d.suppressed  # Medium names nearby and remote: both are routed


async def test_a_silenced_remote_is_not_claimed(running: Running, robot: Robot) -> None:
    from datetime import timedelta

    from shared.contracts import Silence

    now = running.clock.now()
    running.dispatcher.add_silence(Silence(silence_id="s1", zone="corridor-2f", starts_at=now,
                                           ends_at=now + timedelta(hours=1), comment="drill"))
    d = await running.dispatcher.accept(medium(clock=running.clock, message="Keep back; staff have been notified."))
    assert d is not None and d.message == "Keep back."  # nothing went to staff: nothing said about them
    assert {s.reason for s in d.suppressed} == {SuppressionReason.SILENCED}


async def test_the_fallback_says_what_is_routed_and_is_spoken_from_the_cache(
        make_dispatcher: Callable[..., Any], nothing_remote: Settings, robot: Robot) -> None:
    running: Running = await make_dispatcher(nothing_remote)
    obs = observation()
    await running.dispatcher.on_observation(obs, "sayso/r1/observation")
    await running.advance(20)
    rows = running.dispatcher.store.deliveries(observation_id=obs.observation_id)
    found = running.dispatcher.store.decision(rows[0].decision_id)
    assert found is not None and found[0].message == UNKNOWN_MESSAGE  # Medium: remote is not configured
    # Every form of the pre-formulated alerts is synthesised ahead, so the fallback never waits for it.
    assert found[0].message in {text for text, _ in fallback_phrases()}
    assert honest_message(UNKNOWN_MESSAGE, remote=True, coordination=False, level=Level.MEDIUM) in \
        {text for text, _ in fallback_phrases()}
    await until(lambda: bool(robot.speech), what="fallback spoken")
    assert robot.speech[0].text == UNKNOWN_MESSAGE and robot.speech[0].wav.startswith(b"RIFF")
