"""A robot's ROS 2 configuration (YAML or JSON): its namespace, the observation context, and the site
map whose zones become markers and Nav2 keepout areas.

```yaml
namespace: /robot1            # the bridge's --namespace (or rmw_zenoh's node namespace)
zone: kitchen-1               # the zone this robot's frames are observed in
location_type: kitchen        # default: the zone's location_type
people_count: 0
vulnerable_present: false
site:                         # or `site: site.yaml`, relative to this file
  frame_id: map
  resolution: 0.05            # metres per cell, as in a Nav2 map.yaml
  origin: [-10.0, -5.0, 0.0]  # the lower-left cell's corner (x, y, yaw = 0)
  width: 400                  # cells
  height: 200
  zones:
    kitchen-1:
      location_type: kitchen
      pose: [2.0, 1.0]        # where rviz draws the marker (default: the polygon's centroid)
      polygon: [[0.5, 0.0], [4.0, 0.0], [4.0, 2.5], [0.5, 2.5]]   # the keepout area, map frame
```

The keepout mask is an OccupancyGrid over the site map: 100 (keep out) in the cells whose centres lie
inside an active zone's polygon, 0 elsewhere; Nav2's KeepoutFilter reads it with base 0, multiplier 1.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from shared.contracts import LocationType
from shared.ids import SafeId

Point = tuple[float, float]
KEEPOUT, FREE = 100, 0


class ConfigError(ValueError):
    """A ROS 2 config file that cannot be used, with what to fix."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


class Zone(_Strict):
    location_type: LocationType | None = None
    pose: tuple[float, float] | tuple[float, float, float] | None = None  # x, y[, yaw]
    polygon: Annotated[list[Point], Field(max_length=1000)] | None = None

    @field_validator("polygon")
    @classmethod
    def _a_real_polygon(cls, value: list[Point] | None) -> list[Point] | None:
        if value is not None and len(value) < 3:
            raise ValueError("a polygon needs at least 3 points [x, y]")
        return value

    def marker_pose(self) -> tuple[float, float, float] | None:
        """Where the zone's marker goes: its pose, else its polygon's centroid (yaw 0)."""
        if self.pose is not None:
            return (self.pose[0], self.pose[1], self.pose[2] if len(self.pose) == 3 else 0.0)
        if self.polygon:
            xs, ys = zip(*self.polygon, strict=True)
            return (sum(xs) / len(xs), sum(ys) / len(ys), 0.0)
        return None


class SiteMap(_Strict):
    frame_id: Annotated[str, Field(min_length=1, max_length=200)] = "map"
    resolution: Annotated[float, Field(gt=0, le=100)] = 0.05
    origin: tuple[float, float] | tuple[float, float, float] = (0.0, 0.0)
    width: Annotated[int, Field(ge=1, le=20_000)] = 1
    height: Annotated[int, Field(ge=1, le=20_000)] = 1
    zones: dict[SafeId, Zone] = {}

    @field_validator("origin")
    @classmethod
    def _not_rotated(cls, value: tuple[float, ...]) -> tuple[float, ...]:
        if len(value) == 3 and value[2] != 0:
            raise ValueError("a rotated map origin (yaw ≠ 0) is not supported; give the origin with yaw 0")
        return value

    def mask(self, zones: set[str] | frozenset[str]) -> np.ndarray:
        """The keepout mask (int8, row-major from the lower-left cell, as OccupancyGrid.data) for the
        given zones; zones without a polygon leave it untouched."""
        grid = np.full((self.height, self.width), FREE, dtype=np.int8)
        for name in sorted(zones):
            zone = self.zones.get(name)
            if zone is not None and zone.polygon:
                grid[self.cells_inside(zone.polygon)] = KEEPOUT
        return grid

    def cells_inside(self, polygon: list[Point]) -> np.ndarray:
        """Boolean (height, width): the cells whose centres lie inside the polygon (even-odd rule),
        computed over the polygon's bounding box only."""
        inside = np.zeros((self.height, self.width), dtype=bool)
        xs = np.array([p[0] for p in polygon]) - self.origin[0]
        ys = np.array([p[1] for p in polygon]) - self.origin[1]
        r = self.resolution
        c0, c1 = max(0, int(np.floor(xs.min() / r))), min(self.width, int(np.ceil(xs.max() / r)) + 1)
        r0, r1 = max(0, int(np.floor(ys.min() / r))), min(self.height, int(np.ceil(ys.max() / r)) + 1)
        if c0 >= c1 or r0 >= r1:
            return inside  # the polygon lies outside the map
        cx = (np.arange(c0, c1) + 0.5) * r
        cy = (np.arange(r0, r1) + 0.5) * r
        px, py = np.meshgrid(cx, cy)
        hit = np.zeros(px.shape, dtype=bool)
        for (x1, y1), (x2, y2) in zip(zip(xs, ys, strict=True), zip(np.roll(xs, -1), np.roll(ys, -1), strict=True),
                                      strict=True):
            if y1 == y2:
                continue  # a horizontal edge never crosses the ray
            crosses = (y1 > py) != (y2 > py)
            x_at = x1 + (py - y1) * (x2 - x1) / (y2 - y1)
            hit ^= crosses & (px < x_at)
        inside[r0:r1, c0:c1] = hit
        return inside


