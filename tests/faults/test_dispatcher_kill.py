"""kill -9 of the dispatcher with every delivery pending and failing, receivers back only after the
restart: the outbox keeps everything, the stored schedule continues (nothing dead-lettered while
the receivers are still down after the restart), and each alert arrives once."""

from __future__ import annotations

import pytest

from services.faults import scenarios
from services.faults.stack import FaultStack
from tests.faults.conftest import DELIVERIES_PER_HIGH, assert_clean

pytestmark = pytest.mark.slow


async def test_sigkill_with_deliveries_pending_loses_and_repeats_nothing(stack: FaultStack) -> None:
    starts = stack.dispatcher.starts
    count = await scenarios.dispatcher_kill9(stack, alerts=12, down_after_restart_s=2.0)
    assert stack.dispatcher.starts == starts + 1, "the dispatcher was not restarted"
    assert count.extra["pending_and_failing_at_kill"], f"not every delivery was pending and failing: {count.extra}"
    assert count.extra["dead_letters_before_receivers_up"] == 0, count.explain()
    assert_clean(count, stack)
    assert count.sent == count.delivered == 12 * DELIVERIES_PER_HIGH
