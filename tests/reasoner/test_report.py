"""`sayso eval … --report DIR` (issue 17): the page and each figure exist, the page is self-contained,
and what its tables say equals the JSON line and the `--out` rows (the HTML is parsed back)."""

from __future__ import annotations

import base64
import contextlib
import io
import json
import sys
from collections.abc import Iterator
from dataclasses import dataclass, field
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from services.cli import main as cli_main
from services.reasoner.evaluation.evaluate import main
from services.reasoner.evaluation.figures.style import LEVELS, STAGES, reasoner_look
from services.reasoner.evaluation.pipeline import child_env
from tests.conftest import REPO

DATA = Path(__file__).with_name("data")
# 60 rows, where baseline both under- and over-escalates (the paper's failure mode) and rules misses a few
ROUND_Y = DATA / "round3_blind_y.jsonl"
ALWAYS = ("epsilon", "confusion", "risk", "messages")


# --- a small DOM from the standard library's parser --------------------------------------------


@dataclass
class Node:
    tag: str
    attrs: dict[str, str]
    children: list[Node] = field(default_factory=list)
    text: list[str] = field(default_factory=list)

    def all(self, tag: str | None = None, **attrs: str) -> Iterator[Node]:
        for child in self.children:
            if (tag is None or child.tag == tag) and all(child.attrs.get(k.replace("_", "-")) == v
                                                         for k, v in attrs.items()):
                yield child
            yield from child.all(tag, **attrs)

    def one(self, tag: str | None = None, **attrs: str) -> Node:
        found = list(self.all(tag, **attrs))
        assert len(found) == 1, f"expected one <{tag} {attrs}>, found {len(found)}"
        return found[0]

    def content(self) -> str:
        return "".join(self.text) + "".join(c.content() for c in self.children)


VOID = {"meta", "img", "br", "link", "input", "hr"}


class Tree(HTMLParser):
    def __init__(self, page: str) -> None:
        super().__init__(convert_charrefs=True)
        self.root = Node("root", {})
        self.stack = [self.root]
        self.feed(page)

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        node = Node(tag, {k: v or "" for k, v in attrs})
        self.stack[-1].children.append(node)
        if tag not in VOID:
            self.stack.append(node)

    def handle_endtag(self, tag: str) -> None:
        if tag in VOID:
            return
        while len(self.stack) > 1:
            if self.stack.pop().tag == tag:
                break

    def handle_data(self, data: str) -> None:
        # text in document order: a child's text is its own, so keep it on the innermost node
        self.stack[-1].children.append(Node("#text", {}, text=[data]))


# --- running the command --------------------------------------------------------------------


@dataclass
class Report:
    code: int
    line: dict[str, Any]
    rows: list[dict[str, Any]]
    directory: Path
    page: Node
    html: str
    stderr: str


def run_report(directory: Path, *argv: str) -> Report:
    """`sayso eval ARGV --report DIRECTORY --out ROWS` through the console script's own entry point."""
    out_rows = directory.parent / f"{directory.name}-rows.jsonl"
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = cli_main(["eval", *argv, "--report", str(directory), "--out", str(out_rows)])
    lines = stdout.getvalue().strip().splitlines()
    line = json.loads(lines[-1]) if code == 0 else {}
    rows = [json.loads(x) for x in out_rows.read_text().splitlines()] if out_rows.exists() else []
    html = (directory / "index.html").read_text(encoding="utf-8") if (directory / "index.html").exists() else ""
    return Report(code, line, rows, directory, Tree(html).root, html, stderr.getvalue())


@pytest.fixture(scope="module")
def blind_y(tmp_path_factory: pytest.TempPathFactory) -> Report:
    report = run_report(tmp_path_factory.mktemp("report") / "y", str(ROUND_Y), "--reasoner", "rules", "baseline")
    assert report.code == 0, report.stderr
    return report


def summaries(report: Report) -> dict[str, dict[str, Any]]:
    return {s["reasoner"]: s for s in report.line["reasoners"]}


def as_number(text: str) -> float | int | None:
    text = text.strip()
    return None if text == "–" else float(text)


# --- the page and its figures ---------------------------------------------------------------