class RobotConfig(_Strict):
    robot_id: SafeId | None = None
    namespace: Annotated[str, Field(max_length=200)] = ""
    zone: SafeId | None = None
    location_type: LocationType | None = None
    people_count: Annotated[int, Field(ge=0, le=100_000)] = 0
    vulnerable_present: bool = False
    site: SiteMap = Field(default_factory=SiteMap)
    mask_topic: Annotated[str, Field(min_length=1, max_length=200)] = "keepout_filter_mask"
    filter_info_topic: Annotated[str, Field(min_length=1, max_length=200)] = "costmap_filter_info"

    @model_validator(mode="after")
    def _zone_is_on_the_map(self) -> RobotConfig:
        if self.zone and self.site.zones and self.zone not in self.site.zones:
            raise ValueError(f"zone {self.zone!r} is not one of the site's zones {sorted(self.site.zones)}")
        return self

    def location_type_of(self, zone: str) -> str | None:
        known = self.site.zones.get(zone)
        return self.location_type or (known.location_type if known else None)


def _read(path: Path) -> Any:
    text = path.read_text()
    if path.suffix.lower() == ".json":
        return json.loads(text)
    import yaml  # YAML is a superset of JSON: .yaml, .yml and anything else

    return yaml.safe_load(text)


def load(path: Path | str) -> RobotConfig:
    """Read and validate a robot config; every problem is one ConfigError naming the file and field."""
    path = Path(path)
    try:
        data = _read(path)
        if data is None:
            data = {}
        if not isinstance(data, dict):
            raise ConfigError(f"{path}: the file must hold a mapping (namespace, zone, site …), not "
                              f"{type(data).__name__}")
        if isinstance(data.get("site"), str):  # a site map shared by several robots
            site_path = (path.parent / data["site"]).resolve()
            data = {**data, "site": _read(site_path)}
        return RobotConfig.model_validate(data)
    except ConfigError:
        raise
    except ValidationError as exc:
        problems = "; ".join(f"{'.'.join(str(p) for p in e['loc']) or '(top)'}: {e['msg']}" for e in exc.errors())
        raise ConfigError(f"{path}: {problems}") from exc
    except OSError as exc:
        raise ConfigError(f"cannot read the ROS 2 config {exc.filename or path}: {exc.strerror or exc}") from exc
    except ValueError as exc:  # JSON / YAML syntax
        raise ConfigError(f"{path} is not valid YAML or JSON: {exc}") from exc
    except Exception as exc:  # yaml.YAMLError is not a ValueError
        raise ConfigError(f"{path} is not valid YAML or JSON: {exc}") from exc
