"""The Grafana dashboard and the Prometheus rules query metrics that exist, with labels that exist.

Everything is checked against `shared.metrics` (names, types, labels) and the contract enums (stage,
criticality, source, channel, status, reason values), so renaming a metric or a label breaks this test
instead of silently emptying a panel or an alert.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml
from prometheus_client.metrics import MetricWrapperBase

from shared import metrics
from shared.contracts import Channel, DeliveryStatus, Source, SuppressionReason
from shared.policy import Level
from shared.settings import Settings

REPO = Path(__file__).resolve().parents[2]
DASHBOARD = REPO / "deploy/grafana/dashboards/sayso.json"
RULES = REPO / "deploy/prometheus/rules.yml"
PROVISIONING = REPO / "deploy/grafana/provisioning"

# Labels Prometheus adds to every scraped series (prometheus.yml): not declared in shared/metrics.py.
TARGET_LABELS = {"job", "instance", "service"}
# Values a label may take, from the contracts: a typo in a matcher would match nothing.
LABEL_VALUES: dict[str, set[str]] = {
    "stage": set(metrics.STAGES),
    "criticality": {level.value for level in Level},
    "source": {s.value for s in Source},
    "channel": {c.value for c in Channel},
    "status": {s.value for s in DeliveryStatus},
}
SUPPRESSION_REASONS = {r.value for r in SuppressionReason}

# Panel title → (metric it must query, labels it must break the series down by).
REQUIRED_PANELS: dict[str, tuple[str, set[str]]] = {
    "Stage latency p50 / p95": ("sayso_stage_seconds_bucket", {"stage"}),
    "T_total p95 vs T_max": ("sayso_total_seconds_bucket", set()),
    "Decisions by criticality and source": ("sayso_decisions_total", {"criticality", "source"}),
    "Fallbacks": ("sayso_fallbacks_total", set()),
    "Deliveries by channel and status": ("sayso_deliveries_total", {"channel", "status"}),
    "Suppressions by reason": ("sayso_suppressions_total", {"reason"}),
    "Queue depth": ("sayso_queue_depth", {"queue"}),
    "Model readiness": ("sayso_model_ready", {"model"}),
    "Live replicas": ("sayso_replicas", {"stage"}),
    "Queue depth per replica": ("sayso_queue_depth", {"instance", "queue"}),
    "Takeovers": ("sayso_bus_takeover_seconds_bucket", {"stage"}),
}

METRIC_RE = re.compile(r"\b(sayso[_:][A-Za-z0-9_:]*|up)\b(?!\s*\()")
SELECTOR_RE = re.compile(r"\b(sayso_[A-Za-z0-9_]+|up)\s*\{([^}]*)\}")
MATCHER_RE = re.compile(r'([A-Za-z_][A-Za-z0-9_]*)\s*(=~|!~|!=|=)\s*"([^"]*)"')
GROUPING_RE = re.compile(r"\b(?:by|without|on|ignoring|group_left|group_right)\s*\(([^)]*)\)")


# ---------------------------------------------------------------------------------------------------
# What exists: sample names and labels from shared/metrics.py, recorded series from rules.yml
# ---------------------------------------------------------------------------------------------------


def declared_metrics() -> Iterator[MetricWrapperBase]:
    for value in vars(metrics).values():
        if isinstance(value, MetricWrapperBase):
            yield value


def sample_labels() -> dict[str, set[str]]:
    """Every sample name Prometheus will store for shared/metrics.py, with its labels."""
    suffixes = {"counter": ("_total", "_created"), "gauge": ("",),
                "histogram": ("_bucket", "_count", "_sum", "_created"), "summary": ("_count", "_sum", "_created")}
    out: dict[str, set[str]] = {}
    for metric in declared_metrics():
        labels = set(getattr(metric, "_labelnames", ()))
        for family in metric.describe():
            for suffix in suffixes[family.type]:
                extra = {"le"} if suffix == "_bucket" else set()
                out[family.name + suffix] = labels | extra
    return out


SAMPLES = sample_labels()


def rules() -> list[dict[str, Any]]:
    doc = yaml.safe_load(RULES.read_text())
    return [rule for group in doc["groups"] for rule in group["rules"]]


def recorded() -> dict[str, set[str]]:
    """Recording rules' series. Their labels: what survives their aggregation (none, here)."""
    return {rule["record"]: set() for rule in rules() if "record" in rule}


KNOWN = {**SAMPLES, **recorded(), "up": set()}


def dashboard() -> dict[str, Any]:
    data: dict[str, Any] = json.loads(DASHBOARD.read_text())
    return data


def panels() -> list[dict[str, Any]]:
    return [p for p in dashboard()["panels"] if p["type"] != "row"]


def exprs_of(panel: dict[str, Any]) -> list[str]:
    return [t["expr"] for t in panel.get("targets", [])]


