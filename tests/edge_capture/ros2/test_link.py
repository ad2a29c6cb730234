"""The ROS 2 link on real Zenoh sessions, in-process: a "robot" (plain zenoh-python, where the bridge or an
rmw_zenoh node would be) publishes CDR camera samples and listens on the hazard topics; the edge runs with
its real pipeline and a stand-in for the cloud stages that speaks the real contracts on the bus."""

from __future__ import annotations

import asyncio
import logging
import threading
import time
from collections.abc import AsyncIterator, Callable
from datetime import timedelta
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import zenoh.ext as zext
from prometheus_client import REGISTRY

from services.edge_capture.ros2 import link as link_module
from services.edge_capture.ros2 import site
from services.edge_capture.ros2.link import Ros2Link, context_for
from services.edge_capture.ros2.messages import Codec
from services.edge_capture.ros2.transport import decode_attachment, encode_attachment
from shared.bus import Bus
from shared.contracts import AlarmState, Character, Level, NavHazard, SpeechAlert, utcnow
from shared.keys import Topic, key
from tests.edge_capture.conftest import Downstream, EdgeFactory, EdgeHarness, eventually
from tests.edge_capture.ros2.conftest import Robot, compressed_sample, raw_sample

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning")  # zenoh.ext is marked unstable

CAMERA = "robot1/camera/image_raw/compressed"
STATUS, MARKERS, SPEECH = "robot1/hazard/status", "robot1/hazard/markers", "robot1/hazard/speech"
MASK, INFO = "robot1/keepout_filter_mask", "robot1/costmap_filter_info"


def frames(outcome: str) -> float:
    return REGISTRY.get_sample_value("sayso_ros2_frames_total", {"outcome": outcome}) or 0.0


LinkFactory = Callable[..., Any]


@pytest.fixture
async def make_link(make_edge: EdgeFactory, robot_config: Path, link_endpoint: str
                    ) -> AsyncIterator[LinkFactory]:
    links: list[Ros2Link] = []

    async def factory(*, fps: float = 20.0, decide: bool = True, topic: str = "/camera/image_raw/compressed",
                      **overrides: Any) -> tuple[Ros2Link, EdgeHarness, Downstream]:
        down = Downstream(decide=decide)
        edge = await make_edge(bus_handlers=down.register,
                               **{"ros2_zenoh_listen": link_endpoint, "nav_avoid_s": 60, **overrides})
        config = site.load(robot_config)
        link = Ros2Link(edge.component, edge.component.settings, topic=topic, robot_id="r1",
                        context=context_for(config, None, None), config=config, fps=fps)
        link.attach()
        await link.start()
        links.append(link)
        await eventually(lambda: link.session is not None, timeout=10)
        return link, edge, down

    yield factory
    for link in links:
        await link.stop()


async def connected(robot: Robot, link: Ros2Link, *keys: str) -> None:
    """Subscribe the robot to `keys` and wait until both sessions hear each other (Zenoh drops what is put
    before): a ping each way on a key of its own. Declarations and samples travel in order on the one
    link, so a ping that arrives proves the subscriptions sent before it have arrived too."""
    for k in keys:
        robot.listen(k)
    session = link.session
    assert session is not None
    at_link, at_robot = threading.Event(), threading.Event()
    # Kept until the sessions close: undeclaring right before a put has been seen to lose that put.
    robot.keep += [session.declare_subscriber("sayso-test/ping/robot", lambda _s: at_link.set()),
                          robot.session.declare_subscriber("sayso-test/ping/link", lambda _s: at_robot.set())]

    def pinged() -> bool:
        robot.session.put("sayso-test/ping/robot", b"1")
        session.put("sayso-test/ping/link", b"1")
        return at_link.is_set() and at_robot.is_set()

    await eventually(pinged, timeout=20)


async def test_compressed_frames_on_the_bridge_key_are_decided_and_the_status_decodes(
        make_link: LinkFactory, robot: Robot) -> None:
    link, edge, down = await make_link()
    codec = Codec("humble")
    await connected(robot, link, STATUS, MARKERS)
    robot.put(CAMERA, compressed_sample(codec))
    await eventually(lambda: down.observations)
    obs = down.observations[0]
    assert (obs.robot_id, obs.context.zone, obs.context.location_type) == ("r1", "kitchen-1", "kitchen")
    assert obs.heatmap_summary is not None and obs.latency.camera_s and obs.latency.camera_s > 0
    await eventually(lambda: edge.component.documents.get(obs.observation_id).status.value == "decided")
    sample = (await eventually(lambda: robot.got(STATUS)))[0]
    assert sample.attachment is None  # the bridge's keys carry none
    status = codec.decode(sample.payload.to_bytes(), "diagnostic_msgs/msg/DiagnosticArray").status[0]
    values = {kv.key: kv.value for kv in status.values}
    assert status.level == 2 and values["hazard"] == "sharp_object" and values["observation_id"] == obs.observation_id
    markers = codec.decode((await eventually(lambda: robot.got(MARKERS)))[0].payload.to_bytes(),
                           "visualization_msgs/msg/MarkerArray")
    assert markers.markers[0].ns == "sayso/kitchen-1" and markers.markers[0].action == 0


