"""The router SIGKILLed for a few seconds while images and assessments stream in: every alert is
delivered once, every observation document reaches `decided`, every assessment answers `filed`."""

from __future__ import annotations

import pytest

from services.faults import scenarios
from services.faults.stack import FaultStack
from tests.faults.conftest import assert_clean

pytestmark = pytest.mark.slow


async def test_router_sigkill_mid_stream_leaves_nothing_lost_or_stuck(stack: FaultStack) -> None:
    count = await scenarios.router_sigkill(stack, images=12, assessments=12, outage_s=3.0, stream_s=3.0)
    assert_clean(count, stack)
    assert count.extra["router_down_s"] >= 3.0
    assert count.extra["images"] == 12 and count.extra["assessments"] == 12, count.extra
    assert count.sent > 0 and count.sent == count.delivered