def all_dashboard_exprs() -> list[str]:
    return [e for p in panels() for e in exprs_of(p)]


def all_rule_exprs() -> list[str]:
    return [str(rule["expr"]) for rule in rules()]


# ---------------------------------------------------------------------------------------------------
# A small PromQL reader: enough to pull metric names, label matchers and grouping labels
# ---------------------------------------------------------------------------------------------------


def metric_names(expr: str) -> set[str]:
    # Strip label matchers and grouping clauses first, so label names are not read as metrics.
    bare = GROUPING_RE.sub("", re.sub(r"\{[^}]*\}", "", expr))
    return set(METRIC_RE.findall(bare))


def matchers(expr: str) -> list[tuple[str, str, str, str]]:
    """(metric, label, operator, value) for every `metric{label op "value"}`."""
    return [(name, *m) for name, body in SELECTOR_RE.findall(expr) for m in MATCHER_RE.findall(body)]


def grouping_labels(expr: str) -> set[str]:
    return {label.strip() for body in GROUPING_RE.findall(expr) for label in body.split(",") if label.strip()}


def test_the_promql_reader_reads_what_the_checks_rely_on() -> None:
    expr = ('histogram_quantile(0.95, sum by (le, stage) (rate(sayso_stage_seconds_bucket{stage="llm"}[5m])))'
            ' > on() group_left() sayso:t_max_seconds')
    assert metric_names(expr) == {"sayso_stage_seconds_bucket", "sayso:t_max_seconds"}
    assert matchers(expr) == [("sayso_stage_seconds_bucket", "stage", "=", "llm")]
    assert grouping_labels(expr) == {"le", "stage"}
    assert metric_names("sum(rate(sayso_decisoins_total[5m]))") == {"sayso_decisoins_total"}


# ---------------------------------------------------------------------------------------------------
# The dashboard
# ---------------------------------------------------------------------------------------------------


def test_dashboard_loads_and_uses_the_provisioned_data_source() -> None:
    dash = dashboard()
    assert dash["uid"] == "sayso-overview" and dash["panels"]
    source = yaml.safe_load((PROVISIONING / "datasources/prometheus.yml").read_text())["datasources"][0]
    assert source["type"] == "prometheus" and source["url"] == "http://prometheus:9090"
    for panel in panels():
        assert panel["datasource"] == {"type": "prometheus", "uid": source["uid"]}, panel["title"]
        for target in panel["targets"]:
            assert target["datasource"]["uid"] == source["uid"], panel["title"]


def test_dashboard_provider_reads_the_folder_compose_mounts() -> None:
    provider = yaml.safe_load((PROVISIONING / "dashboards/sayso.yml").read_text())["providers"][0]
    compose = yaml.safe_load((REPO / "docker-compose.yml").read_text())
    mounts = compose["services"]["grafana"]["volumes"]
    assert f"./deploy/grafana/dashboards:{provider['options']['path']}:ro" in mounts
    assert "./deploy/grafana/provisioning:/etc/grafana/provisioning:ro" in mounts


def test_panel_ids_are_unique_and_panels_do_not_overlap() -> None:
    every = dashboard()["panels"]
    ids = [p["id"] for p in every]
    assert len(ids) == len(set(ids))
    cells: dict[tuple[int, int], str] = {}
    for p in every:
        g = p["gridPos"]
        assert 0 <= g["x"] and g["x"] + g["w"] <= 24, p["title"]
        for x in range(g["x"], g["x"] + g["w"]):
            for y in range(g["y"], g["y"] + g["h"]):
                assert (x, y) not in cells, f"{p['title']!r} overlaps {cells[(x, y)]!r}"
                cells[(x, y)] = p["title"]


@pytest.mark.parametrize("title", REQUIRED_PANELS)
def test_required_panel_is_present_and_queries_its_metric(title: str) -> None:
    by_title = {p["title"]: p for p in panels()}
    assert title in by_title, f"panel {title!r} is missing; panels: {sorted(by_title)}"
    metric, labels = REQUIRED_PANELS[title]
    exprs = exprs_of(by_title[title])
    assert any(metric in metric_names(e) for e in exprs), f"{title!r} does not query {metric}"
    assert labels <= set().union(*(grouping_labels(e) for e in exprs)), f"{title!r} not broken down by {labels}"


def test_stage_latency_shows_p50_and_p95_of_every_stage() -> None:
    panel = next(p for p in panels() if p["title"] == "Stage latency p50 / p95")
    quantiles = {float(q) for e in exprs_of(panel) for q in re.findall(r"histogram_quantile\(\s*([0-9.]+)", e)}
    assert quantiles == {0.5, 0.95}
    # Grouped by stage with no stage filter: every stage of Eq. 14 gets its line.
    assert all(label != "stage" for e in exprs_of(panel) for _, label, _, _ in matchers(e))


