"""The store's API, the same tests on both backends: SQLite (the embedded default) and PostgreSQL (a real
server from the Debian packages, a fresh database per test; tests/postgres.py).

What several dispatchers on one database rely on is here too: one active incident per key is the
database's rule, `lock` makes a second transaction wait, and leases (`claim_unfinished`, `renew_claims`,
`release_claims`) hand each unfinished delivery to exactly one dispatcher — concurrent claims are
disjoint, a lease that runs out is taken over, a stopped dispatcher's are free at once."""

from __future__ import annotations

import sqlite3
import threading
import time
from collections.abc import Iterator
from datetime import UTC, datetime, timedelta, timezone
from pathlib import Path

import psycopg
import pytest
from pydantic import ValidationError

from services.dispatcher.records import DeliveryRow, IncidentRow, Note, Watch, WatchState
from services.dispatcher.store import SCHEMA_VERSION, Store
from shared.contracts import (
    Channel,
    Context,
    Delivery,
    DeliveryStatus,
    Disarm,
    Incident,
    IncidentNote,
    IncidentState,
    NoteKind,
    Recipient,
)
from shared.decide import make_decision
from shared.policy import Level
from shared.settings import Settings
from tests.dispatcher.conftest import medium

T0 = datetime(2026, 1, 1, 12, 0, tzinfo=UTC)


