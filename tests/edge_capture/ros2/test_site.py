"""The robot config (YAML or JSON) and the keepout mask's cells against the zone polygon."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from services.edge_capture.ros2.link import context_for
from services.edge_capture.ros2.site import KEEPOUT, ConfigError, RobotConfig, SiteMap, load


def test_yaml_and_json_configs_load_the_same(tmp_path: Path, site: dict[str, Any]) -> None:
    body = {"namespace": "/robot1", "zone": "kitchen-1", "people_count": 2, "site": site}
    (tmp_path / "r.yaml").write_text(yaml.safe_dump(body))
    (tmp_path / "r.json").write_text(json.dumps(body))
    a, b = load(tmp_path / "r.yaml"), load(tmp_path / "r.json")
    assert a == b and a.namespace == "/robot1" and a.site.zones["kitchen-1"].location_type == "kitchen"
    ctx = context_for(a, None, None)
    assert (ctx.zone, ctx.location_type, ctx.people_count) == ("kitchen-1", "kitchen", 2)
    assert context_for(a, "hall", None).location_type == "corridor"  # the flag's zone, its type
    assert context_for(a, "hall", "lobby").location_type == "lobby"


def test_a_site_map_file_can_be_shared_by_robots(tmp_path: Path, site: dict[str, Any]) -> None:
    (tmp_path / "site.yaml").write_text(yaml.safe_dump(site))
    (tmp_path / "robots").mkdir()
    (tmp_path / "robots" / "r2.yaml").write_text("namespace: /robot2\nzone: hall\nsite: ../site.yaml\n")
    config = load(tmp_path / "robots" / "r2.yaml")
    assert set(config.site.zones) == {"kitchen-1", "hall"} and config.zone == "hall"


@pytest.mark.parametrize(("text", "fragment"), [
    ("zone: nowhere\nsite: {zones: {a: {}}}\n", "not one of the site's zones"),
    ("site: {zones: {a: {polygon: [[0, 0], [1, 1]]}}}\n", "at least 3 points"),
    ("site: {origin: [0, 0, 1.57]}\n", "rotated"),
    ("site: {zones: {'bad*zone': {}}}\n", "bad*zone"),
    ("bogus: 1\n", "bogus"),
    ("- a list\n", "must hold a mapping"),
    ("zone: [unclosed\n", "not valid YAML or JSON"),
    ("site: {resolution: -1}\n", "resolution"),
])
def test_bad_configs_say_what_to_fix(tmp_path: Path, text: str, fragment: str) -> None:
    path = tmp_path / "robot.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=r"robot\.yaml") as info:
        load(path)
    assert fragment in str(info.value)


def test_a_missing_config_is_one_sentence(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"cannot read the ROS 2 config .*nope\.yaml"):
        load(tmp_path / "nope.yaml")


def inside_by_winding(px: float, py: float, polygon: list[tuple[float, float]]) -> bool:
    """An independent point-in-polygon test (winding number, one point at a time)."""
    winding = 0
    for (x1, y1), (x2, y2) in zip(polygon, polygon[1:] + polygon[:1], strict=True):
        cross = (x2 - x1) * (py - y1) - (px - x1) * (y2 - y1)
        if y1 <= py < y2 and cross > 0:
            winding += 1
        elif y2 <= py < y1 and cross < 0:
            winding -= 1
    return winding != 0


def test_mask_covers_exactly_the_cells_whose_centres_are_in_a_rectangle(site: dict[str, Any]) -> None:
    grid = SiteMap.model_validate(site)
    mask = grid.mask({"kitchen-1"})
    assert mask.shape == (10, 20) and mask.dtype == np.int8
    # kitchen-1 spans x 0..3, y 0..2 m; the map starts at (-2, -1) with 0.5 m cells: columns 4..9, rows 2..5.
    expected = np.zeros((10, 20), np.int8)
    expected[2:6, 4:10] = KEEPOUT
    assert np.array_equal(mask, expected)
    assert not grid.mask(set()).any() and not grid.mask({"hall"}).any()  # no polygon: no keepout


def test_mask_matches_an_independent_check_for_a_concave_zone() -> None:
    l_shape = [(1.0, 1.0), (9.0, 1.0), (9.0, 3.0), (3.5, 3.0), (3.5, 8.2), (1.0, 8.2)]
    grid = SiteMap(resolution=0.25, origin=(0.0, 0.0), width=48, height=40,
                   zones={"l": {"polygon": l_shape}, "tri": {"polygon": [(6, 4), (11.5, 5), (7, 9.7)]}})
    mask = grid.mask({"l", "tri"})
    for row in range(grid.height):
        for col in range(grid.width):
            cx, cy = (col + 0.5) * 0.25, (row + 0.5) * 0.25
            want = inside_by_winding(cx, cy, l_shape) or inside_by_winding(cx, cy, [(6, 4), (11.5, 5), (7, 9.7)])
            assert (mask[row, col] == KEEPOUT) == want, (row, col)
    assert (mask == KEEPOUT).sum() > 200  # not vacuous


def test_a_zone_partly_off_the_map_is_clipped() -> None:
    grid = SiteMap(resolution=1.0, origin=(0.0, 0.0), width=5, height=5,
                   zones={"edge": {"polygon": [(-3, -3), (2, -3), (2, 2), (-3, 2)]},
                          "away": {"polygon": [(50, 50), (60, 50), (60, 60)]}})
    mask = grid.mask({"edge", "away"})
    assert (mask == KEEPOUT).sum() == 4 and mask[0:2, 0:2].all()


def test_defaults_are_a_usable_config() -> None:
    config = RobotConfig()
    assert config.namespace == "" and config.site.zones == {}
    assert context_for(config, None, None).zone == "zone-1"