def test_t_total_panel_draws_the_budget_from_the_rules() -> None:
    panel = next(p for p in panels() if p["title"] == "T_total p95 vs T_max")
    names = set().union(*(metric_names(e) for e in exprs_of(panel)))
    assert "sayso:t_max_seconds" in names and "sayso:t_max_seconds" in recorded()


# ---------------------------------------------------------------------------------------------------
# Dashboard and rules against shared/metrics.py
# ---------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("where", ["dashboard", "rules"])
def test_every_metric_queried_exists_in_shared_metrics(where: str) -> None:
    exprs = all_dashboard_exprs() if where == "dashboard" else all_rule_exprs()
    assert exprs
    for expr in exprs:
        unknown = metric_names(expr) - set(KNOWN)
        assert not unknown, f"{where}: {sorted(unknown)} not defined in shared/metrics.py (or rules.yml) in {expr}"


@pytest.mark.parametrize("where", ["dashboard", "rules"])
def test_every_label_used_exists_on_the_metric(where: str) -> None:
    exprs = all_dashboard_exprs() if where == "dashboard" else all_rule_exprs()
    for expr in exprs:
        names = metric_names(expr)
        available = TARGET_LABELS | set().union(*(KNOWN[n] for n in names if n in KNOWN))
        missing = grouping_labels(expr) - available
        assert not missing, f"{where}: grouping by {sorted(missing)}, which {sorted(names)} do not carry: {expr}"
        for metric, label, _, _ in matchers(expr):
            assert label in KNOWN.get(metric, set()) | TARGET_LABELS, f"{where}: {metric} has no label {label}"


@pytest.mark.parametrize("where", ["dashboard", "rules"])
def test_label_values_matched_are_values_the_code_emits(where: str) -> None:
    exprs = all_dashboard_exprs() if where == "dashboard" else all_rule_exprs()
    for expr in exprs:
        for metric, label, op, value in matchers(expr):
            if op != "=":
                continue
            allowed = SUPPRESSION_REASONS if (metric.startswith("sayso_suppressions") and label == "reason") \
                else LABEL_VALUES.get(label)
            if label == "job":
                allowed = {"sayso"}
            if allowed is not None:
                assert value in allowed, f"{where}: {metric}{{{label}={value!r}}} matches nothing the code emits"


# ---------------------------------------------------------------------------------------------------
# Rules against the settings they stand for
# ---------------------------------------------------------------------------------------------------


def rule(name: str) -> dict[str, Any]:
    return next(r for r in rules() if r.get("alert") == name or r.get("record") == name)


def test_rules_cover_the_latency_budget_and_the_failure_modes() -> None:
    alerts = {r["alert"] for r in rules() if "alert" in r}
    assert {"SaysoLatencyBudgetExceeded", "SaysoFallbackRateHigh", "SaysoServiceDown", "SaysoHandOffsRetrying",
            "SaysoModelNotReady", "SaysoDeliveriesDeadLettered", "SaysoQueueDepthHigh"} <= alerts
    for r in rules():
        if "alert" in r:
            assert r["labels"]["severity"] in ("warning", "critical") and r["annotations"]["summary"], r["alert"]


def test_t_max_in_the_rules_is_the_default_of_sayso_t_max_s() -> None:
    default = Settings.model_fields["t_max_s"].default
    assert rule("sayso:t_max_seconds")["expr"] == f"vector({default:g})"
    assert "sayso_total_seconds_bucket" in metric_names(rule("sayso:total_seconds:p95_5m")["expr"])
    assert "sayso:t_max_seconds" in metric_names(rule("SaysoLatencyBudgetExceeded")["expr"])


def test_fallback_rate_divides_fallbacks_by_decisions() -> None:
    expr = rule("sayso:fallback_ratio:10m")["expr"]
    numerator, _, denominator = expr.partition("/")
    assert metric_names(numerator) == {"sayso_fallbacks_total"}
    assert metric_names(denominator) == {"sayso_decisions_total"}


def test_queue_alert_fires_before_the_dispatcher_starts_shedding() -> None:
    threshold = float(re.findall(r">\s*([0-9.]+)", rule("SaysoQueueDepthHigh")["expr"])[0])
    assert threshold == 0.8 * Settings.model_fields["queue_max"].default


def test_dead_letter_alert_pages_on_the_reasons_someone_must_fix() -> None:
    """The dispatcher's dead-letter reasons (docs/dispatcher.md): a receiver refusing or down for a whole
    window pages; moot ones (resolved, superseded, acknowledged) and overload (shed) do not."""
    expr = rule("SaysoDeliveriesDeadLettered")["expr"]
    (reason,) = [m for m in matchers(expr) if m[0] == "sayso_dead_letters_total" and m[1] == "reason"]
    assert reason[2] == "=~" and set(reason[3].split("|")) == {"refused", "window", "attempts", "unroutable"}
