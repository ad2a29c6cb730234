"""Nearby channels, delivered to the robot over the bus and acknowledged by the edge:
speech (`alert/speech`), visual state (`alert/visual`), alarm (`alarm`) and navigation (`nav/hazard`)."""

from __future__ import annotations

import logging
from datetime import timedelta

from pydantic import BaseModel

from services.dispatcher.channels.base import NotifyContext, NotifyError, message_text
from services.dispatcher.channels.speech import EspeakSynth, rate_wpm, volume
from services.dispatcher.clock import Clock
from shared.bus import Bus, BusNotConnected, MessageRejected, NotAcknowledged, Urgency
from shared.contracts import (
    AlarmState,
    Channel,
    Decision,
    Delivery,
    Hazard,
    Language,
    NavHazard,
    SpeechAlert,
    VisualAlert,
)
from shared.keys import Topic, key
from shared.languages import INFO
from shared.policy import Level

TOPICS = {
    Channel.SPEECH: Topic.SPEECH,
    Channel.VISUAL: Topic.VISUAL,
    Channel.ALARM: Topic.ALARM,
    Channel.NAV: Topic.NAV_HAZARD,
}
log = logging.getLogger("sayso.dispatcher.robot")

LOOK = {  # criticality → (colour, pattern) of the robot's light
    Level.LOW: ("amber", "steady"),
    Level.MEDIUM: ("orange", "slow_blink"),
    Level.HIGH: ("red", "fast_blink"),
}


def voice_for(language: Language, synth: EspeakSynth | None) -> str | None:
    """The espeak-ng voice of a message's language; English keeps the configured one (SAYSO_TTS_VOICE
    may pick an accent, en-gb-scotland)."""
    if language == "en":
        return synth.voice if synth is not None else None
    return INFO[language].voice


class RobotNotifier:
    def __init__(
        self, bus: Bus, channel: Channel, *, clock: Clock, deadline_s: float, nav_avoid_s: float,
        synth: EspeakSynth | None,
    ) -> None:
        self.bus = bus
        self.channel = channel
        self.clock = clock
        self.deadline_s = deadline_s
        self.nav_avoid_s = nav_avoid_s
        self.synth = synth

    def target(self) -> str:
        return f"sayso/<robot>/{TOPICS[self.channel].value}"

    async def payload(self, decision: Decision, ctx: NotifyContext) -> BaseModel:
        clear = decision.hazard == Hazard.NONE
        if self.channel is Channel.SPEECH:
            text = message_text(decision, ctx)
            rate, amp = rate_wpm(decision.tone), volume(decision.tone)
            wav = await self._wav(text, rate, amp, voice_for(decision.language, self.synth))
            return SpeechAlert(
                observation_id=decision.observation_id, robot_id=decision.robot_id, zone=decision.zone,
                text=text, character=decision.character, tone=decision.tone, rate_wpm=rate, volume=amp, wav=wav,
            )
        if self.channel is Channel.VISUAL:
            color, pattern = ("green", "off") if clear else LOOK[decision.criticality]
            return VisualAlert(
                observation_id=decision.observation_id, robot_id=decision.robot_id, zone=decision.zone,
                criticality=decision.criticality, character=decision.character, color=color,
                pattern=pattern, text="" if clear else decision.message, active=not clear,
            )
        if self.channel is Channel.ALARM:
            on = decision.alarm and not clear
            reason = "zone reports no hazard" if clear else f"{decision.criticality.value} {decision.hazard}"
            return AlarmState(
                observation_id=decision.observation_id, robot_id=decision.robot_id, zone=decision.zone, on=on,
                criticality=None if clear else decision.criticality, reason=reason,
            )
        now = self.clock.now()
        return NavHazard(
            observation_id=decision.observation_id, robot_id=decision.robot_id, zone=decision.zone,
            hazard=decision.hazard, criticality=decision.criticality, active=not clear,
            avoid_until=now if clear else now + timedelta(seconds=self.nav_avoid_s),
        )

    async def _wav(self, text: str, rate: int, amplitude: int, voice: str | None = None) -> bytes:
        """The spoken message; when synthesis fails, the alert still goes, as text the robot can show
        or speak itself (a message nobody hears is worse than one without our audio)."""
        if self.synth is None:
            return b""
        try:
            return await self.synth.synth(text, rate=rate, amplitude=amplitude, voice=voice)
        except NotifyError as exc:
            log.warning("speech synthesis failed, sending the alert as text only: %s", exc)
            return b""

    async def notify(self, delivery: Delivery, decision: Decision, ctx: NotifyContext) -> None:
        message = await self.payload(decision, ctx)
        try:
            # `deliver`: a plain put too, so any Zenoh subscriber on the documented key sees it (a robot
            # stack, a dashboard), plus the acknowledged send that the edge's robot side answers.
            await self.bus.deliver(
                key(decision.robot_id, TOPICS[self.channel]), message,
                urgency=Urgency.for_level(decision.criticality), deadline_s=self.deadline_s,
            )
        except MessageRejected as exc:  # the robot cannot read this message: sending it again will not help
            raise NotifyError(f"robot {decision.robot_id} rejected the alert: {exc}", recoverable=False) from exc
        except (NotAcknowledged, BusNotConnected) as exc:  # offline, or its handler failing for now
            raise NotifyError(f"robot {decision.robot_id} did not acknowledge: {exc}", recoverable=True) from exc
