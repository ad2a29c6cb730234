"""What Sayso tells a ROS 2 robot, as ROS 2 messages. Pure builders: contracts in, rosbags messages out.

- `hazard/status`, diagnostic_msgs/DiagnosticArray, for each decision: level OK / WARN / ERROR from k
  (Low / Medium / High; OK for no hazard); hazard, τ, φ, ρ, incident id and message as key-values.
- `hazard/markers`, visualization_msgs/MarkerArray, for each decision in a zone with a pose or a polygon:
  a cylinder coloured by k, a text, the zone's outline; DELETE when the zone clears.
- `hazard/speech`, std_msgs/String: each spoken alert the dispatcher delivers (for a robot's own TTS).
- `keepout_filter_mask`, nav_msgs/OccupancyGrid: the site map with the active hazard zones at 100.
- `costmap_filter_info`, nav2_msgs/CostmapFilterInfo: type 0 (keepout), base 0, multiplier 1, the mask.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from services.edge_capture.ros2.messages import Codec
from services.edge_capture.ros2.site import SiteMap, Zone
from shared.contracts import Decision, Hazard, SpeechAlert
from shared.policy import Level

OK, WARN, ERROR = 0, 1, 2  # diagnostic_msgs/DiagnosticStatus levels
LEVEL_OF = {Level.LOW: OK, Level.MEDIUM: WARN, Level.HIGH: ERROR}
KEEPOUT_FILTER = 0  # CostmapFilterInfo.type: keepout / lanes
COLOUR = {  # RGBA of a zone's marker by criticality (the robot's light colours)
    Level.LOW: (1.0, 0.75, 0.0, 0.8),
    Level.MEDIUM: (1.0, 0.5, 0.0, 0.8),
    Level.HIGH: (1.0, 0.0, 0.0, 0.9),
}
MARKER_IDS = (0, 1, 2)  # cylinder, text, outline: one set per zone, in namespace sayso/<zone>
ADD, DELETE = 0, 2
CYLINDER, LINE_STRIP, TEXT_VIEW_FACING = 3, 4, 9


def status(codec: Codec, decision: Decision) -> Any:
    """One DiagnosticStatus for the decision's zone, named `sayso/<robot>/<zone>`."""
    clear = decision.hazard == Hazard.NONE
    values = {
        "hazard": decision.hazard,
        "criticality": decision.criticality.value,
        "criticality_level": decision.criticality_level.value,
        "time_sensitivity": decision.time_sensitivity.value,
        "feasibility": decision.feasibility.value,
        "risk_score": f"{decision.risk_score:g}",
        "alarm": str(decision.alarm).lower(),
        "recipients": ",".join(r.value for r in decision.recipients),
        "incident_id": decision.incident_id or "",
        "observation_id": decision.observation_id,
        "zone": decision.zone,
        "location_type": decision.location_type,
        "source": decision.source.value,
        "message": decision.message,
    }
    entry = codec.new(
        "diagnostic_msgs/msg/DiagnosticStatus",
        level=OK if clear else LEVEL_OF[decision.criticality],
        name=f"sayso/{decision.robot_id}/{decision.zone}",
        message="no hazard" if clear else decision.message,
        hardware_id=decision.robot_id,
        values=[codec.new("diagnostic_msgs/msg/KeyValue", key=k, value=v) for k, v in values.items()],
    )
    return codec.new("diagnostic_msgs/msg/DiagnosticArray", header=codec.header(), status=[entry])


def speech(codec: Codec, alert: SpeechAlert) -> Any:
    return codec.new("std_msgs/msg/String", data=alert.text)


def markers(codec: Codec, site: SiteMap, decision: Decision, lifetime_s: float) -> Any | None:
    """The zone's markers for a hazard (ADD, gone from rviz after `lifetime_s` unless renewed) or a clear
    zone (DELETE); None when the zone has no place on the map."""
    zone = site.zones.get(decision.zone)
    if zone is None or zone.marker_pose() is None:
        return None
    if decision.hazard == Hazard.NONE:
        return clear_markers(codec, site, decision.zone)
    header = codec.header(site.frame_id)
    label = f"{decision.criticality.value.upper()} {decision.hazard}: {decision.message}"
    return codec.new("visualization_msgs/msg/MarkerArray", markers=[
        _marker(codec, header, decision.zone, zone, 0, CYLINDER, decision.criticality, lifetime_s=lifetime_s),
        _marker(codec, header, decision.zone, zone, 1, TEXT_VIEW_FACING, decision.criticality, text=label,
                lifetime_s=lifetime_s),
        *([_marker(codec, header, decision.zone, zone, 2, LINE_STRIP, decision.criticality, lifetime_s=lifetime_s)]
          if zone.polygon else []),
    ])