async def test_frames_are_rate_limited_to_fps_keeping_the_newest(make_link: LinkFactory, robot: Robot) -> None:
    link, _edge, down = await make_link(fps=2.0, decide=False)
    codec = Codec("humble")
    await connected(robot, link)
    superseded, accepted = frames("superseded"), frames("accepted")
    burst = [compressed_sample(codec, _jpeg(seed)) for seed in range(20)]
    for payload in burst:  # 20 frames in ≈ 0.2 s, as a 100 Hz camera would
        robot.put(CAMERA, payload)
        await asyncio.sleep(0.01)
    await asyncio.sleep(1.2)
    taken = frames("accepted") - accepted
    assert 1 <= taken <= 3, taken  # 2 fps for ≈ 1.4 s, not 20
    assert frames("superseded") - superseded >= 15
    await eventually(lambda: len(down.observations) == taken)
    assert link.frames_received >= 20


def _jpeg(seed: int) -> bytes:
    from tests.edge_capture.conftest import encode, scene_image

    return encode(scene_image(seed=seed))


async def test_bad_frames_are_counted_logged_once_each_and_skipped(make_link: LinkFactory, robot: Robot,
                                                                   caplog: pytest.LogCaptureFixture) -> None:
    link, _edge, down = await make_link(fps=50.0, decide=False, topic="/camera/image_raw")
    codec = Codec("humble")
    await connected(robot, link)
    invalid = frames("invalid")
    good = np.zeros((32, 48, 3), np.uint8)
    bad = [raw_sample(codec, good, "yuv422"), raw_sample(codec, good, "rgb8")[:-40], b"\x00\x01\x00\x00garbage"]
    with caplog.at_level(logging.WARNING, logger="sayso.edge.ros2"):
        for payload in bad:
            robot.put("robot1/camera/image_raw", payload)
            await asyncio.sleep(0.15)  # one at a time, so none supersedes another
        await eventually(lambda: frames("invalid") - invalid == 3)
    lines = [r for r in caplog.records if "skipped" in r.getMessage()]
    assert len(lines) == 3 and "(415)" in lines[0].getMessage() and "rgb8, bgr8 or mono8" in lines[0].getMessage()
    assert all("(400)" in r.getMessage() for r in lines[1:])
    assert not down.observations
    robot.put("robot1/camera/image_raw", raw_sample(codec, good, "bgr8"))  # the link keeps going
    await eventually(lambda: down.observations)
    assert (down.observations[0].width, down.observations[0].height) == (48, 32)


async def deliver(bus: Bus, topic: Topic, message: Any) -> None:
    """As the dispatcher delivers a nearby alert: an acknowledged send the edge's robot side answers."""
    await bus.publish_acked(key("r1", topic), message, deadline_s=5)


