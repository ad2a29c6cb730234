"""The report's HTML: one page, no external assets (figures inlined as data URLs, styles inline, a
Content-Security-Policy that loads nothing else), every scenario text escaped.

Each table carries its numbers as they are in the JSON line and `--out` rows (`data-key`,
`data-field`, `data-reasoner` attributes), so what the page says can be checked against them.
"""

from __future__ import annotations

import base64
from collections.abc import Iterable, Sequence
from datetime import UTC, datetime
from html import escape
from typing import Any

from services.reasoner.evaluation.figures.confusion import ORDER, counts
from services.reasoner.evaluation.results import STAGES, Row, Run

TABLE_ROWS = 20  # the paper's table shows the file's first rows; the miss lists show them all
# (JSON key, what the page calls it, the paper's figure for BLIP + GPT-4 where it gives one)
SUMMARY = (
    ("n", "scenarios", None),
    ("hazard_accuracy", "ε_det: hazard right", 0.80),
    ("criticality_accuracy", "criticality k right", None),
    ("message_alignment", "ε_msg: message in k's register", 0.82),
    ("coordination", "ε_coord: recipients and channels of Eq. 13", 1.00),
    ("latency_compliance", "ε_lat: mean of 1 − T_total/T_max", None),
    ("epsilon", "ε (Eq. 6, equal weights)", 0.81),
    ("under_escalations", "under-escalations (expected only High, got Low)", None),
    ("over_escalations", "over-escalations (expected only Low, got High)", None),
    ("alarm_violations", "alarm violations (Eq. 12)", 0),
    ("false_alarms", "false alarms (expected only Low, alarm on)", None),
    ("errors", "scenarios without a decision", None),
)
QUALITY = (("n", "messages"), ("words_mean", "words, mean"), ("words_max", "words, max"),
           ("reading_ease_mean", "reading ease, mean"), ("reading_ease_min", "reading ease, min"),
           ("instruction_first", "instruction first"), ("within_25_words", "≤ 25 words"), ("inquiry", "inquiry"))
CSS = """
body{font:15px/1.45 system-ui,-apple-system,"Segoe UI",Roboto,"DejaVu Sans",sans-serif;color:#1b1b1b;margin:0;
background:#fafafa}
main{max-width:1240px;margin:0 auto;padding:1.2rem 1.5rem 3rem;background:#fff}
h1{font-size:1.6rem;margin:.3rem 0}h2{font-size:1.25rem;margin-top:2.2rem;border-bottom:2px solid #333}
h3{font-size:1.1rem;margin-top:1.6rem}h4{font-size:1rem;margin:1rem 0 .3rem}.lede{color:#444}
figure{margin:1rem 0}figure img{max-width:100%;height:auto;border:1px solid #ddd}
figcaption{font-size:.9rem;color:#333;margin-top:.3rem}
table{border-collapse:collapse;margin:.6rem 0;font-size:.86rem}
th,td{border:1px solid #bbb;padding:.25rem .45rem;vertical-align:top;text-align:left}
thead th{background:#eee;position:sticky;top:0}td.num{text-align:right;font-variant-numeric:tabular-nums}
tr.miss td{background:#fdecea}tr.miss td:first-child{border-left:5px solid #a50f15}
.badge{display:inline-block;font-weight:700;font-size:.75rem;padding:0 .3rem;border:1.5px solid #a50f15;
color:#a50f15;border-radius:3px;margin-left:.2rem}
.ok{color:#1a5e20}.note{color:#555;font-size:.9rem}.wide{overflow-x:auto}
ul.verdict li{margin:.35rem 0}td.msg{min-width:15rem}td.ctx{min-width:12rem;max-width:18rem}
#paper-table{font-size:.82rem}.nw{white-space:nowrap}
"""


def e(value: object) -> str:
    return escape(str(value), quote=True)


