"""Fixtures for the ROS 2 link: a codec, camera samples as a ROS 2 camera driver publishes them, a robot
config with a site map, and a "robot": a plain zenoh-python session standing where the bridge (or an
rmw_zenoh node) would be, publishing and subscribing CDR on the ROS 2 keys."""

from __future__ import annotations

import asyncio
import json
import threading
import time
from collections.abc import AsyncIterator, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import zenoh

from services.edge_capture.ros2.messages import Codec
from shared.procs import free_port
from tests.edge_capture.conftest import encode, scene_image

SITE = {
    "frame_id": "map",
    "resolution": 0.5,
    "origin": [-2.0, -1.0, 0.0],
    "width": 20,   # x from -2 to 8 m
    "height": 10,  # y from -1 to 4 m
    "zones": {
        "kitchen-1": {"location_type": "kitchen", "pose": [2.0, 1.0],
                      "polygon": [[0.0, 0.0], [3.0, 0.0], [3.0, 2.0], [0.0, 2.0]]},
        "hall": {"location_type": "corridor", "pose": [6.0, 3.0]},  # a pose, no polygon: markers only
    },
}


@pytest.fixture
def codec() -> Codec:
    return Codec("humble")


def compressed_sample(codec: Codec, data: bytes | None = None, fmt: str = "jpeg") -> bytes:
    data = encode(scene_image()) if data is None else data
    msg = codec.new("sensor_msgs/msg/CompressedImage", header=codec.header("camera"), format=fmt,
                    data=np.frombuffer(data, dtype=np.uint8))
    return codec.encode(msg)


def raw_sample(codec: Codec, pixels: np.ndarray, encoding: str, step: int | None = None) -> bytes:
    height, width = pixels.shape[:2]
    row = pixels.reshape(height, -1)
    step = row.shape[1] if step is None else step
    padded = np.zeros((height, step), np.uint8)
    padded[:, : row.shape[1]] = row
    msg = codec.new("sensor_msgs/msg/Image", header=codec.header("camera"), height=height, width=width,
                    encoding=encoding, is_bigendian=0, step=step, data=padded.reshape(-1))
    return codec.encode(msg)


@pytest.fixture
def robot_config(tmp_path: Path) -> Path:
    path = tmp_path / "robot1.json"
    path.write_text(json.dumps({"namespace": "/robot1", "zone": "kitchen-1", "site": SITE}))
    return path


class Robot:
    """The robot's end of Zenoh: a peer connected to the link's listen endpoint."""

    def __init__(self, endpoint: str) -> None:
        conf = zenoh.Config()
        conf.insert_json5("mode", '"peer"')
        conf.insert_json5("scouting/multicast/enabled", "false")
        conf.insert_json5("connect/endpoints", json.dumps([endpoint]))
        self.session = zenoh.open(conf)
        self.samples: dict[str, list[zenoh.Sample]] = {}
        self._lock = threading.Lock()
        self._subs: list[Any] = []
        self.keep: list[Any] = []  # entities a test keeps declared until the session closes

    def listen(self, key_expr: str) -> None:
        def on_sample(sample: zenoh.Sample) -> None:
            with self._lock:
                self.samples.setdefault(key_expr, []).append(sample)

        self._subs.append(self.session.declare_subscriber(key_expr, on_sample))

    def got(self, key_expr: str) -> list[zenoh.Sample]:
        with self._lock:
            return list(self.samples.get(key_expr, []))

    def put(self, key_expr: str, payload: bytes, attachment: bytes | None = None) -> None:
        # Blocking, as zenoh-bridge-ros2dds routes a RELIABLE camera writer (reliable_routes_blocking):
        # on a loaded machine a dropping put loses samples before they leave the process.
        self.session.put(key_expr, payload, attachment=attachment, congestion_control=zenoh.CongestionControl.BLOCK)

    def close(self) -> None:
        for sub in self._subs:
            sub.undeclare()
        self.session.close()


@pytest.fixture
def link_endpoint() -> str:
    return f"tcp/127.0.0.1:{free_port()}"


@pytest.fixture
async def robot(link_endpoint: str) -> AsyncIterator[Robot]:
    r = await asyncio.to_thread(Robot, link_endpoint)
    yield r
    await asyncio.to_thread(r.close)


def wait_until(check: Any, timeout: float = 10.0) -> Any:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = check()
        if value:
            return value
        time.sleep(0.02)
    raise AssertionError("condition not reached in time")


@pytest.fixture
def site() -> Iterator[dict[str, Any]]:
    yield json.loads(json.dumps(SITE))
