"""Patrol sources: folder and video replay into observations on the bus (a live camera cannot be
tested on this machine: there is none)."""

from __future__ import annotations

import asyncio
from pathlib import Path

import cv2
import numpy as np
import pytest

from services.edge_capture.patrol import Source, SourceError, main, patrol_and_report, run_patrol
from shared.contracts import Context
from tests.edge_capture.conftest import Downstream, EdgeFactory, encode, eventually, scene_image


def write_video(path: Path, frames: int, fps: float) -> None:
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter.fourcc(*"MJPG"), fps, (160, 120))
    assert writer.isOpened()
    for i in range(frames):
        frame = np.full((120, 160, 3), 30, dtype=np.uint8)
        cv2.rectangle(frame, (10 + 10 * i, 20), (50 + 10 * i, 80), (0, 0, 255), -1)
        writer.write(frame)
    writer.release()


async def test_folder_source_publishes_each_image_once(make_edge: EdgeFactory, tmp_path: Path) -> None:
    down = Downstream(decide=False)
    edge = await make_edge(bus_handlers=down.register)
    (tmp_path / "a.jpg").write_bytes(encode(scene_image(seed=1)))
    (tmp_path / "b.data").write_bytes(encode(scene_image(seed=2), "PNG"))  # PNG by content
    (tmp_path / "c.jpg").write_bytes(b"not an image at all")  # skipped, logged
    (tmp_path / "d.png").write_bytes(encode(scene_image(seed=3), "PNG"))
    context = Context(location_type="corridor", zone="east")
    sent = await run_patrol(edge.component, Source.parse(f"folder:{tmp_path}"), 50.0, "patrol-1", context)
    assert sent == 3
    await eventually(lambda: len(down.observations) == 3)
    assert {o.robot_id for o in down.observations} == {"patrol-1"}
    assert all(o.context.zone == "east" and o.heatmap_summary is not None for o in down.observations)
    assert all(o.latency.camera_s is not None and o.latency.camera_s > 0 for o in down.observations)


async def test_video_source_is_sampled_at_the_patrol_rate(make_edge: EdgeFactory, tmp_path: Path) -> None:
    down = Downstream(decide=False)
    edge = await make_edge(bus_handlers=down.register)
    video = tmp_path / "patrol.avi"
    write_video(video, frames=10, fps=100.0)
    context = Context(location_type="warehouse", zone="aisle-3")
    loop = asyncio.get_running_loop()
    started = loop.time()
    sent = await run_patrol(edge.component, Source.parse(f"video:{video}"), 50.0, "r2", context)
    assert sent == 5  # every second frame: 100 fps of video at 50 fps of patrol
    assert loop.time() - started >= 4 / 50  # paced, not flushed at once
    await eventually(lambda: len(down.observations) == 5)
    assert {(o.width, o.height) for o in down.observations} == {(160, 120)}
    assert all(o.heatmap_summary is not None for o in down.observations)


async def test_max_frames_and_bad_fps(make_edge: EdgeFactory, tmp_path: Path) -> None:
    edge = await make_edge(bus_handlers=Downstream(decide=False).register)
    for i in range(3):
        (tmp_path / f"{i}.jpg").write_bytes(encode(scene_image(seed=i)))
    ctx = Context(location_type="lab", zone="z")
    assert await run_patrol(edge.component, Source.parse(f"folder:{tmp_path}"), 100.0, "r", ctx, max_frames=2) == 2
    with pytest.raises(SourceError):
        await run_patrol(edge.component, Source.parse(f"folder:{tmp_path}"), 0.0, "r", ctx)


async def test_unopenable_video_says_so(make_edge: EdgeFactory, tmp_path: Path) -> None:
    edge = await make_edge(wait_model=False)
    bogus = tmp_path / "broken.avi"
    bogus.write_bytes(b"this is no video")
    with pytest.raises(SourceError, match="could not be opened"):
        await run_patrol(edge.component, Source.parse(f"video:{bogus}"), 10.0, "r",
                         Context(location_type="lab", zone="z"))


async def test_a_camera_that_will_not_open_shows_in_readyz(make_edge: EdgeFactory) -> None:
    """No camera on this machine: the failure path is what can be tested here."""
    edge = await make_edge()
    sent = await patrol_and_report(edge.component, Source.parse("camera:99"), 5.0, "r1",
                                   Context(location_type="lab", zone="z"))
    assert sent == 0
    ready = (await edge.client.get("/readyz")).json()
    assert ready["status"] == "degraded"
    assert any("camera '99' could not be opened" in p["detail"] for p in ready["degraded"])
    assert (await edge.client.get("/healthz")).status_code == 200


@pytest.mark.parametrize("text", ["webcam:0", "folder:", "folder:/no/such/dir", "video:/no/such.mp4", "camera"])
def test_bad_sources_are_refused(text: str) -> None:
    with pytest.raises(SourceError):
        Source.parse(text)


def test_main_refuses_bad_arguments(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--source", "nowhere:1"]) == 2
    assert main(["--source", f"folder:{tmp_path}", "--robot", "r*"]) == 2
    assert main(["--source", f"folder:{tmp_path}", "--fps", "0"]) == 2
    out = capsys.readouterr().out
    assert "camera:0, folder:PATH, video:PATH or ros2:/TOPIC" in out and "--robot" in out
