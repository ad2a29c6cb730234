"""Which channels this deployment can use: one builder per channel, each with the sentence `/readyz`
shows when its settings are missing (Alertmanager builds its integrations from receiver configs the
same way). Adding a channel is one row in `BUILDERS`."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import httpx

from services.dispatcher.channels.base import Notifier
from services.dispatcher.channels.coordination import ApiNotifier, CapNotifier
from services.dispatcher.channels.email import EmailNotifier
from services.dispatcher.channels.robot import TOPICS, RobotNotifier
from services.dispatcher.channels.speech import EspeakSynth
from services.dispatcher.channels.webhook import WebhookNotifier
from services.dispatcher.clock import Clock
from shared.bus import Bus
from shared.contracts import Channel
from shared.settings import Settings


@dataclass(frozen=True)
class Deps:
    settings: Settings
    bus: Bus
    clock: Clock
    http: httpx.AsyncClient
    synth: EspeakSynth | None


@dataclass(frozen=True)
class Builder:
    channel: Channel
    missing: Callable[[Settings], str | None]  # why it cannot work with these settings, or None
    build: Callable[[Deps], Notifier]


Missing = Callable[[Settings], str | None]


def _robot(channel: Channel) -> Builder:
    def build(d: Deps) -> Notifier:
        return RobotNotifier(d.bus, channel, clock=d.clock, deadline_s=d.settings.delivery_timeout_s,
                             nav_avoid_s=d.settings.nav_avoid_s,
                             synth=d.synth if channel is Channel.SPEECH else None)

    return Builder(channel, lambda _s: None, build)


def _mail_missing(channel: Channel, to_setting: str, to: Callable[[Settings], str]) -> Missing:
    def missing(s: Settings) -> str | None:
        if not s.smtp_host:
            return f"{channel.value}: SAYSO_SMTP_HOST not set"
        if not to(s):
            return f"{channel.value}: {to_setting} not set"
        return None

    return missing


def _url_missing(channel: Channel, setting: str, url: Callable[[Settings], str | None]) -> Missing:
    return lambda s: None if url(s) else f"{channel.value}: {setting} not set"


def _webhook(d: Deps) -> Notifier:
    s = d.settings
    assert s.webhook_remote_url is not None
    return WebhookNotifier(d.http, s.webhook_remote_url, s.delivery_timeout_s, secret=s.webhook_secret)


def _api(d: Deps) -> Notifier:
    assert d.settings.coordination_url is not None
    return ApiNotifier(d.http, d.settings.coordination_url, d.settings.delivery_timeout_s)


def _cap(d: Deps) -> Notifier:
    assert d.settings.coordination_url is not None
    return CapNotifier(d.http, d.settings.coordination_url, d.settings.delivery_timeout_s)


BUILDERS: tuple[Builder, ...] = (
    *(_robot(channel) for channel in TOPICS),
    Builder(Channel.EMAIL, _mail_missing(Channel.EMAIL, "SAYSO_EMAIL_REMOTE_TO", lambda s: s.email_remote_to),
            lambda d: EmailNotifier(d.settings, d.settings.email_remote_to)),
    Builder(Channel.WEBHOOK, _url_missing(Channel.WEBHOOK, "SAYSO_WEBHOOK_REMOTE_URL", lambda s: s.webhook_remote_url),
            _webhook),
    Builder(Channel.API, _url_missing(Channel.API, "SAYSO_COORDINATION_URL", lambda s: s.coordination_url), _api),
    Builder(Channel.CAP, _url_missing(Channel.CAP, "SAYSO_COORDINATION_URL", lambda s: s.coordination_url), _cap),
    Builder(Channel.CAP_EMAIL,
            _mail_missing(Channel.CAP_EMAIL, "SAYSO_EMAIL_COORDINATION_TO", lambda s: s.email_coordination_to),
            lambda d: EmailNotifier(d.settings, d.settings.email_coordination_to, with_cap=True)),
)


def build_notifiers(deps: Deps) -> tuple[dict[Channel, Notifier], list[str]]:
    """The channels that can work with these settings, and a sentence for each one that cannot."""
    notifiers: dict[Channel, Notifier] = {}
    skipped: list[str] = []
    for builder in BUILDERS:
        why = builder.missing(deps.settings)
        if why is None:
            notifiers[builder.channel] = builder.build(deps)
        else:
            skipped.append(why)
    return notifiers, skipped


def build_synth(settings: Settings) -> tuple[EspeakSynth | None, list[str]]:
    if settings.tts != "espeak-ng":
        return None, []
    synth = EspeakSynth(settings.tts_voice)
    if not synth.available():
        return None, ["speech: espeak-ng is not installed; speech alerts carry text only (SAYSO_TTS=none)"]
    return synth, []
