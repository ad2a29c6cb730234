"""The faults, each sized by its caller (seconds in CI, a minute in `sayso bench faults`), each ending
with the ledger's count (`ledger.Count`) of the alerts it sent.

Every scenario uses robots and zones of its own (a tag in the ids), so several can run on one stack
one after another, and counts only its own alerts. Each one restores what it broke (a receiver back
up, the router restarted) before it returns, even when it fails.

- `smtp_down`: the mail server is down while Highs are sent, then back.
- `webhook_500`: the webhook answers 500 while Highs are sent, then 200.
- `dispatcher_kill9`: every receiver down, Highs stored and pending, the dispatcher SIGKILLed and
  started again, the receivers back only some time after the restart.
- `router_sigkill`: images and assessments streaming while the router is SIGKILLed, then restarted.
- `poison`: far-future and far-past timestamps and malformed requests at the edges, and a far-future
  assessment, an undecodable message and a far-future observation straight onto the bus.
- `burst`: many assessments, a share of them High, at high concurrency; the Highs' latency against
  idle, and how many Highs were refused.
"""

from __future__ import annotations

import asyncio
import contextlib
import sqlite3
import time
from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field
from datetime import UTC, datetime, timedelta
from typing import Any

import httpx

from services.faults.ledger import Count, Receivers, count, decided_observations, read_outbox, unfinished
from services.faults.stack import FaultStack

HIGH_CAPTION = "a man pointing a gun at people in a crowded corridor"
DOWN_CAPTION = "a person lying motionless on the floor"
MEDIUM_CAPTION = "a knife lying on the floor of a busy corridor"
LOW_CAPTION = "an empty plastic bottle on the floor"
FAR_FUTURE = "9999-12-31T23:59:59+00:00"


def receivers_of(stack: FaultStack) -> Receivers:
    return Receivers(webhook=stack.webhook.tally, coordination=stack.coordination.tally, smtp=stack.smtp.tally,
                     robot=stack.robot.tally)


@dataclass
class Sent:
    """What a scenario submitted and how the system answered."""

    accepted: list[str] = field(default_factory=list)  # observation ids the system took
    unconfirmed: list[str] = field(default_factory=list)  # dispatch: true answered without its incident
    refused: list[str] = field(default_factory=list)  # a sentence per refusal (status and body)

    def merge(self, other: Sent) -> None:
        self.accepted += other.accepted
        self.unconfirmed += other.unconfirmed
        self.refused += other.refused


async def assess(client: httpx.AsyncClient, robot: str, zone: str, caption: str, **extra: Any) -> tuple[
        httpx.Response, float]:
    """`POST /v1/assessments` with `dispatch: true`; the response and when it was sent (perf_counter)."""
    body: dict[str, Any] = {"robot_id": robot, "zone": zone, "location_type": "corridor", "people_count": 4,
                            "caption": caption, "dispatch": True, **extra}
    t0 = time.perf_counter()
    return await client.post("/v1/assessments", json=body), t0


def record(sent: Sent, response: httpx.Response, what: str) -> str | None:
    """Note one answer of `POST /v1/assessments`; the observation id when it was accepted."""
    if response.status_code != 200:
        sent.refused.append(f"{what}: {response.status_code} {response.text[:160]}")
        return None
    observation_id = str(response.json()["observation_id"])
    sent.accepted.append(observation_id)
    if response.headers.get("x-sayso-dispatch") != "filed" or response.json().get("incident_id") is None:
        sent.unconfirmed.append(f"{observation_id} ({what}: {response.headers.get('x-sayso-dispatch')})")
    return observation_id


async def send_highs(stack: FaultStack, tag: str, n: int, *, robots: int = 2) -> Sent:
    """`n` High assessments at once, each in a zone of its own (no cooldown folding, no inhibition)."""
    sent = Sent()
    async with httpx.AsyncClient(base_url=stack.reasoner.url, timeout=60) as client:
        answers = await asyncio.gather(*(assess(client, f"{tag}-r{i % robots}", f"{tag}-z{i}", HIGH_CAPTION)
                                         for i in range(n)))
    for i, (response, _) in enumerate(answers):
        record(sent, response, f"{tag} high {i}")
    return sent


async def until(condition: Callable[[], bool], timeout_s: float, every_s: float = 0.1) -> bool:
    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline:
            return False
        await asyncio.sleep(every_s)
    return True


