"""docs/configuration.md stays true to shared/settings.py, and settings validate."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from scripts.gen_config_doc import DOC, render
from shared.settings import Settings


def test_configuration_reference_is_current() -> None:
    assert DOC.read_text() == render(), "run: .venv/bin/python -m scripts.gen_config_doc"


def test_settings_read_the_environment_and_reject_nonsense(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SAYSO_T_MAX_S", "7.5")
    monkeypatch.setenv("SAYSO_API_TOKEN", "hunter2")
    s = Settings()
    assert s.t_max_s == 7.5
    assert "hunter2" not in repr(s) and "hunter2" not in s.model_dump_json()
    monkeypatch.setenv("SAYSO_T_MAX_S", "-1")
    with pytest.raises(ValidationError, match="t_max_s"):
        Settings()