@pytest.fixture(params=["sqlite", "postgresql"])
def location(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    if request.param == "sqlite":
        return str(tmp_path / "outbox.db")
    url: str = request.getfixturevalue("pg_url")
    return url


@pytest.fixture
def store(location: str) -> Iterator[Store]:
    s = Store(location)
    yield s
    s.close()


def delivery(n: int = 0, *, priority: int = 1, created: datetime = T0, incident: str | None = None) -> DeliveryRow:
    d = Delivery(observation_id=f"obs{n}", incident_id=incident, channel=Channel.WEBHOOK, recipient=Recipient.REMOTE,
                 target="http://hook", idempotency_key=f"inc:obs{n}:e0:webhook", created_at=created,
                 updated_at=created)
    return DeliveryRow(d, f"dec{n}", "r1", priority, created + timedelta(seconds=20), Note.ANNOUNCE,
                       next_attempt_at=created, retry_until=created + timedelta(days=1))


def incident(incident_id: str, *, hazard: str = "spill", state: IncidentState = IncidentState.OPEN) -> IncidentRow:
    inc = Incident(incident_id=incident_id, robot_id="r1", zone="hall", hazard=hazard, criticality=Level.MEDIUM,
                   state=state, opened_at=T0, updated_at=T0)
    return IncidentRow(inc, T0, T0, 0)


def test_a_decision_and_its_deliveries_round_trip(store: Store) -> None:
    decision = make_decision(medium(robot="r1", zone="hall"))
    with store.transaction():
        store.add_decision("dec0", decision, b"\xff\xd8overlay", T0)
        assert store.add_delivery(delivery(0))
    found = store.decision("dec0")
    assert found is not None and found[0] == decision and found[1] == b"\xff\xd8overlay"
    assert store.latest_observation_decision(decision.observation_id) == decision
    rows = store.deliveries(observation_id="obs0")
    assert [r.delivery.idempotency_key for r in rows] == ["inc:obs0:e0:webhook"]
    assert rows[0].next_attempt_at == T0 and rows[0].retry_until == T0 + timedelta(days=1)
    assert store.dialect in ("sqlite", "postgresql") and store.path


def test_the_newest_decision_of_an_observation_wins_ties_by_insertion(store: Store) -> None:
    first = make_decision(medium(observation_id="o1"))
    second = first.model_copy(update={"message": "the later one"})
    store.add_decision("d1", first, None, T0)
    store.add_decision("d2", second, None, T0)  # the same time stamp: insertion order decides
    latest = store.latest_observation_decision("o1")
    assert latest is not None and latest.message == "the later one"


def test_an_idempotency_key_is_stored_once(store: Store) -> None:
    assert store.add_delivery(delivery(0))
    again = delivery(0)
    assert not store.add_delivery(again)
    assert len(store.all_deliveries()) == 1


def test_a_retry_never_overwrites_a_dead_letter(store: Store) -> None:
    row = delivery(0)
    store.add_delivery(row)
    row.delivery.status = DeliveryStatus.DEAD_LETTER
    assert store.update_unfinished(row)
    row.delivery.status = DeliveryStatus.RETRYING
    assert not store.update_unfinished(row)
    stored = store.delivery(row.delivery.delivery_id)
    assert stored is not None and stored.delivery.status is DeliveryStatus.DEAD_LETTER


def test_one_active_incident_per_key_is_the_databases_rule(store: Store) -> None:
    store.save_incident(incident("a"))
    store.save_incident(incident("b", hazard="fire_smoke"))  # another hazard: another key
    with pytest.raises((sqlite3.IntegrityError, psycopg.IntegrityError)), store.transaction():
        store.save_incident(incident("c"))
    active = store.active_incident("r1", "hall", "spill")
    assert active is not None and active.incident.incident_id == "a"
    resolved = incident("a", state=IncidentState.RESOLVED)
    store.save_incident(resolved)
    store.save_incident(incident("c"))  # once the first is resolved, the next sighting opens a new one
    assert {r.incident.incident_id for r in store.active_incidents()} == {"b", "c"}


def test_a_watch_is_added_once_and_read_back(store: Store) -> None:
    watch = Watch(observation_id="o1", robot_id="r1", zone="hall", deadline=T0, captured_at=T0,
                  context=Context(location_type="corridor", zone="hall"))
    assert store.add_watch(watch)
    assert not store.add_watch(watch.model_copy(update={"deadline": T0 + timedelta(seconds=5)}))
    assert [w.observation_id for w in store.waiting_watches()] == ["o1"]
    watch.state, watch.final_decided = WatchState.DECIDED, True
    store.save_watch(watch)
    stored = store.watch("o1")
    assert stored is not None and stored.state is WatchState.DECIDED and stored.final_decided
    assert stored.deadline == T0 and store.waiting_watches() == []


def test_the_zone_alarm_state_is_shared(location: str) -> None:
    one, two = Store(location), Store(location)
    try:
        assert one.alarm_on("r1", "hall") is None
        one.set_alarm("r1", "hall", True, T0)
        assert two.alarm_on("r1", "hall") is True
        two.set_alarm("r1", "hall", False, T0)
        assert one.alarm_on("r1", "hall") is False
    finally:
        one.close()
        two.close()


def test_a_lock_makes_a_second_transaction_wait(location: str) -> None:
    one, two = Store(location), Store(location)
    order: list[str] = []
    try:
        with one.transaction():
            one.lock("r1", "hall")

            def other() -> None:
                with two.transaction():
                    two.lock("r1", "hall")
                    order.append("two has it")

            thread = threading.Thread(target=other)
            thread.start()
            time.sleep(0.3)
            order.append("one commits")
        thread.join(10)
        assert order == ["one commits", "two has it"]
    finally:
        one.close()
        two.close()


def test_lock_is_only_for_use_inside_a_transaction(store: Store) -> None:
    with pytest.raises(RuntimeError, match=r"inside store\.transaction"):
        store.lock("r1", "hall")


def test_leases_give_each_delivery_to_one_dispatcher_and_return_when_they_run_out(location: str) -> None:
    a, b = Store(location), Store(location)
    try:
        for n in range(6):
            a.add_delivery(delivery(n, priority=n % 3, created=T0 + timedelta(seconds=n)))
        until = T0 + timedelta(seconds=10)
        got = a.claim_unfinished("A", T0, until, limit=4)
        assert [r.priority for r in got] == sorted((r.priority for r in got), reverse=True)  # High first
        assert len(got) == 4 and all(r.claimed_by == "A" and r.claim_until == until for r in got)
        rest = b.claim_unfinished("B", T0, until)
        assert len(rest) == 2 and not {r.delivery.delivery_id for r in rest} & {r.delivery.delivery_id for r in got}
        assert b.claim_unfinished("B", T0 + timedelta(seconds=5), until) == []  # A's lease still runs
        # A dies; once its lease has run out B takes over what A held.
        later = T0 + timedelta(seconds=11)
        taken = b.claim_unfinished("B", later, later + timedelta(seconds=10))
        assert {r.delivery.delivery_id for r in taken} == {r.delivery.delivery_id for r in got}
        assert a.renew_claims("A", later + timedelta(seconds=10)) == set()  # A (were it alive) holds nothing now
        assert len(b.renew_claims("B", later + timedelta(seconds=10))) == 6
        # B stops: its leases are free for anyone at once, whatever their time.
        assert b.release_claims("B") == 6
        assert len(a.claim_unfinished("A", later, later + timedelta(seconds=10))) == 6
        # A lone dispatcher restarting on its database (SQLite) steals what its predecessor held.
        assert len(b.claim_unfinished("B2", later, later + timedelta(seconds=10), steal=True)) == 6
    finally:
        a.close()
        b.close()


def test_concurrent_claims_are_disjoint_and_cover_everything(location: str) -> None:
    seed = Store(location)
    for n in range(200):
        seed.add_delivery(delivery(n))
    seed.close()
    claimed: dict[str, list[str]] = {}

    def claimer(name: str) -> None:
        s = Store(location)
        mine: list[str] = []
        try:
            while rows := s.claim_unfinished(name, T0, T0 + timedelta(seconds=30), limit=7):
                mine += [r.delivery.delivery_id for r in rows]
        finally:
            s.close()
        claimed[name] = mine

    threads = [threading.Thread(target=claimer, args=(f"d{i}",)) for i in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    every = [i for ids in claimed.values() for i in ids]
    assert len(every) == len(set(every)) == 200


def test_the_schema_version_is_recorded(store: Store, location: str) -> None:
    if store.dialect == "sqlite":
        db = sqlite3.connect(location)
        assert db.execute("PRAGMA user_version").fetchone()[0] == SCHEMA_VERSION
        db.close()
    else:
        with psycopg.connect(location) as db:
            row = db.execute("SELECT value FROM sayso_meta WHERE key='schema_version'").fetchone()
            assert row is not None and int(row[0]) == SCHEMA_VERSION
    Store(location).close()  # opening again migrates nothing and fails on nothing


def test_disarms_are_shared_saved_once_and_deleted_once(location: str) -> None:
    """Issue 16's switch: what one dispatcher stores every dispatcher on the database reads (each admission
    reads it), oldest first; saving the same id again updates it; deleting says whether it was there."""
    a, b = Store(location), Store(location)
    try:
        zone = Disarm(disarm_id="dz", zone="hall", since=T0, author="ops", comment="cleaning")
        robot = Disarm(disarm_id="dr", robot_id="r7", since=T0 - timedelta(minutes=1))
        a.save_disarm(zone)
        a.save_disarm(robot)
        assert [d.disarm_id for d in b.disarms()] == ["dr", "dz"]
        a.save_disarm(zone.model_copy(update={"comment": "still cleaning"}))
        assert [d.comment for d in b.disarms()] == ["", "still cleaning"]
        assert b.delete_disarm("dz") is True and b.delete_disarm("dz") is False
        assert [d.disarm_id for d in a.disarms()] == ["dr"]
    finally:
        a.close()
        b.close()


def test_a_secret_in_the_url_is_not_in_the_stores_location(pg_url: str) -> None:
    with_password = pg_url.replace("sayso@", "sayso:s3cret@")
    s = Store(with_password)  # trust authentication: the password is not needed, but is given
    try:
        assert "s3cret" not in s.path and "***" in s.path
    finally:
        s.close()


def test_an_unreachable_server_is_one_sentence() -> None:
    port = 1  # nothing listens there
    with pytest.raises(RuntimeError, match=r"cannot connect to PostgreSQL at postgresql://x:\*\*\*@127\.0\.0\.1:1/db"):
        Store(f"postgresql://x:secret@127.0.0.1:{port}/db")


# -- what the operator console reads (issue 14's methods), on both backends --------------------------------


def test_an_incidents_decisions_and_overlays_are_read_back_in_order(store: Store) -> None:
    first = make_decision(medium(observation_id="o1"))
    first.incident_id = "inc1"
    second = first.model_copy(update={"observation_id": "o2", "message": "the later one"})
    elsewhere = first.model_copy(update={"observation_id": "o3", "incident_id": "inc2"})
    with store.transaction():
        store.add_decision("d1", first, b"\xff\xd8first", T0)
        store.add_decision("d2", second, None, T0)  # the same time stamp: insertion order decides
        store.add_decision("d3", elsewhere, b"\xff\xd8other", T0)
    found = store.incident_decisions("inc1")
    assert [(d.decision_id, d.has_overlay, d.stored_at) for d in found] == [("d1", True, T0), ("d2", False, T0)]
    assert found[1].decision.message == "the later one"
    assert store.incident_decisions("nothing") == []
    assert store.overlay("o1") == b"\xff\xd8first" and store.overlay("o2") is None
    store.add_decision("d4", first, b"\xff\xd8newer", T0 + timedelta(seconds=1))
    assert store.overlay("o1") == b"\xff\xd8newer"  # the newest decision of the observation that has one


def test_an_observation_keeps_what_it_was_first_given_and_fills_in_the_rest(store: Store) -> None:
    store.save_observation("o1", "r1", T0, caption="a wet floor", region_caption=None, frame=None)
    store.save_observation("o1", "r1", T0, caption="something else", region_caption="a puddle",
                           frame=b"\xff\xd8frame")
    store.save_observation("o1", "r1", T0, caption=None, region_caption=None, frame=b"\xff\xd8later")
    store.save_observation("o2", "r1", T0, caption="", region_caption="", frame=None)  # empty is none
    seen = store.observations(["o1", "o2", "unknown"])
    assert set(seen) == {"o1", "o2"}
    assert (seen["o1"].caption, seen["o1"].region_caption, seen["o1"].has_frame) == ("a wet floor", "a puddle", True)
    assert (seen["o2"].caption, seen["o2"].region_caption, seen["o2"].has_frame) == (None, None, False)
    assert store.frame("o1") == b"\xff\xd8frame" and store.frame("o2") is None and store.frame("unknown") is None
    assert store.observations([]) == {}


def test_zones_are_the_pairs_decisions_named_newest_first(store: Store) -> None:
    for n, (robot, zone, at) in enumerate((("r1", "hall", 0), ("r2", "lab", 5), ("r1", "hall", 10),
                                           ("r1", "yard", 7))):
        store.add_decision(f"d{n}", make_decision(medium(robot=robot, zone=zone)), None,
                           T0 + timedelta(seconds=at))
    assert store.zones() == [("r1", "hall"), ("r1", "yard"), ("r2", "lab")]
    assert store.zones(limit=1) == [("r1", "hall")]


def test_incidents_are_listed_by_criticality_and_last_activity(store: Store) -> None:
    for n, (minutes, hazard) in enumerate(((0, "spill"), (10, "trash"), (20, "obstruction"))):
        row = incident(f"i{n}", hazard=hazard)
        row.incident.updated_at = T0 + timedelta(minutes=minutes)
        if n == 2:
            row.incident.criticality = Level.HIGH
        store.save_incident(row)

    def ids(**kw: object) -> list[str]:
        found = store.list_incidents(robot_id=None, zone=None, state=None, limit=10, **kw)  # type: ignore[arg-type]
        return [r.incident.incident_id for r in found]

    assert ids() == ["i2", "i1", "i0"]
    assert ids(criticality="High") == ["i2"]
    # Bounds in another time zone mean the same instants (stored as UTC text).
    plus2 = timezone(timedelta(hours=2))
    assert ids(since=(T0 + timedelta(minutes=5)).astimezone(plus2)) == ["i2", "i1"]
    assert ids(since=T0 + timedelta(minutes=5), until=(T0 + timedelta(minutes=10)).astimezone(plus2)) == ["i1"]


def test_an_incidents_attempts_come_by_delivery_in_order(store: Store) -> None:
    a, b, other = delivery(1, incident="inc1"), delivery(2, incident="inc1"), delivery(3, incident="inc2")
    for row in (a, b, other):
        store.add_delivery(row)
    store.record_attempt(a.delivery.delivery_id, 1, T0, "answered 503")
    store.record_attempt(b.delivery.delivery_id, 1, T0 + timedelta(seconds=1), None)
    store.record_attempt(a.delivery.delivery_id, 2, T0 + timedelta(seconds=2), None)
    store.record_attempt(other.delivery.delivery_id, 1, T0, None)
    found = store.incident_attempts("inc1")
    assert set(found) == {a.delivery.delivery_id, b.delivery.delivery_id}
    assert [(x["attempt"], x["ok"], x["error"]) for x in found[a.delivery.delivery_id]] == [
        (1, 0, "answered 503"), (2, 1, None)]
    assert datetime.fromisoformat(found[b.delivery.delivery_id][0]["at"]) == T0 + timedelta(seconds=1)
    assert store.incident_attempts("nothing") == {}


def test_operator_notes_are_kept_with_the_incident(store: Store) -> None:
    row = incident("inc1")
    row.incident.notes.append(IncidentNote(at=T0, kind=NoteKind.ACKNOWLEDGED, author="ana", comment="on my way"))
    store.save_incident(row)
    row.incident.state = IncidentState.RESOLVED
    row.incident.notes.append(IncidentNote(at=T0 + timedelta(minutes=1), kind=NoteKind.RESOLVED, author=None))
    store.save_incident(row)
    stored = store.incident("inc1")
    assert stored is not None and stored.incident.state is IncidentState.RESOLVED
    assert [(n.kind, n.author, n.comment) for n in stored.incident.notes] == [
        (NoteKind.ACKNOWLEDGED, "ana", "on my way"), (NoteKind.RESOLVED, None, "")]


def test_a_db_url_that_is_not_postgresql_is_refused_with_what_to_set() -> None:
    with pytest.raises(ValidationError, match=r"SAYSO_DB_URL must be a PostgreSQL URL.*SAYSO_DB_PATH"):
        Settings(db_url="mysql://x@db/sayso")
    assert Settings(db_url="").db_url is None  # empty: unset, SQLite