async def settle(stack: FaultStack, observation_ids: list[str], timeout_s: float) -> None:
    """Wait until every stored delivery of these observations has reached its receiver and each one has
    a decision, or `timeout_s` passes (then the count shows what is missing)."""
    receivers = receivers_of(stack)

    def done() -> bool:
        if decided_observations(stack.db_path, observation_ids) != set(observation_ids):
            return False
        return not unfinished(read_outbox(stack.db_path, observation_ids), receivers)

    await until(done, timeout_s, every_s=0.25)


def tally(stack: FaultStack, sent: Sent, stuck: list[str] | None = None) -> Count:
    ids = sent.accepted
    result = count(read_outbox(stack.db_path, ids), receivers_of(stack), accepted=ids,
                   decided=decided_observations(stack.db_path, ids), stuck=[*sent.unconfirmed, *(stuck or [])])
    result.extra["refused"] = len(sent.refused)
    if sent.refused:
        result.extra["refusals"] = sent.refused[:5]
    return result


def recovery_s(stack: FaultStack) -> float:
    """Long enough for a receiver back up to take everything that waited: a few of the longest backoffs."""
    return max(20.0, 6 * stack.timing.backoff_max_s + 4 * stack.timing.delivery_timeout_s)


async def after_outage(stack: FaultStack, sent: Sent, *, began: float) -> Count:
    """The receivers are back: wait until what waited has arrived (or the recovery time is over), then
    count; with how long the outage lasted and how long the backlog took to arrive after it."""
    back = time.monotonic()
    await settle(stack, sent.accepted, recovery_s(stack))
    result = tally(stack, sent)
    result.extra.update({"outage_s": round(back - began, 1), "settled_after_s": round(time.monotonic() - back, 1)})
    return result


# -- the faults --------------------------------------------------------------------------------------


async def smtp_down(stack: FaultStack, *, alerts: int = 10, outage_s: float = 3.0) -> Count:
    """The mail server is down while `alerts` Highs are sent and for `outage_s`, then comes back. The
    other receivers' lanes must not wait for it: the webhook gets every alert while mail is down."""
    tag = f"smtp{int(time.time() * 1000) % 100_000}"
    stack.smtp.down()
    went_down = time.monotonic()
    try:
        sent = await send_highs(stack, tag, alerts)
        webhook_meanwhile = await until(
            lambda: sum(1 for i in sent.accepted if stack.webhook.tally.first_at(i) is not None) == len(sent.accepted),
            timeout_s=max(outage_s, 15.0))
        await asyncio.sleep(max(0.0, outage_s - (time.monotonic() - went_down)))
        mails_meanwhile = sum(1 for i in sent.accepted if stack.smtp.tally.first_at(i) is not None)
    finally:
        stack.smtp.up()
    result = await after_outage(stack, sent, began=went_down)
    result.extra.update({"webhook_done_while_mail_down": webhook_meanwhile, "mail_while_down": mails_meanwhile})
    return result


async def webhook_500(stack: FaultStack, *, alerts: int = 10, outage_s: float = 3.0) -> Count:
    """The webhook answers 500 while `alerts` Highs are sent and for `outage_s`, then 200 again."""
    tag = f"w500{int(time.time() * 1000) % 100_000}"
    refused_before = sum(stack.webhook.tally.refused.values())
    stack.webhook.fail_with(500)
    began = time.monotonic()
    try:
        sent = await send_highs(stack, tag, alerts)

        def answered() -> int:
            return sum(stack.webhook.tally.refused.values()) - refused_before

        tried = await until(lambda: answered() >= len(sent.accepted), outage_s + 10)
        await asyncio.sleep(max(0.0, outage_s - (time.monotonic() - began)))
        answered_500 = answered()
    finally:
        stack.webhook.recover()
    result = await after_outage(stack, sent, began=began)
    result.extra.update({"answered_500": answered_500, "each_tried_during_outage": tried})
    return result


