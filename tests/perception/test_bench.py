"""`sayso bench perception` runs the service's captioner and ends with one JSON line of figures."""

from __future__ import annotations

import json

import pytest

from services.perception.bench import main


def test_bench_prints_figures_and_a_json_last_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--size", "tiny", "--quick", "--tokens", "4"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    figures = json.loads(lines[-1])
    for name in ("seconds_per_caption_unbatched", "batch4_s", "batch8_s", "batch4_images_per_s",
                 "batch8_images_per_s", "throughput_ratio", "peak_rss_mb"):
        assert figures[name] > 0, name
    assert figures["model"] == "blip-tiny" and figures["tokens"] == 4
    # The ratio is what the figures say it is: batch-8 throughput over unbatched throughput.
    expected = figures["batch8_images_per_s"] * figures["seconds_per_caption_unbatched"]
    assert figures["throughput_ratio"] == pytest.approx(expected, rel=0.01)
    assert any(line.startswith("batch 8:") for line in lines)


def test_bench_rejects_nonsense_options() -> None:
    with pytest.raises(SystemExit):
        main(["--tokens", "0"])


def test_bench_measures_a_real_perception_process(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--size", "tiny", "--quick", "--service", "--tokens", "4"]) == 0
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    # The service process loaded the model from disk and captioned 8 observations over zenoh.
    assert figures["service_peak_rss_mb"] >= figures["service_loaded_rss_mb"] > 100
    assert 0 < figures["service_median_caption_s"] <= figures["service_seconds"]
