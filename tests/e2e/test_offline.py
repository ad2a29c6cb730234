"""A new user's first run on a machine that cannot reach the model hub: `sayso up --demo` says in a few
lines what is missing and what to run, instead of a storm of retry warnings."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from shared.procs import free_port
from tests.conftest import REPO

pytestmark = pytest.mark.slow


def test_demo_offline_prints_a_few_lines_about_missing_weights(tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("SAYSO_", "HF_", "TRANSFORMERS_"))}
    env.update({
        "HF_HOME": str(tmp_path / "hf"),  # an empty cache: nothing downloaded before
        "HF_ENDPOINT": f"http://127.0.0.1:{free_port()}",  # the hub does not answer (nothing listens there)
        "SAYSO_DB_PATH": str(tmp_path / "demo.db"),
        "SAYSO_TTS": "none",
    })
    out = subprocess.run([sys.executable, "-m", "services.cli", "up", "--demo", "--exit-after-demo", "--port",
                          str(free_port())], cwd=REPO, env=env, capture_output=True, text=True, timeout=240)
    text = out.stdout + out.stderr
    assert out.returncode == 0, text[-3000:]
    assert "Retrying" not in text and "MaxRetryError" not in text  # no huggingface_hub retry storm
    about = [line for line in text.splitlines() if not line.startswith("Loading weights")  # a load that worked
             and any(w in line for w in ("Hugging Face", "weights", "not on this machine", "local files only"))]
    assert 1 <= len(about) <= 3, "\n".join(about)
    assert all("sayso models pull" in line or "what to run" in line or "captions are supplied" in line
               or "SAYSO_CAPTIONER" in line for line in about), about
    assert "captions are supplied" in out.stdout
    assert sum(line.startswith("{") for line in out.stdout.splitlines()) == 5  # every example decided
