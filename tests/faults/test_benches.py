"""`sayso bench notify` and `sayso bench faults` as a user runs them: the notify bench end to end on a
couple of alerts (its figures are the bench's, not asserted), and the faults bench's refusal of a fault
it does not know."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from tests.conftest import REPO

pytestmark = pytest.mark.slow


def sayso(*args: str, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "services.cli", *args], cwd=REPO, capture_output=True, text=True,
                          timeout=timeout)


def test_bench_notify_measures_api_accept_to_webhook_and_ends_with_its_json_line() -> None:
    out = sayso("bench", "notify", "--alerts", "3", "--warmup", "1", "--no-alertmanager", "--tts", "none")
    assert out.returncode == 0, out.stderr[-2000:]
    line = json.loads(out.stdout.strip().splitlines()[-1])
    assert line["benchmark"] == "notify" and line["alerts"] == 3
    assert 0 < line["sayso_median_ms"] <= line["sayso_p90_ms"] < 30_000  # a real arrival, not a placeholder
    assert line["alertmanager_median_ms"] is None and line["ratio"] is None


def test_bench_faults_refuses_a_fault_it_does_not_know() -> None:
    out = sayso("bench", "faults", "--only", "smtp_down,meteor", timeout=60)
    assert out.returncode == 2 and "meteor" in out.stderr and "router_sigkill" in out.stderr
