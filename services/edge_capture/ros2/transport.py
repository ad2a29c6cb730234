"""Where ROS 2 topics live on Zenoh, for the two ways ROS 2 reaches it.

- **bridge** (`zenoh-bridge-ros2dds`, the default): a topic's key is its ROS name without the leading
  `/`, under the bridge's namespace: `/camera/image_raw` behind a bridge run with `-n /robot1` is
  `robot1/camera/image_raw`. Inside the robot the namespace is invisible: nodes see `/camera/image_raw`.
  Payloads are CDR, with no attachment.
- **rmw_zenoh** (ROS 2 nodes speaking Zenoh natively): `<domain>/<fully qualified name>/<dds type>/<type
  hash>`, e.g. `0/robot1/hazard/status/diagnostic_msgs::msg::dds_::DiagnosticArray_/RIHS01_…`; every
  entity announces itself with a liveliness token under `@ros2_lv/<domain>/…`; every sample carries an
  attachment (sequence number, source timestamp, publisher GID) that rmw_zenoh's subscribers parse
  unconditionally and crash on when it is malformed — so it is built here byte for byte as
  rmw_zenoh_cpp's `AttachmentData::serialize_to_zbytes` does (zenoh-cpp's ext serializer: int64
  little-endian, int64 little-endian, then std::array<uint8_t, 16> as a LEB128 length and the bytes).

Pure: strings and bytes, no session.
"""

from __future__ import annotations

import hashlib
import re
import struct
from dataclasses import dataclass, field
from typing import Literal

from services.edge_capture.ros2.messages import dds_type_name

Transport = Literal["bridge", "rmw_zenoh"]

GID_SIZE = 16  # RMW_GID_STORAGE_SIZE since Iron (and in rmw_zenoh on Humble)
ATTACHMENT_SIZE = 8 + 8 + 1 + GID_SIZE
_ATTACHMENT = struct.Struct("<qqB")

# rmw_zenoh's liveliness tokens (liveliness_utils.cpp)
ADMIN_SPACE = "@ros2_lv"
NODE, PUBLISHER, SUBSCRIPTION = "NN", "MP", "MS"

_ROS_NAME = re.compile(r"^(/?[A-Za-z_][A-Za-z0-9_]*)*/?$")


class RosNameError(ValueError):
    """A ROS name or namespace that ROS 2 (and Zenoh) would not accept."""


def clean_name(name: str, what: str) -> str:
    """`/a/b/` → `a/b`; refuses what ROS 2 refuses (and so every Zenoh wildcard or `$`)."""
    if not _ROS_NAME.match(name) or "//" in name:
        raise RosNameError(
            f"{what} {name!r} is not a ROS 2 name: use /-separated tokens of letters, digits and "
            "underscores, not starting with a digit (e.g. /robot1 or /camera/image_raw)"
        )
    return name.strip("/")


@dataclass(frozen=True)
class Qos:
    """The QoS rmw_zenoh encodes in its tokens; only what Sayso's endpoints use."""

    transient_local: bool = False
    depth: int = 10

    def keyexpr(self) -> str:
        """rmw_zenoh's `qos_to_keyexpr`: a field equal to rmw_zenoh's default (reliable, volatile,
        keep-last 42, infinite deadline / lifespan / lease, automatic liveliness) is left empty."""
        durability = "1" if self.transient_local else ""  # RMW_QOS_POLICY_DURABILITY_TRANSIENT_LOCAL
        depth = "" if self.depth == 42 else str(self.depth)
        return f":{durability}:,{depth}:,:,:,,"


SENSOR_QOS = Qos()
LATCHED_QOS = Qos(transient_local=True, depth=1)  # Nav2's map, mask and filter info are transient local