async def test_speech_markers_and_the_nav2_keepout_follow_the_dispatcher(make_link: LinkFactory,
                                                                         robot: Robot) -> None:
    link, edge, _down = await make_link(decide=False)
    codec = Codec("humble")
    await connected(robot, link, SPEECH, MASK, INFO, MARKERS)
    grid = link.config.site
    # The clear mask and the filter info are published as soon as the link is up (and latched).
    late_got: list[Any] = []
    late = zext.declare_advanced_subscriber(robot.session, INFO, late_got.append,
                                            history=zext.HistoryConfig(detect_late_publishers=True, max_samples=1))
    info = codec.decode((await eventually(lambda: late_got))[0].payload.to_bytes(), "nav2_msgs/msg/CostmapFilterInfo")
    assert (info.type, info.filter_mask_topic, info.base, info.multiplier) == (0, "/keepout_filter_mask", 0.0, 1.0)
    late.undeclare()

    await deliver(edge.bus, Topic.SPEECH, SpeechAlert(
        observation_id="o1", robot_id="r1", zone="kitchen-1", text="A knife is on the floor. Keep clear.",
        character=Character.URGENT, tone=9, rate_wpm=220, volume=160))
    said = await eventually(lambda: robot.got(SPEECH))
    assert codec.decode(said[0].payload.to_bytes(), "std_msgs/msg/String").data.startswith("A knife")

    masks_before = len(robot.got(MASK))
    await deliver(edge.bus, Topic.NAV_HAZARD, NavHazard(
        observation_id="o1", robot_id="r1", zone="kitchen-1", hazard="sharp_object", criticality=Level.HIGH,
        avoid_until=utcnow() + timedelta(seconds=60)))
    got = await eventually(lambda: robot.got(MASK)[masks_before:])
    mask = codec.decode(got[-1].payload.to_bytes(), "nav_msgs/msg/OccupancyGrid")
    cells = mask.data.reshape(mask.info.height, mask.info.width)
    assert np.array_equal(cells, grid.mask({"kitchen-1"})) and (cells == 100).sum() == 24
    assert set(link.keepout) == {"kitchen-1"}

    masks_before = len(robot.got(MASK))
    await deliver(edge.bus, Topic.NAV_HAZARD, NavHazard(
        observation_id="o2", robot_id="r1", zone="kitchen-1", hazard="none", criticality=Level.LOW,
        avoid_until=utcnow(), active=False))
    cleared = await eventually(lambda: robot.got(MASK)[masks_before:])
    assert not codec.decode(cleared[-1].payload.to_bytes(), "nav_msgs/msg/OccupancyGrid").data.any()
    assert link.keepout == {}
    # The robot side still holds and acknowledged every alert.
    assert edge.component.robot_side.view("r1")["received"] == 3


def last(robot: Robot, key_expr: str, typename: str) -> Any | None:
    got = robot.got(key_expr)
    return Codec("humble").decode(got[-1].payload.to_bytes(), typename) if got else None


def mask_is(robot: Robot, zone_cells: np.ndarray | None) -> bool:
    """The robot's latest mask has exactly `zone_cells` at 100 (None: is all clear)."""
    mask = last(robot, MASK, "nav_msgs/msg/OccupancyGrid")
    if mask is None:
        return False
    cells = mask.data.reshape(mask.info.height, mask.info.width)
    return not cells.any() if zone_cells is None else bool(np.array_equal(cells, zone_cells))


async def test_the_alarm_reset_and_the_expiry_clear_the_keepout(make_link: LinkFactory, robot: Robot) -> None:
    link, edge, _down = await make_link(decide=False)
    await connected(robot, link, MASK, MARKERS)
    zone = link.config.site.mask({"kitchen-1"})
    await deliver(edge.bus, Topic.NAV_HAZARD, NavHazard(
        observation_id="o1", robot_id="r1", zone="kitchen-1", hazard="spill", criticality=Level.MEDIUM,
        avoid_until=utcnow() + timedelta(seconds=60)))
    await eventually(lambda: mask_is(robot, zone))
    await deliver(edge.bus, Topic.ALARM, AlarmState(robot_id="r1", zone="kitchen-1", on=False,
                                                     reason="zone reports no hazard"))
    await eventually(lambda: mask_is(robot, None))
    assert not link.keepout

    await deliver(edge.bus, Topic.NAV_HAZARD, NavHazard(
        observation_id="o3", robot_id="r1", zone="kitchen-1", hazard="spill", criticality=Level.MEDIUM,
        avoid_until=utcnow() + timedelta(seconds=0.6)))
    await eventually(lambda: mask_is(robot, zone))
    await eventually(lambda: mask_is(robot, None), timeout=10)  # the avoid_until passed
    assert not link.keepout

    def markers_deleted() -> bool:
        gone = last(robot, MARKERS, "visualization_msgs/msg/MarkerArray")
        return gone is not None and {m.action for m in gone.markers} == {2}

    await eventually(markers_deleted)  # the zone's markers are deleted with it


async def test_a_zone_clear_decision_clears_the_keepout(make_link: LinkFactory, robot: Robot) -> None:
    from tests.edge_capture.ros2.test_hazards import decision

    link, edge, _down = await make_link(decide=False)
    await connected(robot, link, STATUS, MASK)
    link.avoid("kitchen-1", utcnow() + timedelta(seconds=60))
    await eventually(lambda: mask_is(robot, link.config.site.mask({"kitchen-1"})))
    edge.bus.publish(key("r1", Topic.DECISION), decision("none", Level.LOW, 0.0))
    await eventually(lambda: mask_is(robot, None))
    assert not link.keepout
    status = await eventually(lambda: last(robot, STATUS, "diagnostic_msgs/msg/DiagnosticArray"))
    assert status.status[0].level == 0 and status.status[0].message == "no hazard"
    # Another robot's decisions are not this robot's.
    edge.bus.publish(key("r2", Topic.DECISION), decision().model_copy(update={"robot_id": "r2"}))
    await asyncio.sleep(0.3)
    assert len(robot.got(STATUS)) == 1


