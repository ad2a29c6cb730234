"""The dispatcher answers for its stored decisions: a zenoh get on
`sayso/<robot>/decision?observation_id=ID[|ID...]` (the robot may be `*`) returns, for each id it
knows, the latest decision with the observation's deliveries (`DecisionRecord`).

The decision broadcast is a plain put, and zenoh drops a put while a link is down or a subscription
is still propagating after a router restart. The edge and `POST /v1/assessments` ask here for what
they missed, so no document stays `perceived` after its alert went out and `dispatch: true`
answers with the incident. Any zenoh tool can ask too: `z_get -s 'sayso/r1/decision?observation_id=ID'`.
"""

from __future__ import annotations

from collections.abc import Callable

from pydantic import BaseModel

from services.dispatcher.store import Store
from shared.contracts import DecisionRecord
from shared.ids import InvalidId, check_id
from shared.keys import LOOKUP_PARAM, Topic, key
from shared.topology import Answer, Wire

MAX_IDS = 256  # ids one get may ask for; more are ignored (the asker batches)


def lookup_wiring(store: Callable[[], Store | None]) -> list[Wire]:
    """Answer gets on every robot's decision key from the store `store()` returns (None: not started)."""

    async def answer(key_expr: str, params: dict[str, str]) -> list[tuple[str, BaseModel]]:
        opened = store()
        if opened is None:
            return []
        robot = key_expr.split("/")[1] if key_expr.count("/") >= 2 else "*"
        replies: list[tuple[str, BaseModel]] = []
        for observation_id in params.get(LOOKUP_PARAM, "").split("|")[:MAX_IDS]:
            try:
                check_id(observation_id, LOOKUP_PARAM)
            except InvalidId:
                continue
            decision = opened.latest_observation_decision(observation_id)
            if decision is None or robot not in ("*", decision.robot_id):
                continue
            deliveries = [r.delivery for r in opened.deliveries(observation_id=observation_id)]
            replies.append((key(decision.robot_id, Topic.DECISION),
                            DecisionRecord(decision=decision, deliveries=deliveries[-256:])))
        return replies

    return [Answer(Topic.DECISION, answer)]

