"""The edge's ROS 2 link: camera frames in from a ROS 2 topic, hazards out as ROS 2 messages, over Zenoh.

`sayso serve edge --source ros2:/camera/image_raw/compressed` builds one `Ros2Link` for its robot:

- **in**: it subscribes to the camera topic's key (transport.py), keeps only the newest sample, and at
  most `--fps` times a second decodes it (frames.py, the edge's intake limits) and hands the frame to
  the edge pipeline like any patrol frame. Samples replaced before their turn count as `superseded`,
  bad ones as `invalid` (one log line each), in `sayso_ros2_frames_total`.
- **out**: every decision for the robot becomes `hazard/status` and `hazard/markers`; every spoken alert
  the robot side acknowledges becomes `hazard/speech`; the dispatcher's `nav/hazard` message puts the
  zone's polygon into the Nav2 keepout mask until its `avoid_until`, and the zone leaves it when a
  decision says it is clear, the alarm is reset, `nav/hazard` says `active: false`, or the time passes.
  The mask and the CostmapFilterInfo are latched (transient local, as Nav2 subscribes to them).

The link owns its own Zenoh session (SAYSO_ROS2_ZENOH_*, by default the bus's endpoints), so the ROS 2
traffic and the Sayso bus never wait on each other; it opens in the background and retries, and `/readyz`
says what is missing meanwhile.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from datetime import datetime
from typing import Any

import zenoh
from pydantic import BaseModel

from services.edge_capture.intake import IntakeError
from services.edge_capture.pipeline import Capture, Overloaded
from services.edge_capture.ros2 import hazards
from services.edge_capture.ros2.frames import frame_from_sample
from services.edge_capture.ros2.messages import (
    COMPRESSED_IMAGE,
    COSTMAP_FILTER_INFO,
    DIAGNOSTIC_ARRAY,
    IMAGE,
    MARKER_ARRAY,
    OCCUPANCY_GRID,
    STRING,
    Codec,
)
from services.edge_capture.ros2.site import RobotConfig
from services.edge_capture.ros2.transport import (
    LATCHED_QOS,
    PUBLISHER,
    SENSOR_QOS,
    SUBSCRIPTION,
    Naming,
    Node,
    Qos,
    encode_attachment,
    gid_for,
)
from services.edge_capture.service import EdgeComponent
from shared import metrics
from shared.bus import BusConfig, open_session, split_endpoints
from shared.contracts import AlarmState, Context, Decision, Hazard, NavHazard, SpeechAlert, utcnow
from shared.http import Problem
from shared.keys import Topic, key
from shared.settings import Settings

log = logging.getLogger("sayso.edge.ros2")

STATUS, MARKERS, SPEECH = "hazard/status", "hazard/markers", "hazard/speech"
NO_FRAME_GRACE_S = 15.0  # how long a started link waits for its first frame before /readyz says so


def session_config(settings: Settings) -> BusConfig:
    """The ROS 2 session: SAYSO_ROS2_ZENOH_CONNECT / _LISTEN, or else the bus's endpoints (never its
    listen endpoints, which the bus holds)."""
    own = split_endpoints(settings.ros2_zenoh_connect) or split_endpoints(settings.ros2_zenoh_listen)
    mode = "peer" if own or settings.zenoh_mode == "router" else settings.zenoh_mode
    return BusConfig(
        mode=mode,
        connect=split_endpoints(settings.ros2_zenoh_connect) if own else split_endpoints(settings.zenoh_connect),
        listen=split_endpoints(settings.ros2_zenoh_listen),
        multicast_scouting=settings.zenoh_multicast_scouting,
        retry_ms=settings.zenoh_retry_ms,
        retry_max_ms=settings.zenoh_retry_max_ms,
    )


@dataclass
class _Output:
    """One ROS 2 topic the link publishes, with what rmw_zenoh needs per publisher."""

    topic: str
    typename: str
    qos: Qos
    key: str
    publisher: Any = None
    token: Any = None
    gid: bytes = b""
    sequence: int = field(default=0)


class Ros2Link:
    def __init__(self, edge: EdgeComponent, settings: Settings, *, topic: str, robot_id: str, context: Context,
                 config: RobotConfig, fps: float) -> None:
        if fps <= 0:
            raise ValueError("--fps must be positive")
        self.edge = edge
        self.settings = settings
        self.robot_id = robot_id
        self.context = context
        self.config = config
        self.fps = fps
        self.codec = Codec(settings.ros2_distro)
        self.naming = Naming.create(settings.ros2_transport, settings.ros2_namespace or config.namespace,
                                    settings.ros2_domain_id)
        self.topic = topic
        # image_transport's convention: a compressed stream is the raw topic's `/compressed` child.
        self.image_type = COMPRESSED_IMAGE if topic.rstrip("/").endswith("compressed") else IMAGE
        self.camera_key = self.naming.subscription_key(topic)
        self.session_config = session_config(settings)
        self.keepout_enabled = any(z.polygon for z in config.site.zones.values())
        wanted = [(STATUS, DIAGNOSTIC_ARRAY, SENSOR_QOS), (MARKERS, MARKER_ARRAY, SENSOR_QOS),
                  (SPEECH, STRING, SENSOR_QOS)]
        if self.keepout_enabled:
            wanted += [(config.mask_topic, OCCUPANCY_GRID, LATCHED_QOS),
                       (config.filter_info_topic, COSTMAP_FILTER_INFO, LATCHED_QOS)]
        self.outputs = {t: _Output(t, ty, q, self.naming.key(t, ty, self.codec.type_hash(ty))) for t, ty, q in wanted}
        self.keepout: dict[str, float] = {}  # zone → monotonic deadline
        self.frames_received = 0
        self.last_frame_at: float | None = None
        self.last_error: str | None = None
        self._session: zenoh.Session | None = None
        self._entities: list[Any] = []  # subscriber and liveliness tokens, undeclared on stop
        self._latest: tuple[str, zenoh.ZBytes] | None = None
        self._lock = threading.Lock()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._arrived = asyncio.Event()
        self._keepout_changed = asyncio.Event()
        self._tasks: list[asyncio.Task[None]] = []
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="sayso-ros2")
        self._started_at = time.monotonic()

    @property
    def session(self) -> zenoh.Session | None:
        """The ROS 2 Zenoh session once open (None before)."""
        return self._session

    # -- lifecycle --------------------------------------------------------------------------------

    def attach(self) -> None:
        """Hook into the edge before it starts: decisions from the bus, alerts from the robot side, /readyz."""
        self.edge.bus.subscribe(key(self.robot_id, Topic.DECISION), Decision, self.on_decision)
        self.edge.robot_side.listeners.append(self.on_alert)
        self.edge.problem_sources.append(self.problems)

    async def start(self) -> None:
        self._loop = asyncio.get_running_loop()
        self._started_at = time.monotonic()
        for run in (self._connect, self._feed, self._expire):
            self._tasks.append(self._loop.create_task(run()))

    async def stop(self) -> None:
        for task in self._tasks:
            task.cancel()
        for task in self._tasks:
            with contextlib.suppress(BaseException):
                await task
        session, self._session = self._session, None
        await asyncio.get_running_loop().run_in_executor(self._pool, lambda: None)  # queued puts go out first
        for entity in [*self._entities, *(o.publisher for o in self.outputs.values()),
                       *(o.token for o in self.outputs.values())]:
            if entity is not None:
                with contextlib.suppress(Exception):
                    entity.undeclare()
        if session is not None:
            await asyncio.get_running_loop().run_in_executor(self._pool, session.close)
        self._pool.shutdown(wait=False, cancel_futures=True)

    async def _connect(self) -> None:
        delay = 0.2
        while self._session is None:
            try:
                session = await asyncio.get_running_loop().run_in_executor(self._pool, open_session,
                                                                           self.session_config)
            except Exception as exc:  # zenoh says why in a sentence
                self.last_error = str(exc)
                log.warning("ROS 2 zenoh session failed to open (%s); retrying in %.1fs", exc, delay)
                await asyncio.sleep(delay)
                delay = min(delay * 2, 5.0)
                continue
            self._declare(session)
            self._session = session
        log.info("ROS 2 link for %s: %s on %s, frames from %s", self.robot_id, self.naming.transport,
                 ", ".join(self.session_config.connect + self.session_config.listen) or "(no endpoints)",
                 self.camera_key)
        self._publish_keepout()  # a clear mask from the start, latched for Nav2

    def _declare(self, session: zenoh.Session) -> None:
        import zenoh.ext as zext

        rmw = self.naming.transport == "rmw_zenoh"
        node = Node(str(session.zid()), namespace=self.naming.namespace, domain_id=self.naming.domain_id)
        if rmw:  # the ROS 2 graph (`ros2 node list`, `ros2 topic info`) sees the edge as a node
            self._entities.append(session.liveliness().declare_token(node.token()))
        for out in self.outputs.values():
            # Block rather than drop under congestion, as the bridge routes RELIABLE writers: a lost mask
            # or status would leave Nav2 or the robot with a stale state. Puts run on the link's own
            # thread, never the event loop's, so a blocked put stalls no request.
            if out.qos.transient_local:  # a late subscriber (Nav2 restarting) still gets the last one
                out.publisher = zext.declare_advanced_publisher(
                    session, out.key, congestion_control=zenoh.CongestionControl.BLOCK,
                    cache=zext.CacheConfig(max_samples=out.qos.depth), publisher_detection=True,
                    sample_miss_detection=zext.MissDetectionConfig(heartbeat=None, sporadic_heartbeat=0.5))
            else:
                out.publisher = session.declare_publisher(out.key, congestion_control=zenoh.CongestionControl.BLOCK)
            if rmw:
                token = node.entity_token(PUBLISHER, self.naming.ros_name(out.topic), out.typename,
                                          self.codec.type_hash(out.typename), out.qos)
                out.gid = gid_for(token)
                out.token = session.liveliness().declare_token(token)
        if rmw:
            token = node.entity_token(SUBSCRIPTION, self.naming.ros_name(self.topic), self.image_type,
                                      self.codec.type_hash(self.image_type), SENSOR_QOS)
            self._entities.append(session.liveliness().declare_token(token))
        self._entities.append(session.declare_subscriber(self.camera_key, self._on_sample))

    # -- frames in --------------------------------------------------------------------------------

    def _on_sample(self, sample: zenoh.Sample) -> None:
        """Zenoh's thread: keep the newest sample only (zero copy), wake the feed."""
        with self._lock:
            superseded = self._latest is not None
            self._latest = (str(sample.key_expr), sample.payload)
            self.frames_received += 1
            self.last_frame_at = time.monotonic()
        if superseded:
            metrics.ROS2_FRAMES.labels(outcome="superseded").inc()
        if self._loop is not None:
            self._loop.call_soon_threadsafe(self._arrived.set)

    async def _feed(self) -> None:
        await asyncio.to_thread(self.edge.explainer.wait_loaded, 300)  # heatmaps from the first frame on
        period = 1.0 / self.fps
        while True:
            await self._arrived.wait()
            self._arrived.clear()
            with self._lock:
                item, self._latest = self._latest, None
            if item is None:
                continue
            started = time.monotonic()
            await self._take(*item)
            await asyncio.sleep(max(0.0, started + period - time.monotonic()))  # the patrol rate

    async def _take(self, bus_key: str, payload: zenoh.ZBytes) -> None:
        typename = self.naming.type_in_key(bus_key) or self.image_type
        began = time.perf_counter()
        try:
            async with self.edge.intake_slots:
                frame = await asyncio.to_thread(frame_from_sample, self.codec, typename, payload.to_bytes(),
                                                self.edge.limits)
        except IntakeError as exc:
            metrics.ROS2_FRAMES.labels(outcome="invalid").inc()
            log.warning("ROS 2 frame on %s skipped (%d): %s", bus_key, exc.status, exc.message)
            return
        capture = Capture(robot_id=self.robot_id, context=self.context, camera_s=time.perf_counter() - began)
        try:
            await self.edge.pipeline.accept(frame, capture)
        except Overloaded as exc:
            metrics.ROS2_FRAMES.labels(outcome="overloaded").inc()
            log.warning("ROS 2 frame dropped: %s", exc)
            return
        metrics.ROS2_FRAMES.labels(outcome="accepted").inc()

    # -- hazards out ------------------------------------------------------------------------------

    def publish(self, topic: str, message: Any) -> bool:
        """Queue CDR on the topic's key (in order, on the link's thread); False when not connected."""
        out = self.outputs.get(topic)
        if out is None or out.publisher is None or self._session is None or self._session.is_closed():
            return False
        try:
            self._pool.submit(self._put, out, message)
        except RuntimeError:  # stopping
            return False
        return True

    def _put(self, out: _Output, message: Any) -> None:
        attachment = None
        if self.naming.transport == "rmw_zenoh":
            out.sequence += 1
            attachment = encode_attachment(out.sequence, time.time_ns(), out.gid)
        try:
            out.publisher.put(self.codec.encode(message), attachment=attachment)
        except Exception as exc:  # a closing session; the state is kept and republished on change
            log.warning("ROS 2 publish on %s failed: %s", out.key, exc)
            return
        metrics.ROS2_MESSAGES.labels(topic=out.topic).inc()

    async def on_decision(self, decision: Decision, _key: str) -> None:
        if decision.robot_id != self.robot_id:
            return
        self.publish(STATUS, hazards.status(self.codec, decision))
        markers = hazards.markers(self.codec, self.config.site, decision, lifetime_s=self.settings.nav_avoid_s)
        if markers is not None:
            self.publish(MARKERS, markers)
        if decision.hazard == Hazard.NONE:
            self.clear_keepout(decision.zone, "the zone reports no hazard")

    async def on_alert(self, message: BaseModel, robot_id: str) -> None:
        """The robot side's hook: called for each nearby alert it holds (and acknowledges)."""
        if robot_id != self.robot_id:
            return
        if isinstance(message, SpeechAlert):
            self.publish(SPEECH, hazards.speech(self.codec, message))
        elif isinstance(message, NavHazard):
            if message.active:
                self.avoid(message.zone, message.avoid_until)
            else:
                self.clear_keepout(message.zone, "navigation may return (nav/hazard inactive)")
        elif isinstance(message, AlarmState) and not message.on:
            self.clear_keepout(message.zone, "the zone's alarm was reset")

    # -- the keepout ------------------------------------------------------------------------------

    def avoid(self, zone: str, until: datetime) -> None:
        if not self.keepout_enabled or zone not in self.config.site.zones or not self.config.site.zones[zone].polygon:
            return  # no polygon for the zone: nothing to keep out of
        left = (until - utcnow()).total_seconds()
        if left <= 0:  # the robot's clock runs ahead of the dispatcher's: keep out for the usual time
            log.warning("nav/hazard for %s expired on arrival (%.0f s ago by this clock); avoiding it for "
                        "SAYSO_NAV_AVOID_S=%g s instead", zone, -left, self.settings.nav_avoid_s)
            left = self.settings.nav_avoid_s
        self.keepout[zone] = time.monotonic() + left
        log.info("keepout: %s avoided for %.0f s", zone, left)
        self._publish_keepout()
        self._keepout_changed.set()

    def clear_keepout(self, zone: str, why: str) -> None:
        if self.keepout.pop(zone, None) is not None:
            log.info("keepout: %s cleared (%s)", zone, why)
            self._publish_keepout()
            self._keepout_changed.set()

    def _publish_keepout(self) -> None:
        if not self.keepout_enabled:
            return
        site = self.config.site
        self.publish(self.config.mask_topic, hazards.keepout_mask(self.codec, site, frozenset(self.keepout)))
        self.publish(self.config.filter_info_topic,
                     hazards.filter_info(self.codec, site, self.naming.ros_name(self.config.mask_topic)))

    async def _expire(self) -> None:
        """Take zones out of the keepout when their time passes (and their markers off rviz)."""
        while True:
            self._keepout_changed.clear()
            now = time.monotonic()
            expired = [zone for zone, deadline in self.keepout.items() if deadline <= now]
            for zone in expired:
                del self.keepout[zone]
                log.info("keepout: %s expired", zone)
                self.publish(MARKERS, hazards.clear_markers(self.codec, self.config.site, zone))
            if expired:
                self._publish_keepout()
            wait = min(self.keepout.values(), default=now + 3600) - now
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(self._keepout_changed.wait(), timeout=max(0.0, wait))

    # -- readiness --------------------------------------------------------------------------------

    def problems(self) -> list[Problem]:
        if self._session is None:
            where = ", ".join(self.session_config.connect + self.session_config.listen) or "(no endpoints)"
            why = f" ({self.last_error})" if self.last_error else ""
            return [Problem("edge", f"ROS 2 link: zenoh session not open yet ({self.session_config.mode}, "
                                    f"{where}){why}; frames from {self.topic} wait for it")]
        now = time.monotonic()
        if self.last_frame_at is None and now - self._started_at > NO_FRAME_GRACE_S:
            return [Problem("edge", f"ROS 2 link: no frame has arrived on {self.camera_key} since start "
                                    f"({now - self._started_at:.0f} s); is {self.topic} published, and does the "
                                    "namespace (SAYSO_ROS2_NAMESPACE) match the bridge's --namespace?")]
        return []


def context_for(config: RobotConfig, zone: str | None, location_type: str | None) -> Context:
    """Flags first, then the config file, then the patrol defaults."""
    zone = zone or config.zone or "zone-1"
    return Context(zone=zone, location_type=location_type or config.location_type_of(zone) or "unspecified",
                   people_count=config.people_count, vulnerable_present=config.vulnerable_present)

