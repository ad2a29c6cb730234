"""The webhook answers 500 for a while, then 200: each alert is retried through it and arrives once."""

from __future__ import annotations

import pytest

from services.faults import scenarios
from services.faults.stack import FaultStack
from tests.faults.conftest import DELIVERIES_PER_HIGH, assert_clean

pytestmark = pytest.mark.slow


async def test_webhook_answering_500_then_200_gets_every_alert_once(stack: FaultStack) -> None:
    count = await scenarios.webhook_500(stack, alerts=10, outage_s=3.0)
    assert_clean(count, stack)
    assert count.sent == count.delivered == 10 * DELIVERIES_PER_HIGH
    assert count.extra["each_tried_during_outage"] and count.extra["answered_500"] >= 10, count.extra
