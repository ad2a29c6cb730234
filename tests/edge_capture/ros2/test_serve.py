"""`sayso serve edge --source ros2:...` refuses what cannot work with one sentence and exit status 2."""

from __future__ import annotations

from pathlib import Path

import pytest

from services.edge_capture.patrol import Source, SourceError, main


@pytest.mark.parametrize(("argv", "env", "fragment"), [
    (["--source", "ros2:/cam*"], {}, "not a ROS 2 name"),
    (["--source", "ros2:"], {}, "use camera:0, folder:PATH, video:PATH or ros2:/TOPIC"),
    (["--source", "ros2:/camera/image_raw", "--ros2-config", "/nonexistent/robot.yaml"], {},
     "cannot read the ROS 2 config /nonexistent/robot.yaml"),
    (["--source", "ros2:/camera/image_raw"], {"SAYSO_ROS2_NAMESPACE": "robot-1"}, "not a ROS 2 name"),
    (["--source", "ros2:/camera/image_raw", "--zone", "a/b"], {}, "--zone"),
    (["--source", "ros2:/camera/image_raw", "--fps", "0"], {}, "--fps must be positive"),
])
def test_bad_ros2_sources_are_one_sentence(argv: list[str], env: dict[str, str], fragment: str,
                                           monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
                                           ) -> None:
    for name, value in env.items():
        monkeypatch.setenv(name, value)
    assert main(argv) == 2
    out = capsys.readouterr().out
    assert out.startswith("sayso serve edge: ") and fragment in out and out.count("\n") == 1


def test_a_bad_config_file_names_the_field(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    config = tmp_path / "robot.yaml"
    config.write_text("site:\n  zones:\n    kitchen-1:\n      polygon: [[0, 0], [1, 0]]\n")
    assert main(["--source", "ros2:/camera/image_raw", "--ros2-config", str(config)]) == 2
    assert "site.zones.kitchen-1.polygon" in capsys.readouterr().out


def test_the_ros2_source_parses_and_is_not_a_frame_iterator() -> None:
    source = Source.parse("ros2:/camera/image_raw/compressed")
    assert (source.kind, source.target) == ("ros2", "/camera/image_raw/compressed")
    from services.edge_capture.intake import Limits
    from services.edge_capture.patrol import frames

    with pytest.raises(SourceError, match="ROS 2 link"):
        next(frames(source, 1.0, Limits()))


def test_bench_ros2_prints_its_json_line(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    from services.edge_capture.ros2.bench import main as bench

    assert bench(["--frames", "3", "--messages", "5"]) == 0
    figures = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert figures["bench"] == "ros2" and figures["status_received"] == 5
    assert 0 < figures["compressed_640x480_median_ms"] <= figures["compressed_640x480_p95_ms"]
    assert figures["mask_400x400_median_ms"] > 0 and figures["mask_2000x2000_median_ms"] > 0
