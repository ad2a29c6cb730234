"""The console script: every command of INTERFACES.md is listed, and misuse says what to fix."""

from __future__ import annotations

import subprocess
import sys

from tests.conftest import REPO


def sayso(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "services.cli", *args], cwd=REPO, capture_output=True,
                          text=True, timeout=60)


def test_help_lists_every_command() -> None:
    out = sayso("--help")
    assert out.returncode == 0
    for command in ("up", "serve", "router", "submit", "eval", "models", "bench"):
        assert f"    {command} " in out.stdout or f"    {command}\n" in out.stdout, command


def test_unknown_benchmark_is_an_error_naming_the_choices() -> None:
    out = sayso("bench", "warp-drive")
    assert out.returncode == 2 and "bus" in out.stderr and "pipeline" in out.stderr


def test_submit_of_a_missing_file_fails_clearly() -> None:
    out = sayso("submit", "/no/such.jpg", "--robot", "r1", "--zone", "z1", "--location-type", "lab")
    assert out.returncode == 2 and "no such file" in out.stderr


def test_serve_rejects_unknown_service() -> None:
    out = sayso("serve", "toaster")
    assert out.returncode == 2 and "invalid choice" in out.stderr
