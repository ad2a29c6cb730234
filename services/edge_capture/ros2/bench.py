"""`sayso bench ros2`: what the ROS 2 link costs on top of the edge.

- T_camera of a ROS 2 frame: a 640×480 JPEG in a CDR CompressedImage (decode CDR + the edge's intake),
  next to the same JPEG through the REST intake alone; and a 1280×720 rgb8 sensor_msgs/Image.
- The Nav2 keepout mask: rasterising the active zones and encoding the OccupancyGrid, for a 20 m × 20 m
  and a 100 m × 100 m site at 5 cm.
- A hazard/status DiagnosticArray from one Zenoh session to another on loopback (one way, same clock),
  with rmw_zenoh's attachment: encode, put, receive, decode.
The last line is one JSON object.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import statistics
import threading
import time
from collections.abc import Callable

import numpy as np

from services.edge_capture.intake import Limits, decode_image
from services.edge_capture.ros2 import hazards
from services.edge_capture.ros2.frames import frame_from_sample
from services.edge_capture.ros2.messages import COMPRESSED_IMAGE, IMAGE, Codec
from services.edge_capture.ros2.site import SiteMap
from services.edge_capture.ros2.transport import encode_attachment


def _ms(fn: Callable[[], object], n: int) -> list[float]:
    out = []
    for _ in range(n):
        t = time.perf_counter()
        fn()
        out.append((time.perf_counter() - t) * 1000)
    return out


def _p(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return round(ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))], 3)


def _jpeg(width: int, height: int) -> bytes:
    from PIL import Image

    rng = np.random.default_rng(0)
    y, x = np.mgrid[0:height, 0:width]
    pixels = np.stack([x * 255 // width, y * 255 // height, (x + y) % 256], -1)
    pixels = pixels + rng.integers(0, 30, (height, width, 3))
    buf = io.BytesIO()
    Image.fromarray(pixels.clip(0, 255).astype(np.uint8), "RGB").save(buf, "JPEG", quality=90)
    return buf.getvalue()


def _site(side_m: float) -> SiteMap:
    cells = round(side_m / 0.05)
    zones = {f"z{i}": {"polygon": [(1 + 6 * i, 1), (5 + 6 * i, 1), (5 + 6 * i, 4), (3 + 6 * i, 6), (1 + 6 * i, 4)]}
             for i in range(3)}
    return SiteMap(resolution=0.05, origin=(0.0, 0.0), width=cells, height=cells, zones=zones)


def _one_way(codec: Codec, n: int) -> list[float]:
    import zenoh

    from shared.procs import free_port

    endpoint = f"tcp/127.0.0.1:{free_port()}"

    def config(**endpoints: list[str]) -> zenoh.Config:
        conf = zenoh.Config()
        conf.insert_json5("scouting/multicast/enabled", "false")
        for name, value in endpoints.items():
            conf.insert_json5(f"{name}/endpoints", json.dumps(value))
        return conf

    edge, robot = zenoh.open(config(listen=[endpoint])), zenoh.open(config(connect=[endpoint]))
    got: list[float] = []
    done = threading.Event()

    def on_sample(sample: zenoh.Sample) -> None:
        codec.decode(sample.payload.to_bytes(), "diagnostic_msgs/msg/DiagnosticArray")
        got.append(time.perf_counter())
        if len(got) == n:
            done.set()

    sub = robot.declare_subscriber("robot1/hazard/status", on_sample)
    pub = edge.declare_publisher("robot1/hazard/status")
    time.sleep(0.5)
    status = codec.new("diagnostic_msgs/msg/DiagnosticArray", header=codec.header(), status=[codec.new(
        "diagnostic_msgs/msg/DiagnosticStatus", level=2, name="sayso/r1/kitchen-1", message="Keep clear.",
        hardware_id="r1", values=[codec.new("diagnostic_msgs/msg/KeyValue", key=f"k{i}", value="v" * 20)
                                  for i in range(14)])])
    sent = []
    for i in range(n):
        sent.append(time.perf_counter())
        pub.put(codec.encode(status), attachment=encode_attachment(i + 1, time.time_ns(), bytes(16)))
        time.sleep(0.005)
    done.wait(10)
    sub.undeclare()
    pub.undeclare()
    edge.close()
    robot.close()
    return [(r - s) * 1000 for s, r in zip(sent, got, strict=False)]


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="sayso bench ros2", description=__doc__)
    parser.add_argument("--frames", type=int, default=50)
    parser.add_argument("--messages", type=int, default=200)
    args = parser.parse_args(argv)
    codec, limits = Codec("humble"), Limits()
    jpeg = _jpeg(640, 480)
    compressed = codec.encode(codec.new(COMPRESSED_IMAGE, header=codec.header("camera"), format="jpeg",
                                        data=np.frombuffer(jpeg, np.uint8)))
    raw = codec.encode(codec.new(IMAGE, header=codec.header("camera"), height=720, width=1280, encoding="rgb8",
                                 is_bigendian=0, step=3840,
                                 data=np.random.default_rng(1).integers(0, 255, 720 * 3840, dtype=np.uint8)))
    rest = _ms(lambda: decode_image(jpeg, limits), args.frames)
    ros = _ms(lambda: frame_from_sample(codec, COMPRESSED_IMAGE, compressed, limits), args.frames)
    rgb = _ms(lambda: frame_from_sample(codec, IMAGE, raw, limits), max(5, args.frames // 5))
    small, large = _site(20), _site(100)
    mask_small = _ms(lambda: codec.encode(hazards.keepout_mask(codec, small, frozenset(small.zones))), 10)
    mask_large = _ms(lambda: codec.encode(hazards.keepout_mask(codec, large, frozenset(large.zones))), 5)
    one_way = _one_way(codec, args.messages)
    figures = {
        "bench": "ros2",
        "frames": args.frames,
        "compressed_640x480_median_ms": _p(ros, 0.5),
        "compressed_640x480_p95_ms": _p(ros, 0.95),
        "rest_jpeg_640x480_median_ms": _p(rest, 0.5),
        "cdr_overhead_median_ms": round(_p(ros, 0.5) - _p(rest, 0.5), 3),
        "raw_rgb8_1280x720_median_ms": _p(rgb, 0.5),
        "mask_400x400_median_ms": _p(mask_small, 0.5),
        "mask_2000x2000_median_ms": _p(mask_large, 0.5),
        "status_one_way_p50_ms": _p(one_way, 0.5) if one_way else None,
        "status_one_way_p99_ms": _p(one_way, 0.99) if one_way else None,
        "status_received": len(one_way),
        "load_avg_1m": round(os.getloadavg()[0], 2),
    }
    print(f"ROS 2 frame (640×480 JPEG in CDR): median {figures['compressed_640x480_median_ms']} ms "
          f"(REST intake {figures['rest_jpeg_640x480_median_ms']} ms); 1280×720 rgb8: "
          f"{figures['raw_rgb8_1280x720_median_ms']} ms")
    print(f"keepout mask 400×400: {figures['mask_400x400_median_ms']} ms, 2000×2000: "
          f"{figures['mask_2000x2000_median_ms']} ms; hazard/status one way p50 "
          f"{figures['status_one_way_p50_ms']} ms, p99 {figures['status_one_way_p99_ms']} ms "
          f"({statistics.mean(one_way) if one_way else 0:.2f} ms mean)")
    print(json.dumps(figures))
    return 0
