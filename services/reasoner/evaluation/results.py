"""What `sayso eval` keeps per scenario (the rows of `--out`, what the report draws) and sums up per
reasoner (its object in the JSON line). The same for the in-process engine and for `--pipeline`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

from services.reasoner.evaluation.quality import message_quality
from services.reasoner.evaluation.scenarios import ScenarioRow
from services.reasoner.evaluation.scoring import Score, score
from shared.contracts import Decision
from shared.policy import Level
from shared.settings import Settings

Row = dict[str, Any]
# Eq. 14's terms, in the order the latency budget adds them up
STAGES = ("camera_s", "heatmap_s", "caption_s", "llm_s", "comm_s")


@dataclass
class Run:
    """One reasoner scored on one file: its summary (its object in the JSON line) and its rows."""

    reasoner: str
    summary: dict[str, Any]
    rows: list[Row]
    pipeline: bool = False
    notes: list[str] = field(default_factory=list)  # how it ran, said on the report (e.g. models not loaded)


def llm_note(mode: str, settings: Settings) -> list[str]:
    """Which LLM an LLM mode was scored with (a file name or a host, never a key), for the report."""
    if mode not in ("hybrid", "llm", "vlm"):
        return []
    notes = []
    if settings.llm_gguf and not settings.llm_base_url:
        notes.append(f"LLM: the local GGUF {Path(settings.llm_gguf).name} in llama.cpp")
    elif settings.llm_base_url:
        notes.append(f"LLM: {settings.llm_model} at {urlsplit(settings.llm_base_url).hostname}")
    vision_url = settings.llm_vision_base_url or settings.llm_base_url
    if (settings.llm_vision_model or settings.llm_vision_base_url) and vision_url:
        notes.append(f"vision model: {settings.llm_vision_model or settings.llm_model} at "
                     f"{urlsplit(vision_url).hostname}")
    elif (settings.llm_vision or mode == "vlm") and settings.llm_base_url:
        notes.append(f"vision: {settings.llm_model} sees the frame and the crop")
    return notes


def _scenario_fields(row: ScenarioRow, reasoner: str) -> Row:
    return {"id": row.id, "reasoner": reasoner, "caption": row.caption, "image": row.image,
            "location_type": row.location_type,
            "zone": row.zone, "people_count": row.people_count, "vulnerable_present": row.vulnerable_present,
            "expected": row.expected.model_dump(mode="json")}


def scored_row(row: ScenarioRow, decision: Decision, s: Score, reasoner: str, llm_error: str | None = None) -> Row:
    """One scenario's decision (every field the paper's table shows) and its score flags."""
    latency = decision.latency
    return {
        **_scenario_fields(row, reasoner),
        "hazard": decision.hazard, "hazard_detected": decision.hazard_detected,
        "criticality_level": decision.criticality_level.value, "time_sensitivity": decision.time_sensitivity.value,
        "feasibility": decision.feasibility.value, "risk_score": decision.risk_score,
        "criticality": decision.criticality.value, "tone": decision.tone, "character": decision.character.value,
        "alarm": decision.alarm, "recipients": [r.value for r in decision.recipients], "message": decision.message,
        "source": decision.source.value, "rationale": decision.rationale,
        "images_sent": [i.model_dump(mode="json") for i in decision.images_sent],
        "latency_s": latency.total_s, "stages": {stage: getattr(latency, stage) for stage in STAGES},
        "llm_error": llm_error,
        **vars(s),
    }


def decision_row(row: ScenarioRow, decision: Decision, reasoner: str, t_max_s: float,
                 llm_error: str | None = None) -> Row:
    """Score a decision against the row's expectations and keep both."""
    s = score(decision, row.expected.hazard, row.expected.criticality, t_max_s)
    return scored_row(row, decision, s, reasoner, llm_error)


def error_row(row: ScenarioRow, reasoner: str, error: str) -> Row:
    """A scenario no decision came for: scored as a miss on every measure."""
    return {**_scenario_fields(row, reasoner), "error": error}


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, math.ceil(q * len(ordered)) - 1))]


def stage_latency(rows: list[Row]) -> dict[str, dict[str, float | int]]:
    """Per stage of Eq. 14 (and the total): how many rows it ran in, its mean and p95, in seconds."""
    out: dict[str, dict[str, float | int]] = {}
    for stage in (*STAGES, "total_s"):
        values = [v for r in rows if "error" not in r
                  if (v := r["latency_s"] if stage == "total_s" else r["stages"][stage]) is not None]
        if values:
            out[stage] = {"n": len(values), "mean_s": round(sum(values) / len(values), 6),
                          "p95_s": round(percentile(values, 0.95), 6)}
    return out


def summarise(rows: list[Row], reasoner: str, **extra: Any) -> dict[str, Any]:
    """The reasoner's object in the JSON line: INTERFACES.md's keys first, then the extras given."""
    n = len(rows)
    scored = [r for r in rows if "error" not in r]

    def share(flag: str) -> float:
        return round(sum(bool(r[flag]) for r in scored) / n, 4)

    def count(flag: str) -> int:
        return sum(bool(r[flag]) for r in scored)

    lat = round(sum(r["latency"] for r in scored) / n, 4)
    epsilon = round(0.25 * (share("hazard_ok") + share("message_ok") + share("coordination_ok") + lat), 4)
    totals = [r["latency_s"] or 0.0 for r in scored]
    return {
        "n": n,
        "hazard_accuracy": share("hazard_ok"),
        "criticality_accuracy": share("criticality_ok"),
        "message_alignment": share("message_ok"),
        "coordination": share("coordination_ok"),
        "latency_compliance": lat,
        "epsilon": epsilon,
        "alarm_violations": count("alarm_violation"),
        "under_escalations": count("under_escalation"),
        "over_escalations": count("over_escalation"),
        "false_alarms": count("false_alarm"),
        "errors": n - len(scored),
        "reasoner": reasoner,
        **extra,
        "message_quality": message_quality([(Level(r["criticality"]), r["message"]) for r in scored
                                            if r["hazard_detected"]]),
        "mean_latency_ms": round(1000 * sum(totals) / len(totals), 3) if totals else 0.0,
        "stage_latency": stage_latency(rows),
    }