async def dispatcher_kill9(stack: FaultStack, *, alerts: int = 12, down_after_restart_s: float = 2.0) -> Count:
    """Every receiver down; `alerts` Highs stored, each delivery tried and failing; the dispatcher
    SIGKILLed and started again; the receivers stay down `down_after_restart_s` more, then come back.
    Nothing may be lost (the outbox), duplicated, or given up early (the stored schedule continues)."""
    tag = f"kill{int(time.time() * 1000) % 100_000}"
    receivers = (stack.webhook, stack.coordination, stack.smtp, stack.robot)
    for receiver in receivers:
        receiver.down()
    try:
        sent = await send_highs(stack, tag, alerts)

        def pending_and_failing() -> bool:
            """Every alert stored, none of its deliveries finished, and each channel's failing already
            (a dead robot takes SAYSO_DELIVERY_TIMEOUT_S per attempt, so not every delivery is tried yet)."""
            if decided_observations(stack.db_path, sent.accepted) != set(sent.accepted):
                return False
            rows = read_outbox(stack.db_path, sent.accepted)
            failing = {r.channel for r in rows if r.status == "retrying"}
            return bool(rows) and all(r.status in ("pending", "retrying") for r in rows) and \
                failing == {r.channel for r in rows}

        pending_before = await until(pending_and_failing, timeout_s=30)
        killed = time.monotonic()
        await asyncio.to_thread(stack.dispatcher.kill)
        await asyncio.to_thread(stack.dispatcher.start)
        await asyncio.sleep(down_after_restart_s)
        rows = read_outbox(stack.db_path, sent.accepted)
        dead_before_up = [r.key for r in rows if r.status == "dead_letter"]
    finally:
        for receiver in receivers:
            receiver.up()
    result = await after_outage(stack, sent, began=killed)
    result.extra.update({"pending_at_kill": len(rows), "pending_and_failing_at_kill": pending_before,
                         "dead_letters_before_receivers_up": len(dead_before_up)})
    return result


async def post_image(client: httpx.AsyncClient, robot: str, zone: str, caption: str, jpeg: bytes) -> httpx.Response:
    form = {"robot_id": robot, "zone": zone, "location_type": "corridor", "people_count": "3", "caption": caption}
    return await client.post("/v1/observations", data=form, files={"image": ("frame.jpg", jpeg, "image/jpeg")})


def frame(seed: int) -> bytes:
    """A small real JPEG, different per seed (Pillow comes with the ml extra the edge needs)."""
    import io

    from PIL import Image

    img = Image.new("RGB", (96, 72), ((seed * 37) % 256, (seed * 91) % 256, (seed * 53) % 256))
    for x in range(0, 96, 8):
        for y in range(0, 72, 8):
            img.putpixel((x, y), ((x * seed) % 256, (y * 7) % 256, 128))
    out = io.BytesIO()
    img.save(out, format="JPEG", quality=85)
    return out.getvalue()


async def router_sigkill(stack: FaultStack, *, images: int = 12, assessments: int = 12, outage_s: float = 3.0,
                         stream_s: float = 3.0, hold_outbox_s: float = 1.0) -> Count:
    """Images (edge → perception → reasoner → dispatcher) and `dispatch: true` assessments stream in over
    `stream_s`; one third of the way in, the router is SIGKILLed for `outage_s` and started again on
    the same port. Every observation document must reach `decided`, every assessment answer `filed`.

    The worst moment for the router to die is while the dispatcher holds work: it then stores,
    broadcasts the decisions and acknowledges, all into the void. To make that moment certain rather
    than lucky, the outbox's write lock is held from outside for `hold_outbox_s` before the kill (the
    dispatcher's commits wait for it, well inside SQLite's 5 s busy timeout) and released just after."""
    tag = f"rtr{int(time.time() * 1000) % 100_000}"
    sent = Sent()
    observation_ids: list[str] = []
    every = stream_s / max(images, assessments, 1)
    async with httpx.AsyncClient(base_url=stack.edge.url, timeout=90) as edge, \
            httpx.AsyncClient(base_url=stack.reasoner.url, timeout=90) as reasoner:

        async def stream_images() -> None:
            for i in range(images):
                caption = DOWN_CAPTION if i % 2 else MEDIUM_CAPTION
                r = await post_image(edge, f"{tag}-cam{i % 2}", f"{tag}-hall{i}", caption, frame(i))
                if r.status_code == 202:
                    observation_ids.append(r.json()["observation_id"])
                else:
                    sent.refused.append(f"image {i}: {r.status_code} {r.text[:160]}")
                await asyncio.sleep(every)

        async def one_assessment(i: int) -> None:
            r, _ = await assess(reasoner, f"{tag}-r{i % 3}", f"{tag}-ward{i}", HIGH_CAPTION if i % 2 else DOWN_CAPTION)
            record(sent, r, f"assessment {i}")

        async def stream_assessments() -> None:
            tasks = []
            for i in range(assessments):
                tasks.append(asyncio.create_task(one_assessment(i)))
                await asyncio.sleep(every)
            await asyncio.gather(*tasks)

        async def outage() -> float:
            await asyncio.sleep(stream_s / 3)
            lock = await asyncio.to_thread(hold_write_lock, stack) if hold_outbox_s > 0 else None
            await asyncio.sleep(hold_outbox_s)
            await asyncio.to_thread(stack.router.kill)
            killed = time.monotonic()
            if lock is not None:
                await asyncio.sleep(0.2)
                await asyncio.to_thread(release, lock)
            await asyncio.sleep(max(0.0, outage_s - (time.monotonic() - killed)))
            await asyncio.to_thread(stack.router.start)
            return time.monotonic() - killed

        down_s, *_ = await asyncio.gather(outage(), stream_images(), stream_assessments())
        sent.accepted += observation_ids
        await settle(stack, sent.accepted, recovery_s(stack) + stack.timing.t_max_s)
        stuck = await undecided(edge, observation_ids, timeout_s=stack.timing.t_max_s + 15)
    result = tally(stack, sent, stuck)
    result.extra.update({"router_down_s": round(down_s, 1), "images": len(observation_ids),
                         "assessments": len(sent.accepted) - len(observation_ids)})
    return result