def num(value: Any) -> str:
    """A number as the JSON has it (4 decimals at most), so that the page reads back the same value."""
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:g}" if abs(value) >= 1e-4 or value == 0 else f"{value:.6f}"
    return str(value)


def img(name: str, data: bytes, alt: str) -> str:
    src = "data:image/png;base64," + base64.b64encode(data).decode("ascii")
    return f'<img src="{src}" alt="{e(alt)}" data-file="{e(name)}.png">'


def figure(name: str, data: bytes | None, alt: str, caption: str) -> str:
    if data is None:
        return ""
    return f'<figure id="fig-{e(name)}">{img(name, data, alt)}<figcaption>{caption}</figcaption></figure>'


def table(head: Sequence[str], body: Iterable[str], table_id: str) -> str:
    th = "".join(f"<th>{h}</th>" for h in head)
    return f'<div class="wide"><table id="{e(table_id)}"><thead><tr>{th}</tr></thead><tbody>{"".join(body)}' \
           "</tbody></table></div>"


def context_text(r: Row) -> str:
    people = f"{r['people_count']} {'person' if r['people_count'] == 1 else 'people'}"
    vulnerable = ", vulnerable present" if r["vulnerable_present"] else ""
    return f"{e(r['location_type'])}, zone {e(r['zone'])}, {people}{vulnerable}"


def expected_text(r: Row) -> str:
    x = r["expected"]
    return f"{e(' / '.join(x['hazard']))}: {e(' or '.join(x['criticality']))}"


def pct(share: float) -> str:
    return f"{100 * share:.0f} %" if share in (0, 1) else f"{100 * share:.1f} %"


# --- sections ----------------------------------------------------------------------------------


def header(runs: list[Run], source: str, t_max_s: float) -> str:
    n = runs[0].summary["n"]
    how = ("through a real <code>sayso up</code> per reasoner (captions supplied), so T_total is every stage of "
           "Eq. 14" if runs[0].pipeline else
           "in process (the real reasoner and policy; T_total is the reasoning time only: run with "
           "<code>--pipeline</code> for the whole budget)")
    names = ", ".join(f"<b>{e(r.reasoner)}</b>" for r in runs)
    stamp = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    return (f"<h1>Sayso evaluation: {e(source)}</h1><p class=\"lede\">{n} scenarios scored for {names}, {how}. "
            f"T_max = {t_max_s:g} s. Written {stamp} by <code>sayso eval</code>.</p>")


def verdict(runs: list[Run]) -> str:
    items = []
    for run in runs:
        s = run.summary
        right = round(s["criticality_accuracy"] * s["n"])
        alarm = ("the alarm rule (Eq. 12) held in every decision" if s["alarm_violations"] == 0
                 else f"<span class=\"badge\">{s['alarm_violations']} alarm violations</span>")
        errors = f"; {s['errors']} scenarios got no decision" if s["errors"] else ""
        items.append(
            f"<li><b>{e(run.reasoner)}</b>: criticality right in {right} of {s['n']} "
            f"({pct(s['criticality_accuracy'])}); <b>{s['under_escalations']}</b> under-escalations (a High read "
            f"as Low), <b>{s['over_escalations']}</b> over-escalations (a Low read as High); {alarm}; "
            f"ε = {num(s['epsilon'])}{errors}.</li>")
    return f'<section id="verdict"><h2>In short</h2><ul class="verdict">{"".join(items)}</ul></section>'


def summary_table(runs: list[Run]) -> str:
    head = ["measure", *(e(r.reasoner) for r in runs), "paper (BLIP + GPT-4, its own runs)"]
    body = []
    for key, label, paper in SUMMARY:
        cells = "".join(f'<td class="num" data-reasoner="{e(r.reasoner)}">{num(r.summary[key])}</td>' for r in runs)
        body.append(f'<tr data-key="{key}"><th>{e(label)}</th>{cells}<td class="num">{num(paper)}</td></tr>')
    return (f'<section id="summary"><h2>Scores</h2>{table(head, body, "summary-table")}<p class="note">As in the '
            "JSON line that <code>sayso eval</code> prints last. The paper's figures are from its own 60+ runs of "
            "five scenarios (Section IV), not from this file.</p></section>")


