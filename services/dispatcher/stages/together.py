"""Several hazards in one frame (the decision's `findings`): each finding has its own plan — its own
incident and policy, so its own recipients — but the robot speaks once. The first plan that routes the
nearby channels (the worst one, unless its repeat is folded by the cooldown) keeps them, and its speech,
light and alarm are rendered from the frame's decision: the combined message, led by the worst, with the
worst one's tone and alarm. The other plans keep their remote and coordination routes. Every history
entry names the incidents it was announced together with."""

from __future__ import annotations

from services.dispatcher.records import STATE_CHANNELS
from services.dispatcher.stages.plan import Plan
from shared.contracts import CHANNELS_BY_RECIPIENT, Channel, Recipient

NEARBY = frozenset({*CHANNELS_BY_RECIPIENT[Recipient.NEARBY], Channel.NAV})


def one_voice(plans: list[Plan]) -> Plan | None:
    """The plan that speaks for the frame (None: nobody is spoken to); the others lose their nearby routes."""
    if len(plans) < 2:
        return plans[0] if plans else None
    speaker = next((p for p in plans if any(ch in NEARBY for ch, _ in p.routes)), None)
    ids = [p.incident.incident.incident_id for p in plans if p.incident is not None]
    for p in plans:
        if p.entry is not None and p.incident is not None:
            p.entry.together_with = [i for i in ids if i != p.incident.incident.incident_id]
        if p is speaker:
            continue
        p.routes = [r for r in p.routes if r[0] not in NEARBY]
        # The speaker's own states supersede the zone's older ones; this plan sends none.
        p.retire = [r for r in p.retire if r.row.delivery.channel not in STATE_CHANNELS]
        if p.entry is not None:
            p.entry.asked = False
    return speaker