def hold_write_lock(stack: FaultStack) -> sqlite3.Connection:
    """Take the dispatcher's outbox write lock (its commits wait, up to SQLite's busy timeout)."""
    db = sqlite3.connect(stack.db_path, isolation_level=None, timeout=10, check_same_thread=False)
    db.execute("BEGIN IMMEDIATE")
    return db


def release(db: sqlite3.Connection) -> None:
    db.execute("COMMIT")
    db.close()


async def undecided(edge: httpx.AsyncClient, observation_ids: list[str], timeout_s: float) -> list[str]:
    """The observation documents that are not `decided` (with a decision) when `timeout_s` has passed
    (each document is looked at until it is, so a healthy run returns as soon as all are)."""
    waiting = set(observation_ids)
    deadline = time.monotonic() + timeout_s
    last: dict[str, str] = {}
    while waiting and time.monotonic() < deadline:
        for observation_id in sorted(waiting):
            r = await edge.get(f"/v1/observations/{observation_id}")
            doc = r.json() if r.status_code == 200 else {}
            last[observation_id] = f"{r.status_code} {doc.get('status')}"
            if doc.get("status") == "decided" and doc.get("decision"):
                waiting.discard(observation_id)
        if waiting:
            await asyncio.sleep(0.5)
    return [f"{i} ({last.get(i)})" for i in sorted(waiting)]


@dataclass
class Probe:
    """One poison input and what the system must answer."""

    name: str
    send: Callable[[], Awaitable[httpx.Response]]
    expect: int


