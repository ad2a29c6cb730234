"""`sayso bench reasoner [--n N]`: local assessment latency per reasoner (rules, rules + backstop,
semantic, baseline); `sayso bench backstop`: the backstop's thresholds by cross-validation.

Times `assess` (caption → Assessment, message included) over a fixed set of captions, after one
warm-up pass; prints median and p95 in milliseconds per reasoner and the semantic model's load
time, and ends with one JSON line of those figures.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

from services.reasoner.engine import LocalReasoner
from services.reasoner.evaluation.scenarios import EvalError, load_scenarios
from services.reasoner.rules import RulesReasoner, normalise
from services.reasoner.rules.baseline import BaselineReasoner
from services.reasoner.scene import SceneInput
from services.reasoner.semantic import SemanticReasoner, calibration
from services.reasoner.semantic.prototypes import prototypes
from services.reasoner.semantic.reasoner import BACKSTOP_FLOOR, BACKSTOP_HAZARDS, BACKSTOP_LEVELS, BACKSTOP_MARGIN
from shared.contracts import Context
from shared.policy import Level
from shared.settings import Settings

# The labelled regression files the backstop is calibrated on (a source checkout's tests; never a blind file).
DATA_DIR = Path(__file__).resolve().parents[3] / "tests" / "reasoner" / "data"

CAPTIONS = (
    ("a person holding a knife near other people", "corridor"),
    ("a knife next to a cutting board with bread", "kitchen"),
    ("a person lying on the floor", "corridor"),
    ("a toy gun on a shelf with stuffed animals", "playroom"),
    ("a trash bag and a mop in a hallway", "corridor"),
    ("people panicking and running toward the exit", "lobby"),
    ("spilled coffee on the floor near the elevator", "lobby"),
    ("a suitcase left alone in the departure hall", "airport"),
    ("a fire extinguisher blocking a doorway", "corridor"),
    ("a pan on fire on a stove", "kitchen"),
    ("candles burning on a birthday cake", "party_room"),
    ("a long empty corridor with fluorescent lights", "corridor"),
)


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, round(q * (len(ordered) - 1))))]


def time_reasoner(reasoner: LocalReasoner, scenes: list[SceneInput], n: int) -> dict[str, float]:
    for s in scenes:  # warm-up
        reasoner.assess(s)
    times = []
    for i in range(n):
        s = scenes[i % len(scenes)]
        t0 = time.perf_counter()
        reasoner.assess(s)
        times.append((time.perf_counter() - t0) * 1000)
    return {"median_ms": round(statistics.median(times), 3), "p95_ms": round(percentile(times, 0.95), 3),
            "n": n}


def main(argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="sayso bench reasoner")
    p.add_argument("--n", type=int, default=300, help="assessments per local reasoner (semantic: n/3)")
    args = p.parse_args(argv)
    scenes = [SceneInput.build(c, Context(location_type=loc, zone="bench", people_count=2)) for c, loc in CAPTIONS]
    figures: dict[str, object] = {}
    for reasoner in (RulesReasoner(), BaselineReasoner()):
        figures[reasoner.name] = time_reasoner(reasoner, scenes, args.n)
    semantic = SemanticReasoner(Settings().embedder)
    t0 = time.perf_counter()
    semantic.load()
    if semantic.ready:
        figures["semantic_load_s"] = round(time.perf_counter() - t0, 2)
        figures["semantic"] = time_reasoner(semantic, scenes, max(1, args.n // 3))
        # the default reasoner as served: rules, with the semantic backstop on captions without a cue
        figures["rules_backstop"] = time_reasoner(RulesReasoner(backstop=semantic.backstop), scenes, args.n)
    else:
        figures["semantic"] = {"error": semantic.status()}
    for name in ("rules", "rules_backstop", "semantic", "baseline"):
        f = figures.get(name)
        if isinstance(f, dict) and "median_ms" in f:
            print(f"{name:>9}: median {f['median_ms']:.3f} ms, p95 {f['p95_ms']:.3f} ms over {f['n']} assessments")
        elif f is not None:
            print(f"{name:>9}: {f}")
    if "semantic_load_s" in figures:
        print(f"semantic model load: {figures['semantic_load_s']} s")
    print(json.dumps(figures), flush=True)
    return 0


def main_backstop(argv: list[str]) -> int:
    """`sayso bench backstop [FILE ...]`: the backstop's thresholds by leave-one-file-out cross-validation on
    the labelled files (default: tests/reasoner/data/*.jsonl), with the real MiniLM; one JSON line at the end."""
    p = argparse.ArgumentParser(prog="sayso bench backstop")
    p.add_argument("files", nargs="*", type=Path, help=f"labelled scenario files (default: {DATA_DIR}/*.jsonl)")
    p.add_argument("--cost", type=float, default=calibration.COST, help="what one false raise costs, in true raises")
    args = p.parse_args(argv)
    files = args.files or sorted(DATA_DIR.glob("*.jsonl"))
    if not files:
        print(f"sayso bench backstop: no labelled files (looked in {DATA_DIR})", file=sys.stderr)
        return 2
    semantic = SemanticReasoner(Settings().embedder)
    semantic.load()
    if not semantic.ready:
        print(f"sayso bench backstop: {semantic.status()}", file=sys.stderr)
        return 2
    labels = [(h, level) for h, level, _ in prototypes()]
    examples: list[calibration.Example] = []
    no_cue: list[calibration.Example] = []  # the captions the backstop really sees: no rule read them
    plain = RulesReasoner()
    t0 = time.perf_counter()
    for path in files:
        try:
            rows = load_scenarios(path)
        except EvalError as exc:
            print(f"sayso bench backstop: {exc}", file=sys.stderr)
            return 2
        scenes = [SceneInput.build(r.caption, r.context()) for r in rows]
        sims = semantic.similarities([normalise(s) for s in scenes])
        for row, scene, row_sims in zip(rows, scenes, sims, strict=True):
            sim, margin, _ = calibration.features(row_sims, labels, BACKSTOP_HAZARDS, BACKSTOP_LEVELS)
            example = calibration.Example(path.name, any(c is not Level.LOW for c in row.expected.criticality),
                                          sim, margin)
            examples.append(example)
            if not plain.find(scene).cue:
                no_cue.append(example)
    folds = calibration.cross_validate(examples, args.cost)
    chosen = calibration.choose(examples, args.cost)
    tp, fp = sum(f.true_raises for f in folds), sum(f.false_raises for f in folds)
    positives, negatives = sum(e.positive for e in examples), sum(not e.positive for e in examples)
    shipped = calibration.Thresholds(BACKSTOP_FLOOR, BACKSTOP_MARGIN)
    nc_tp, nc_fp = calibration.counts(no_cue, shipped)
    print(f"{len(examples)} labelled captions in {len(files)} files ({positives} Medium/High acceptable, "
          f"{negatives} Low only), embedded in {time.perf_counter() - t0:.1f} s")
    print(f"leave-one-file-out: {tp} true raises, {fp} false raises on the held-out files "
          f"(precision {tp / max(1, tp + fp):.3f}, recall {tp / max(1, positives):.3f}, "
          f"false-raise rate {fp / max(1, negatives):.3f})")
    print(f"chosen on all files: floor {chosen.floor}, margin {chosen.margin} "
          f"(shipped: floor {shipped.floor}, margin {shipped.margin})")
    print(f"shipped thresholds on the {len(no_cue)} captions no rule reads: {nc_tp} true raises, {nc_fp} false")
    print(json.dumps({"examples": len(examples), "files": len(files), "cost": args.cost,
                      "cv_true_raises": tp, "cv_false_raises": fp, "positives": positives, "negatives": negatives,
                      "chosen": {"floor": chosen.floor, "margin": chosen.margin},
                      "shipped": {"floor": shipped.floor, "margin": shipped.margin},
                      "fold_choices": sorted({(f.chosen.floor, f.chosen.margin) for f in folds}),
                      "no_cue": {"n": len(no_cue), "true_raises": nc_tp, "false_raises": nc_fp}}), flush=True)
    return 0