def test_the_page_and_each_figure_exist_and_are_pictures(blind_y: Report) -> None:
    from matplotlib import image

    assert (blind_y.directory / "index.html").is_file()
    assert blind_y.line["report"] == str(blind_y.directory / "index.html")
    for name in ALWAYS:
        path = blind_y.directory / f"{name}.png"
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
        pixels = image.imread(path)
        height, width = pixels.shape[:2]
        assert width >= 600 and height >= 300, (name, width, height)
        assert float(np.std(pixels[..., :3])) > 0.05, f"{name}.png is (nearly) blank"
    # in process no latency budget was measured: no figure, and the page says how to measure it
    assert not (blind_y.directory / "latency.png").exists()
    assert "--pipeline" in blind_y.page.one(id="latency-note").content()


def test_the_page_shows_each_figure_inline_as_the_file_beside_it(blind_y: Report) -> None:
    images = {node.attrs["data-file"]: node for node in blind_y.page.all("img")}
    assert set(images) == {f"{name}.png" for name in ALWAYS}
    for name, node in images.items():
        src = node.attrs["src"]
        assert src.startswith("data:image/png;base64,")
        assert base64.b64decode(src.split(",", 1)[1]) == (blind_y.directory / name).read_bytes()
        assert len(node.attrs["alt"]) > 20  # described for a reader who cannot see it


def test_the_page_is_self_contained(blind_y: Report) -> None:
    assert not list(blind_y.page.all("script")) and not list(blind_y.page.all("link"))
    for node in blind_y.page.all():
        for attr in ("src", "href", "srcset", "poster", "data"):
            value = node.attrs.get(attr)
            assert value is None or value.startswith("data:"), (node.tag, attr, value[:80])
    assert "url(" not in blind_y.html  # no stylesheet fetches either
    csp = [m.attrs["content"] for m in blind_y.page.all("meta") if m.attrs.get("http-equiv") ==
           "Content-Security-Policy"]
    assert csp and "default-src 'none'" in csp[0] and "img-src data:" in csp[0]


# --- its numbers are the JSON line's and the rows' ---------------------------------------------


def test_the_score_table_equals_the_json_line(blind_y: Report) -> None:
    table = blind_y.page.one("table", id="summary-table")
    rows = {tr.attrs["data-key"]: tr for tr in table.all("tr") if "data-key" in tr.attrs}
    keys = {"n", "hazard_accuracy", "criticality_accuracy", "message_alignment", "coordination",
            "latency_compliance", "epsilon", "under_escalations", "over_escalations", "alarm_violations",
            "false_alarms", "errors"}
    assert set(rows) == keys
    for name, summary in summaries(blind_y).items():
        for key, tr in rows.items():
            assert as_number(tr.one("td", data_reasoner=name).content()) == summary[key], (name, key)
    # the file exercises both escalation lists (baseline reads objects only: it misses and over-raises)
    assert summaries(blind_y)["baseline"]["under_escalations"] >= 1
    assert summaries(blind_y)["baseline"]["over_escalations"] >= 1


def test_the_json_line_keeps_one_object_per_reasoner(blind_y: Report) -> None:
    line = blind_y.line
    assert [s["reasoner"] for s in line["reasoners"]] == ["rules", "baseline"]
    assert {k: v for k, v in line.items() if k not in ("reasoners", "report")} == line["reasoners"][0]
    assert all(s["n"] == 60 for s in line["reasoners"])
    assert line["reasoners"][0]["criticality_accuracy"] > line["reasoners"][1]["criticality_accuracy"]
    assert {r["reasoner"] for r in blind_y.rows} == {"rules", "baseline"} and len(blind_y.rows) == 120


def test_the_papers_table_equals_the_out_rows(blind_y: Report) -> None:
    table = blind_y.page.one("table", id="paper-table")
    trs = [tr for tr in table.all("tr") if "data-id" in tr.attrs]
    by_key = {(r["id"], r["reasoner"]): r for r in blind_y.rows}
    first = [r["id"] for r in blind_y.rows if r["reasoner"] == "rules"][:20]
    assert [tr.attrs["data-id"] for tr in trs] == [i for i in first for _ in ("rules", "baseline")]
    for tr in trs:
        row = by_key[(tr.attrs["data-id"], tr.attrs["data-reasoner"])]
        shown = {span.attrs["data-field"]: span.content() for span in tr.all("span") if "data-field" in span.attrs}
        assert float(shown["risk_score"]) == row["risk_score"] and float(shown["tone"]) == row["tone"]
        for name in ("hazard", "criticality_level", "time_sensitivity", "feasibility", "criticality", "character",
                     "message"):
            assert shown[name] == row[name], name
        assert shown["alarm"] == ("on" if row["alarm"] else "off")
        assert shown["recipients"].split(", ") == row["recipients"]
        missed = not (row["criticality_ok"] and row["hazard_ok"])
        assert (tr.attrs.get("class") == "miss") is missed, row["id"]
        assert ("✗" in tr.content()) is missed
    assert "The first 20 of 60 scenarios" in blind_y.html