async def poison(stack: FaultStack) -> Count:
    """Poison at every edge. Refused at the HTTP edges with a clear status (and nothing stored): a
    far-future `captured_at` (400, both edges), a wrong type (422), a bad id (422), a 30,000-deep JSON
    (422), an oversized body (413). Accepted and delivered: a far-past `captured_at` (T_max counts from
    receipt). Straight onto the bus, past every HTTP check: a far-future assessment (handled, delivered),
    a message that is not an assessment at all (rejected at once, not retried for ever), and a far-future
    observation whose assessment never comes (the T_max fallback still fires for it)."""
    from shared.bus import Bus, BusConfig, MessageRejected
    from shared.contracts import Assessment, AssessmentEvent, Context, Latency, Observation, Source, SpeechAlert
    from shared.ids import new_id
    from shared.keys import Topic, key
    from shared.policy import Character, Feasibility, Level, TimeSensitivity

    tag = f"psn{int(time.time() * 1000) % 100_000}"
    sent = Sent()
    answers: dict[str, str] = {}
    refused_robot = f"{tag}-refused"
    async with httpx.AsyncClient(base_url=stack.reasoner.url, timeout=60) as reasoner:
        base = {"robot_id": refused_robot, "zone": "z", "location_type": "corridor", "caption": HIGH_CAPTION,
                "dispatch": True}
        deep = ("[" * 30_000) + ("]" * 30_000)
        probes = [
            Probe("assessment captured_at 9999", lambda: reasoner.post("/v1/assessments",
                                                                       json={**base, "captured_at": FAR_FUTURE}), 400),
            Probe("assessment people_count text", lambda: reasoner.post("/v1/assessments",
                                                                        json={**base, "people_count": "3"}), 422),
            Probe("assessment robot id with a wildcard", lambda: reasoner.post(
                "/v1/assessments", json={**base, "robot_id": "r/*"}), 400),
            Probe("assessment 30,000-deep JSON", lambda: reasoner.post(
                "/v1/assessments", content=deep.encode(), headers={"Content-Type": "application/json"}), 422),
            Probe("assessment 1 MB body", lambda: reasoner.post(
                "/v1/assessments", content=b'{"caption": "' + b"x" * 1_000_000 + b'"}',
                headers={"Content-Type": "application/json"}), 413),
        ]
        if "edge" in stack.services:
            edge = httpx.AsyncClient(base_url=stack.edge.url, timeout=60)
            form = {"robot_id": refused_robot, "zone": "z", "location_type": "corridor", "caption": HIGH_CAPTION,
                    "captured_at": FAR_FUTURE}
            probes.append(Probe("observation captured_at 9999", lambda: edge.post(
                "/v1/observations", data=form, files={"image": ("f.jpg", frame(1), "image/jpeg")}), 400))
        else:
            edge = None
        try:
            for probe in probes:
                r = await probe.send()
                answers[probe.name] = f"{r.status_code}"
                if r.status_code != probe.expect:
                    sent.refused.append(f"{probe.name}: expected {probe.expect}, got {r.status_code} {r.text[:160]}")
        finally:
            if edge is not None:
                await edge.aclose()
        past = (datetime.now(UTC) - timedelta(days=3650)).isoformat()
        r, _ = await assess(reasoner, f"{tag}-r0", f"{tag}-past", HIGH_CAPTION, captured_at=past)
        record(sent, r, "far-past captured_at")

    # Straight onto the bus, as a buggy or hostile robot on the mesh would.
    bus = Bus(BusConfig(mode="client", connect=[stack.router.endpoint], ack_timeout_s=1.0))
    await bus.connect()
    try:
        robot = f"{tag}-bus"
        event = AssessmentEvent(observation_id=new_id(), robot_id=robot,
                                context=Context(location_type="corridor", zone=f"{tag}-far", people_count=3),
                                captured_at=datetime(9999, 12, 31, 23, 59, 59, tzinfo=UTC),
                                assessment=Assessment(
                                    hazard="weapon", criticality_level=Level.HIGH,
                                    time_sensitivity=TimeSensitivity.IMMEDIATE, feasibility=Feasibility.HELP_NEEDED,
                                    risk_score=9.5, message="A gun is pointed at people. Move away now.",
                                    rationale="a poison timestamp sent straight onto the bus"),
                                source=Source.RULES, caption=HIGH_CAPTION)
        acked = await _acked(bus.publish_acked(key(robot, Topic.ASSESSMENT), event, deadline_s=30))
        answers["bus assessment captured_at 9999"] = acked
        if acked == "ack":
            sent.accepted.append(event.observation_id)
        else:
            sent.refused.append(f"bus assessment captured_at 9999: {acked}")
        not_an_assessment = SpeechAlert(observation_id=new_id(), robot_id=robot, zone="z", text="hello",
                                        character=Character.INQUIRY, tone=1.0, rate_wpm=160, volume=100)
        began = time.monotonic()
        outcome = await _acked(bus.publish_acked(key(robot, Topic.ASSESSMENT), not_an_assessment, deadline_s=30),
                               rejected=MessageRejected)
        answers["bus undecodable message"] = f"{outcome} after {time.monotonic() - began:.1f} s"
        if outcome != "rejected":
            sent.refused.append(f"an undecodable assessment was not rejected at once: {outcome}")
        watch = Observation(robot_id=robot, context=Context(location_type="corridor", zone=f"{tag}-nobody"),
                            captured_at=datetime(9999, 12, 31, 23, 59, 59, tzinfo=UTC), latency=Latency())
        await asyncio.sleep(0.5)  # the subscription on the router is in place
        bus.publish(key(robot, Topic.OBSERVATION), watch)
        sent.accepted.append(watch.observation_id)
    finally:
        await bus.close()
    await settle(stack, sent.accepted, recovery_s(stack) + stack.timing.t_max_s)
    result = tally(stack, sent)
    refused_stored = decided_observations_of_robot(stack, refused_robot)
    if refused_stored:
        result.stuck += refused_stored
        result.stuck_items.append(f"{refused_stored} decisions stored for refused requests")
    result.extra["answers"] = answers
    return result


