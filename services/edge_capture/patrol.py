"""`sayso serve edge --source camera:0|folder:PATH|video:PATH|ros2:/TOPIC --fps F`: the edge app plus a
capture loop that turns frames from a patrol source into observations, at F frames per second.

- `camera:N` (or `camera:/dev/videoN`, `camera:rtsp://...`): OpenCV VideoCapture, runs until stopped.
- `folder:PATH`: every JPEG / PNG in the folder (decided by content, sorted by name), once.
- `video:PATH`: a video file, sampled at F frames per second of video time, once.
- `ros2:/TOPIC`: a ROS 2 camera topic over Zenoh (CompressedImage when the name ends in `compressed`,
  else Image), the newest frame at F frames per second, until stopped; hazards go back to the robot as
  ROS 2 messages (services/edge_capture/ros2/, docs/ros2.md).
Frames go through the same normalisation and Grad-CAM as uploads. When the bus backs up, a patrol
drops frames (it never queues without bound); a frame that fails intake is skipped and logged.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import logging
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from services.edge_capture.intake import Frame, IntakeError, Limits, decode_image, from_array_bgr
from services.edge_capture.pipeline import Capture, Overloaded
from services.edge_capture.service import EdgeComponent, create_component
from shared.contracts import Context
from shared.http import Problem

log = logging.getLogger("sayso.edge.patrol")


class SourceError(ValueError):
    """A --source that cannot be used, with what to do about it."""


@dataclass(frozen=True)
class Source:
    kind: str  # camera | folder | video | ros2
    target: str

    @classmethod
    def parse(cls, text: str) -> Source:
        kind, sep, target = text.partition(":")
        if not sep or kind not in ("camera", "folder", "video", "ros2") or not target:
            raise SourceError(f"--source {text!r}: use camera:0, folder:PATH, video:PATH or ros2:/TOPIC")
        if kind == "ros2":
            from services.edge_capture.ros2.transport import RosNameError, clean_name

            try:
                clean_name(target, "ROS 2 topic")
            except RosNameError as exc:
                raise SourceError(f"--source {text!r}: {exc}") from exc
        if kind in ("folder", "video") and not Path(target).exists():
            raise SourceError(f"--source {text!r}: {target} does not exist")
        if kind == "folder" and not Path(target).is_dir():
            raise SourceError(f"--source {text!r}: {target} is not a folder")
        return cls(kind, target)


def frames(source: Source, fps: float, limits: Limits) -> Iterator[tuple[Frame, float]]:
    """(frame, T_camera) pairs. Blocking: iterate it from a worker thread."""
    if source.kind == "ros2":
        raise SourceError("a ros2: source is fed by its ROS 2 link (services/edge_capture/ros2/link.py)")
    if source.kind == "folder":
        yield from _folder_frames(Path(source.target), limits)
    else:
        yield from _capture_frames(source, fps, limits)


def _folder_frames(folder: Path, limits: Limits) -> Iterator[tuple[Frame, float]]:
    for path in sorted(p for p in folder.iterdir() if p.is_file()):
        started = time.perf_counter()
        try:
            frame = decode_image(path.read_bytes(), limits)
        except IntakeError as exc:
            log.warning("patrol skips %s: %s", path.name, exc.message)
            continue
        except OSError as exc:
            log.warning("patrol cannot read %s: %s", path, exc)
            continue
        yield frame, time.perf_counter() - started


def _capture_frames(source: Source, fps: float, limits: Limits) -> Iterator[tuple[Frame, float]]:
    import cv2

    target: Any = int(source.target) if source.kind == "camera" and source.target.isdigit() else source.target
    cap = cv2.VideoCapture(target)
    if not cap.isOpened():
        raise SourceError(f"{source.kind} {source.target!r} could not be opened by OpenCV")
    try:
        # A file is sampled in video time; a live camera is simply read at the patrol rate.
        step = 1
        if source.kind == "video":
            native = cap.get(cv2.CAP_PROP_FPS) or 0.0
            step = max(1, round(native / fps)) if native > 0 else 1
        index = 0
        while True:
            started = time.perf_counter()
            ok, pixels = cap.read()
            if not ok:
                if source.kind == "camera":
                    raise SourceError(f"camera {source.target!r} stopped delivering frames")
                return
            index += 1
            if (index - 1) % step:
                continue
            try:
                frame = from_array_bgr(pixels, limits)
            except IntakeError as exc:
                log.warning("patrol skips a frame: %s", exc.message)
                continue
            yield frame, time.perf_counter() - started
    finally:
        cap.release()


async def run_patrol(
    edge: EdgeComponent,
    source: Source,
    fps: float,
    robot_id: str,
    context: Context,
    *,
    max_frames: int | None = None,
) -> int:
    """Feed the source's frames into the edge at `fps`; return how many became observations."""
    if fps <= 0:
        raise SourceError("--fps must be positive")
    await asyncio.to_thread(edge.explainer.wait_loaded, 300)  # heatmaps from the first frame on
    it = frames(source, fps, edge.limits)
    sent = 0
    period = 1.0 / fps
    next_at = time.monotonic()
    while max_frames is None or sent < max_frames:
        item: tuple[Frame, float] | None = await asyncio.to_thread(next, it, None)
        if item is None:
            break
        frame, camera_s = item
        try:
            await edge.pipeline.accept(frame, Capture(robot_id=robot_id, context=context, camera_s=camera_s))
            sent += 1
        except Overloaded as exc:
            log.warning("patrol drops a frame: %s", exc)
        next_at += period
        await asyncio.sleep(max(0.0, next_at - time.monotonic()))  # the patrol rate, not a wait
    return sent


