"""The ledger counts what it claims to: a key that never arrived is lost, one accepted twice is a
duplicate, an accepted alert with no stored decision is lost before the outbox, and the nearby
channels are counted at the robot by (observation, channel). Without this, a fault test could pass
because the counting saw nothing."""

from __future__ import annotations

from services.faults.ledger import Receivers, StoredDelivery, count
from services.faults.receivers import Tally, key_of_message_id, nearby_key


def row(key: str, channel: str, observation: str = "o1", status: str = "delivered") -> StoredDelivery:
    return StoredDelivery(key=key, channel=channel, status=status, observation_id=observation, note="announce",
                          reminder=0, event_no=0, last_error=None)


def test_a_key_that_never_arrived_is_lost_and_one_accepted_twice_is_a_duplicate() -> None:
    webhook, robot = Tally(), Tally()
    webhook.accept("i1:o1:e0:webhook", "o1")
    webhook.accept("i1:o2:e0:webhook", "o2")
    webhook.accept("i1:o2:e0:webhook", "o2")  # re-sent after a success
    robot.accept(nearby_key("o1", "speech"), "o1")
    rows = [row("i1:o1:e0:webhook", "webhook"), row("i1:o2:e0:webhook", "webhook", "o2"),
            row("i1:o3:e0:webhook", "webhook", "o3", status="retrying"), row("i1:o1:e0:speech", "speech"),
            row("i1:o1:e0:email", "email")]  # no SMTP receiver given: not counted
    c = count(rows, Receivers(webhook=webhook, robot=robot), accepted=["o1", "o2", "o3"], decided={"o1", "o2", "o3"})
    assert (c.sent, c.delivered, c.lost, c.duplicated, c.stuck) == (4, 3, 1, 1, 0)
    assert c.lost_keys[0].startswith("i1:o3:e0:webhook (retrying")
    assert not c.clean


def test_an_accepted_alert_with_no_stored_decision_is_lost_and_stuck_documents_are_counted() -> None:
    c = count([], Receivers(webhook=Tally()), accepted=["o1", "o2"], decided={"o1"}, stuck=["o1 (perceived)"])
    assert (c.sent, c.lost, c.stuck) == (1, 1, 1)
    assert "o2 (accepted, no decision stored)" in c.lost_keys


def test_a_second_delivered_key_for_the_same_alert_and_channel_is_a_duplicate() -> None:
    webhook = Tally()
    for k in ("i1:o1:e0:webhook", "i2:o1:e0:webhook"):
        webhook.accept(k, "o1")
    c = count([row("i1:o1:e0:webhook", "webhook"), row("i2:o1:e0:webhook", "webhook")], Receivers(webhook=webhook),
              accepted=["o1"], decided={"o1"})
    assert c.duplicated == 1 and c.lost == 0


def test_a_mail_is_counted_under_the_key_it_was_sent_for() -> None:
    assert key_of_message_id("i1.o1.e0.cap_email@sayso") == "i1:o1:e0:cap_email"
