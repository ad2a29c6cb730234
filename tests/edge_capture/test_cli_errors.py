"""The edge's command-line tools fail with a sentence that says what to check, never a traceback."""

from __future__ import annotations

from pathlib import Path

import pytest

from services import cli, submit
from shared.procs import free_port
from tests.edge_capture.conftest import encode, scene_image


def test_submit_to_a_down_server_names_the_url_and_what_to_check(tmp_path: Path,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    image = tmp_path / "frame.jpg"
    image.write_bytes(encode(scene_image()))
    api = f"http://127.0.0.1:{free_port()}"  # nothing listens there
    code = submit.main([str(image), "--robot", "r1", "--zone", "z1", "--location-type", "corridor",
                        "--api", api, "--timeout", "2"])
    err = capsys.readouterr().err
    assert code == 1
    assert api in err and "SAYSO_API" in err and "sayso up" in err
    assert "Traceback" not in err


def test_models_tiny_into_an_unwritable_dir_is_a_sentence_and_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["models", "tiny", "/proc/nope"]) == 2  # the `sayso` entry point's status
    err = capsys.readouterr().err
    assert "/proc/nope" in err and "cannot create" in err and "Traceback" not in err
