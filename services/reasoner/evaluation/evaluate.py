"""`sayso eval FILE.jsonl [--reasoner NAME] [--out FILE]`: score a reasoner on scenarios.

Runs the real reasoner (the same `Engine` the service uses) and the real policy
(`shared.decide.make_decision`) on every scenario, prints one line per scenario, and ends with one
JSON object: n, hazard_accuracy (ε_det), criticality_accuracy, message_alignment (ε_msg),
coordination (ε_coord), latency_compliance (ε_lat), epsilon (Eq. 6, equal weights),
alarm_violations, under_escalations, over_escalations, false_alarms, errors, reasoner, and
llm_failures (scenarios where the LLM was asked and failed, so a local reasoner answered: with
`--reasoner llm` against a dead endpoint that is every row, and the scores are the local reasoner's).
`--out` writes one JSON row per scenario. A bad file is a clear error and exit status 2.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import sys
import time
from datetime import UTC, datetime
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from services.reasoner.engine import MODES, ConfigError, Engine, Verdict, default_mode
from services.reasoner.evaluation.quality import describe, message_quality
from services.reasoner.evaluation.scoring import Score, score
from services.reasoner.scene import SceneInput
from services.reasoner.worker import delivery_margin_s
from shared.contracts import AssessmentEvent, Context, Latency, LocationType, known_hazards
from shared.decide import make_decision
from shared.ids import SafeId
from shared.policy import Level
from shared.settings import Settings


class EvalError(Exception):
    """A problem with the command line or the scenario file; the message says what to fix."""


class Expected(BaseModel):
    model_config = ConfigDict(extra="forbid")
    hazard: Annotated[list[str], Field(min_length=1)]
    criticality: Annotated[list[Level], Field(min_length=1)]

    @field_validator("hazard")
    @classmethod
    def _known(cls, value: list[str]) -> list[str]:
        unknown = sorted(set(value) - known_hazards())
        if unknown:
            raise ValueError(f"unknown hazard(s) {unknown}; expected from {sorted(known_hazards())}")
        return value


class ScenarioRow(BaseModel):
    model_config = ConfigDict(extra="ignore")
    id: Annotated[str, Field(min_length=1, max_length=200)]
    caption: Annotated[str, Field(min_length=1, max_length=2000)]
    location_type: LocationType
    zone: SafeId = "eval"
    people_count: Annotated[int, Field(ge=0, le=100_000)] = 0
    vulnerable_present: bool = False
    expected: Expected

    def context(self) -> Context:
        return Context(location_type=self.location_type, zone=self.zone, people_count=self.people_count,
                       vulnerable_present=self.vulnerable_present)


def load_scenarios(path: Path) -> list[ScenarioRow]:
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except FileNotFoundError:
        raise EvalError(f"{path}: no such file; give a JSONL scenario file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise EvalError(f"{path}: cannot read it as UTF-8 text ({exc})") from None
    rows: list[ScenarioRow] = []
    seen: set[str] = set()
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            doc = json.loads(line)
        except json.JSONDecodeError as exc:
            raise EvalError(f"{path}:{number}: not valid JSON ({exc.msg}); write one JSON object per line") from None
        if not isinstance(doc, dict):
            raise EvalError(f"{path}:{number}: each line must be a JSON object, got {type(doc).__name__}")
        try:
            row = ScenarioRow.model_validate(doc)
        except ValidationError as exc:
            problems = "; ".join(f"{'.'.join(str(x) for x in e['loc'])}: {e['msg']}" for e in exc.errors())
            raise EvalError(f"{path}:{number}: {problems}") from None
        if row.id in seen:
            raise EvalError(f"{path}:{number}: duplicate id {row.id!r}; ids must be unique")
        seen.add(row.id)
        rows.append(row)
    if not rows:
        raise EvalError(f"{path}: no scenarios in the file")
    return rows


def count_change(changes: dict[str, int], verdict: Verdict, final: Level) -> None:
    asked = verdict.llm_level is not None or verdict.llm_error is not None
    if not asked or verdict.triage_level is None:
        return
    changes["asked"] += 1
    if verdict.llm_level is None:
        return  # it failed: llm_failures counts those
    if final > verdict.triage_level:
        changes["raised"] += 1
    elif final < verdict.triage_level:
        changes["lowered"] += 1
    elif verdict.llm_level == verdict.triage_level:
        changes["kept"] += 1
    else:
        changes["refused"] += 1


def _mean(values: list[float]) -> float:
    return round(sum(values) / len(values), 4) if values else 0.0


Rows = list[dict[str, Any]]


async def run_eval(rows: list[ScenarioRow], engine: Engine, t_max_s: float) -> tuple[dict[str, Any], Rows]:
    budget = t_max_s - delivery_margin_s(t_max_s)
    scores: list[Score] = []
    quality_rows: list[tuple[Level, str]] = []
    out_rows: list[dict[str, Any]] = []
    errors = 0
    llm_failures = 0
    changes = {"asked": 0, "raised": 0, "lowered": 0, "kept": 0, "refused": 0}
    for row in rows:
        scene = SceneInput.build(row.caption, row.context())
        try:
            verdict = await engine.final(scene, budget)
            event = AssessmentEvent(observation_id=f"eval-{len(out_rows)}", robot_id="eval", context=row.context(),
                                    captured_at=datetime.now(UTC), assessment=verdict.assessment,
                                    source=verdict.source, caption=scene.caption,
                                    latency=Latency(llm_s=verdict.elapsed_s))
            decision = make_decision(event)
            llm_failures += verdict.llm_error is not None
            count_change(changes, verdict, decision.criticality)
        except Exception as exc:  # a reasoner that cannot decide is scored, not fatal
            errors += 1
            out_rows.append({"id": row.id, "error": f"{type(exc).__name__}: {exc}"})
            print(f"{row.id:>8}  ERROR {type(exc).__name__}: {exc}")
            continue
        s = score(decision, row.expected.hazard, row.expected.criticality, t_max_s)
        if decision.hazard_detected:
            quality_rows.append((decision.criticality, decision.message))
        scores.append(s)
        mark = "ok " if s.hazard_ok and s.criticality_ok else "MISS"
        print(f"{row.id:>8} {mark} {decision.hazard:>15} {decision.criticality.value:>6} "
              f"(expected {'/'.join(row.expected.hazard)} {'/'.join(x.value for x in row.expected.criticality)})"
              f"  {row.caption[:60]}")
        out_rows.append({
            "id": row.id, "caption": row.caption, "expected": row.expected.model_dump(mode="json"),
            "hazard": decision.hazard, "criticality": decision.criticality.value,
            "risk_score": decision.risk_score, "alarm": decision.alarm,
            "recipients": [r.value for r in decision.recipients], "message": decision.message,
            "source": decision.source.value, "rationale": decision.rationale,
            "latency_s": decision.latency.total_s, "llm_error": verdict.llm_error,
            **{k: v for k, v in vars(s).items()},
        })
    n = len(rows)

    def share(flag: str) -> float:
        return round(sum(getattr(s, flag) for s in scores) / n, 4)

    lat = round(sum(s.latency for s in scores) / n, 4)
    epsilon = round(0.25 * (share("hazard_ok") + share("message_ok") + share("coordination_ok") + lat), 4)
    summary: dict[str, Any] = {
        "n": n,
        "hazard_accuracy": share("hazard_ok"),
        "criticality_accuracy": share("criticality_ok"),
        "message_alignment": share("message_ok"),
        "coordination": share("coordination_ok"),
        "latency_compliance": lat,
        "epsilon": epsilon,
        "alarm_violations": sum(s.alarm_violation for s in scores),
        "under_escalations": sum(s.under_escalation for s in scores),
        "over_escalations": sum(s.over_escalation for s in scores),
        "false_alarms": sum(s.false_alarm for s in scores),
        "errors": errors,
        "reasoner": engine.mode,
        "llm_failures": llm_failures,
        # how often the LLM was asked, and what it did to the level against the local triage:
        # raised / lowered (the final level moved), kept (it agreed), refused (it proposed another
        # level and the guard or hybrid's gate kept the triage)
        "llm_changes": changes,
        "message_quality": message_quality(quality_rows),
        "mean_latency_ms": round(1000 * _mean([r["latency_s"] or 0.0 for r in out_rows if "latency_s" in r]), 3),
    }
    return summary, out_rows


def make_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="sayso eval", description="Score a reasoner on a JSONL scenario file.")
    p.add_argument("file", type=Path, help="scenario file, one JSON object per line")
    p.add_argument("--reasoner", choices=MODES, default=None,
                   help="default: SAYSO_REASONER, else hybrid with an LLM configured, else rules")
    p.add_argument("--out", type=Path, default=None, help="write per-scenario rows here (JSONL)")
    return p


def main(argv: list[str]) -> int:
    parser = make_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    settings = Settings()
    mode = args.reasoner or default_mode(settings)
    try:
        rows = load_scenarios(args.file)
        engine = Engine.from_settings(settings, mode)
    except (EvalError, ConfigError) as exc:
        print(f"sayso eval: {exc}", file=sys.stderr)
        return 2
    if mode == "semantic" or engine.uses_semantic:
        started = time.perf_counter()
        engine.semantic.load()
        if not engine.semantic.ready:
            print(f"sayso eval: {engine.semantic.status()}", file=sys.stderr)
            return 1
        print(f"semantic model loaded in {time.perf_counter() - started:.1f} s", file=sys.stderr)
    elif engine.uses_backstop:  # the default reasoner's backstop: scored as served once loaded
        engine.semantic.load()
        if not engine.semantic.ready:
            print(f"sayso eval: semantic backstop not loaded ({engine.semantic.status()}); rules alone",
                  file=sys.stderr)

    async def go() -> tuple[dict[str, Any], list[dict[str, Any]]]:
        try:
            await engine.start()  # a local GGUF model loads before scoring, as served
            return await run_eval(rows, engine, settings.t_max_s)
        finally:
            await engine.aclose()

    summary, out_rows = asyncio.run(go())
    if args.out is not None:
        try:
            args.out.write_text("".join(json.dumps(r, ensure_ascii=False) + "\n" for r in out_rows), encoding="utf-8")
        except OSError as exc:
            print(f"sayso eval: cannot write {args.out} ({exc})", file=sys.stderr)
            return 2
    for line in describe(summary["message_quality"]):
        print(line)
    print(json.dumps(summary), flush=True)
    return 0
