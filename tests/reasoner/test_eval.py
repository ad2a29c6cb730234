"""`sayso eval` over the real reasoner and policy: the JSON line, the targets, the failure mode, bad files."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from services.reasoner.evaluation.evaluate import main
from services.reasoner.evaluation.scoring import register
from shared.policy import Level
from tests.conftest import REPO
from tests.reasoner.fake_llm import FakeLLM

DATA = Path(__file__).with_name("data")
HELD_OUT = sorted(DATA.glob("heldout*.jsonl"))  # where each file came from: docs/reasoner.md, "Held-out files"
SHARED = REPO.parent / "shared" / "scenarios" / "scenarios.jsonl"
KEYS = {"n", "hazard_accuracy", "criticality_accuracy", "message_alignment", "coordination",
        "latency_compliance", "epsilon", "alarm_violations", "under_escalations", "over_escalations", "reasoner"}


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, dict[str, Any] | None, str]:
    code = main(list(argv))
    out = capsys.readouterr()
    lines = out.out.strip().splitlines()
    summary = json.loads(lines[-1]) if code == 0 and lines else None
    return code, summary, out.err


@pytest.mark.parametrize("path", HELD_OUT, ids=lambda p: p.name)
def test_default_offline_reasoner_meets_the_targets_on_held_out_scenarios(
        capsys: pytest.CaptureFixture[str], path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SAYSO_LLM_BASE_URL", raising=False)
    monkeypatch.delenv("SAYSO_REASONER", raising=False)
    code, s, _ = run(capsys, str(path))
    assert code == 0 and s is not None
    assert KEYS <= set(s)
    assert s["reasoner"] == "rules" and s["n"] >= 20
    assert s["criticality_accuracy"] >= 0.9
    assert s["under_escalations"] == 0 and s["alarm_violations"] == 0
    assert s["epsilon"] == pytest.approx(0.25 * (s["hazard_accuracy"] + s["message_alignment"]
                                                 + s["coordination"] + s["latency_compliance"]), abs=1e-3)


def test_held_out_files_cover_every_hazard_and_level() -> None:
    assert len(HELD_OUT) >= 4
    rows = [json.loads(line) for p in HELD_OUT for line in p.read_text().splitlines() if line.strip()]
    hazards = {h for r in rows for h in r["expected"]["hazard"]}
    assert hazards >= {"sharp_object", "weapon", "person_down", "distress", "fire_smoke", "spill", "obstruction",
                       "unattended_item", "trash", "none"}
    assert {c for r in rows for c in r["expected"]["criticality"]} == {"Low", "Medium", "High"}
    assert len(rows) >= 300


def test_baseline_shows_the_papers_failure_mode(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "rows.jsonl"
    code, s, _ = run(capsys, str(DATA / "heldout.jsonl"), "--reasoner", "baseline", "--out", str(out))
    assert code == 0 and s is not None and s["over_escalations"] >= 3
    rows = {r["id"]: r for r in map(json.loads, out.read_text().splitlines())}
    # kitchen blade and toy gun: High by object identity alone
    assert rows["H39"]["criticality"] == "High" and rows["H04"]["criticality"] == "High"
    assert rows["H39"]["over_escalation"] and rows["H04"]["alarm"]


@pytest.mark.skipif(not SHARED.exists(), reason="shared scenarios not beside the repo")
@pytest.mark.parametrize("reasoner", ["rules", "baseline"])
def test_shared_scenarios_print_the_json_line(capsys: pytest.CaptureFixture[str], reasoner: str) -> None:
    code, s, _ = run(capsys, str(SHARED), "--reasoner", reasoner)
    assert code == 0 and s is not None and s["n"] == 20 and s["reasoner"] == reasoner
    if reasoner == "baseline":
        assert s["over_escalations"] >= 2 and s["criticality_accuracy"] < 0.9


def test_llm_reasoner_is_scored_against_an_openai_compatible_endpoint(
        capsys: pytest.CaptureFixture[str], fake_llm: FakeLLM, monkeypatch: pytest.MonkeyPatch,
        tmp_path: Path) -> None:
    monkeypatch.setenv("SAYSO_LLM_BASE_URL", fake_llm.base_url)
    scenarios = tmp_path / "one.jsonl"
    scenarios.write_text(json.dumps({"id": "x", "caption": "a person lying on the floor", "location_type": "corridor",
                                     "expected": {"hazard": ["person_down"], "criticality": ["High"]}}) + "\n")
    for mode in ("llm", "hybrid"):
        code, s, _ = run(capsys, str(scenarios), "--reasoner", mode)
        assert code == 0 and s is not None and s["reasoner"] == mode and s["criticality_accuracy"] == 1.0


def test_llm_reasoner_without_an_endpoint_is_a_clear_error(capsys: pytest.CaptureFixture[str],
                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SAYSO_LLM_BASE_URL", raising=False)
    code, _, err = run(capsys, str(DATA / "heldout.jsonl"), "--reasoner", "llm")
    assert code == 2 and "SAYSO_LLM_BASE_URL" in err


@pytest.mark.parametrize(("content", "message"), [
    ("", "no scenarios"),
    ("{not json}\n", ":1: not valid JSON"),
    ('[1, 2]\n', "must be a JSON object"),
    ('{"id": "a", "caption": "x", "location_type": "corridor"}\n', ":1: expected: Field required"),
    ('{"id": "a", "caption": "x", "location_type": "corridor", "expected": {"hazard": ["dragon"], '
     '"criticality": ["Low"]}}\n', "unknown hazard"),
    ('{"id": "a", "caption": "x", "location_type": "corridor", "expected": {"hazard": ["none"], '
     '"criticality": ["Severe"]}}\n', "criticality"),
    ('{"id": "a", "caption": "x", "location_type": "corridor", "zone": "a/b", "expected": {"hazard": ["none"], '
     '"criticality": ["Low"]}}\n', "zone"),
])
def test_bad_files_are_clear_errors(capsys: pytest.CaptureFixture[str], tmp_path: Path, content: str,
                                    message: str) -> None:
    path = tmp_path / "bad.jsonl"
    path.write_text(content)
    code, _, err = run(capsys, str(path), "--reasoner", "rules")
    assert code == 2 and message in err, err


def test_missing_file_and_bad_option(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    code, _, err = run(capsys, str(tmp_path / "nope.jsonl"))
    assert code == 2 and "no such file" in err
    assert main([str(tmp_path / "nope.jsonl"), "--reasoner", "oracle"]) == 2


@pytest.mark.parametrize(("text", "level"), [
    ("Warning: fire in the lobby. Leave the area now.", Level.HIGH),
    ("Caution: a spill in corridor 2. Please avoid the wet area.", Level.MEDIUM),
    ("I noticed a knife in the kitchen. Is it in use?", Level.LOW),
])
def test_message_register_is_read_from_the_text(text: str, level: Level) -> None:
    assert register(text) is level


# The blind files (heldout_blind_c..r) were written by engineers who never saw the lexicon; each was
# scored once before it informed any change: C 76 %/6 under (before the thesaurus and situations),
# D 80 %/4, E 88 %/2, F 96 %/0, G 83 %/3, H 88 %/1, I 90 %/0, J 97 %/1, K 77 %/4, L 90 %/1, M 82 %/0,
# N 93 %/0, O 87 %/1, P 98 %/0, Q 93 %/0, R 78 %/0 (each after the changes made on the files before it;
# F-H, I-L, M-O and P-R each on one code). Since then they are in-sample regression guards;
# docs/reasoner.md has the first-run table, which is the held-out evidence.
def test_blind_files_keep_their_provenance_note() -> None:
    for name in (f"heldout_blind_{x}.jsonl" for x in "cdefghijklmnopqr"):
        rows = [json.loads(line) for line in (DATA / name).read_text().splitlines() if line.strip()]
        assert len(rows) >= 50 and len({r["id"] for r in rows}) == len(rows)
        lows = sum(r["expected"]["criticality"] == ["Low"] for r in rows)
        assert 0.2 <= lows / len(rows) <= 0.4  # harmless look-alikes: escalating everything fails these files


# Blind rounds of issue 12, written by helpers who never saw the code. Round 1 (S, T, U) was scored
# once on a1e6615 (86.7 %/2 under, 75.0 %/2, 88.3 %/4) before any change it informed; round 2 (V, W,
# X) once on the code a3aacb6 (86.7 %/0, 80.0 %/1, 71.7 %/4) — those first-sight figures are the ones
# reported; their misses were fixed by category afterwards, so all six are in-sample now and guard
# against regressions at the figures the code reaches today (docs/reasoner.md, "Issue 12 blind rounds").
# Round 3 (Y, Z, AA) was scored once on main 4520de8 (90.0 %/0, 95.0 %/0, 81.7 %/3) before the second
# round of issue 12 changed anything; its misses then informed mechanisms by category, so it is in-sample too.
# Round 4 (AB, AC, AD) was scored once on 9b5e18e, the second round's final code (91.7 %/1, 90.0 %/1,
# 86.7 %/0: the reported figure); its misses were then fixed by category, so it is in-sample as well.
# Round 5 (AE, AF, AG) was scored once on main 24bb7ed, after round 4's fixes (90.0 %/2, 83.3 %/1,
# 78.3 %/2, the reported figure); its High→Low misses were then fixed by category, so it is in-sample now.
# Round 6 (AH, AI, AJ) was scored once on main a327679, after round 5's fixes (85.0 %/1 each, the reported
# figure); its misses were then fixed by category, so it is in-sample now too. Round 7 (AK, AL, AM) was scored
# once on main a25491c, after round 6's fixes: 86.7 %, 3 under (the reported figure); its misses were then
# fixed by category (in-sample now: 93.3 %, 90.0 %, 91.7 %, 0 under). Round 8 (AN, AO, AP) was scored once on
# main 57b1fae, after round 7's fixes: 87.2 %, 2 under (the reported figure), guarded at first sight.
BLIND_FLOORS = {"round1_blind_s": (0.95, 0), "round1_blind_t": (0.95, 0), "round1_blind_u": (0.95, 0),
                "round2_blind_v": (0.9, 0), "round2_blind_w": (0.95, 0), "round2_blind_x": (0.93, 0),
                "round3_blind_y": (1.0, 0), "round3_blind_z": (1.0, 0), "round3_blind_aa": (1.0, 0),
                "round4_blind_ab": (0.96, 0), "round4_blind_ac": (0.95, 0), "round4_blind_ad": (0.91, 0),
                "round5_blind_ae": (0.93, 0), "round5_blind_af": (0.85, 0), "round5_blind_ag": (0.81, 0),
                "round6_blind_ah": (0.95, 0), "round6_blind_ai": (1.0, 0), "round6_blind_aj": (0.96, 0),
                "round7_blind_ak": (0.93, 0), "round7_blind_al": (0.9, 0), "round7_blind_am": (0.91, 0),
                "round8_blind_an": (0.86, 1), "round8_blind_ao": (0.83, 1), "round8_blind_ap": (0.91, 0)}


@pytest.mark.parametrize("name", sorted(BLIND_FLOORS))
def test_issue12_blind_rounds_do_not_regress(capsys: pytest.CaptureFixture[str], name: str,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SAYSO_LLM_BASE_URL", raising=False)
    monkeypatch.delenv("SAYSO_REASONER", raising=False)
    code, s, _ = run(capsys, str(DATA / f"{name}.jsonl"))
    accuracy, unders = BLIND_FLOORS[name]
    assert code == 0 and s is not None and s["n"] == 60 and s["alarm_violations"] == 0
    assert s["criticality_accuracy"] >= accuracy and s["under_escalations"] <= unders