def test_the_confusion_matrix_counts_the_json_lines_escalations(blind_y: Report) -> None:
    for name, summary in summaries(blind_y).items():
        table = blind_y.page.one("table", id=f"confusion-{name}")
        cell = {(td.attrs["data-expected"], td.attrs["data-got"]): int(td.content()) for td in table.all("td")}
        assert cell[("High", "Low")] == summary["under_escalations"]
        assert cell[("Low", "High")] == summary["over_escalations"]
        assert sum(cell.values()) == summary["n"] - summary["errors"]
        diagonal = sum(cell[(x, x)] for x in ("Low", "Medium", "High"))
        assert diagonal == round(summary["criticality_accuracy"] * summary["n"])


def test_every_escalation_is_listed_with_its_caption_and_rationale(blind_y: Report) -> None:
    for name in ("rules", "baseline"):
        rows = [r for r in blind_y.rows if r["reasoner"] == name]
        for kind, flag in (("under", "under_escalation"), ("over", "over_escalation")):
            wanted = {r["id"]: r for r in rows if r[flag]}
            if not wanted:
                assert "None" in blind_y.page.one(id=f"{kind}-{name}").content()
                continue
            table = blind_y.page.one("table", id=f"{kind}-{name}")
            listed = {tr.attrs["data-id"]: tr.content() for tr in table.all("tr") if "data-id" in tr.attrs}
            assert set(listed) == set(wanted), (name, kind)
            for row_id, text in listed.items():
                assert wanted[row_id]["caption"] in text and wanted[row_id]["rationale"] in text


def test_message_quality_table_equals_the_json_line(blind_y: Report) -> None:
    table = blind_y.page.one("table", id="quality-table")
    for name, summary in summaries(blind_y).items():
        for level, figures in summary["message_quality"].items():
            tr = table.one("tr", data_reasoner=name, data_level=level)
            for td in tr.all("td"):
                if "data-key" in td.attrs:
                    assert as_number(td.content()) == figures.get(td.attrs["data-key"]), (name, level, td.attrs)


# --- what a reader must never trip on -----------------------------------------------------------


def test_scenario_text_cannot_inject_markup(tmp_path: Path) -> None:
    hostile = '<script>alert("x")</script><img src=https://example.com/p.png>'
    scenarios = tmp_path / "hostile.jsonl"
    scenarios.write_text(json.dumps({"id": "<b>S1</b>", "caption": "a person lying on the floor " + hostile,
                                     "location_type": "corridor", "zone": "corridor-2f", "people_count": 1,
                                     "expected": {"hazard": ["person_down"], "criticality": ["Low"]}}) + "\n")
    report = run_report(tmp_path / "out", str(scenarios), "--reasoner", "baseline")
    assert report.code == 0, report.stderr
    assert not list(report.page.all("script")) and not list(report.page.all("b", id="S1"))
    assert "https://example.com" not in {n.attrs.get("src", "") for n in report.page.all("img")}
    assert "&lt;script&gt;" in report.html and "&lt;b&gt;S1&lt;/b&gt;" in report.html


def test_figures_do_not_depend_on_colour_alone() -> None:
    levels = [LEVELS[k] for k in ("Low", "Medium", "High")]
    assert len({x.marker for x in levels}) == 3 and len({x.hatch for x in levels}) == 3
    assert len({x.marker for x in LEVELS.values() if x.label != "any level"}) >= 6
    looks = [reasoner_look(i) for i in range(5)]
    assert len({x.hatch for x in looks}) == 5 and len({x.marker for x in looks}) == 5
    assert len({x.hatch for x in STAGES.values()}) == len(STAGES)