async def _acked(send: Awaitable[int], rejected: type[Exception] | None = None) -> str:
    try:
        await send
    except Exception as exc:
        if rejected is not None and isinstance(exc, rejected):
            return "rejected"
        return f"{type(exc).__name__}: {exc}"
    return "ack"


def decided_observations_of_robot(stack: FaultStack, robot_id: str) -> int:
    if not stack.db_path.exists():
        return 0
    db = sqlite3.connect(f"file:{stack.db_path}?mode=ro", uri=True, timeout=10)
    try:
        return int(db.execute("SELECT COUNT(*) FROM decisions WHERE robot_id=?", (robot_id,)).fetchone()[0])
    finally:
        db.close()


def percentile(values: list[float], q: float) -> float:
    """The nearest-rank `q`-th percentile (of 50 samples the 99th is the largest; of 200, the third largest)."""
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q / 100 * (len(ordered) - 1)))]


def load_average() -> float:
    """The 1-minute load average of the box (Linux), reported beside every figure: the cores are shared."""
    try:
        with open("/proc/loadavg") as f:
            return float(f.read().split()[0])
    except (OSError, ValueError, IndexError):
        return float("nan")


async def loadgen(stack: FaultStack, tag: str, *, total: int, high_every: int, concurrency: int, robots: int,
                  gap_s: float = 0.0) -> list[dict[str, Any]]:
    """Run `services.faults.loadgen` against the reasoner; its one JSON line per request."""
    import json
    import sys

    from services.faults.stack import REPO, child_env

    proc = await asyncio.create_subprocess_exec(
        sys.executable, "-m", "services.faults.loadgen", "--url", stack.reasoner.url, "--tag", tag,
        "--total", str(total), "--high-every", str(high_every), "--concurrency", str(concurrency),
        "--robots", str(robots), "--gap-s", str(gap_s), cwd=REPO, env=child_env({}),
        stdout=asyncio.subprocess.PIPE, stderr=asyncio.subprocess.PIPE)
    out, err = await proc.communicate()
    if proc.returncode != 0:
        raise RuntimeError(f"the load generator failed: {err.decode(errors='replace')[-1500:]}")
    return [json.loads(line) for line in out.decode().splitlines() if line.strip()]


async def latencies(stack: FaultStack, results: list[dict[str, Any]]) -> list[float]:
    """Submit → webhook received (seconds) of the accepted Highs among `results`."""
    out = []
    for r in results:
        if r["high"] and r["status"] == 200 and r["observation_id"]:
            with contextlib.suppress(TimeoutError):
                out.append(await stack.webhook.tally.arrival(r["observation_id"], 30) - r["t0"])
    return out


QUIET_S = 3.0


def cpu_seconds(stack: FaultStack, since: dict[str, float] | None = None) -> dict[str, float]:
    """CPU seconds each Sayso process has used (minus `since`): what a phase cost, whatever the load."""
    used = {name: service.cpu_s() for name, service in stack.services.items()}
    return {name: round(t - (since or {}).get(name, 0.0), 2) for name, t in used.items()}


def spread(name: str, values: list[float]) -> dict[str, Any]:
    """`{name}_n`, `_p50_ms`, `_p90_ms`, `_p99_ms` of every sample (none dropped or trimmed)."""
    figures: dict[str, Any] = {f"{name}_n": len(values)}
    for q in (50, 90, 99):
        figures[f"{name}_p{q}_ms"] = _ms(percentile(values, q)) if values else None
    return figures


def accepted_ids(runs: list[dict[str, Any]]) -> list[str]:
    return [r["observation_id"] for r in runs if r["status"] == 200 and r["observation_id"]]


