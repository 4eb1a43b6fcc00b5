"""The ROS contract shared by the nodes and the offline tools (no rclpy import here).

Topic names are relative (so a namespace per robot just works) and all remappable.
"""
from __future__ import annotations

ODOM = 'odom'
GROUND_TRUTH = 'ground_truth/odom'
REFERENCE_PATH = 'reference/path'
CMD_VEL = 'cmd_vel'
WHEEL_SPEEDS = 'wheel_speeds'
TRACKING = 'controller/tracking'
"""The controller's ``~/tracking`` as it resolves for the default node name ``controller``."""
CLOCK = '/clock'

TRACKING_FIELDS: tuple[str, ...] = (
    'odom_stamp',   # s, stamp of the odometry the command was computed from
    't_ref',        # s, reference time evaluated
    'e_x', 'e_y', 'e_theta',   # body-frame errors from the measured pose (m, m, rad)
    'distance',     # m, hypot of the position error (measured pose)
    'V',            # law's Lyapunov function (NaN when the law has none)
    'V_dot_bound',  # nominal V_dot of P-KBLC (NaN for other laws)
    'saturated',    # 1.0 when saturation acted on this command
    'v_raw', 'omega_raw',   # law output before saturation
    'v', 'omega',   # command sent
)
"""Layout of the ``~/tracking`` std_msgs/Float64MultiArray; ``layout.dim[0].label`` carries these
names joined by ',' so a bag is self-describing."""
