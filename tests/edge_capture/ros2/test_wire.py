"""The wire formats, checked against what the other side parses: CDR of every type (round trip, and the
nav2 type byte for byte), the rmw_zenoh attachment byte for byte from the C++ layout, the key mappings of
zenoh-bridge-ros2dds and rmw_zenoh, and rmw_zenoh's liveliness tokens as its parser reads them."""

from __future__ import annotations

import numpy as np
import pytest
import zenoh
import zenoh.ext as zext

from services.edge_capture.ros2 import messages
from services.edge_capture.ros2.messages import Codec, dds_type_name
from services.edge_capture.ros2.transport import (
    LATCHED_QOS,
    PUBLISHER,
    SENSOR_QOS,
    Naming,
    Node,
    Qos,
    RosNameError,
    decode_attachment,
    encode_attachment,
    gid_for,
)

# ---------------------------------------------------------------------------------------------------
# CDR
# ---------------------------------------------------------------------------------------------------


def every_type(codec: Codec) -> list[object]:
    n, h = codec.new, codec.header("map", stamp_ns=1_700_000_000_123_456_789)
    point = n("geometry_msgs/msg/Point", x=1.5, y=-2.0, z=0.25)
    pose = n("geometry_msgs/msg/Pose", position=point,
             orientation=n("geometry_msgs/msg/Quaternion", x=0.0, y=0.0, z=0.0, w=1.0))
    marker = n("visualization_msgs/msg/Marker", header=h, ns="sayso/kitchen-1", id=1, type=9, action=0, pose=pose,
               scale=n("geometry_msgs/msg/Vector3", x=0.0, y=0.0, z=0.3),
               color=n("std_msgs/msg/ColorRGBA", r=1.0, g=0.0, b=0.0, a=0.9),
               lifetime=n("builtin_interfaces/msg/Duration", sec=300, nanosec=0), frame_locked=False,
               points=[point], colors=[], texture_resource="",
               texture=n("sensor_msgs/msg/CompressedImage", header=h, format="", data=np.zeros(0, np.uint8)),
               uv_coordinates=[], text="HIGH sharp_object: keep clear", mesh_resource="",
               mesh_file=n("visualization_msgs/msg/MeshFile", filename="", data=np.zeros(0, np.uint8)),
               mesh_use_embedded_materials=False)
    return [
        n("sensor_msgs/msg/CompressedImage", header=h, format="jpeg", data=np.arange(50, dtype=np.uint8)),
        n("sensor_msgs/msg/Image", header=h, height=2, width=3, encoding="rgb8", is_bigendian=0, step=9,
          data=np.arange(18, dtype=np.uint8)),
        n("diagnostic_msgs/msg/DiagnosticArray", header=h, status=[
            n("diagnostic_msgs/msg/DiagnosticStatus", level=2, name="sayso/r1/kitchen-1", message="knife",
              hardware_id="r1", values=[n("diagnostic_msgs/msg/KeyValue", key="risk_score", value="8.5")])]),
        n("visualization_msgs/msg/MarkerArray", markers=[marker]),
        n("std_msgs/msg/String", data="A knife is on the floor. Keep clear."),
        n("nav_msgs/msg/OccupancyGrid", header=h, info=n(
            "nav_msgs/msg/MapMetaData", map_load_time=h.stamp, resolution=0.05, width=4, height=2, origin=pose),
          data=np.array([0, 100, 100, 0, -1, 0, 0, 100], dtype=np.int8)),
        n(messages.COSTMAP_FILTER_INFO, header=h, type=0, filter_mask_topic="/keepout_filter_mask", base=0.0,
          multiplier=1.0),
    ]


def same(a: object, b: object) -> bool:
    if isinstance(a, np.ndarray):
        return isinstance(b, np.ndarray) and a.dtype == b.dtype and np.array_equal(a, b)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float):  # float32 fields (colours, base, multiplier) keep 24 bits
        return isinstance(b, float) and abs(a - b) <= 1e-6 * max(1.0, abs(a))
    if hasattr(a, "__dataclass_fields__"):
        return type(a) is type(b) and all(same(getattr(a, f), getattr(b, f)) for f in a.__dataclass_fields__)
    return a == b


@pytest.mark.parametrize("distro", ["humble", "jazzy"])
def test_every_message_type_round_trips_through_cdr(distro: messages.Distro) -> None:
    codec = Codec(distro)
    for message in every_type(codec):
        payload = codec.encode(message)
        assert payload[:4] == b"\x00\x01\x00\x00"  # CDR little endian, as DDS and rmw_zenoh send it
        back = codec.decode(payload, message.__msgtype__)  # type: ignore[attr-defined]
        assert same(message, back), message.__msgtype__  # type: ignore[attr-defined]


