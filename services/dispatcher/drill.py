"""The console's "send test alert": the robot serving a zone says a test sentence on its speaker,
acknowledged end to end like any speech alert, so an operator can tell that people there would hear
Sayso. A test is not an incident: it goes around the reasoner, the policy and the outbox, is sent once
(not retried: a failed test is its result), and changes no alarm, light or navigation state.
"""

from __future__ import annotations

import logging
import time

from pydantic import BaseModel

from services.dispatcher.channels.base import NotifyError
from services.dispatcher.channels.speech import EspeakSynth, rate_wpm, volume
from shared.bus import Bus, BusNotConnected, MessageRejected, NotAcknowledged, Urgency
from shared.contracts import Character, SpeechAlert
from shared.ids import new_id
from shared.keys import Topic, key

log = logging.getLogger("sayso.dispatcher.drill")

TEST_TONE = 2.0  # an inquiry's calm voice: a test must not sound like an alarm


class TestAlertResult(BaseModel):
    """What `POST /v1/test-alerts` answers: whether the robot acknowledged the test, and how fast."""

    __test__ = False  # not a pytest test class, whatever its name

    robot_id: str
    zone: str
    channel: str = "speech"
    text: str
    delivered: bool
    seconds: float
    error: str | None = None


def drill_sentence(zone: str) -> str:
    return f"This is a test of the Sayso alert system in zone {zone.replace('-', ' ')}. No action is needed."


async def send_test_alert(bus: Bus, synth: EspeakSynth | None, robot_id: str, zone: str, *, deadline_s: float,
                          author: str | None = None) -> TestAlertResult:
    text = drill_sentence(zone)
    rate, amplitude = rate_wpm(TEST_TONE), volume(TEST_TONE)
    started = time.monotonic()
    wav, error = b"", None
    if synth is not None:
        try:
            wav = await synth.synth(text, rate=rate, amplitude=amplitude)
        except NotifyError as exc:  # as for any alert: sent as text when synthesis fails
            log.warning("test alert synthesis failed, sent as text: %s", exc)
    alert = SpeechAlert(observation_id=new_id(), robot_id=robot_id, zone=zone, text=text, character=Character.INQUIRY,
                        tone=TEST_TONE, rate_wpm=rate, volume=amplitude, wav=wav)
    try:
        await bus.deliver(key(robot_id, Topic.SPEECH), alert, urgency=Urgency.DATA, deadline_s=deadline_s)
    except MessageRejected as exc:
        error = f"robot {robot_id} rejected the test alert: {exc}"
    except (NotAcknowledged, BusNotConnected) as exc:
        error = f"robot {robot_id} did not acknowledge the test alert within {deadline_s:g} s: {exc}"
    seconds = round(time.monotonic() - started, 3)
    log.info("test alert%s to robot %s, zone %s: %s", f" by {author}" if author else "", robot_id, zone,
             f"acknowledged in {seconds:.3f} s" if error is None else error)
    return TestAlertResult(robot_id=robot_id, zone=zone, text=text, delivered=error is None, seconds=seconds,
                           error=error)
