"""How `sayso eval` scores one decision against a scenario's expectations (definitions: docs/reasoner.md).

- hazard correct (ε_det): the decision's hazard is one of the expected hazards.
- criticality correct: the final k is one of the expected criticalities.
- message aligned (ε_msg): k is acceptable, the message is 1-3 sentences, and its register — read
  from the text itself by `register`, independent of who wrote it — is the register of k: calm
  inquiry for Low, alert for Medium, urgent for High.
- coordination (ε_coord): the recipients are those of Eq. 13 for an acceptable k, and the channels
  they imply (nearby: speech, visual, alarm; remote: email, webhook; coordination: API, CAP) follow,
  with the alarm channel on exactly when k ≥ Medium.
- latency (ε_lat): 1 − T_total / T_max, clamped to [0, 1].
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from services.reasoner.messages import register
from shared import policy
from shared.contracts import CHANNELS_BY_RECIPIENT, Channel, Decision
from shared.policy import Level

_SENTENCE = re.compile(r"[^.!?]+[.!?]*")


def sentences(text: str) -> int:
    return len([s for s in _SENTENCE.findall(text) if re.search(r"\w", s)])


def channels(decision: Decision) -> set[Channel]:
    out = {c for r in decision.recipients for c in CHANNELS_BY_RECIPIENT[r]}
    if not decision.alarm:
        out.discard(Channel.ALARM)
    return out


@dataclass(frozen=True)
class Score:
    hazard_ok: bool
    criticality_ok: bool
    message_ok: bool
    coordination_ok: bool
    latency: float
    alarm_violation: bool
    under_escalation: bool
    over_escalation: bool
    false_alarm: bool


def score(decision: Decision, hazards: list[str], levels: list[Level], t_max_s: float) -> Score:
    k = decision.criticality
    k_ok = k in levels
    msg_ok = k_ok and 1 <= sentences(decision.message) <= 3 and register(decision.message) is k
    wanted = [policy.recipients(x) for x in levels]
    expected_channels = [{c for r in w for c in CHANNELS_BY_RECIPIENT[r]} - (set() if x >= Level.MEDIUM
                                                                               else {Channel.ALARM})
                         for w, x in zip(wanted, levels, strict=True)]
    coord_ok = decision.recipients in wanted and channels(decision) in expected_channels
    total = decision.latency.total_s or 0.0
    return Score(
        hazard_ok=decision.hazard in hazards,
        criticality_ok=k_ok,
        message_ok=msg_ok,
        coordination_ok=coord_ok,
        latency=min(1.0, max(0.0, 1.0 - total / t_max_s)),
        alarm_violation=decision.alarm != policy.alarm(k),
        under_escalation=set(levels) == {Level.HIGH} and k is Level.LOW,
        over_escalation=set(levels) == {Level.LOW} and k is Level.HIGH,
        false_alarm=set(levels) == {Level.LOW} and decision.alarm,
    )
