"""Zenoh key expressions, built only from validated ids (INTERFACES.md, "Zenoh key expressions")."""

from __future__ import annotations

from enum import StrEnum

from shared.ids import check_id

PREFIX = "sayso"


class Topic(StrEnum):
    OBSERVATION = "observation"
    SCENE = "scene"
    ASSESSMENT = "assessment"
    DECISION = "decision"
    SPEECH = "alert/speech"
    VISUAL = "alert/visual"
    ALARM = "alarm"
    NAV_HAZARD = "nav/hazard"
    DELIVERY = "delivery"  # delivery status updates, for observation documents
    REPLY = "reply"  # what was said back to the robot (its own speech-to-text), as text


def key(robot_id: str, topic: Topic) -> str:
    """`sayso/<robot_id>/<topic>`; raises InvalidId before a bad id can become a wildcard."""
    return f"{PREFIX}/{check_id(robot_id, 'robot_id')}/{topic.value}"


def all_robots(topic: Topic) -> str:
    """The subscription pattern for one topic across every robot."""
    return f"{PREFIX}/*/{topic.value}"


def robot_of(key_expr: str) -> str:
    """The robot id in a concrete key `sayso/<robot>/...`."""
    parts = key_expr.split("/")
    if len(parts) < 3 or parts[0] != PREFIX:
        raise ValueError(f"{key_expr!r} is not a sayso key")
    return check_id(parts[1], "robot_id")


LOOKUP_PARAM = "observation_id"


def decision_lookup(observation_ids: list[str], robot_id: str | None = None) -> str:
    """The zenoh get that asks the dispatcher for these observations' stored decisions (one robot's
    decision key, or every robot's): `sayso/<robot>/decision?observation_id=ID|ID...`."""
    where = key(robot_id, Topic.DECISION) if robot_id is not None else all_robots(Topic.DECISION)
    return f"{where}?{LOOKUP_PARAM}={'|'.join(check_id(i, LOOKUP_PARAM) for i in observation_ids)}"
