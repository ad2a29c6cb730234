"""ROS 2 message types and their CDR wire format, through `rosbags` (pure Python, no ROS install).

One type store per process, chosen by SAYSO_ROS2_DISTRO: `humble`'s store, or `jazzy` / `kilted` (whose
message definitions also give the RIHS01 type hashes that rmw_zenoh puts in its key expressions).
`nav2_msgs/msg/CostmapFilterInfo` is in no rosbags store: it is registered here from its `.msg` text.
The payloads are CDR with the 4-byte encapsulation header, exactly what DDS, zenoh-bridge-ros2dds and
rmw_zenoh carry, so a ROS 2 node receives these bytes as typed messages.
"""

from __future__ import annotations

import time
from functools import lru_cache
from typing import Any, Literal

Distro = Literal["humble", "jazzy", "kilted"]

COMPRESSED_IMAGE = "sensor_msgs/msg/CompressedImage"
IMAGE = "sensor_msgs/msg/Image"
DIAGNOSTIC_ARRAY = "diagnostic_msgs/msg/DiagnosticArray"
MARKER_ARRAY = "visualization_msgs/msg/MarkerArray"
STRING = "std_msgs/msg/String"
OCCUPANCY_GRID = "nav_msgs/msg/OccupancyGrid"
COSTMAP_FILTER_INFO = "nav2_msgs/msg/CostmapFilterInfo"

# nav2_msgs/msg/CostmapFilterInfo.msg as Nav2 ships it (comments trimmed; the fields are what count).
COSTMAP_FILTER_INFO_MSG = """\
std_msgs/Header header
# 0: keepout/lanes filter, 1: speed limit in % of maximum speed, 2: speed limit in m/s
uint8 type
string filter_mask_topic
# filter value = base + multiplier * OccupancyGrid value
float32 base
float32 multiplier
"""

# Humble has no type hashes; rmw_zenoh on Humble writes this in their place.
NO_TYPE_HASH = "TypeHashNotSupported"


class Ros2Unavailable(RuntimeError):
    """rosbags is not installed (the `ros2` extra)."""


class CdrError(ValueError):
    """Bytes that are not a CDR sample of the expected type (truncated, oversized, another type)."""


@lru_cache(maxsize=4)
def typestore(distro: Distro = "humble") -> Any:
    """The rosbags type store for `distro`, with nav2_msgs/msg/CostmapFilterInfo registered."""
    try:
        from rosbags.typesys import Stores, get_types_from_msg, get_typestore
    except ImportError as exc:  # pragma: no cover - exercised only without the extra
        raise Ros2Unavailable(
            "the ROS 2 link needs the rosbags package; install it with pip install 'sayso[ros2]'"
        ) from exc
    store = get_typestore({"humble": Stores.ROS2_HUMBLE, "jazzy": Stores.ROS2_JAZZY,
                           "kilted": Stores.ROS2_KILTED}[distro])
    store.register(get_types_from_msg(COSTMAP_FILTER_INFO_MSG, COSTMAP_FILTER_INFO))
    return store


class Codec:
    """Build, encode and decode messages of one distro's type store."""

    def __init__(self, distro: Distro = "humble") -> None:
        self.distro = distro
        self.store = typestore(distro)

    def new(self, typename: str, **fields: Any) -> Any:
        return self.store.types[typename](**fields)

    def encode(self, message: Any) -> bytes:
        return bytes(self.store.serialize_cdr(message, message.__msgtype__))

    def decode(self, payload: bytes | memoryview, typename: str) -> Any:
        """CDR → typed message; anything wrong is a CdrError that says what, never another exception."""
        try:
            return self.store.deserialize_cdr(payload, typename)
        except Exception as exc:  # rosbags raises SerdeError, but a fuzzed sample may find others
            raise CdrError(f"not a CDR {typename} sample ({type(exc).__name__}: {exc})") from exc

    def header(self, frame_id: str = "", stamp_ns: int | None = None) -> Any:
        ns = time.time_ns() if stamp_ns is None else stamp_ns
        stamp = self.new("builtin_interfaces/msg/Time", sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
        return self.new("std_msgs/msg/Header", stamp=stamp, frame_id=frame_id)

    def type_hash(self, typename: str) -> str:
        """The RIHS01 hash rmw_zenoh puts in key expressions (Iron and later), or Humble's placeholder."""
        return NO_TYPE_HASH if self.distro == "humble" else str(self.store.hash_rihs01(typename))


def dds_type_name(typename: str) -> str:
    """`pkg/msg/Name` → `pkg::msg::dds_::Name_`, the type name rmw_zenoh writes in its keys and tokens."""
    package, kind, name = typename.split("/")
    return f"{package}::{kind}::dds_::{name}_"
