"""The robot side of the nearby channels: the edge runs on the robot, so it serves
`sayso/<robot>/alert/speech`, `.../alert/visual`, `.../alarm` and `.../nav/hazard` and
acknowledges each once it holds it, which is how the dispatcher's nearby deliveries are
confirmed end to end. It keeps the latest state per robot (speech) and per robot and zone
(visual, alarm, navigation) for `GET /v1/robots/{robot_id}/alerts`.

Playing the WAV on a speaker and driving lights are the robot integrator's job; this module is where
that hooks in: each listener (`listeners`, e.g. the ROS 2 link) is told of every alert once it is held,
before it is acknowledged. A listener that fails is logged and does not cost the acknowledgement: the
edge holds the alert either way.
"""

from __future__ import annotations

import logging
from collections.abc import Awaitable, Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from pydantic import BaseModel

from shared.contracts import AlarmState, NavHazard, SpeechAlert, VisualAlert, utcnow
from shared.ids import check_id
from shared.keys import PREFIX, Topic, all_robots, key
from shared.topology import HandOff, Wire

log = logging.getLogger("sayso.edge.robot")

AlertListener = Callable[[BaseModel, str], Awaitable[None]]  # (alert, robot id)


@dataclass
class RobotState:
    speech: SpeechAlert | None = None
    speech_wav_bytes: int = 0
    visual: dict[str, VisualAlert] = field(default_factory=dict)
    alarm: dict[str, AlarmState] = field(default_factory=dict)
    nav_hazard: dict[str, NavHazard] = field(default_factory=dict)
    received: int = 0
    updated_at: str | None = None

    def view(self, robot_id: str) -> dict[str, Any]:
        speech = None
        if self.speech is not None:
            speech = self.speech.model_dump(mode="json") | {"wav_bytes": self.speech_wav_bytes}
        return {
            "robot_id": robot_id,
            "alarm_on": any(a.on for a in self.alarm.values()),
            "speech": speech,
            "visual": {z: v.model_dump(mode="json") for z, v in self.visual.items()},
            "alarm": {z: a.model_dump(mode="json") for z, a in self.alarm.items()},
            "nav_hazard": {z: n.model_dump(mode="json") for z, n in self.nav_hazard.items()},
            "received": self.received,
            "updated_at": self.updated_at,
        }


class RobotSide:
    def __init__(self, robots: Iterable[str] = ()) -> None:
        self.robots = [r for r in robots if r]  # empty: every robot (all-in-one mode)
        self._state: dict[str, RobotState] = {}
        self.listeners: list[AlertListener] = []

    def patterns(self, topic: Topic) -> list[str]:
        return [key(r, topic) for r in self.robots] if self.robots else [all_robots(topic)]

    def wiring(self) -> list[Wire]:
        """The nearby channels of this edge's robots (all, in all-in-one mode), acknowledged once held."""
        robots = tuple(check_id(r, "SAYSO_EDGE_ROBOTS") for r in self.robots)
        return [HandOff(Topic.SPEECH, self.on_speech, robots), HandOff(Topic.VISUAL, self.on_visual, robots),
                HandOff(Topic.ALARM, self.on_alarm, robots), HandOff(Topic.NAV_HAZARD, self.on_nav, robots)]

    def state(self, robot_id: str) -> RobotState:
        return self._state.setdefault(robot_id, RobotState())

    def view(self, robot_id: str) -> dict[str, Any]:
        return self._state.get(robot_id, RobotState()).view(robot_id)

    def _touch(self, msg_robot: str, bus_key: str) -> RobotState:
        robot = _robot_in(bus_key) or msg_robot
        st = self.state(robot)
        st.received += 1
        st.updated_at = utcnow().isoformat()
        return st

    async def _tell(self, msg: BaseModel, bus_key: str, robot_id: str) -> None:
        robot = _robot_in(bus_key) or robot_id
        for listener in self.listeners:
            try:
                await listener(msg, robot)
            except Exception:
                log.exception("alert listener failed for %s", bus_key)

    async def on_speech(self, msg: SpeechAlert, bus_key: str) -> None:
        st = self._touch(msg.robot_id, bus_key)
        st.speech, st.speech_wav_bytes = msg.model_copy(update={"wav": b""}), len(msg.wav)
        log.info("robot %s says (%s): %s", msg.robot_id, msg.character, msg.text)
        await self._tell(msg, bus_key, msg.robot_id)

    async def on_visual(self, msg: VisualAlert, bus_key: str) -> None:
        self._touch(msg.robot_id, bus_key).visual[msg.zone] = msg
        await self._tell(msg, bus_key, msg.robot_id)

    async def on_alarm(self, msg: AlarmState, bus_key: str) -> None:
        self._touch(msg.robot_id, bus_key).alarm[msg.zone] = msg
        log.info("robot %s alarm for zone %s: %s", msg.robot_id, msg.zone, "ON" if msg.on else "off")
        await self._tell(msg, bus_key, msg.robot_id)

    async def on_nav(self, msg: NavHazard, bus_key: str) -> None:
        self._touch(msg.robot_id, bus_key).nav_hazard[msg.zone] = msg
        await self._tell(msg, bus_key, msg.robot_id)


def _robot_in(bus_key: str) -> str | None:
    parts = bus_key.split("/")
    return parts[1] if len(parts) > 2 and parts[0] == PREFIX else None
