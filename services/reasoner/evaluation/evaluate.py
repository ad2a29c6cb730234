"""`sayso eval FILE.jsonl [--reasoner NAME ...] [--out FILE] [--report DIR] [--pipeline]`: score
reasoners on scenarios.

Runs the real reasoner (the same `Engine` the service uses) and the real policy
(`shared.decide.make_decision`) on every scenario, prints one line per scenario, and ends with one
JSON object: n, hazard_accuracy (ε_det), criticality_accuracy, message_alignment (ε_msg),
coordination (ε_coord), latency_compliance (ε_lat), epsilon (Eq. 6, equal weights),
alarm_violations, under_escalations, over_escalations, false_alarms, errors, reasoner, and
llm_failures (scenarios where the LLM was asked and failed, so a local reasoner answered: with
`--reasoner llm` against a dead endpoint that is every row, and the scores are the local reasoner's).

Several `--reasoner` values score each on the same rows: the JSON line's top level is the first
one's object (as with one) and `reasoners` holds one object per reasoner, in the order given.
`--pipeline` sends the rows through a real `sayso up` instead (`pipeline.py`), so every term of
Eq. 14 is measured. `--out` writes one JSON row per scenario and reasoner; `--report DIR` writes
the HTML report (`report.py`). A bad file or option is a clear error and exit status 2.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import sys
import time
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from services.reasoner.engine import MODES, ConfigError, Engine, Verdict, default_mode
from services.reasoner.evaluation.quality import describe
from services.reasoner.evaluation.results import Row, Run, decision_row, error_row, llm_note, summarise
from services.reasoner.evaluation.scenarios import EvalError, Expected, ScenarioRow, load_scenarios
from services.reasoner.scene import SceneInput
from services.reasoner.worker import delivery_margin_s
from shared.contracts import AssessmentEvent, Latency
from shared.decide import make_decision
from shared.policy import Level
from shared.settings import Settings

__all__ = ["EvalError", "Expected", "ScenarioRow", "load_scenarios", "main", "run_eval"]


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


def print_row(row: Row) -> None:
    """One line per scenario as it is scored."""
    if "error" in row:
        print(f"{row['id']:>8}  ERROR {row['error']}")
        return
    expected = row["expected"]
    mark = "ok " if row["hazard_ok"] and row["criticality_ok"] else "MISS"
    what = (row["caption"] or f"[image {Path(row['image']).name}]") if row.get("image") else row["caption"]
    print(f"{row['id']:>8} {mark} {row['hazard']:>15} {row['criticality']:>6} "
          f"(expected {'/'.join(expected['hazard'])} {'/'.join(expected['criticality'])})  {what[:60]}")


def scene_for(row: ScenarioRow, engine: Engine) -> SceneInput:
    """The row as the reasoner reads it; its image (and the box's crop) only where a model sees images."""
    if row.image is None or engine.vlm is None:
        return SceneInput.build(row.caption, row.context())
    frame, crop = row.images(engine.vlm.image_max_side, engine.vlm.image_max_bytes)
    return SceneInput.build(row.caption, row.context(), frame_jpeg=frame, crop_jpeg=crop)


async def run_eval(rows: list[ScenarioRow], engine: Engine, t_max_s: float) -> tuple[dict[str, Any], list[Row]]:
    """Every scenario through the engine and the policy, in process: the summary and the rows."""
    budget = t_max_s - delivery_margin_s(t_max_s)
    out_rows: list[Row] = []
    llm_failures = 0
    changes = {"asked": 0, "raised": 0, "lowered": 0, "kept": 0, "refused": 0}
    for row in rows:
        try:
            scene = scene_for(row, engine)
            verdict = await engine.final(scene, budget)
            event = AssessmentEvent(observation_id=f"eval-{len(out_rows)}", robot_id="eval", context=row.context(),
                                    captured_at=datetime.now(UTC), assessment=verdict.assessment,
                                    source=verdict.source, caption=scene.caption,
                                    latency=Latency(llm_s=verdict.elapsed_s),
                                    images_sent=list(verdict.images_sent))
            decision = make_decision(event)
            llm_failures += verdict.llm_error is not None
            count_change(changes, verdict, decision.criticality)
        except Exception as exc:  # a reasoner that cannot decide is scored, not fatal
            out_rows.append(error_row(row, engine.mode, f"{type(exc).__name__}: {exc}"))
            print_row(out_rows[-1])
            continue
        out_rows.append(decision_row(row, decision, engine.mode, t_max_s, verdict.llm_error))
        print_row(out_rows[-1])
    # llm_changes: how often the LLM was asked, and what it did to the level against the local triage:
    # raised / lowered (the final level moved), kept (it agreed), refused (it proposed another level
    # and the guard or hybrid's gate kept the triage)
    summary = summarise(out_rows, engine.mode, llm_failures=llm_failures, llm_changes=changes, pipeline=False)
    return summary, out_rows


def make_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="sayso eval", description="Score reasoners on a JSONL scenario file.")
    p.add_argument("file", type=Path, nargs="?", help="scenario file, one JSON object per line")
    p.add_argument("--reasoner", nargs="+", default=None, metavar="NAME",
                   help=f"one or more of {', '.join(MODES)}, each scored on the same rows (default: "
                        "SAYSO_REASONER, else hybrid with an LLM configured, else rules)")
    p.add_argument("--out", type=Path, default=None, help="write per-scenario rows here (JSONL)")
    p.add_argument("--report", type=Path, default=None, metavar="DIR",
                   help="write DIR/index.html, one self-contained page, and the PNG figures it shows "
                        "(needs matplotlib: pip install 'sayso[report]')")
    p.add_argument("--pipeline", action="store_true",
                   help="send the rows through a real `sayso up` (captions supplied), measuring every stage of "
                        "Eq. 14 (T_camera, T_heatmap, T_caption, T_llm, T_comm) instead of the reasoner alone")
    return p


