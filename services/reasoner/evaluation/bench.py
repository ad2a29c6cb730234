"""`sayso bench reasoner [--n N]`: local assessment latency per reasoner (rules, rules + backstop,
semantic, baseline).

Times `assess` (caption → Assessment, message included) over a fixed set of captions, after one
warm-up pass; prints median and p95 in milliseconds per reasoner and the semantic model's load
time, and ends with one JSON line of those figures.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

from services.reasoner.engine import LocalReasoner
from services.reasoner.rules import RulesReasoner
from services.reasoner.rules.baseline import BaselineReasoner
from services.reasoner.scene import SceneInput
from services.reasoner.semantic import SemanticReasoner
from shared.contracts import Context
from shared.settings import Settings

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