def confusion_tables(runs: list[Run]) -> str:
    parts = []
    for run in runs:
        matrix = counts(run.rows)
        body = []
        for i, expected in enumerate(ORDER):
            cells = "".join(f'<td class="num" data-expected="{expected.value}" data-got="{got.value}">'
                            f"{matrix[i][j]}</td>" for j, got in enumerate(ORDER))
            body.append(f"<tr><th>expected {expected.value}</th>{cells}</tr>")
        head = [e(run.reasoner), *(f"got {x.value}" for x in ORDER)]
        parts.append(table(head, body, f"confusion-{run.reasoner}"))
    return '<div class="confusion">' + "".join(parts) + "</div>"


def seen_text(r: Row) -> str:
    """What the reasoner was given: the caption, and the image's file name for a row that names one."""
    image = r.get("image")
    name = f"[image {image.replace(chr(92), '/').rsplit('/', 1)[-1]}]" if image else ""
    return e(" ".join(part for part in (r["caption"], name) if part))


def miss_list(rows: list[Row], title: str, list_id: str, empty: str) -> str:
    if not rows:
        return f'<h4>{title}</h4><p class="ok" id="{e(list_id)}">{empty}</p>'
    head = ["scenario", "context", "caption", "expected", "got", "ρ", "rationale", "message"]
    body = [f"<tr class=\"miss\" data-id=\"{e(r['id'])}\"><td>{e(r['id'])}</td><td class=\"ctx\">{context_text(r)}"
            f"</td><td>{seen_text(r)}</td><td>{expected_text(r)}</td>"
            + (f"<td colspan=\"4\">no decision: {e(r['error'])}</td></tr>" if "error" in r else
               f"<td>{e(r['hazard'])}: <b>{e(r['criticality'])}</b></td><td class=\"num\">{num(r['risk_score'])}</td>"
               f"<td>{e(r['rationale'])}</td><td class=\"msg\">{e(r['message'])}</td></tr>")
            for r in rows]
    return f"<h4>{title} ({len(rows)})</h4>" + table(head, body, list_id)


def misses(runs: list[Run]) -> str:
    parts = []
    for run in runs:
        rows = run.rows
        scored = [r for r in rows if "error" not in r]
        parts.append(f"<h3>Misses of {e(run.reasoner)}</h3>")
        parts.append(miss_list([r for r in scored if r["under_escalation"]],
                               "Under-escalations: expected only High, got Low", f"under-{run.reasoner}",
                               "None: no High was read as Low."))
        parts.append(miss_list([r for r in scored if r["over_escalation"]],
                               "Over-escalations: expected only Low, got High", f"over-{run.reasoner}",
                               "None: no Low was read as High."))
        other = [r for r in scored if not r["criticality_ok"] and not r["under_escalation"]
                 and not r["over_escalation"]]
        if other:
            parts.append(miss_list(other, "Other criticality misses (one level off)", f"other-{run.reasoner}", ""))
        hazard = [r for r in scored if r["criticality_ok"] and not r["hazard_ok"]]
        if hazard:
            parts.append(miss_list(hazard, "Hazard misnamed, level right", f"hazard-{run.reasoner}", ""))
        failed = [r for r in rows if "error" in r]
        if failed:
            parts.append(miss_list(failed, "No decision", f"errors-{run.reasoner}", ""))
    return "".join(parts)


def field(name: str, text: str, cls: str = "") -> str:
    """A value the reader sees and a test reads back: `data-field` names its key in the `--out` row."""
    klass = f' class="{cls}"' if cls else ""
    return f'<span data-field="{name}"{klass}>{text}</span>'


