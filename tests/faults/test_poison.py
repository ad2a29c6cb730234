"""Poison at every edge: refused where a request can be refused (with its status, storing nothing),
handled where it cannot (straight onto the bus), and nothing retried for ever."""

from __future__ import annotations

import pytest

from services.faults import scenarios
from services.faults.stack import FaultStack
from tests.faults.conftest import assert_clean

pytestmark = pytest.mark.slow


async def test_poison_inputs_are_refused_or_handled_and_the_pipeline_keeps_delivering(stack: FaultStack) -> None:
    count = await scenarios.poison(stack)
    answers = count.extra["answers"]
    assert answers["observation captured_at 9999"] == "400" and answers["assessment captured_at 9999"] == "400"
    assert answers["bus assessment captured_at 9999"] == "ack", answers
    assert answers["bus undecodable message"].startswith("rejected"), answers
    assert_clean(count, stack)  # the far-past, the bus far-future and the fallback for the far-future watch
    assert count.sent >= 3 and count.sent == count.delivered

    # ...and a plain High still goes through everything afterwards.
    after = await scenarios.send_highs(stack, "after-poison", 1)
    await scenarios.settle(stack, after.accepted, 20)
    assert_clean(scenarios.tally(stack, after), stack)