def load_engine(engine: Engine) -> str | None:
    """Load what the engine scores with, as served; a sentence when the reasoner cannot run at all."""
    if engine.uses_semantic:
        started = time.perf_counter()
        engine.semantic.load()
        if not engine.semantic.ready:
            return engine.semantic.status()
        print(f"semantic model loaded in {time.perf_counter() - started:.1f} s", file=sys.stderr)
    elif engine.uses_backstop:  # the default reasoner's backstop: scored as served once loaded
        engine.semantic.load()
        if not engine.semantic.ready:
            print(f"sayso eval: semantic backstop not loaded ({engine.semantic.status()}); rules alone",
                  file=sys.stderr)
    return None


def evaluate_in_process(rows: list[ScenarioRow], engine: Engine, settings: Settings) -> Run:
    async def go() -> tuple[dict[str, Any], list[Row]]:
        try:
            await engine.start()  # a local GGUF model loads before scoring, as served
            return await run_eval(rows, engine, settings.t_max_s)
        finally:
            await engine.aclose()

    summary, out_rows = asyncio.run(go())
    return Run(engine.mode, summary, out_rows, notes=llm_note(engine.mode, settings))


def choose_modes(args: argparse.Namespace, settings: Settings) -> list[str]:
    """The reasoners to score, in the order given. `--reasoner NAME FILE` (the file after one name, as
    before several were allowed) still works: a last value that is no reasoner is the file."""
    modes: list[str] = list(args.reasoner or [default_mode(settings)])
    if args.file is None and args.reasoner and modes[-1] not in MODES:
        args.file = Path(modes.pop())
    if args.file is None:
        raise EvalError("give a scenario file: sayso eval FILE.jsonl [--reasoner NAME ...]")
    unknown = [m for m in modes if m not in MODES]
    if unknown or not modes:
        raise EvalError(f"unknown reasoner {' '.join(unknown) or '(none given)'}; choose from {', '.join(MODES)}")
    repeated = sorted({m for m in modes if modes.count(m) > 1})
    if repeated:
        raise EvalError(f"--reasoner {' '.join(repeated)} given more than once; name each reasoner once")
    return modes


def main(argv: list[str]) -> int:
    parser = make_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    settings = Settings()
    try:
        modes = choose_modes(args, settings)
        rows = load_scenarios(args.file)
        if args.report is not None:
            from services.reasoner.evaluation.report import prepare_report_dir

            prepare_report_dir(args.report)
        engines = [Engine.from_settings(settings, mode) for mode in modes]
    except (EvalError, ConfigError) as exc:
        print(f"sayso eval: {exc}", file=sys.stderr)
        return 2
    runs: list[Run] = []
    for engine in engines:
        print(f"== {engine.mode}{' through sayso up' if args.pipeline else ''}: {len(rows)} scenarios", flush=True)
        if args.pipeline:
            from services.reasoner.evaluation.pipeline import PipelineError, evaluate_through_pipeline

            asyncio.run(engine.aclose())  # only its configuration was checked; `sayso up` runs the reasoner
            try:
                runs.append(evaluate_through_pipeline(rows, engine.mode, settings, on_row=print_row))
            except PipelineError as exc:
                print(f"sayso eval: {exc}", file=sys.stderr)
                return 1
            continue
        problem = load_engine(engine)
        if problem is not None:
            print(f"sayso eval: {problem}", file=sys.stderr)
            return 1
        runs.append(evaluate_in_process(rows, engine, settings))
    if args.out is not None:
        try:
            args.out.write_text("".join(json.dumps(r, ensure_ascii=False) + "\n" for run in runs for r in run.rows),
                                encoding="utf-8")
        except OSError as exc:
            print(f"sayso eval: cannot write {args.out} ({exc})", file=sys.stderr)
            return 2
    for run in runs:
        for text in describe(run.summary["message_quality"]):
            print(f"{run.reasoner}: {text}" if len(runs) > 1 else text)
    line: dict[str, Any] = {**runs[0].summary, "reasoners": [run.summary for run in runs]}
    if args.report is not None:
        from services.reasoner.evaluation.report import write_report

        try:
            page = write_report(args.report, runs, source=args.file, t_max_s=settings.t_max_s)
        except OSError as exc:
            print(f"sayso eval: cannot write the report in {args.report} ({exc})", file=sys.stderr)
            return 2
        print(f"report: {page}", file=sys.stderr)
        line["report"] = str(page)
    print(json.dumps(line), flush=True)
    return 0
