"""The controller's built-in reference (``trajectory``): the core trajectory itself, in real time
from the first odometry's stamp, without a reference/path subscription."""
from __future__ import annotations

import threading
import time
from typing import Any

from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
import numpy as np
from rclpy.qos import QoSProfile
from std_msgs.msg import Float64MultiArray

from ros_helpers import wait_for  # noqa: I100 (test-local module)

from pkblc_ros.core.trajectories import make_trajectory
from pkblc_ros.ros.conversions import ns_to_time, set_quaternion, tracking_fields

START_NS = 1_000_000_000_000   # the robot's clock: 1000 s, not the trajectory's time 0
SHAPE = {'radius': 1.5, 'period': 30.0, 'duration': 30.0}


def test_builtin_trajectory_starts_on_the_first_odometry_and_gives_the_feedforward(
        probe: Any, start_node: Any) -> None:
    node = probe.node
    rows: list[dict[str, float]] = []
    cmds: list[tuple[float, float]] = []
    node.create_subscription(Float64MultiArray, '/controller/tracking',
                             lambda m: rows.append(tracking_fields(m)), QoSProfile(depth=200))
    node.create_subscription(Twist, 'cmd_vel',
                             lambda m: cmds.append((m.linear.x, m.angular.z)), 200)
    odom = node.create_publisher(Odometry, 'odom', 10)
    ctl = start_node('pkblc_ros.ros.controller_node',
                     {'law': 'pkblc', 'mode': 'realtime', 'rate_hz': 50.0,
                      'trajectory': 'circle', 'trajectory_start': 'first_odom',
                      **{f'circle.{k}': v for k, v in SHAPE.items()}})
    assert ctl.wait_log('reference: trajectory circle over 30.000 s from the first odometry'), \
        ctl.text()
    assert wait_for(lambda: odom.get_subscription_count() > 0, 20.0), ctl.text()
    assert node.count_subscribers('/reference/path') == 0   # no path taken
    traj = make_trajectory('circle', SHAPE)
    stop = threading.Event()

    def robot() -> None:   # odometry exactly on the reference, from the robot's own clock
        msg = Odometry()
        msg.header.frame_id = 'odom'
        k = 0
        while not stop.is_set():
            t = k * 0.02
            ref = traj.sample(np.array([t])).row(0)
            ns_to_time(START_NS + round(t * 1e9), msg.header.stamp)
            msg.pose.pose.position.x, msg.pose.pose.position.y = ref.x, ref.y
            set_quaternion(msg.pose.pose.orientation, ref.theta)
            odom.publish(msg)
            time.sleep(0.02)
            # at rest at the start (the same odometry again) until the controller started on it
            if k or any(np.isfinite(r['t_ref']) for r in rows):
                k += 1
    th = threading.Thread(target=robot, daemon=True)
    th.start()
    try:
        assert wait_for(lambda: len(rows) >= 50, 20.0), ctl.text()
    finally:
        stop.set()
        th.join()
    tracked = [r for r in rows if np.isfinite(r['t_ref'])]
    assert len(tracked) >= 30
    assert tracked[0]['t_ref'] == 0.0 and tracked[0]['odom_stamp'] == START_NS * 1e-9
    assert tracked[-1]['t_ref'] > 0.5   # it moved on with the robot's clock
    ref = traj.sample(np.array([0.0])).row(0)   # a circle: the same v_d, omega_d all along
    for r in tracked:   # trajectory time = stamp - the first odometry's stamp
        assert abs(r['t_ref'] - (r['odom_stamp'] - START_NS * 1e-9)) < 1e-6, r
        assert abs(r['v'] - ref.v) < 1e-9 and abs(r['omega'] - ref.omega) < 1e-9, r
    assert any(abs(v - ref.v) < 1e-9 for v, _ in cmds)   # the feedforward, on cmd_vel