async def patrol_and_report(edge: EdgeComponent, source: Source, fps: float, robot_id: str,
                            context: Context) -> int:
    """`run_patrol`, with a source that fails (a camera that will not open) shown in /readyz."""
    try:
        sent = await run_patrol(edge, source, fps, robot_id, context)
        log.info("patrol source %s:%s finished after %d frames", source.kind, source.target, sent)
        return sent
    except SourceError as exc:
        edge.extra_problems.append(Problem("edge", f"patrol source: {exc}; the REST API keeps serving"))
        log.error("patrol source failed: %s", exc)
        return 0


def make_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="sayso serve edge", description=__doc__.splitlines()[0] if __doc__ else "")
    p.add_argument("--source", required=True, help="camera:0 | folder:PATH | video:PATH | ros2:/TOPIC")
    p.add_argument("--fps", type=float, default=1.0)
    p.add_argument("--host", default="0.0.0.0")
    p.add_argument("--port", type=int, default=8001)
    # Unset: the ROS 2 config's (ros2: sources), else robot-1 / zone-1 / unspecified.
    p.add_argument("--robot", default=None)
    p.add_argument("--zone", default=None)
    p.add_argument("--location-type", default=None)
    p.add_argument("--ros2-config", default=None, help="ros2: sources: the robot's YAML / JSON config "
                   "(default SAYSO_ROS2_CONFIG)")
    return p


def main(argv: list[str]) -> int:
    import uvicorn

    from shared import topology
    from shared.bus import Bus, BusConfig
    from shared.http import build_app
    from shared.ids import InvalidId, check_id
    from shared.settings import Settings

    args = make_parser().parse_args(argv)
    settings = Settings()
    try:
        source = Source.parse(args.source)
        if args.fps <= 0:
            raise SourceError("--fps must be positive")
        config = _ros2_config(args, settings) if source.kind == "ros2" else None
        robot = check_id(args.robot or (config.robot_id if config else None) or "robot-1", "--robot")
        if config is not None:
            from services.edge_capture.ros2.link import context_for

            context = context_for(config, args.zone and check_id(args.zone, "--zone"), args.location_type)
        else:
            context = Context(location_type=args.location_type or "unspecified",
                              zone=check_id(args.zone or "zone-1", "--zone"))
    except (SourceError, InvalidId, ValueError) as exc:
        print(f"sayso serve edge: {exc}", flush=True)
        return 2
    if not settings.edge_robots:  # this edge is that robot: it serves that robot's nearby alerts
        settings = settings.model_copy(update={"edge_robots": robot})
    bus = Bus(BusConfig.from_settings(settings))
    edge = create_component(settings, bus)
    tasks: list[asyncio.Task[int]] = []
    link = None
    if config is not None:
        from services.edge_capture.ros2.link import Ros2Link

        try:
            link = Ros2Link(edge, settings, topic=source.target, robot_id=robot, context=context, config=config,
                            fps=args.fps)
        except ValueError as exc:  # a namespace ROS 2 would refuse
            print(f"sayso serve edge: {exc}", flush=True)
            return 2
        link.attach()

    async def start() -> None:
        bus.start_background()
        if link is not None:
            await link.start()
        else:
            tasks.append(asyncio.get_running_loop().create_task(patrol()))

    async def patrol() -> int:
        return await patrol_and_report(edge, source, args.fps, robot, context)

    async def stop() -> None:
        for t in tasks:
            t.cancel()
            with contextlib.suppress(BaseException):
                await t
        if link is not None:
            await link.stop()
        await bus.close()

    def bus_problems() -> list[Problem]:
        status = bus.status()
        return [Problem("bus", status, fatal=not bus.connected)] if status else []

    topology.declare_routes(bus)
    app = build_app([edge], settings, on_startup=[start], on_shutdown=[stop], extra_problems=bus_problems,
                    on_started=lambda component: topology.register(bus, edge.wiring()),
                    title="Sayso edge (patrol)")
    uvicorn.run(app, host=args.host, port=args.port, log_level=settings.log_level.lower(), access_log=False)
    return 0


def _ros2_config(args: argparse.Namespace, settings: Any) -> Any:
    """The robot's ROS 2 config (--ros2-config, else SAYSO_ROS2_CONFIG, else defaults); rosbags checked here
    so that a missing extra is one sentence at start, not a failure later."""
    from services.edge_capture.ros2 import site
    from services.edge_capture.ros2.messages import Ros2Unavailable, typestore

    try:
        typestore(settings.ros2_distro)
    except Ros2Unavailable as exc:
        raise SourceError(str(exc)) from exc
    path = args.ros2_config or settings.ros2_config
    try:
        return site.load(path) if path else site.RobotConfig()
    except site.ConfigError as exc:
        raise SourceError(str(exc)) from exc
