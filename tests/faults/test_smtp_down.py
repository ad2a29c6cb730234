"""SMTP down, then back: every mail of every High arrives once, after the server is back, and the
other receivers did not wait for it (each has a lane of its own)."""

from __future__ import annotations

import pytest

from services.faults import scenarios
from services.faults.stack import FaultStack
from tests.faults.conftest import DELIVERIES_PER_HIGH, assert_clean

pytestmark = pytest.mark.slow


async def test_mail_server_down_loses_no_mail_and_holds_up_no_other_receiver(stack: FaultStack) -> None:
    count = await scenarios.smtp_down(stack, alerts=10, outage_s=3.0)
    assert_clean(count, stack)
    assert count.sent == count.delivered == 10 * DELIVERIES_PER_HIGH
    assert count.extra["mail_while_down"] == 0, "the mail server was not really down"
    assert count.extra["webhook_done_while_mail_down"], "the webhook waited for the mail server"
