"""The fault suite's stack: `sayso router` and `sayso serve dispatcher|reasoner|perception|edge` as real
processes (tiny models for the edge and perception), against a webhook receiver, a coordination API
receiver, an SMTP server and a robot on the bus (`services.faults`, shared with `sayso bench faults`).

One stack serves the folder (starting four processes is most of its cost); each fault uses
robots and zones of its own and puts back what it broke. Retry backoffs are short (0.2 s doubling to
1 s), so an outage of a few seconds is a real outage with real retries; the bench runs the long ones.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from services.faults.stack import FaultStack, Timing
from tests.e2e.conftest import tiny_models

__all__ = ["tiny_models"]


@pytest.fixture(scope="package")  # up for this folder's tests only, then stopped
def stack(tmp_path_factory: pytest.TempPathFactory, tiny_models: Path) -> Iterator[FaultStack]:
    workdir = tmp_path_factory.mktemp("faults")
    running = FaultStack(workdir, timing=Timing(backoff_s=0.2, backoff_max_s=1.0, delivery_timeout_s=2.0,
                                                t_max_s=8.0), models=tiny_models).start()
    yield running
    running.stop()


DELIVERIES_PER_HIGH = 9  # speech, visual, alarm, nav; email, webhook; api, cap, cap_email


def assert_clean(count: object, stack: FaultStack) -> None:
    """0 lost, 0 duplicated, 0 stuck, nothing refused — or the ledger's sentences and the logs."""
    from services.faults.ledger import Count

    assert isinstance(count, Count)
    problems = (count.lost, count.duplicated, count.stuck, count.extra.get("refused", 0))
    assert problems == (0, 0, 0, 0), f"{count.explain()}; {count.extra}\n{stack.logs()}"