def clear_markers(codec: Codec, site: SiteMap, zone_name: str) -> Any:
    header = codec.header(site.frame_id)
    return codec.new("visualization_msgs/msg/MarkerArray", markers=[
        _marker(codec, header, zone_name, Zone(), i, CYLINDER, Level.LOW, action=DELETE) for i in MARKER_IDS
    ])


def _marker(codec: Codec, header: Any, zone_name: str, zone: Zone, marker_id: int, kind: int, level: Level,
            *, text: str = "", action: int = ADD, lifetime_s: float = 0.0) -> Any:
    # The outline's points are in the map frame, so its own pose is the identity.
    x, y, yaw = (0.0, 0.0, 0.0) if kind == LINE_STRIP else zone.marker_pose() or (0.0, 0.0, 0.0)
    r, g, b, a = COLOUR[level]
    z = {CYLINDER: 0.5, TEXT_VIEW_FACING: 1.5, LINE_STRIP: 0.05}[kind]
    scale = {CYLINDER: (1.0, 1.0, 1.0), TEXT_VIEW_FACING: (0.0, 0.0, 0.3), LINE_STRIP: (0.05, 0.0, 0.0)}[kind]
    points = [] if kind != LINE_STRIP or not zone.polygon else [
        codec.new("geometry_msgs/msg/Point", x=px, y=py, z=0.0) for px, py in [*zone.polygon, zone.polygon[0]]
    ]
    n = codec.new
    return n(
        "visualization_msgs/msg/Marker",
        header=header, ns=f"sayso/{zone_name}", id=marker_id, type=kind, action=action,
        pose=n("geometry_msgs/msg/Pose", position=n("geometry_msgs/msg/Point", x=x, y=y, z=z),
               orientation=n("geometry_msgs/msg/Quaternion", x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))),
        scale=n("geometry_msgs/msg/Vector3", x=scale[0], y=scale[1], z=scale[2]),
        color=n("std_msgs/msg/ColorRGBA", r=r, g=g, b=b, a=a),
        lifetime=n("builtin_interfaces/msg/Duration", sec=int(lifetime_s), nanosec=0),  # 0: until deleted
        frame_locked=False, points=points, colors=[], texture_resource="",
        texture=n("sensor_msgs/msg/CompressedImage", header=codec.header(), format="", data=np.zeros(0, np.uint8)),
        uv_coordinates=[], text=text, mesh_resource="",
        mesh_file=n("visualization_msgs/msg/MeshFile", filename="", data=np.zeros(0, np.uint8)),
        mesh_use_embedded_materials=False,
    )


def keepout_mask(codec: Codec, site: SiteMap, zones: set[str] | frozenset[str]) -> Any:
    """The whole site map as an OccupancyGrid, with the active zones' cells at 100."""
    header = codec.header(site.frame_id)
    n = codec.new
    info = n(
        "nav_msgs/msg/MapMetaData", map_load_time=header.stamp, resolution=site.resolution,
        width=site.width, height=site.height,
        origin=n("geometry_msgs/msg/Pose",
                 position=n("geometry_msgs/msg/Point", x=site.origin[0], y=site.origin[1], z=0.0),
                 orientation=n("geometry_msgs/msg/Quaternion", x=0.0, y=0.0, z=0.0, w=1.0)),
    )
    return n("nav_msgs/msg/OccupancyGrid", header=header, info=info, data=site.mask(zones).reshape(-1))


def filter_info(codec: Codec, site: SiteMap, mask_ros_name: str) -> Any:
    """Nav2's CostmapFilterInfo for a keepout filter reading `mask_ros_name` as is (base 0, × 1)."""
    return codec.new("nav2_msgs/msg/CostmapFilterInfo", header=codec.header(site.frame_id), type=KEEPOUT_FILTER,
                     filter_mask_topic=mask_ros_name, base=0.0, multiplier=1.0)
