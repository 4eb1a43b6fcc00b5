"""The ROS contract shared by the nodes and the offline tools (no rclpy import here).

Topic names are relative (so a namespace per robot just works) and all remappable.
"""
from __future__ import annotations

from pkblc_ros.core.tracking import TRACKING_FIELDS as _TRACKING_FIELDS

ODOM = 'odom'
GROUND_TRUTH = 'ground_truth/odom'
IMU = 'imu'
FIX = 'fix'
ODOM_FILTERED = 'odometry/filtered'
REFERENCE_PATH = 'reference/path'
CMD_VEL = 'cmd_vel'
WHEEL_SPEEDS = 'wheel_speeds'
TRACKING = 'controller/tracking'
"""The controller's ``~/tracking`` as it resolves for the default node name ``controller``."""
CLOCK = '/clock'

TRACKING_FIELDS = _TRACKING_FIELDS
"""Layout of the ``~/tracking`` std_msgs/Float64MultiArray; ``layout.dim[0].label`` carries these
names joined by ',' so a bag is self-describing (defined with the rows in
:mod:`pkblc_ros.core.tracking`)."""
