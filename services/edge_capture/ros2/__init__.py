"""The edge's ROS 2 side, over Zenoh, with no ROS installation: frames in from a camera topic, hazards out
as typed ROS 2 messages and a Nav2 keepout (docs/ros2.md).

| module | what |
|---|---|
| `messages.py` | the rosbags type store (plus nav2_msgs/CostmapFilterInfo), CDR encode / decode |
| `transport.py` | keys for zenoh-bridge-ros2dds and rmw_zenoh, liveliness tokens, rmw_zenoh's attachment |
| `frames.py` | a CompressedImage / Image sample → a frame, through the edge's intake limits |
| `site.py` | the robot's config file: namespace, context, site map, zone polygons → keepout mask |
| `hazards.py` | decisions and alerts → DiagnosticArray, MarkerArray, String, OccupancyGrid, CostmapFilterInfo |
| `link.py` | the running link: its Zenoh session, the frame feed, the publishers, the keepout's lifetime |
"""
