"""On-call escalation chains (Alertmanager #2150: escalate to another receiver when nobody acknowledges),
per recipient group, from a YAML file (`SAYSO_ONCALL_FILE`):

    chains:
      remote:                     # starts when an announcement reaches this group...
        levels: [High]            # ...at one of these levels (default: High)
        steps:
          - after_s: 0            # seconds after the chain started, if still unacknowledged
            email: [duty-officer@example.org]
          - after_s: 300
            email: [deputy@example.org]
            webhook: [https://pager.example.org/hook]

A chain starts once per incident; each step is due `after_s` after the start and is sent only while the
incident is open and unacknowledged (an acknowledgement or a resolution stops it). Where the incident
is in its chain (`Incident.oncall`) is stored with the incident, so the sweeper finds due steps after a
restart; a step's deliveries are created in the same transaction that records the step, with keys of
their own (`...:oncall:<step>.<n>`), so no step is lost or sent twice.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Self

import httpx
from pydantic import Field, model_validator

from services.dispatcher.channels.base import Notifier
from services.dispatcher.channels.email import EmailNotifier
from services.dispatcher.channels.http import safe_url
from services.dispatcher.channels.webhook import WebhookNotifier
from services.dispatcher.config_files import ConfigError, FileModel, load
from shared.contracts import Channel, Recipient
from shared.policy import Level
from shared.settings import Settings

SETTING = "SAYSO_ONCALL_FILE"
Address = Annotated[str, Field(pattern=r"^[^@\s,]+@[^@\s,]+$", max_length=254)]
Url = Annotated[str, Field(pattern=r"^https?://[^\s]+$", max_length=500)]


class StepEntry(FileModel):
    after_s: Annotated[float, Field(ge=0, le=7 * 86400)]
    email: list[Address] = Field(default_factory=list)
    webhook: list[Url] = Field(default_factory=list)

    @model_validator(mode="after")
    def _someone(self) -> Self:
        if not self.email and not self.webhook:
            raise ValueError("a step needs at least one email address or webhook URL")
        return self


class ChainEntry(FileModel):
    levels: Annotated[list[Level], Field(min_length=1)] = Field(default_factory=lambda: [Level.HIGH])
    steps: Annotated[list[StepEntry], Field(min_length=1, max_length=20)]

    @model_validator(mode="after")
    def _in_order(self) -> Self:
        times = [s.after_s for s in self.steps]
        if times != sorted(times):
            raise ValueError(f"steps must come in order of after_s; got {times}")
        return self


class OncallFile(FileModel):
    chains: dict[Recipient, ChainEntry] = Field(default_factory=dict)


@dataclass(frozen=True)
class Target:
    channel: Channel
    target: str  # what the delivery records: the addresses, or the URL without secrets


@dataclass(frozen=True)
class Step:
    number: int  # 1-based
    after_s: float
    targets: tuple[Target, ...]


@dataclass(frozen=True)
class Chain:
    group: Recipient
    levels: frozenset[Level]
    steps: tuple[Step, ...]


@dataclass(frozen=True)
class Oncall:
    chains: dict[Recipient, Chain]
    notifiers: dict[tuple[Channel, str], Notifier]  # (channel, recorded target) → the integration

    def starting(self, level: Level, groups: set[Recipient]) -> list[Chain]:
        return [c for g, c in self.chains.items() if g in groups and level in c.levels]


def load_oncall(settings: Settings, http: httpx.AsyncClient | None) -> Oncall:
    """The chains and one notifier per step target; refuses a file this deployment cannot send."""
    if settings.oncall_file is None:
        return Oncall({}, {})
    where = f"{SETTING}={settings.oncall_file}"
    spec = load(settings.oncall_file, OncallFile, SETTING)
    chains: dict[Recipient, Chain] = {}
    notifiers: dict[tuple[Channel, str], Notifier] = {}
    urls: dict[str, str] = {}
    for group, entry in spec.chains.items():
        steps: list[Step] = []
        for n, step in enumerate(entry.steps, 1):
            targets: list[Target] = []
            if step.email:
                if not settings.smtp_host:
                    raise ConfigError(f"{where}: chains.{group.value}.steps.{n - 1} sends email but SAYSO_SMTP_HOST "
                                      "is not set; set it or take the email addresses out of the step")
                to = ", ".join(step.email)
                targets.append(Target(Channel.EMAIL, to))
                notifiers.setdefault((Channel.EMAIL, to), EmailNotifier(settings, to))
            for url in step.webhook:
                shown = safe_url(url)
                if urls.setdefault(shown, url) != url:
                    raise ConfigError(f"{where}: two webhook URLs differ only in credentials or query ({shown}); "
                                      "give each receiver its own path")
                targets.append(Target(Channel.WEBHOOK, shown))
                if http is not None:
                    notifiers.setdefault((Channel.WEBHOOK, shown), WebhookNotifier(
                        http, url, settings.delivery_timeout_s, secret=settings.webhook_secret))
            steps.append(Step(n, step.after_s, tuple(targets)))
        chains[group] = Chain(group, frozenset(entry.levels), tuple(steps))
    return Oncall(chains, notifiers)
