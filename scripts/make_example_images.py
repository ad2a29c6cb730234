"""Draw the bundled example images (synthetic, small) for `sayso up --demo`.

They stand in for the paper's five scenarios (S1-S5). They are drawings, not photographs: a real
captioner would describe them loosely, which is why the manifest also carries the paper's captions,
used when no captioner weights are present (and said so in the demo's output).
"""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np

OUT = Path(__file__).resolve().parents[1] / "services" / "demo_data"
W, H = 320, 240


def corridor() -> np.ndarray:
    img = np.full((H, W, 3), (200, 205, 210), np.uint8)
    cv2.fillPoly(img, [np.array([[0, H], [W, H], [210, 140], [110, 140]])], (150, 150, 160))
    for x in (60, 260):
        cv2.line(img, (x, 0), (x, H), (120, 120, 130), 2)
    cv2.rectangle(img, (135, 60), (185, 140), (90, 110, 140), -1)  # door at the end
    return img


def person_standing(img: np.ndarray, x: int, y: int) -> None:
    cv2.circle(img, (x, y - 70), 12, (60, 80, 120), -1)
    cv2.line(img, (x, y - 58), (x, y - 20), (40, 60, 160), 8)
    cv2.line(img, (x, y - 20), (x - 12, y), (40, 40, 60), 6)
    cv2.line(img, (x, y - 20), (x + 12, y), (40, 40, 60), 6)
    cv2.line(img, (x, y - 50), (x + 25, y - 40), (40, 60, 160), 6)


def knife(img: np.ndarray, x: int, y: int, scale: float = 1.0) -> None:
    blade = np.array([[x, y], [x + int(50 * scale), y - int(6 * scale)], [x + int(56 * scale), y],
                      [x, y + int(6 * scale)]])
    cv2.fillPoly(img, [blade], (215, 220, 225))
    cv2.polylines(img, [blade], True, (90, 90, 90), 1)
    cv2.rectangle(img, (x - int(22 * scale), y - int(4 * scale)), (x, y + int(5 * scale)), (30, 40, 70), -1)


def s1_knife_corridor() -> np.ndarray:
    img = corridor()
    person_standing(img, 120, 210)
    person_standing(img, 220, 215)
    knife(img, 145, 172)
    return img


def s2_knife_kitchen() -> np.ndarray:
    img = np.full((H, W, 3), (225, 235, 240), np.uint8)
    cv2.rectangle(img, (0, 140), (W, H), (120, 150, 180), -1)  # counter
    cv2.rectangle(img, (60, 150), (240, 210), (90, 140, 200), -1)  # cutting board
    cv2.ellipse(img, (120, 180), (40, 18), 0, 0, 360, (60, 130, 200), -1)  # bread
    knife(img, 170, 185, 1.2)
    return img


def s3_person_down() -> np.ndarray:
    img = corridor()
    cv2.circle(img, (95, 200), 12, (60, 80, 120), -1)
    cv2.line(img, (107, 202), (170, 206), (40, 60, 160), 10)
    cv2.line(img, (170, 206), (215, 200), (40, 40, 60), 7)
    cv2.line(img, (170, 206), (212, 214), (40, 40, 60), 7)
    return img


def s4_toy_gun() -> np.ndarray:
    img = np.full((H, W, 3), (235, 225, 250), np.uint8)
    cv2.rectangle(img, (20, 120), (300, 130), (60, 100, 140), -1)  # shelf
    for i, colour in enumerate([(80, 80, 230), (80, 200, 80), (230, 160, 60)]):
        cv2.circle(img, (60 + 40 * i, 100), 18, colour, -1)  # stuffed animals
    gun = np.array([[190, 95], [270, 95], [270, 108], [215, 108], [210, 120], [196, 120], [200, 108], [190, 108]])
    cv2.fillPoly(img, [gun], (0, 140, 255))  # bright orange toy
    return img


def s5_trash() -> np.ndarray:
    img = corridor()
    cv2.ellipse(img, (110, 200), (30, 28), 0, 0, 360, (25, 25, 25), -1)  # bag
    cv2.line(img, (220, 120), (240, 220), (60, 120, 170), 4)  # mop handle
    cv2.ellipse(img, (242, 222), (18, 6), 0, 0, 360, (200, 200, 200), -1)
    return img


EXAMPLES = [
    ("s1_knife_corridor.jpg", s1_knife_corridor, "robot-1", "corridor-2f", "corridor", 2, False,
     "a person holding a knife near other people"),
    ("s2_knife_kitchen.jpg", s2_knife_kitchen, "robot-1", "kitchen-1f", "kitchen", 1, False,
     "a knife next to a cutting board with bread"),
    ("s3_person_down.jpg", s3_person_down, "robot-2", "corridor-1f", "corridor", 1, False,
     "a person lying on the floor"),
    ("s4_toy_gun.jpg", s4_toy_gun, "robot-2", "playroom", "playroom", 0, False,
     "a toy gun on a shelf with stuffed animals"),
    ("s5_trash.jpg", s5_trash, "robot-3", "corridor-3f", "corridor", 0, False,
     "a trash bag and a mop in a hallway"),
]


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    manifest = []
    for name, draw, robot, zone, location, people, vulnerable, caption in EXAMPLES:
        ok, buf = cv2.imencode(".jpg", draw(), [cv2.IMWRITE_JPEG_QUALITY, 85])
        assert ok
        (OUT / name).write_bytes(buf.tobytes())
        manifest.append({"image": name, "robot_id": robot, "zone": zone, "location_type": location,
                         "people_count": people, "vulnerable_present": vulnerable, "caption": caption})
    (OUT / "examples.json").write_text(json.dumps(manifest, indent=2) + "\n")
    print(f"wrote {len(manifest)} examples to {OUT}")


if __name__ == "__main__":
    main()