@pytest.mark.parametrize("problem", ["file", "repeated"])
def test_bad_report_options_are_clear_errors_that_write_nothing(tmp_path: Path, problem: str,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "report"
    argv = [str(ROUND_Y), "--reasoner", "rules", "--report", str(target)]
    if problem == "file":
        target.write_text("not a directory")
    else:
        argv[2:3] = ["rules", "baseline", "rules"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert ("is a file; give a directory" in err) if problem == "file" else ("given more than once" in err)
    assert not (tmp_path / "report" / "index.html").exists() or problem == "file"
    assert problem != "file" or target.read_text() == "not a directory"


def test_without_matplotlib_the_report_says_how_to_install_it(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                               capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # what an install without the extra sees
    assert main([str(ROUND_Y), "--reasoner", "baseline", "--report", str(tmp_path / "r")]) == 2
    assert "pip install 'sayso[report]'" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_a_second_report_in_the_same_directory_leaves_no_stale_figure(tmp_path: Path) -> None:
    directory = tmp_path / "r"
    directory.mkdir()
    (directory / "latency.png").write_bytes(b"from an earlier --pipeline run")
    scenarios = tmp_path / "two.jsonl"
    scenarios.write_text("".join(ROUND_Y.read_text().splitlines(keepends=True)[:2]))
    report = run_report(directory, str(scenarios), "--reasoner", "baseline")
    assert report.code == 0 and not (directory / "latency.png").exists()


# --- through a real `sayso up` ---------------------------------------------------------------


def test_the_pipeline_child_is_kept_off_the_sites_bus_store_and_people(tmp_path: Path,
                                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    for name, value in {"SAYSO_ZENOH_CONNECT": "tcp/site-router:7447", "SAYSO_DB_PATH": "/var/lib/sayso.db",
                        "SAYSO_SMTP_HOST": "mail.site", "SAYSO_WEBHOOK_REMOTE_URL": "https://site/hook",
                        "SAYSO_COORDINATION_URL": "https://site/api", "SAYSO_API_TOKEN": "secret",
                        "SAYSO_EDGE_ROBOTS": "r1", "SAYSO_T_MAX_S": "12", "SAYSO_LLM_BASE_URL": "http://llm/v1",
                        "SAYSO_CAM_MODEL": "/models/cam", "SAYSO_REASONER": "llm"}.items():
        monkeypatch.setenv(name, value)
    env = child_env("rules", 4321, tmp_path)
    assert env["SAYSO_REASONER"] == "rules" and env["SAYSO_PORT"] == "4321" and env["SAYSO_HOST"] == "127.0.0.1"
    assert env["SAYSO_DB_PATH"] == str(tmp_path / "sayso.db") and env["SAYSO_ZENOH_MULTICAST_SCOUTING"] == "false"
    for dropped in ("SAYSO_ZENOH_CONNECT", "SAYSO_SMTP_HOST", "SAYSO_WEBHOOK_REMOTE_URL", "SAYSO_COORDINATION_URL",
                    "SAYSO_API_TOKEN", "SAYSO_EDGE_ROBOTS"):
        assert dropped not in env, dropped
    assert env["SAYSO_T_MAX_S"] == "12" and env["SAYSO_LLM_BASE_URL"] == "http://llm/v1"
    assert env["SAYSO_CAM_MODEL"] == "/models/cam"


@pytest.mark.slow
def test_pipeline_measures_the_stages_and_decides_as_in_process(tmp_path: Path, blind_y: Report,
                                                                monkeypatch: pytest.MonkeyPatch) -> None:
    """Three rows through a real `sayso up`: the same decisions as in process, the stages that ran
    measured (no Grad-CAM or captioner weights here: those say so), the latency figure and table
    drawn; and a site's mail server configured in the caller's environment receives nothing."""
    from aiosmtpd.controller import Controller

    from tests.conftest import free_port

    class Inbox:
        def __init__(self) -> None:
            self.messages: list[bytes] = []

        async def handle_DATA(self, server: Any, session: Any, envelope: Any) -> str:
            self.messages.append(envelope.content)
            return "250 OK"

    inbox = Inbox()
    smtp = Controller(inbox, hostname="127.0.0.1", port=free_port())
    smtp.start()
    rows = [json.loads(x) for x in ROUND_Y.read_text().splitlines()[:3]]
    scenarios = tmp_path / "three.jsonl"
    scenarios.write_text("".join(json.dumps(r) + "\n" for r in rows))
    monkeypatch.setenv("SAYSO_CAM_MODEL", str(tmp_path / "no-cam"))
    monkeypatch.setenv("SAYSO_CAPTIONER", str(tmp_path / "no-captioner"))
    monkeypatch.setenv("SAYSO_SMTP_HOST", "127.0.0.1")
    monkeypatch.setenv("SAYSO_SMTP_PORT", str(smtp.port))
    monkeypatch.setenv("SAYSO_EMAIL_REMOTE_TO", "site-security@example.org")
    try:
        piped = run_report(tmp_path / "piped", str(scenarios), "--reasoner", "rules", "--pipeline")
    finally:
        smtp.stop()
    assert piped.code == 0, piped.stderr
    in_process = [r for r in blind_y.rows if r["reasoner"] == "rules"][:3]
    for a, b in zip(piped.rows, in_process, strict=True):
        assert {k: a[k] for k in ("id", "hazard", "criticality", "risk_score", "tone", "message", "recipients")} == \
               {k: b[k] for k in ("id", "hazard", "criticality", "risk_score", "tone", "message", "recipients")}
    summary = piped.line
    assert summary["pipeline"] is True and summary["errors"] == 0 and summary["llm_changes"] is None
    stages = summary["stage_latency"]
    assert set(stages) == {"camera_s", "llm_s", "comm_s", "total_s"}  # no heatmap, no caption: no weights
    for row in piped.rows:
        parts = [v for v in row["stages"].values() if v is not None]
        assert row["latency_s"] == pytest.approx(sum(parts), abs=1e-5)  # T_total is Eq. 14's sum
        assert row["latency"] == pytest.approx(1 - row["latency_s"] / 20.0)
    assert (piped.directory / "latency.png").is_file()
    table = piped.page.one("table", id="latency-table")
    for stage, figures in stages.items():
        mean, p95 = table.one("td", data_stage=stage).content().split(" / ")
        assert float(mean) == figures["mean_s"] and float(p95) == figures["p95_s"]
    for stage in ("caption_s", "heatmap_s"):
        assert "did not run" in table.one("td", data_stage=stage).content()
    notes = piped.page.one(id="notes").content()  # how it ran, said on the page
    assert "captioner" in notes and "Grad-CAM" in notes
    assert inbox.messages == []  # a High went through, and the site's mail server heard nothing
    assert any(r["criticality"] == "High" for r in piped.rows)


def test_the_old_order_still_works_and_unknown_names_are_refused(tmp_path: Path,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    """`sayso eval --reasoner NAME FILE` (one name, then the file) worked before several were allowed."""
    scenarios = tmp_path / "two.jsonl"
    scenarios.write_text("".join(ROUND_Y.read_text().splitlines(keepends=True)[:2]))
    assert main(["--reasoner", "baseline", str(scenarios)]) == 0
    line = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert line["reasoner"] == "baseline" and line["n"] == 2
    assert main([str(scenarios), "--reasoner", "baseline", "oracle"]) == 2
    assert "unknown reasoner oracle; choose from" in capsys.readouterr().err
    assert main(["--reasoner", "baseline"]) == 2
    assert "give a scenario file" in capsys.readouterr().err


def test_docs_show_the_figures_of_the_public_scenarios() -> None:
    """docs/evaluation.md shows every figure the report draws, and each picture is there."""
    from matplotlib import image

    doc = (REPO / "docs" / "evaluation.md").read_text(encoding="utf-8")
    for name in (*ALWAYS, "latency"):
        assert f"](evaluation/{name}.png)" in doc, name
        assert image.imread(REPO / "docs" / "evaluation" / f"{name}.png").shape[1] >= 600, name


def test_a_scenario_without_a_decision_is_shown_as_one(tmp_path: Path, blind_y: Report) -> None:
    """A row the reasoner could not decide (an exception, a pipeline timeout) is a miss on the page too."""
    from services.reasoner.evaluation.report import write_report
    from services.reasoner.evaluation.results import Run, error_row, summarise
    from services.reasoner.evaluation.scenarios import load_scenarios

    first = load_scenarios(ROUND_Y)[0]
    runs = []
    for name in ("rules", "baseline"):
        rows = [r for r in blind_y.rows if r["reasoner"] == name]
        if name == "rules":
            rows[0] = error_row(first, name, "TimeoutError: no decision within T_max")
        runs.append(Run(name, summarise(rows, name, pipeline=False), rows))
    assert runs[0].summary["errors"] == 1 and runs[0].summary["n"] == 60
    page = Tree(write_report(tmp_path, runs, ROUND_Y, 20.0).read_text(encoding="utf-8")).root
    tr = page.one("table", id="paper-table").one("tr", data_id=first.id, data_reasoner="rules")
    assert tr.attrs["class"] == "miss" and "no decision: TimeoutError" in tr.content()
    assert first.id in page.one("table", id="errors-rules").content()
    errors = page.one("table", id="summary-table").one("tr", data_key="errors")
    assert errors.one("td", data_reasoner="rules").content() == "1"
    assert all((tmp_path / f"{name}.png").is_file() for name in ALWAYS)
