"""The bus topology, declared once.

`TOPICS` names, for every key `sayso/<robot_id>/<topic>`, the contract model it carries, and for the
pipeline's three acknowledged hand-offs the stage whose interchangeable replicas share them and the put
that shows a hand-off's work is done downstream:

    observation ──▶ perception ──scene──▶ reasoner ──assessment──▶ dispatcher ──decision──▶ (observers)
    (settled by its scene)      (settled by its decision)  (settled by the ack: stored)

Components do not call `bus.serve` / `bus.subscribe` / `bus.answer`; each returns its wiring —
`HandOff` (an acknowledged receiver), `Subscription` (an observer of puts), `Answer` (gets for stored
state) — from `wiring()`, and the composition root (`services/cli.py`) registers it with `register`, after
the component has started (its handlers may need what `start` opens). `declare_routes` tells a bus how to
address hand-offs (shared/replicas.py): to the owner of the robot among the stage's live replicas.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from pydantic import BaseModel

from shared.bus import Answerer, Bus, Handler
from shared.contracts import (
    AlarmState,
    AssessmentEvent,
    Decision,
    Delivery,
    NavHazard,
    Observation,
    Scene,
    SpeechAlert,
    VisualAlert,
)
from shared.keys import PREFIX, Topic, all_robots


@dataclass(frozen=True)
class TopicSpec:
    model: type[BaseModel]
    stage: str | None = None  # the stage whose replicas share this topic's hand-offs (rendezvous on the robot)
    settled_by: Topic | None = None  # the put, naming the same observation_id, that ends the sender's custody


TOPICS: dict[Topic, TopicSpec] = {
    Topic.OBSERVATION: TopicSpec(Observation, stage="perception", settled_by=Topic.SCENE),
    Topic.SCENE: TopicSpec(Scene, stage="reasoner", settled_by=Topic.DECISION),
    Topic.ASSESSMENT: TopicSpec(AssessmentEvent, stage="dispatcher"),  # acknowledged once stored: nothing to hold
    Topic.DECISION: TopicSpec(Decision),
    Topic.DELIVERY: TopicSpec(Delivery),
    # The nearby channels are served by the robot's own edge (or the compose edge for robots without one).
    Topic.SPEECH: TopicSpec(SpeechAlert),
    Topic.VISUAL: TopicSpec(VisualAlert),
    Topic.ALARM: TopicSpec(AlarmState),
    Topic.NAV_HAZARD: TopicSpec(NavHazard),
}
STAGES = tuple(spec.stage for spec in TOPICS.values() if spec.stage)


def model_of(topic: Topic) -> type[BaseModel]:
    return TOPICS[topic].model


@dataclass(frozen=True)
class HandOff:
    """Receive acknowledged hand-offs on `topic`: acknowledged once `handler` returns. `robots` (ids or
    `$*` id patterns) restricts it to some robots, by hand: such a receiver is not one of its stage's
    interchangeable replicas (it serves only the plain keys of those robots)."""

    topic: Topic
    handler: Handler[Any]
    robots: tuple[str, ...] = ()


@dataclass(frozen=True)
class Subscription:
    """Observe the puts on `topic` (every robot, or the given ones)."""

    topic: Topic
    handler: Handler[Any]
    robots: tuple[str, ...] = ()


@dataclass(frozen=True)
class Answer:
    """Answer zenoh gets on `topic` for every robot with stored state."""

    topic: Topic
    answerer: Answerer


Wire = HandOff | Subscription | Answer


class Wired(Protocol):
    name: str

    def wiring(self) -> Sequence[Wire]: ...


def patterns(topic: Topic, robots: Sequence[str] = ()) -> list[str]:
    """The key patterns of one topic: every robot, or the listed ids / id patterns."""
    chosen = list(dict.fromkeys(r for r in robots if r))
    return [f"{PREFIX}/{robot}/{topic.value}" for robot in chosen] if chosen else [all_robots(topic)]


def register(bus: Bus, wires: Iterable[Wire]) -> None:
    """Declare each wire on the bus with its topic's contract (the composition root's job)."""
    for wire in wires:
        if isinstance(wire, Answer):
            bus.answer(all_robots(wire.topic), wire.answerer)
            continue
        model = model_of(wire.topic)
        for pattern in patterns(wire.topic, wire.robots):
            if isinstance(wire, HandOff):
                stage = TOPICS[wire.topic].stage if not wire.robots else None
                bus.serve(pattern, model, wire.handler, stage=stage)
            else:
                bus.subscribe(pattern, model, wire.handler)


def declare_routes(bus: Bus) -> None:
    """Address every hand-off to its robot's owner among the receiving stage's live replicas."""
    for topic, spec in TOPICS.items():
        if spec.stage is not None:
            settled = all_robots(spec.settled_by) if spec.settled_by is not None else None
            bus.route(topic.value, spec.stage, settled)


async def start(component: Any, bus: Bus) -> None:
    """Start a component, then register its wiring (what the composition root does for each)."""
    await component.start()
    register(bus, component.wiring())
