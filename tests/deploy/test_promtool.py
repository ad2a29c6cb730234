"""promtool accepts prometheus.yml and rules.yml, the rule unit tests pass, and they can fail.

promtool is the one from the Debian `prometheus` package, extracted by scripts/check_deploy.sh into
.tmp/promtool (or any promtool on PATH). Without it these tests skip and say how to get it.
"""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[2]
PROMETHEUS_DIR = REPO / "deploy/prometheus"


def find_promtool() -> str | None:
    local = REPO / ".tmp/promtool/usr/bin/promtool"
    if local.is_file():
        return str(local)
    return shutil.which("promtool")


PROMTOOL = find_promtool()
pytestmark = pytest.mark.skipif(
    PROMTOOL is None, reason="promtool not found: run scripts/check_deploy.sh (fetches it into .tmp/promtool)"
)


def promtool(*args: str, cwd: Path = PROMETHEUS_DIR) -> subprocess.CompletedProcess[str]:
    assert PROMTOOL is not None
    return subprocess.run([PROMTOOL, *args], cwd=cwd, capture_output=True, text=True, timeout=60)


def test_prometheus_config_is_valid_and_finds_the_rules() -> None:
    done = promtool("check", "config", "prometheus.yml")
    assert done.returncode == 0, done.stdout + done.stderr
    assert "1 rule files found" in done.stdout


def test_rules_are_valid() -> None:
    done = promtool("check", "rules", "rules.yml")
    assert done.returncode == 0, done.stdout + done.stderr


def test_rule_unit_tests_pass() -> None:
    done = promtool("test", "rules", "rules_test.yml")
    assert done.returncode == 0, done.stdout + done.stderr
    assert "SUCCESS" in done.stdout


@pytest.mark.parametrize(
    ("change", "failing_test"),
    [
        # The budget raised to 30 s: the 29.4 s p95 no longer breaches it.
        (("vector(20)", "vector(30)"), "latency budget exceeded"),
        # The fallback threshold raised above the 25% the test feeds in.
        (("sayso:fallback_ratio:10m > 0.2", "sayso:fallback_ratio:10m > 0.3"), "fallback rate high"),
        # No `for:` on the latency alert: it would fire at once on a short spike.
        (("        for: 5m\n", ""), "latency budget exceeded"),
    ],
    ids=["t-max", "fallback-threshold", "latency-for"],
)
def test_rule_unit_tests_catch_a_broken_rule(tmp_path: Path, change: tuple[str, str], failing_test: str) -> None:
    rules = (PROMETHEUS_DIR / "rules.yml").read_text()
    old, new = change
    assert old in rules, f"the mutation {old!r} no longer applies to rules.yml; update this test"
    (tmp_path / "rules.yml").write_text(rules.replace(old, new, 1))
    shutil.copy(PROMETHEUS_DIR / "rules_test.yml", tmp_path / "rules_test.yml")
    done = promtool("test", "rules", "rules_test.yml", cwd=tmp_path)
    assert done.returncode != 0
    assert failing_test in done.stdout + done.stderr


def test_every_dashboard_query_is_valid_promql(tmp_path: Path) -> None:
    """promtool parses each panel's query (as a recording rule), with Grafana's variables filled in."""
    dashboard = json.loads((REPO / "deploy/grafana/dashboards/sayso.json").read_text())
    exprs = [t["expr"] for p in dashboard["panels"] for t in p.get("targets", [])]
    assert exprs
    rules = [{"record": f"dashboard:query_{i}", "expr": e.replace("$__rate_interval", "1m")}
             for i, e in enumerate(exprs)]
    (tmp_path / "dashboard_rules.yml").write_text(yaml.safe_dump({"groups": [{"name": "dashboard", "rules": rules}]}))
    done = promtool("check", "rules", "dashboard_rules.yml", cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"{len(exprs)} rules found" in done.stdout
