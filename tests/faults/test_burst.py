"""A burst of assessments, 5 % High, at concurrency 64 from a load generator of its own: Lows may be
shed (429/503), a High never is, and what was accepted is delivered once. The latency figures (High
p99 under the burst against idle) are measured by `sayso bench faults`, not asserted here."""

from __future__ import annotations

import pytest

from services.faults import scenarios
from services.faults.stack import FaultStack
from tests.faults.conftest import assert_clean

pytestmark = pytest.mark.slow


async def test_a_burst_refuses_no_high_and_loses_nothing_it_accepted(stack: FaultStack) -> None:
    count = await scenarios.burst(stack, total=200, high_every=20, concurrency=64, idle_highs=5, warmup=4)
    assert count.extra["highs"] == 10
    assert count.extra["highs_refused"] == 0, count.extra["highs_refusals"]
    assert_clean(count, stack)
    assert count.extra["accepted"] >= 10 and count.sent == count.delivered
