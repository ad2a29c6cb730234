"""`sayso bench edge` runs the edge's own code and ends with one JSON line of figures."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from services.edge_capture.bench import main


def test_bench_prints_its_json_line(tiny_cam: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--model", str(tiny_cam), "--frames", "4", "--warmup", "1"]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    figures = json.loads(last)
    assert figures["bench"] == "edge" and figures["frames"] == 4
    assert 0 < figures["heatmap_median_ms"] <= figures["heatmap_p95_ms"]
    assert figures["camera_median_ms"] > 0 and figures["peak_rss_mb"] > 50
    assert figures["flat_maps"] == 0
    assert isinstance(figures["meets_targets"], bool)


def test_bench_reports_an_unloadable_model(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--model", str(tmp_path / "missing"), "--frames", "1"]) == 1
    assert "cannot load" in capsys.readouterr().out