def paper_row(r: Row, reasoner: str, scenario: str) -> str:
    attrs = f'data-id="{e(r["id"])}" data-reasoner="{e(reasoner)}"'
    if "error" in r:
        return f'<tr class="miss" {attrs}>{scenario}<td>{e(reasoner)}</td><td colspan="8">no decision: ' \
               f'{e(r["error"])}</td></tr>'
    miss = not (r["criticality_ok"] and r["hazard_ok"])
    k_badge = "" if r["criticality_ok"] else '<span class="badge">✗ k</span>'
    h_badge = "" if r["hazard_ok"] else '<span class="badge">✗ hazard</span>'
    theta = "<br>".join(field(f, e(r[f]), "nw") for f in ("criticality_level", "time_sensitivity", "feasibility"))
    cells = [
        field("hazard", e(r["hazard"])) + h_badge, theta, field("risk_score", num(r["risk_score"])),
        f"<b>{field('criticality', e(r['criticality']))}</b>{k_badge}", field("tone", num(r["tone"])),
        field("character", e(r["character"])), field("alarm", "on" if r["alarm"] else "off"),
        field("recipients", e(", ".join(r["recipients"]))), field("message", e(r["message"])),
    ]
    classes = ("", "", "num", "", "num", "", "", "", "msg")
    tds = "".join(f'<td class="{c}">{x}</td>' if c else f"<td>{x}</td>" for c, x in zip(classes, cells, strict=True))
    row_class = ' class="miss"' if miss else ""
    return f"<tr{row_class} {attrs}>{scenario}<td>{e(reasoner)}</td>{tds}</tr>"


def paper_table(runs: list[Run]) -> str:
    """Table III of the paper for the first rows: context in, communication out, per reasoner."""
    n = runs[0].summary["n"]
    shown = min(n, TABLE_ROWS)
    head = ["scenario", "context, caption, expected", "reasoner", "hazard", "θ: d, τ, φ", "ρ", "k", "γ", "χ",
            "alarm", "recipients", "message m"]
    body = []
    for index in range(shown):
        for position, run in enumerate(runs):
            r = run.rows[index]
            scenario = ""
            if position == 0:
                span = f' rowspan="{len(runs)}"' if len(runs) > 1 else ""
                scenario = (f"<td{span}>{e(r['id'])}</td><td{span} class=\"ctx\">{context_text(r)}<br>"
                            f"<i>{seen_text(r)}</i><br>expected {expected_text(r)}</td>")
            body.append(paper_row(r, run.reasoner, scenario))
    more = (f"<p class=\"note\">The first {shown} of {n} scenarios; the lists above name every miss.</p>"
            if n > shown else "")
    return (f'<section id="paper-table-section"><h2>Context → communication (the paper\'s Table III)</h2>'
            "<p class=\"note\">θ = (d criticality level, τ time sensitivity, φ feasibility) as the reasoner read "
            "them, ρ the risk score, k the final criticality (Eq. 8 and the safety floor), γ the tone (Eq. 10), "
            "χ the character (Eq. 11), the alarm (Eq. 12), the recipients (Eq. 13) and the message m. "
            "A shaded row with a ✗ badge is a miss.</p>"
            f"{table(head, body, 'paper-table')}{more}</section>")


def quality_tables(runs: list[Run]) -> str:
    head = ["reasoner", "level", *(label for _, label in QUALITY)]
    body = []
    for run in runs:
        for level, figures in run.summary["message_quality"].items():
            cells = "".join(f'<td class="num" data-key="{key}">{num(figures.get(key))}</td>' for key, _ in QUALITY)
            body.append(f'<tr data-reasoner="{e(run.reasoner)}" data-level="{e(level)}"><td>{e(run.reasoner)}</td>'
                        f"<td>{e(level)}</td>{cells}</tr>")
    return table(head, body, "quality-table")


