"""After a restart the retry schedule continues by time (issue #10, finding 2: kill -9 with 40
deliveries pending and the receivers still down after the restart lost 2 of 10 on every channel, the
restarted process spending what was left of each budget in a burst).

The first dispatcher stops without finishing anything (its store then holds exactly what a kill -9
leaves: every attempt is committed as it ends); `test_outbox.py` does the same with a real SIGKILL of
a `sayso serve dispatcher` process."""

from __future__ import annotations

import itertools
from collections.abc import Callable
from datetime import datetime
from typing import Any

from services.dispatcher.records import DeliveryRow
from services.dispatcher.timing import seconds_between
from shared.contracts import Channel, DeliveryStatus
from shared.settings import Settings
from tests.dispatcher.conftest import Running, assessment
from tests.dispatcher.harness import Receiver, Robot, SmtpServer, message_ids

REMOTE = (Channel.EMAIL, Channel.WEBHOOK, Channel.API, Channel.CAP, Channel.CAP_EMAIL)


def _remote(running: Running) -> list[DeliveryRow]:
    return [r for r in running.dispatcher.store.all_deliveries() if r.delivery.channel in REMOTE]


async def test_a_restart_with_the_receivers_still_down_loses_nothing_and_keeps_the_backoff(
        make_dispatcher: Callable[..., Any], settings: Settings, robot: Robot, smtp: SmtpServer,
        webhook: Receiver, coordination: Receiver) -> None:
    timed = settings.model_copy(update={"delivery_backoff_s": 1.0, "delivery_backoff_max_s": 60.0})
    smtp.down()
    webhook.fail_next = coordination.fail_next = 10**6
    first: Running = await make_dispatcher(timed)
    for n in range(10):
        await first.dispatcher.accept(assessment(zone=f"z{n}", clock=first.clock))
    await first.drive(10)  # 10 s of outage: each remote delivery has failed a few times
    before = {r.delivery.delivery_id: r for r in _remote(first)}
    assert len(before) == 50 and {r.delivery.status for r in before.values()} == {DeliveryStatus.RETRYING}
    assert all(r.delivery.attempts >= 3 and r.next_attempt_at is not None for r in before.values())
    await first.component.stop()

    second: Running = await make_dispatcher(timed)
    await second.drive(0.6)  # the receivers are still down for 0.6 s after the restart
    for row in _remote(second):
        old = before[row.delivery.delivery_id]
        assert old.next_attempt_at is not None
        # No burst: at most the one attempt that was due anyway, and only if it was due by now.
        due = seconds_between(second.clock.now(), old.next_attempt_at) <= 0
        assert row.delivery.attempts - old.delivery.attempts <= (1 if due else 0)
        assert row.delivery.status is DeliveryStatus.RETRYING
    smtp.up()
    webhook.fail_next = coordination.fail_next = 0
    took = await second.drive(40, lambda: {r.delivery.status for r in _remote(second)} == {DeliveryStatus.DELIVERED},
                              what="every remote delivery after the restart")
    assert took <= 17  # within the next backoff (the fourth is 8 s, at most 16 s with the fifth)
    assert len(set(message_ids(smtp.messages))) == 20
    assert len(webhook.processed) == 10 and len(coordination.processed) == 20
    # Each delivery's attempts are spaced by its backoff across the restart, never a burst.
    for row in _remote(second):
        times = [datetime.fromisoformat(a["at"]) for a in second.dispatcher.store.attempts(row.delivery.delivery_id)]
        gaps = [seconds_between(a, b) for a, b in itertools.pairwise(times)]
        assert all(gap >= 0.5 for gap in gaps), gaps