def test_costmap_filter_info_is_registered_and_encodes_as_nav2_expects(codec: Codec) -> None:
    message = codec.new(messages.COSTMAP_FILTER_INFO, header=codec.header("map", stamp_ns=5_000_000_006), type=0,
                        filter_mask_topic="/keepout_filter_mask", base=0.0, multiplier=1.0)
    # Written out from the .msg and the CDR rules (XCDR1, little endian, alignment from after the header).
    expected = bytes.fromhex(
        "00010000"                    # encapsulation: CDR_LE, options 0
        "05000000" "06000000"         # header.stamp: sec 5, nanosec 6
        "04000000" "6d617000"         # header.frame_id: length 4 with NUL, "map\0"
        "00" "000000"                 # type: 0 (keepout), then padding to 4
        "15000000"                    # filter_mask_topic: length 21 with NUL
    ) + b"/keepout_filter_mask\x00" + bytes.fromhex(
        "000000"                      # padding to 4
        "00000000"                    # base: 0.0f
        "0000803f"                    # multiplier: 1.0f
    )
    assert codec.encode(message) == expected


def test_cdr_errors_say_what_was_wrong(codec: Codec) -> None:
    payload = codec.encode(codec.new("std_msgs/msg/String", data="hello"))
    with pytest.raises(messages.CdrError, match="std_msgs/msg/String"):
        codec.decode(payload[:6], "std_msgs/msg/String")
    with pytest.raises(messages.CdrError):
        codec.decode(b"\x07\x07\x00\x00" + payload[4:], "std_msgs/msg/String")  # no such encapsulation


def test_type_names_and_hashes_are_rmw_zenohs() -> None:
    assert dds_type_name("diagnostic_msgs/msg/DiagnosticArray") == "diagnostic_msgs::msg::dds_::DiagnosticArray_"
    assert Codec("humble").type_hash("std_msgs/msg/String") == "TypeHashNotSupported"
    # rmw_zenoh's design document gives this key for /chatter on Jazzy.
    assert Codec("jazzy").type_hash("std_msgs/msg/String") == (
        "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18")


# ---------------------------------------------------------------------------------------------------
# rmw_zenoh's attachment
# ---------------------------------------------------------------------------------------------------

GID = bytes(range(0xA0, 0xB0))


def test_attachment_is_byte_for_byte_rmw_zenohs_layout() -> None:
    # rmw_zenoh_cpp AttachmentData::serialize_to_zbytes: serializer.serialize(int64 sequence_number),
    # serialize(int64 source_timestamp), serialize(std::array<uint8_t, 16> source_gid). zenoh-cpp's ext
    # serializer writes an int64 as 8 bytes little endian and an std::array as a sequence: its length as
    # LEB128 (16 → 0x10), then each element (uint8: one byte). 33 bytes, like zenoh-pico's
    # RMW_ATTACHEMENT_SIZE (8 + 8 + 1 + RMW_GID_STORAGE_SIZE).
    expected = bytes.fromhex(
        "0700000000000000"                  # sequence_number 7
        "15cd5b0700000000"                  # source_timestamp 123456789 ns = 0x075bcd15
        "10"                                # std::array length 16
        "a0a1a2a3a4a5a6a7a8a9aaabacadaeaf"  # the GID
    )
    assert encode_attachment(7, 123_456_789, GID) == expected


def test_attachment_reads_back_with_zenohs_own_deserializer() -> None:
    # zenoh-cpp's Deserializer is zenoh-c's ze_deserializer, i.e. the zenoh-ext serializer that zenoh-python
    # wraps: what it reads is what an rmw_zenoh subscriber reads.
    data = encode_attachment(42, 1_700_000_000_000_000_001, GID)
    seq, stamp, gid = zext.z_deserialize(tuple[zext.Int64, zext.Int64, list[zext.UInt8]], zenoh.ZBytes(data))
    assert (seq, stamp, bytes(gid)) == (42, 1_700_000_000_000_000_001, GID)
    parsed = decode_attachment(data)
    assert (parsed.sequence_number, parsed.source_timestamp_ns, parsed.gid) == (42, 1_700_000_000_000_000_001, GID)


@pytest.mark.parametrize("bad", [b"", bytes(32), bytes(34), bytes(16) + b"\x0f" + bytes(16)])
def test_malformed_attachments_are_refused(bad: bytes) -> None:
    with pytest.raises(ValueError):
        decode_attachment(bad)


def test_attachment_refuses_what_rmw_zenoh_would_misread() -> None:
    with pytest.raises(ValueError, match="16 bytes"):
        encode_attachment(1, 0, bytes(24))  # a pre-Iron 24-byte GID
    with pytest.raises(ValueError, match="start at 1"):
        encode_attachment(0, 0, GID)


def test_gids_are_16_stable_bytes_per_publisher() -> None:
    assert gid_for("a") == gid_for("a") != gid_for("b")
    assert len(gid_for("a")) == 16


# ---------------------------------------------------------------------------------------------------
# Keys
# ---------------------------------------------------------------------------------------------------


