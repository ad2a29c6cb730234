"""A second process on the bus, for the bus tests: `send` an observation or `echo` them back.

    python bus_peer.py send ENDPOINT ROBOT IMAGE_FILE   # acked send of one observation, then exit 0
    python bus_peer.py echo ENDPOINT                    # serve observations, re-send each on .../scene
    python bus_peer.py poison ENDPOINT DEAD_FILE        # serve observations with a handler that always raises
    python bus_peer.py replica ENDPOINT REPLICA_ID      # a perception replica that accepts and never finishes
"""

from __future__ import annotations

import asyncio
import sys
from pathlib import Path

from shared import topology
from shared.bus import Bus, BusConfig
from shared.contracts import Context, Observation, Scene
from shared.keys import Topic, all_robots, key


async def send(endpoint: str, robot: str, image_file: str) -> None:
    bus = Bus(BusConfig(mode="client", connect=[endpoint]))
    bus.start_background()
    obs = Observation(robot_id=robot, context=Context(location_type="corridor", zone="z1"),
                      image=Path(image_file).read_bytes())
    print(obs.observation_id, flush=True)
    await bus.publish_acked(key(robot, Topic.OBSERVATION), obs, deadline_s=60)
    print("acked", flush=True)
    await bus.close()


async def echo(endpoint: str) -> None:
    bus = Bus(BusConfig(mode="client", connect=[endpoint]))

    async def on_observation(obs: Observation, _key: str) -> None:
        scene = Scene(observation_id=obs.observation_id, robot_id=obs.robot_id, context=obs.context,
                      captured_at=obs.captured_at, caption=f"{len(obs.image)} bytes",
                      overlay_jpeg=obs.image)
        bus.publish(key(obs.robot_id, Topic.SCENE), scene)

    bus.subscribe(all_robots(Topic.OBSERVATION), Observation, on_observation)
    await bus.connect()
    print("ready", flush=True)
    await asyncio.Event().wait()


async def poison(endpoint: str, dead_file: str) -> None:
    bus = Bus(BusConfig(mode="client", connect=[endpoint], dead_path=Path(dead_file), handler_attempts=3))
    calls = 0

    async def on_observation(obs: Observation, _key: str) -> None:
        nonlocal calls
        calls += 1
        print(f"call {calls}", flush=True)
        raise OverflowError("date value out of range")  # what a far-future captured_at did to the dispatcher

    bus.serve(all_robots(Topic.OBSERVATION), Observation, on_observation)
    await bus.connect()
    print("ready", flush=True)
    await asyncio.Event().wait()


async def replica(endpoint: str, replica_id: str) -> None:
    """Holds every observation it accepts (prints `got <id>`) and publishes no scene: what a perception
    replica killed mid-caption leaves with its senders."""
    bus = Bus(BusConfig(mode="client", connect=[endpoint], replica_id=replica_id))

    async def on_observation(obs: Observation, _key: str) -> None:
        print(f"got {obs.observation_id}", flush=True)

    topology.register(bus, [topology.HandOff(Topic.OBSERVATION, on_observation)])
    await bus.connect()
    print("ready", flush=True)
    await asyncio.Event().wait()


if __name__ == "__main__":
    mode, *rest = sys.argv[1:]
    asyncio.run({"send": send, "echo": echo, "poison": poison, "replica": replica}[mode](*rest))