def latency_table(runs: list[Run]) -> str:
    head = ["reasoner", *(f"{s[:-2]} mean / p95 (s)" for s in (*STAGES, "total_s"))]
    body = []
    for run in runs:
        stages = run.summary["stage_latency"]
        cells = "".join(
            f'<td class="num" data-stage="{s}">{num(stages[s]["mean_s"])} / {num(stages[s]["p95_s"])}</td>'
            if s in stages else f'<td data-stage="{s}">did not run</td>' for s in (*STAGES, "total_s"))
        body.append(f'<tr data-reasoner="{e(run.reasoner)}"><td>{e(run.reasoner)}</td>{cells}</tr>')
    return table(head, body, "latency-table")


def notes(runs: list[Run]) -> str:
    items = [f"<li><b>{e(run.reasoner)}</b>: {e(note)}</li>" for run in runs for note in run.notes]
    if not items:
        return ""
    return f'<section id="notes"><h2>How it ran</h2><ul>{"".join(items)}</ul></section>'


def render(runs: list[Run], figures: dict[str, bytes], source: str, t_max_s: float) -> str:
    names = " and ".join(r.reasoner for r in runs)
    latency = (figure("latency", figures.get("latency"), f"Stacked latency per stage for {names} against T_max",
                      "Mean time per stage of Eq. 14, stacked, one bar per reasoner; the diamond is the p95 of "
                      "T_total. Left: the stages at a readable scale; right: the same against T_max.")
               + latency_table(runs)) if runs[0].pipeline else (
        "<p class=\"note\" id=\"latency-note\">Latency here is the reasoning stage only (T_llm, mean "
        + ", ".join(f"{e(r.reasoner)} {num(r.summary['mean_latency_ms'])} ms" for r in runs)
        + "): run <code>sayso eval … --pipeline</code> to send the rows through <code>sayso up</code> and "
          "measure T_camera, T_heatmap, T_caption, T_llm and T_comm against T_max.</p>")
    body = [
        header(runs, source, t_max_s), verdict(runs), summary_table(runs),
        "<section id=\"epsilon\"><h2>ε and its parts</h2>",
        figure("epsilon", figures["epsilon"], f"Bar chart of ε and its four parts for {names}",
               "Each group is one part of ε (Eq. 6), one bar per reasoner; the dashed line is what the paper "
               "reports for BLIP + GPT-4."), "</section>",
        "<section id=\"confusion\"><h2>Criticality: expected × got</h2>",
        figure("confusion", figures["confusion"], f"Confusion matrices of criticality for {names}",
               "Rows: the level the scenario expects (a row accepting two levels is counted at the one nearest to "
               "what it got); columns: the final k. Below the diagonal (hatched ////) the reasoner said less than "
               "expected; above it (hatched \\\\\\\\) more. Outlined: High → Low and Low → High."),
        confusion_tables(runs), misses(runs), "</section>",
        "<section id=\"risk\"><h2>Risk scores against the bands</h2>",
        figure("risk", figures["risk"], f"Risk score per scenario against the Low, Medium and High bands for {names}",
               "ρ per scenario, marked by the level it expects; the shaded bands are Eq. 8's (Low ρ < 5, Medium "
               "5–8, High ≥ 8; the alarm is on from 5). A ring names a miss and the k it got; k may sit above "
               "ρ's band (the safety floor), never below."), "</section>",
        "<section id=\"latency\"><h2>Latency budget (Eq. 14)</h2>", latency, "</section>",
        "<section id=\"messages\"><h2>Message quality per level</h2>",
        figure("messages", figures["messages"], f"Message length, reading ease and register shares for {names}",
               "Every delivered message is a point, the bar across them the mean; dashed lines are the targets "
               "(High ≤ 25 words, instruction first; reading ease ≥ 70; a Low message an inquiry)."),
        quality_tables(runs), "</section>",
        paper_table(runs), notes(runs),
    ]
    return ("<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; "
            "style-src 'unsafe-inline'\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
            f"<title>Sayso evaluation: {e(source)}</title><style>{CSS}</style></head><body><main>"
            + "".join(body) + "</main></body></html>\n")