@dataclass(frozen=True)
class Naming:
    """Keys and ROS names of one robot's topics, for one transport."""

    transport: Transport = "bridge"
    namespace: str = ""  # without slashes at the ends; "" is the root namespace
    domain_id: int = 0

    @classmethod
    def create(cls, transport: Transport, namespace: str, domain_id: int = 0) -> Naming:
        return cls(transport, clean_name(namespace, "ROS 2 namespace") if namespace else "", domain_id)

    def _path(self, topic: str) -> str:
        topic = clean_name(topic, "ROS 2 topic")
        return f"{self.namespace}/{topic}" if self.namespace else topic

    def ros_name(self, topic: str) -> str:
        """The name ROS 2 nodes on the robot use (a bridge's namespace is outside the robot)."""
        return "/" + (clean_name(topic, "ROS 2 topic") if self.transport == "bridge" else self._path(topic))

    def key(self, topic: str, typename: str, type_hash: str) -> str:
        if self.transport == "bridge":
            return self._path(topic)
        return f"{self.domain_id}/{self._path(topic)}/{dds_type_name(typename)}/{type_hash}"

    def subscription_key(self, topic: str) -> str:
        """What to subscribe to for a topic whatever its type: rmw_zenoh's type and hash are wildcards."""
        return self._path(topic) if self.transport == "bridge" else f"{self.domain_id}/{self._path(topic)}/*/*"

    def type_in_key(self, key: str) -> str | None:
        """rmw_zenoh keys name the type (`pkg::msg::dds_::Name_`): `pkg/msg/Name`; bridge keys do not."""
        if self.transport == "bridge":
            return None
        parts = key.split("/")
        if len(parts) < 3:
            return None
        match = re.fullmatch(r"([A-Za-z0-9_]+)::([a-z]+)::dds_::([A-Za-z0-9_]+)_", parts[-2])
        return f"{match[1]}/{match[2]}/{match[3]}" if match else None


def mangle(name: str) -> str:
    """rmw_zenoh's `mangle_name`: `/` becomes `%` so a name fits in one key chunk."""
    return name.replace("/", "%")


@dataclass
class Node:
    """One rmw_zenoh node and the ids of its entities, for liveliness tokens and GIDs."""

    zid: str
    name: str = "sayso_edge"
    namespace: str = ""
    domain_id: int = 0
    node_id: int = 0
    _next_id: int = field(default=1, repr=False)

    def token(self) -> str:
        """`@ros2_lv/<domain>/<zid>/<nid>/<id>/NN/<enclave>/<namespace>/<name>`, a node's token."""
        return "/".join([ADMIN_SPACE, str(self.domain_id), self.zid, str(self.node_id), str(self.node_id), NODE,
                         mangle("/"), mangle("/" + self.namespace), self.name])

    def entity_token(self, kind: str, ros_name: str, typename: str, type_hash: str, qos: Qos) -> str:
        """A publisher's (MP) or subscription's (MS) token: the node's parts, then the topic's."""
        entity_id = self._next_id
        self._next_id += 1
        return "/".join([ADMIN_SPACE, str(self.domain_id), self.zid, str(self.node_id), str(entity_id), kind,
                         mangle("/"), mangle("/" + self.namespace), self.name, mangle(ros_name),
                         dds_type_name(typename), type_hash, qos.keyexpr()])


def gid_for(token: str) -> bytes:
    """A publisher's 16-byte GID, derived from its liveliness token as rmw_zenoh does (it uses XXH3-128;
    subscribers only copy the GID into message_info, so any stable 16 bytes per publisher serve)."""
    return hashlib.blake2b(token.encode(), digest_size=GID_SIZE).digest()


def encode_attachment(sequence_number: int, source_timestamp_ns: int, gid: bytes) -> bytes:
    """rmw_zenoh's sample attachment: seq (int64 LE), timestamp (int64 LE), 0x10, the 16 GID bytes."""
    if len(gid) != GID_SIZE:
        raise ValueError(f"a GID has {GID_SIZE} bytes, not {len(gid)}")
    if sequence_number < 1:
        raise ValueError("rmw_zenoh sequence numbers start at 1")
    return _ATTACHMENT.pack(sequence_number, source_timestamp_ns, GID_SIZE) + gid


@dataclass(frozen=True)
class Attachment:
    sequence_number: int
    source_timestamp_ns: int
    gid: bytes


def decode_attachment(data: bytes) -> Attachment:
    """Parse an rmw_zenoh attachment strictly, as its deserializer does (exact length, exact array size)."""
    if len(data) != ATTACHMENT_SIZE:
        raise ValueError(f"an rmw_zenoh attachment has {ATTACHMENT_SIZE} bytes, not {len(data)}")
    seq, stamp, size = _ATTACHMENT.unpack_from(data)
    if size != GID_SIZE:
        raise ValueError(f"the GID array must hold {GID_SIZE} bytes, the attachment says {size}")
    return Attachment(seq, stamp, data[_ATTACHMENT.size:])
