"""Incidents in time on the virtual clock with real receivers: sightings remembered, a spill that stays
escalates Medium → High through the policy, worsening escalates, a hazard no longer seen resolves with
a "resolved" message to whoever was told (per recipient group), and a bad persistence file is refused."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from services.dispatcher.config_files import ConfigError
from services.dispatcher.engine import Dispatcher
from shared import policy
from shared.bus import Bus
from shared.contracts import AssessmentEvent, Channel, IncidentState, Level
from shared.settings import Settings
from tests.dispatcher.conftest import Running, assessment, medium
from tests.dispatcher.harness import Receiver, Robot, SmtpServer


def seen(running: Running, *, rho: float = 6.0, people: int = 3, vulnerable: bool = False,
         zone: str = "corridor-2f") -> AssessmentEvent:
    event = medium(clock=running.clock, rho=rho, zone=zone)
    context = event.context.model_copy(update={"people_count": people, "vulnerable_present": vulnerable})
    return event.model_copy(update={"context": context})


async def test_a_spill_seen_four_times_over_16_min_escalates_medium_to_high_with_the_reason(
        running: Running, robot: Robot, webhook: Receiver, coordination: Receiver, smtp: SmtpServer) -> None:
    d = running.dispatcher
    first = await d.accept(seen(running, people=2))
    assert first is not None and first.criticality is Level.MEDIUM and first.incident_id
    for people in (3, 2):  # 5 min 20 s apart: past the cooldown, so announced again, still Medium
        await running.advance(320)
        again = await d.accept(seen(running, people=people))
        assert again is not None and again.criticality is Level.MEDIUM and again.incident_id == first.incident_id
    await running.drive(2, lambda: len(webhook.processed) == 3, what="three Medium announcements")
    assert not coordination.processed  # Medium never reaches coordination

    await running.advance(320)  # 16 min after the first sighting: past the spill's 15 min window
    fourth = await d.accept(seen(running, people=2))
    assert fourth is not None and fourth.incident_id == first.incident_id
    assert fourth.criticality is Level.HIGH and fourth.rationale.startswith(
        "escalated: present for 16 min across 4 sightings")
    # Eq. 10-13 hold for the escalated decision: the policy's outcome for High at the same ρ.
    expected = policy.outcome_for(Level.HIGH, 6.0)
    assert (fourth.tone, fourth.character, fourth.alarm, fourth.recipients) == (
        expected.tone, expected.character, expected.alarm, expected.recipients)
    assert fourth.risk_score == 6.0  # ρ is what the reasoner said; only k moved, and only up
    # Delivered like any escalation: coordination joins, speech and webhook again.
    await running.drive(5, lambda: bool(coordination.processed) and len(webhook.processed) == 4,
                        what="the escalation delivered")
    assert robot.speech[-1].character.value == "urgent"

    row = d.store.incident(first.incident_id)
    assert row is not None
    inc = row.incident
    assert inc.criticality is Level.HIGH and inc.escalated_at == running.clock.now()
    assert inc.sighting_count == 4 and inc.first_seen_at is not None
    assert [(s.criticality, s.risk_score, s.people_count) for s in inc.sightings] == [
        (Level.MEDIUM, 6.0, 2), (Level.MEDIUM, 6.0, 3), (Level.MEDIUM, 6.0, 2), (Level.HIGH, 6.0, 2)]
    assert inc.history[-1].announced and inc.history[-1].criticality is Level.HIGH
    doc = d.incident_document(row)
    assert doc["sighting_count"] == 4 and len(doc["sightings"]) == 4

    # Seen again soon after: the incident is High already, nothing more to escalate; the frame's own
    # decision stands (Medium, folded by the cooldown) and is counted as a sighting.
    await running.advance(60)
    fifth = await d.accept(seen(running))
    assert fifth is not None and fifth.criticality is Level.MEDIUM and not fifth.rationale.startswith("escalated")
    row = d.store.incident(first.incident_id)
    assert row is not None and row.incident.criticality is Level.HIGH and row.incident.sighting_count == 5


async def test_worsening_escalates_at_once_rising_risk_more_people_vulnerable_arriving(
        running: Running, robot: Robot) -> None:
    d = running.dispatcher
    rising = [await d.accept(seen(running, rho=rho, zone="z-rho")) for rho in (5.2, 5.8, 6.5)]
    crowd = [await d.accept(seen(running, people=p, zone="z-people")) for p in (2, 3, 5)]
    frail = [await d.accept(seen(running, vulnerable=v, zone="z-vuln")) for v in (False, True)]
    flat = [await d.accept(seen(running, rho=rho, zone="z-flat")) for rho in (6.0, 5.5, 6.2)]
    assert all(x is not None for x in rising + crowd + frail + flat)
    assert [x.criticality for x in rising if x] == [Level.MEDIUM, Level.MEDIUM, Level.HIGH]
    assert rising[-1] and rising[-1].rationale.startswith("escalated: risk rising across 3 sightings (5.2 → 5.8 → 6.5)")
    assert [x.criticality for x in crowd if x] == [Level.MEDIUM, Level.MEDIUM, Level.HIGH]
    assert crowd[-1] and crowd[-1].rationale.startswith("escalated: more people nearby (2 → 5)")
    assert [x.criticality for x in frail if x] == [Level.MEDIUM, Level.HIGH]
    assert frail[-1] and frail[-1].rationale.startswith("escalated: vulnerable people now present")
    assert [x.criticality for x in flat if x] == [Level.MEDIUM] * 3  # not rising at every step: no escalation
    # Within the cooldown, yet announced: an escalation always goes out.
    row = d.store.incident(rising[-1].incident_id or "")
    assert row is not None and row.incident.history[-1].announced


def _rules(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "persistence.yaml"
    path.write_text(text)
    return path


async def test_not_seen_for_its_window_resolves_and_tells_whoever_was_told_per_group(
        make_dispatcher: Callable[..., Any], settings: Settings, tmp_path: Path, robot: Robot, webhook: Receiver,
        coordination: Receiver, smtp: SmtpServer) -> None:
    settings.persistence_file = _rules(tmp_path, """
