"""Edge capture: the robot side of Sayso (paper Step 1). Image intake, Grad-CAM, observations."""

import os

# Idle OpenMP workers sleep instead of spinning. On a shared or small CPU (2 cores here, a Jetson
# beside ROS) spinning workers steal the cores the other threads need: measured here, Grad-CAM with
# ResNet-18 went from ≈ 210-490 ms to ≈ 60 ms median under load. Only effective before torch is first
# imported (libgomp reads it once), hence here; an operator's own OMP_WAIT_POLICY wins.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
