"""On-call escalation chains on the virtual clock with a real SMTP server and real HTTP receivers: an
unacknowledged High walks its chain step by step, an ack stops it, the timeline shows each step, a
restart loses no step and sends none twice, and a bad chains file is refused at start."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from services.dispatcher.config_files import ConfigError
from services.dispatcher.engine import Dispatcher
from shared.bus import Bus
from shared.contracts import IncidentState
from shared.settings import Settings
from tests.dispatcher.conftest import Running, assessment, medium
from tests.dispatcher.harness import Receiver, Robot, SmtpServer


@pytest.fixture
def pager() -> Iterator[Receiver]:
    r = Receiver().start()
    yield r
    r.stop()


def chains(tmp_path: Path, pager: Receiver) -> Path:
    path = tmp_path / "oncall.yaml"
    path.write_text(f"""
chains:
  remote:
    levels: [High]
    steps:
      - after_s: 0
        email: [duty-officer@example.org]
      - after_s: 300
        email: [deputy@example.org]
        webhook: ["{pager.url}/page"]
      - after_s: 900
        email: [site-manager@example.org]
""")
    return path


def to(smtp: SmtpServer, address: str) -> list[Any]:
    return [m for m in smtp.messages if m["To"] == address]


@pytest.fixture
def oncall_settings(settings: Settings, tmp_path: Path, pager: Receiver) -> Settings:
    settings.oncall_file = chains(tmp_path, pager)
    settings.renotify_s = 3600  # the chain alone, no reminders in between
    return settings


async def test_an_unacknowledged_high_walks_two_steps_and_an_ack_stops_the_chain(
        make_dispatcher: Callable[..., Any], oncall_settings: Settings, robot: Robot, smtp: SmtpServer,
        pager: Receiver) -> None:
    running: Running = await make_dispatcher(oncall_settings)
    d = running.dispatcher
    medium_first = await d.accept(medium(clock=running.clock, zone="lobby"))
    high = await d.accept(assessment(clock=running.clock))
    assert medium_first and high and high.incident_id
    await running.drive(3, lambda: len(to(smtp, "duty-officer@example.org")) == 1, what="step 1")
    step1 = to(smtp, "duty-officer@example.org")[0]
    assert step1["Subject"] == "[High] [on-call step 1] sharp_object in corridor-2f — Sayso"
    assert not to(smtp, "deputy@example.org") and not pager.processed

    await running.drive(290, step_s=10)
    assert not to(smtp, "deputy@example.org")  # 4 min 50 s: not yet
    await running.drive(30, lambda: bool(pager.processed) and len(to(smtp, "deputy@example.org")) == 1,
                        step_s=5, what="step 2")
    page = pager.by_type("application/json")[0].json()
    assert page["kind"] == "oncall" and page["step"] == 2 and page["incident"]["incident_id"] == high.incident_id
    row = d.store.incident(high.incident_id)
    assert row is not None
    steps = [h.message for h in row.incident.history if h.message.startswith("on-call")]
    assert len(steps) == 2 and steps[0].startswith("on-call step 1 of 3 (remote)") and "duty-officer" in steps[0]
    assert steps[1].startswith("on-call step 2 of 3 (remote), unacknowledged for 30") and "deputy@" in steps[1]
    assert "/page" in steps[1]
    assert row.incident.oncall[0].steps_done == 2 and row.incident.oncall[0].next_step_at is not None

    d.acknowledge(row, "Ana", "on my way")
    await running.drive(1200, step_s=60)
    assert not to(smtp, "site-manager@example.org")  # the ack stopped the chain before step 3
    assert len(to(smtp, "deputy@example.org")) == 1 and len(pager.processed) == 1
    row = d.store.incident(high.incident_id)
    assert row is not None and row.incident.state is IncidentState.ACKNOWLEDGED
    assert row.incident.oncall[0].stopped == "acknowledged" and row.incident.oncall[0].next_step_at is None
    # A Medium starts no High chain.
    lobby = d.store.incident(medium_first.incident_id or "")
    assert lobby is not None and lobby.incident.oncall == []


async def test_a_restart_loses_no_step_and_sends_none_twice(
        make_dispatcher: Callable[..., Any], oncall_settings: Settings, robot: Robot, smtp: SmtpServer,
        pager: Receiver) -> None:
    first: Running = await make_dispatcher(oncall_settings)
    high = await first.dispatcher.accept(assessment(clock=first.clock))
    assert high is not None and high.incident_id
    await first.drive(3, lambda: len(to(smtp, "duty-officer@example.org")) == 1, what="step 1")
    await first.component.stop()
    await first.advance(600)  # down while step 2 came due
    second: Running = await make_dispatcher(oncall_settings)
    await second.drive(60, lambda: bool(pager.processed) and len(to(smtp, "deputy@example.org")) == 1,
                       step_s=5, what="step 2 after the restart")
    await second.drive(400, step_s=20)  # step 3 at 900 s
    assert len(to(smtp, "site-manager@example.org")) == 1
    await second.drive(600, step_s=60)
    assert len(to(smtp, "duty-officer@example.org")) == 1 and len(to(smtp, "deputy@example.org")) == 1
    assert len(to(smtp, "site-manager@example.org")) == 1 and len(pager.requests) == 1
    row = second.dispatcher.store.incident(high.incident_id)
    assert row is not None and row.incident.oncall[0].stopped == "finished"


@pytest.mark.parametrize(("text", "says"), [
    ("chains:\n  pagers: {steps: [{after_s: 0, email: [a@b.c]}]}\n", "chains.pagers"),
    ("chains:\n  remote: {steps: []}\n", "chains.remote.steps"),
    ("chains:\n  remote: {steps: [{after_s: 0}]}\n", "at least one email address or webhook URL"),
    ("chains:\n  remote: {steps: [{after_s: 60, email: [a@b.c]}, {after_s: 0, email: [d@e.f]}]}\n",
     "in order of after_s"),
    ("chains:\n  remote: {steps: [{after_s: 0, email: [not-an-address]}]}\n", "chains.remote.steps.0.email.0"),
    ("chains:\n  remote: {steps: [{after_s: 0, webhook: [ftp://x]}]}\n", "chains.remote.steps.0.webhook.0"),
])
async def test_a_bad_oncall_file_is_refused_at_start(settings: Settings, bus: Bus, tmp_path: Path, text: str,
                                                     says: str) -> None:
    settings.oncall_file = tmp_path / "oncall.yaml"
    settings.oncall_file.write_text(text)
    with pytest.raises(ConfigError) as caught:
        Dispatcher(settings, bus)
    assert says in str(caught.value) and "SAYSO_ONCALL_FILE" in str(caught.value)


async def test_a_chain_that_mails_without_a_mail_server_is_refused(settings: Settings, bus: Bus,
                                                                   tmp_path: Path) -> None:
    settings.oncall_file = tmp_path / "oncall.yaml"
    settings.oncall_file.write_text("chains:\n  remote: {steps: [{after_s: 0, email: [a@b.c]}]}\n")
    settings.smtp_host = None
    with pytest.raises(ConfigError, match="SAYSO_SMTP_HOST is not set"):
        Dispatcher(settings, bus)