def test_bridge_keys_are_the_ros_name_under_the_bridge_namespace() -> None:
    naming = Naming.create("bridge", "/robot1")
    assert naming.subscription_key("/camera/image_raw/compressed") == "robot1/camera/image_raw/compressed"
    assert naming.key("hazard/status", "diagnostic_msgs/msg/DiagnosticArray", "x") == "robot1/hazard/status"
    assert naming.ros_name("keepout_filter_mask") == "/keepout_filter_mask"  # inside the robot, no namespace
    root = Naming.create("bridge", "")
    assert root.key("/costmap_filter_info", "nav2_msgs/msg/CostmapFilterInfo", "x") == "costmap_filter_info"
    assert root.type_in_key("camera/image_raw") is None


def test_rmw_zenoh_keys_carry_domain_name_type_and_hash() -> None:
    naming = Naming.create("rmw_zenoh", "robot1", domain_id=3)
    assert naming.key("hazard/status", "diagnostic_msgs/msg/DiagnosticArray", "TypeHashNotSupported") == (
        "3/robot1/hazard/status/diagnostic_msgs::msg::dds_::DiagnosticArray_/TypeHashNotSupported")
    assert naming.subscription_key("/camera/image_raw") == "3/robot1/camera/image_raw/*/*"
    assert naming.ros_name("keepout_filter_mask") == "/robot1/keepout_filter_mask"
    key = "3/robot1/camera/image_raw/sensor_msgs::msg::dds_::Image_/RIHS01_abc"
    assert naming.type_in_key(key) == "sensor_msgs/msg/Image"


@pytest.mark.parametrize("name", ["robot-1", "/a//b", "/1robot", "cam*", "a/$x", "r 1", "a/**"])
def test_names_ros_2_would_refuse_are_refused(name: str) -> None:
    with pytest.raises(RosNameError, match="not a ROS 2 name"):
        Naming.create("bridge", name)


# ---------------------------------------------------------------------------------------------------
# rmw_zenoh's liveliness tokens
# ---------------------------------------------------------------------------------------------------


def test_qos_keyexpr_leaves_rmw_zenoh_defaults_empty() -> None:
    assert Qos(depth=42).keyexpr() == "::,:,:,:,,"  # reliable, volatile, keep last 42: all defaults
    assert SENSOR_QOS.keyexpr() == "::,10:,:,:,,"
    assert LATCHED_QOS.keyexpr() == ":1:,1:,:,:,,"  # TRANSIENT_LOCAL = 1, depth 1


def test_tokens_are_rmw_zenohs_format() -> None:
    node = Node("a1b2c3", namespace="robot1", domain_id=0)
    assert node.token() == "@ros2_lv/0/a1b2c3/0/0/NN/%/%robot1/sayso_edge"
    token = node.entity_token(PUBLISHER, "/robot1/hazard/status", "diagnostic_msgs/msg/DiagnosticArray",
                              "TypeHashNotSupported", SENSOR_QOS)
    assert token == ("@ros2_lv/0/a1b2c3/0/1/MP/%/%robot1/sayso_edge/%robot1%hazard%status/"
                     "diagnostic_msgs::msg::dds_::DiagnosticArray_/TypeHashNotSupported/::,10:,:,:,,")
    second = node.entity_token(PUBLISHER, "/robot1/hazard/speech", "std_msgs/msg/String", "h", LATCHED_QOS)
    assert second.split("/")[4] == "2"  # entity ids are unique within the node
    for t in (node.token(), token, second):
        rmw_parse_token(t)
    root = Node("a1b2c3")
    assert root.token() == "@ros2_lv/0/a1b2c3/0/0/NN/%/%/sayso_edge"
    rmw_parse_token(root.token())


def rmw_parse_token(token: str) -> dict[str, str]:
    """A transcription of rmw_zenoh_cpp's `Entity::make(keyexpr)` and `keyexpr_to_qos` checks: what it
    rejects, it logs and drops from the ROS graph."""
    parts = token.split("/")
    assert len(parts) >= 9, "fewer parts than a node token"
    assert all(parts), "an empty part"
    assert parts[0] == "@ros2_lv"
    assert parts[5] in {"NN", "MP", "MS", "SS", "SC"}
    int(parts[1])  # std::stoul(domain id)
    info = {"zid": parts[2], "nid": parts[3], "id": parts[4], "kind": parts[5],
            "enclave": parts[6].replace("%", "/"), "namespace": parts[7].replace("%", "/"), "node": parts[8]}
    if parts[5] != "NN":
        assert len(parts) >= 13, "a topic entity without its topic parts"
        qos = parts[12].split(":")
        assert len(qos) >= 6
        assert len(qos[2].split(",")) >= 2 and len(qos[3].split(",")) >= 2 and len(qos[4].split(",")) >= 2
        assert len(qos[5].split(",")) >= 3
        assert qos[0] in ("", "0", "1", "2", "3") and qos[1] in ("", "0", "1", "2", "3")
        for number in [qos[2].split(",")[1], *qos[3].split(","), *qos[4].split(","), *qos[5].split(",")[1:]]:
            assert number == "" or number.isdigit()
        info.update(topic=parts[9].replace("%", "/"), type=parts[10], hash=parts[11])
    return info