async def test_rmw_zenoh_keys_tokens_and_attachments(make_link: LinkFactory, robot: Robot) -> None:
    link, _edge, down = await make_link(ros2_transport="rmw_zenoh", ros2_distro="jazzy")
    codec = Codec("jazzy")
    status_key = f"0/robot1/hazard/status/diagnostic_msgs::msg::dds_::DiagnosticArray_/" \
                 f"{codec.type_hash('diagnostic_msgs/msg/DiagnosticArray')}"
    camera_key = f"0/robot1/camera/image_raw/compressed/sensor_msgs::msg::dds_::CompressedImage_/" \
                 f"{codec.type_hash('sensor_msgs/msg/CompressedImage')}"
    await connected(robot, link, status_key)

    def tokens() -> list[str] | None:
        found = [str(r.ok.key_expr) for r in robot.session.liveliness().get("@ros2_lv/0/**", timeout=3) if r.ok]
        return found if len(found) >= 7 else None

    found = await eventually(tokens, timeout=15)
    assert sorted(t.split("/")[5] for t in found) == ["MP"] * 5 + ["MS", "NN"], found
    subscription = next(t for t in found if t.split("/")[5] == "MS")
    assert "/%robot1%camera%image_raw%compressed/sensor_msgs::msg::dds_::CompressedImage_/RIHS01_" in subscription
    for seq in (1, 2):  # as an rmw_zenoh camera publishes: with its attachment
        robot.put(camera_key, compressed_sample(codec), attachment=encode_attachment(seq, time.time_ns(), bytes(16)))
        await eventually(lambda n=seq: len(down.observations) >= n)
    got = await eventually(lambda: robot.got(status_key) if len(robot.got(status_key)) >= 2 else None)
    attachments = [decode_attachment(s.attachment.to_bytes()) for s in got[:2]]
    assert [a.sequence_number for a in attachments] == [1, 2]
    assert attachments[0].gid == attachments[1].gid and len(attachments[0].gid) == 16
    assert abs(attachments[0].source_timestamp_ns / 1e9 - utcnow().timestamp()) < 30
    entry = codec.decode(got[0].payload.to_bytes(), "diagnostic_msgs/msg/DiagnosticArray").status[0]
    assert entry.level == 2


async def test_readyz_says_when_the_ros_side_is_missing(make_edge: EdgeFactory, robot_config: Path,
                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    from shared.procs import free_port

    edge = await make_edge(ros2_zenoh_connect=f"tcp/127.0.0.1:{free_port()}", zenoh_mode="client")
    config = site.load(robot_config)
    link = Ros2Link(edge.component, edge.component.settings, topic="/camera/image_raw/compressed", robot_id="r1",
                    context=context_for(config, None, None), config=config, fps=1)
    link.attach()
    monkeypatch.setattr(link_module, "NO_FRAME_GRACE_S", 0.0)
    assert "ROS 2 link: zenoh session not open yet" in link.problems()[0].detail
    body = (await edge.client.get("/readyz")).json()
    assert any("ROS 2 link" in p["detail"] for p in body.get("degraded", [])), body
    link._session = object()  # type: ignore[assignment]  # as if open: now the missing frames show
    assert "no frame has arrived on robot1/camera/image_raw/compressed" in link.problems()[0].detail


async def test_a_failing_alert_listener_costs_no_acknowledgement(make_edge: EdgeFactory,
                                                                 caplog: pytest.LogCaptureFixture) -> None:
    edge = await make_edge()
    heard: list[tuple[str, str]] = []

    async def broken(message: Any, robot_id: str) -> None:
        raise RuntimeError("the ROS side is gone")

    async def listening(message: Any, robot_id: str) -> None:
        heard.append((type(message).__name__, robot_id))

    edge.component.robot_side.listeners += [broken, listening]
    with caplog.at_level(logging.ERROR, logger="sayso.edge.robot"):
        await deliver(edge.bus, Topic.ALARM, AlarmState(robot_id="r1", zone="kitchen-1", on=True,
                                                         criticality=Level.HIGH))
    assert heard == [("AlarmState", "r1")]  # the next listener still heard it
    assert edge.component.robot_side.view("r1")["alarm_on"] is True
    assert any("alert listener failed" in r.getMessage() for r in caplog.records)
