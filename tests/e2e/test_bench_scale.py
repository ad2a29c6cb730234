"""`sayso bench scale` end to end, small: two replica counts, a short fixed caption cost. Its last line is the
JSON of INTERFACES.md, and the figures say what the issue asks: throughput grows with the replicas, nothing is
lost or alerted twice, and a killed replica is taken over within 2 s."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from tests.conftest import REPO

pytestmark = pytest.mark.slow


def test_bench_scale_prints_its_figures_and_meets_them() -> None:
    done = subprocess.run([sys.executable, "-m", "services.cli", "bench", "scale", "--replicas", "1,2",
                           "--caption-s", "0.15", "--captions", "5", "--robots", "12"],
                          cwd=REPO, capture_output=True, text=True, timeout=240)
    assert done.returncode == 0, done.stderr[-3000:]
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert result["benchmark"] == "scale"
    assert set(result) >= {"throughput", "speedup_4", "lost", "duplicate_alerts", "takeover_s"}
    one, two = result["throughput"]["1"], result["throughput"]["2"]
    assert 0.8 / 0.15 <= one <= 1.05 / 0.15  # one replica: one caption per caption_s
    assert two >= 1.7 * one
    assert result["speedup_4"] is None  # no count of 4 measured
    assert result["lost"] == 0 and result["duplicate_alerts"] == 0 and result["duplicates"] == 0
    assert result["takeover_s"] is not None and result["takeover_s"] <= 2.0
