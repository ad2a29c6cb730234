"""Priority (Section III-D): a High behind a backlog of Low goes next; bounded queues shed Low first."""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from datetime import UTC, datetime, timedelta
from typing import Any

from services.dispatcher.clock import RealClock
from services.dispatcher.records import DeliveryRow
from services.dispatcher.scheduler import Discipline, Scheduler
from shared.contracts import Channel, Delivery, DeliveryStatus, Recipient, SuppressionReason
from shared.settings import Settings
from tests.dispatcher.conftest import Running, assessment, low
from tests.dispatcher.harness import Robot, until

T0 = datetime(2026, 1, 1, tzinfo=UTC)


def row(n: int, priority: int, channel: Channel = Channel.WEBHOOK, deadline_s: float = 20) -> DeliveryRow:
    d = Delivery(observation_id=f"o{n}", channel=channel, recipient=Recipient.REMOTE, idempotency_key=f"k{n}")
    return DeliveryRow(d, f"dec{n}", "r1", priority, T0 + timedelta(seconds=deadline_s), "announce")


async def _run(discipline: Discipline) -> list[str]:
    order: list[str] = []
    gate = asyncio.Event()

    async def send(r: DeliveryRow) -> None:
        await gate.wait()  # a slow channel: nothing leaves until the gate opens
        order.append(r.delivery.observation_id)

    sched = Scheduler(send, lambda r: None, clock=RealClock(), max_queued=100, workers=1, discipline=discipline)
    sched.start()
    for n in range(20):
        await sched.push(row(n, 0))
    await asyncio.sleep(0)
    await sched.push(row(99, 2))
    await sched.push(row(98, 1, deadline_s=5))
    await sched.push(row(97, 1, deadline_s=1))
    gate.set()
    await until(lambda: len(order) == 23, what="all sent")
    await sched.stop()
    return order


async def test_high_overtakes_a_backlog_of_low() -> None:
    order = await _run("priority")
    # o0 was already being sent when the others arrived; then High, then Medium by deadline, then Low.
    assert order[:4] == ["o0", "o99", "o97", "o98"]
    assert order[4:] == [f"o{n}" for n in range(1, 20)]


async def test_fifo_keeps_arrival_order() -> None:
    order = await _run("fifo")
    assert order[-3:] == ["o99", "o98", "o97"]


async def test_overload_sheds_low_first_and_never_high() -> None:
    shed: list[str] = []
    gate = asyncio.Event()

    async def send(r: DeliveryRow) -> None:
        await gate.wait()

    sched = Scheduler(send, lambda r: shed.append(r.delivery.observation_id), clock=RealClock(), max_queued=3,
                      workers=1)
    for n, p in enumerate([0, 1, 0]):
        await sched.push(row(n, p))
    await sched.push(row(10, 2))  # full: a Low goes (o0 and o2 tie; the first found)
    await sched.push(row(11, 0))  # full of equal or higher ones: the new Low itself is shed
    await sched.push(row(12, 2))  # the other Low goes
    assert shed == ["o0", "o11", "o2"]
    await sched.push(row(13, 2))  # then the Medium
    assert shed[-1] == "o1"
    await sched.push(row(14, 2))  # only Highs left: a High is never shed, the bound gives way
    assert len(shed) == 4 and sched.depth() == 4
    gate.set()
    await sched.stop()


async def test_shed_is_recorded_in_the_incident_and_metric(
    make_dispatcher: Callable[..., Any], settings: Settings, robot: Robot
) -> None:
    from prometheus_client import REGISTRY

    settings.queue_max = 2
    robot.delay_s = 0.2
    running: Running = await make_dispatcher(settings)
    before = REGISTRY.get_sample_value("sayso_suppressions_total", {"reason": "shed"}) or 0
    lows = [await running.dispatcher.accept(low(zone=f"z{n}", clock=running.clock)) for n in range(4)]
    high = await running.dispatcher.accept(assessment(zone="z9", clock=running.clock))
    assert high is not None
    shed_rows = [r for r in running.dispatcher.store.all_deliveries()
                 if r.delivery.status is DeliveryStatus.DEAD_LETTER and "shed" in (r.delivery.last_error or "")]
    assert shed_rows and all(r.priority == 0 for r in shed_rows)
    inc_ids = {r.delivery.incident_id for r in shed_rows}
    for inc_id in inc_ids:
        assert inc_id is not None
        inc = running.dispatcher.store.incident(inc_id)
        assert inc is not None and SuppressionReason.SHED in {s.reason for s in inc.incident.suppressed}
    after = REGISTRY.get_sample_value("sayso_suppressions_total", {"reason": "shed"}) or 0
    assert after - before == len(shed_rows)
    high_rows = running.dispatcher.store.deliveries(incident_id=high.incident_id)
    await until(lambda: all(r.delivery.status is DeliveryStatus.DELIVERED
                            for r in running.dispatcher.store.deliveries(incident_id=high.incident_id)
                            if r.delivery.channel in (Channel.SPEECH, Channel.ALARM)), what="High delivered")
    assert high_rows and lows


