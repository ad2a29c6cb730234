# The ROS 2 config of one robot (docs/ros2.md): mounted at /etc/sayso/ros2 by the compose `ros2` profile.
# SAYSO_ROS2_NAMESPACE, when set, wins over `namespace` here; `--zone` and `--location-type` win over
# `zone` and `location_type`.
namespace: /robot1          # the bridge's --namespace: its topics are robot1/<ROS name> on Zenoh
zone: kitchen-1             # the zone this robot's frames are observed in
location_type: kitchen
site:
  frame_id: map             # the frame of the robot's map (Nav2 map_server)
  resolution: 0.05          # metres per cell, as in the map's YAML
  origin: [-10.0, -10.0, 0.0]
  width: 400                # cells: 20 m × 20 m
  height: 400
  zones:
    kitchen-1:
      location_type: kitchen
      pose: [2.0, 1.5]
      polygon: [[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]]
    corridor-2:
      location_type: corridor
      polygon: [[-6.0, 3.0], [6.0, 3.0], [6.0, 5.0], [-6.0, 5.0]]
