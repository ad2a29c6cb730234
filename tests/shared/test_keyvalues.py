"""KEY=VALUE settings (SAYSO_ZONE_LANGUAGES, SAYSO_DELIVERY_RETRY_WINDOWS): one parser, a sentence for
what is wrong, and the retry windows parsed once per value, refused at start-up."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from pydantic import ValidationError

from shared.keyvalues import parse_key_values
from shared.settings import Settings, parse_retry_windows
from tests.conftest import REPO


def _number(key: str, value: str) -> tuple[str, int]:
    if not value.isdigit():
        raise ValueError(f"{value!r} is not a whole number")
    return key, int(value)


def test_pairs_are_trimmed_blanks_skipped_and_the_last_repeat_wins() -> None:
    assert parse_key_values(" a = 1 ,, b=2, a=3 ,", "SAYSO_X", "NAME=N", _number) == {"a": 3, "b": 2}
    assert parse_key_values("", "SAYSO_X", "NAME=N", _number) == {}


@pytest.mark.parametrize(("value", "says"), [
    ("a=1,b", "SAYSO_X: 'b' is not NAME=N (e.g. a=1)"),
    ("a=one", "SAYSO_X: 'a=one': 'one' is not a whole number"),
])
def test_a_bad_pair_is_named_with_its_setting(value: str, says: str) -> None:
    with pytest.raises(ValueError) as raised:
        parse_key_values(value, "SAYSO_X", "NAME=N (e.g. a=1)", _number)
    assert str(raised.value) == says


@pytest.mark.parametrize(("value", "says"), [
    ("speech", "'speech' is not CHANNEL=SECONDS (e.g. speech=600,email=172800)"),
    ("loudhailer=60", "'loudhailer' is not a channel; CHANNEL is one of speech,"),
    ("speech=soon", "'soon' is not a number of seconds"),
    ("speech=0", "a retry window is more than 0 and at most 2592000 s"),
    ("speech=inf", "a retry window is more than 0"),
])
def test_a_bad_retry_window_is_refused_with_what_to_fix(value: str, says: str) -> None:
    with pytest.raises(ValidationError, match="SAYSO_DELIVERY_RETRY_WINDOWS: .*" + says.replace("(", r"\(")
                       .replace(")", r"\)")):
        Settings(delivery_retry_windows=value)


def test_retry_windows_are_parsed_once_per_value() -> None:
    s = Settings(delivery_retry_windows="speech=600, email=172800", delivery_retry_window_s=900)
    assert (s.retry_window_s("speech"), s.retry_window_s("email"), s.retry_window_s("webhook")) == (600, 172800, 900)
    assert s.retry_windows is s.retry_windows  # the same parsed mapping every delivery, not a new parse
    assert parse_retry_windows("speech=600,email=172800") == dict(s.retry_windows)
    with pytest.raises(TypeError):
        s.retry_windows["speech"] = 1  # type: ignore[index]  # shared by every Settings with this value
    # A copy with another value (tests and benches use model_copy, which does not validate) answers for it.
    copied = s.model_copy(update={"delivery_retry_windows": "speech=30"})
    assert (copied.retry_window_s("speech"), copied.retry_window_s("email")) == (30, 900)
    assert s.retry_window_s("speech") == 600


def test_a_bad_retry_window_stops_the_service_at_start_up(tmp_path: Path) -> None:
    env = {**os.environ, "SAYSO_DELIVERY_RETRY_WINDOWS": "speech=600,mail=60", "SAYSO_DB_PATH": str(tmp_path / "d.db"),
           "HF_HUB_OFFLINE": "1"}
    out = subprocess.run([sys.executable, "-m", "services.cli", "serve", "dispatcher", "--port", "0"], cwd=REPO,
                         env=env, capture_output=True, text=True, timeout=60)
    assert out.returncode == 2, out.stderr
    assert ("sayso: configuration error: SAYSO_DELIVERY_RETRY_WINDOWS: 'mail=60': 'mail' is not a channel; "
            "CHANNEL is one of speech, visual, alarm, email, webhook") in out.stderr
    assert not (tmp_path / "d.db").exists()  # refused before anything was opened