async def test_a_retry_waits_by_time_not_in_a_worker_and_a_due_high_goes_first() -> None:
    """One worker per lane. A delivery whose next attempt is 10 s away does not hold that worker:
    the next one is sent at once. When several are due together, the High goes before the Low."""
    from services.dispatcher.clock import VirtualClock, settle

    clock = VirtualClock()
    order: list[str] = []

    async def send(r: DeliveryRow) -> datetime | None:
        order.append(r.delivery.observation_id)
        return None

    sched = Scheduler(send, lambda r: None, clock=clock, max_queued=100, workers=1)
    sched.start()
    try:
        await sched.push(row(1, 0), due=clock.now() + timedelta(seconds=10))
        for n in (2, 3, 4):
            await sched.push(row(n, 0), due=clock.now() + timedelta(seconds=5))
        await sched.push(row(5, 2), due=clock.now() + timedelta(seconds=5))  # a High, due with the Lows
        await sched.push(row(6, 0))  # due now
        await settle()
        assert order == ["o6"] and sched.waiting() == 5
        await clock.advance(4.9)
        assert order == ["o6"]
        await clock.advance(0.1)
        assert order == ["o6", "o5", "o2", "o3", "o4"]  # the High first, then the Lows in arrival order
        await clock.advance(5)
        assert order[-1] == "o1" and sched.waiting() == 0 and not sched.busy()
    finally:
        await sched.stop()


async def test_a_failed_attempt_comes_back_when_its_retry_is_due() -> None:
    from services.dispatcher.clock import VirtualClock, settle

    clock = VirtualClock()
    attempts: list[datetime] = []

    async def send(r: DeliveryRow) -> datetime | None:
        attempts.append(clock.now())
        return clock.now() + timedelta(seconds=3) if len(attempts) < 3 else None  # fail twice, then pass

    sched = Scheduler(send, lambda r: None, clock=clock, max_queued=100, workers=1)
    sched.start()
    try:
        await sched.push(row(1, 1))
        await settle()
        await clock.advance(10)
        assert [(a - attempts[0]).total_seconds() for a in attempts] == [0, 3, 6]
        assert not sched.busy() and sched.waiting() == 0 and not sched.queued_ids
    finally:
        await sched.stop()


async def _lows_behind_a_high(low_yield_s: float, finish_high_after_s: float | None) -> tuple[list[str], float]:
    """A High to the webhook that is slow to send, then Lows and a Medium in another lane (a robot's speech).
    Returns the order of sends and when the first Low went, seconds after it was queued."""
    order: list[str] = []
    high_out = asyncio.Event()
    first_low_at: list[float] = []
    loop = asyncio.get_running_loop()

    async def send(r: DeliveryRow) -> None:
        if r.priority == 2:
            await high_out.wait()
        elif r.priority == 0 and not first_low_at:
            first_low_at.append(loop.time())
        order.append(r.delivery.observation_id)

    sched = Scheduler(send, lambda r: None, clock=RealClock(), max_queued=100, workers=2, low_yield_s=low_yield_s)
    sched.start()
    await sched.push(row(1, 2))
    await asyncio.sleep(0.01)  # the High is being sent
    queued_at = loop.time()
    for n in range(10, 13):
        await sched.push(row(n, 0, channel=Channel.SPEECH))
    await sched.push(row(20, 1, channel=Channel.EMAIL))
    if finish_high_after_s is not None:
        await asyncio.sleep(finish_high_after_s)
        high_out.set()
    await until(lambda: sum(o.startswith("o1") and o != "o1" for o in order) == 3, what="the Lows sent")
    high_out.set()
    await until(lambda: len(order) == 5, what="everything sent")
    await sched.stop()
    return order, first_low_at[0] - queued_at


async def test_lows_in_other_lanes_give_way_while_a_high_is_being_sent() -> None:
    order, waited = await _lows_behind_a_high(low_yield_s=30.0, finish_high_after_s=0.3)
    # The Medium is not held back; the Lows wait for the High and go as soon as it is out, not at the bound.
    assert order.index("o20") < order.index("o1") < order.index("o10")
    assert 0.25 <= waited < 5.0


async def test_a_low_gives_way_for_at_most_low_yield_s() -> None:
    order, waited = await _lows_behind_a_high(low_yield_s=0.3, finish_high_after_s=None)  # the High hangs
    assert order[:4] == ["o20", "o10", "o11", "o12"]  # the Lows went although the High never finished
    assert 0.25 <= waited < 5.0