hazards:
  sharp_object: {persist_s: null, resolve_after_s: 600}
resolved: {nearby: true, remote: true, coordination: false}
""")
    settings.renotify_s = 3600  # no reminders in between: what goes out after the High is "resolved" only
    running: Running = await make_dispatcher(settings)
    d = running.dispatcher
    high = await d.accept(assessment(clock=running.clock))
    assert high is not None and high.incident_id
    await running.drive(5, lambda: bool(coordination.processed) and len(webhook.processed) == 1
                        and len(smtp.messages) == 2 and len(robot.speech) == 1, what="the High delivered")
    await running.drive(540, step_s=60)
    row = d.store.incident(high.incident_id)
    assert row is not None and row.incident.state is IncidentState.OPEN  # 9 min: not yet
    await running.drive(90, lambda: len(webhook.processed) == 2, step_s=5, what="resolved")
    row = d.store.incident(high.incident_id)
    assert row is not None and row.incident.state is IncidentState.RESOLVED
    assert row.incident.history[-1].kind == "resolved" and "not seen for 10 min" in row.incident.history[-1].message
    await running.drive(5, lambda: len(robot.speech) == 2 and len(smtp.messages) == 3, what="resolved everywhere")
    told = webhook.by_type("application/json")[-1].json()
    assert told["kind"] == "resolved" and told["title"] == "[Resolved] sharp_object in corridor-2f — Sayso"
    assert robot.speech[-1].text.startswith("Resolved: the sharp object in zone corridor-2f — not seen for 10 min")
    mail = smtp.messages[-1]
    assert mail["Subject"] == "[Resolved] sharp_object in corridor-2f — Sayso" and mail["To"] == "oncall@example.org"
    assert len(coordination.processed) == 2  # the API call and the CAP POST of the High; no "resolved" there
    kinds = {(r.delivery.channel, r.note.value) for r in d.store.deliveries(incident_id=high.incident_id)}
    assert (Channel.API, "resolved") not in kinds and (Channel.EMAIL, "resolved") in kinds
    assert (Channel.ALARM, "resolved") not in kinds  # states are not "told": only the robot's report resets them


@pytest.mark.parametrize(("text", "says"), [
    ("hazards:\n  lava: {persist_s: 60}\n", "'lava' is not a hazard"),
    ("hazards:\n  spill: {persist_s: -5}\n", "hazards.spill.persist_s"),
    ("default: {persist_s: 60, resolve_afer_s: 60}\n", "default.resolve_afer_s"),
    ("worsening: {rising_sightings: 1}\n", "worsening.rising_sightings"),
    ("- just\n- a list\n", "must hold a mapping"),
    ("hazards: [unclosed\n", "not valid YAML"),
])
async def test_a_bad_persistence_file_is_refused_at_start_saying_what_to_fix(
        settings: Settings, bus: Bus, tmp_path: Path, text: str, says: str) -> None:
    settings.persistence_file = _rules(tmp_path, text)
    with pytest.raises(ConfigError) as caught:
        Dispatcher(settings, bus)
    assert says in str(caught.value) and "SAYSO_PERSISTENCE_FILE" in str(caught.value)
    settings.persistence_file = tmp_path / "missing.yaml"
    with pytest.raises(ConfigError, match="cannot read it"):
        Dispatcher(settings, bus)