async def burst(stack: FaultStack, *, total: int = 200, high_every: int = 20, concurrency: int = 64,
                idle_highs: int = 200, robots: int = 8, warmup: int = 20, idle_gap_s: float = 0.1) -> Count:
    """`total` assessments, every `high_every`-th a High (5 %), the rest Lows, `concurrency` at a time,
    from a load generator of its own. Lows may be shed (429/503: what is shed first); a High never is.

    Its submit → webhook latency under the burst is compared with an idle reference taken on the same
    processes right before it: `idle_highs` Highs sent one at a time by the same generator, each
    `idle_gap_s` after the previous answer, with nothing else in flight (the warm-up and the idle
    Highs' own deliveries have settled before the next phase starts). Of 30 idle samples the p99 was
    the single slowest, and it ranged 80-600 ms across runs while the p50 stayed 30-57 ms; 200 make it
    the third slowest. Before the idle reference, `warmup` requests (half High, half Low, 4 at a time)
    exercise the paths a fresh process takes lazily the first time (imports, connections, caches);
    they are counted for loss like every other request, and their latencies are reported on their own,
    in no figure. The ratio is p99 under the burst over p99 idle, every sample kept."""
    tag = f"bst{int(time.time() * 1000) % 100_000}"
    load: dict[str, float] = {}
    warm_runs: list[dict[str, Any]] = []
    if warmup:
        warm_runs = await loadgen(stack, f"{tag}w", total=warmup, high_every=2, concurrency=4, robots=2)
        await settle(stack, accepted_ids(warm_runs), recovery_s(stack))
    warm = await latencies(stack, warm_runs)
    quiet = cpu_seconds(stack)
    await asyncio.sleep(QUIET_S)  # what the processes burn with nothing to do, beside what each phase costs
    cpu = {"quiet": cpu_seconds(stack, since=quiet)}
    load["idle_start"] = load_average()
    cpu["idle"] = cpu_seconds(stack)
    idle_runs = await loadgen(stack, f"{tag}i", total=idle_highs, high_every=1, concurrency=1, robots=1,
                              gap_s=idle_gap_s)
    idle = await latencies(stack, idle_runs)
    await settle(stack, accepted_ids(idle_runs), recovery_s(stack))  # the burst starts on a quiet system
    cpu["idle"] = cpu_seconds(stack, since=cpu["idle"])
    load["burst_start"] = load_average()
    cpu["burst"] = cpu_seconds(stack)
    began = time.monotonic()
    runs = await loadgen(stack, tag, total=total, high_every=high_every, concurrency=concurrency, robots=robots)
    took = time.monotonic() - began
    under = await latencies(stack, runs)
    load["burst_end"] = load_average()
    sent = Sent()
    highs_refused = [f"{r['i']}: {r['status']}" for r in runs if r["high"] and r["status"] != 200]
    lows_shed = sum(1 for r in runs if not r["high"] and r["status"] in (429, 503))
    for phase, phase_runs in (("warm-up", warm_runs), ("idle", idle_runs), ("burst", runs)):
        for r in phase_runs:
            if r["status"] == 200 and r["observation_id"]:
                sent.accepted.append(r["observation_id"])
                if not r["filed"]:
                    sent.unconfirmed.append(f"{r['observation_id']} ({phase} {r['i']}: not filed)")
            elif r["high"] or phase != "burst" or r["status"] not in (429, 503):
                sent.refused.append(f"{phase} {r['i']} ({'High' if r['high'] else 'Low'}): {r['status']}")
    await settle(stack, sent.accepted, recovery_s(stack))
    cpu["burst"] = cpu_seconds(stack, since=cpu["burst"])  # to the last delivery of the burst
    result = tally(stack, sent)
    idle_p99 = percentile(idle, 99) if idle else float("nan")
    burst_p99 = percentile(under, 99) if under else float("nan")
    result.extra.update({
        "requests": total, "concurrency": concurrency, "highs": sum(1 for r in runs if r["high"]),
        "highs_refused": len(highs_refused), "highs_refusals": highs_refused[:5], "lows_shed": lows_shed,
        "accepted": sum(1 for r in runs if r["status"] == 200), "burst_s": round(took, 1),
        **spread("idle_high", idle), **spread("burst_high", under), **spread("warmup_high", warm),
        "high_p99_ratio": round(burst_p99 / idle_p99, 2) if idle and under else None,
        "load_average": {k: round(v, 2) for k, v in load.items()},
        "cpu_s": cpu,
    })
    return result


def _ms(seconds: float) -> float:
    return round(seconds * 1000, 1)
