"""Drop-in use on a robot that is not our simulator: namespace, remapped TwistStamped, best-effort
odometry, fresh stamps."""
from __future__ import annotations

import math
import threading
import time
from typing import Any

from geometry_msgs.msg import TwistStamped
from nav_msgs.msg import Odometry, Path

import numpy as np
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from ros_helpers import wait_for  # noqa: I100 (test-local module)

from pkblc_ros.ros.conversions import (ns_to_time, path_to_timed_path, quaternion_to_yaw,
                                       set_quaternion)

NS = '/robot1'
RATE = 50.0


class UnicycleRobot:
    """A robot of its own (unicycle, 50 Hz), like a ros2_control diff_drive_controller would be:
    TwistStamped in on ``diff_drive_controller/cmd_vel``, best-effort Odometry out."""

    def __init__(self, node: Any, pose: tuple[float, float, float]) -> None:
        self.node = node
        self.pose = list(pose)
        self.cmd = (0.0, 0.0)
        self.stamps: list[tuple[int, int]] = []   # (command stamp, receipt ROS time) ns
        self.nonzero = 0
        best_effort = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT)
        self.odom_pub = node.create_publisher(Odometry, f'{NS}/odom', best_effort)
        node.create_subscription(TwistStamped, f'{NS}/diff_drive_controller/cmd_vel',
                                 self._on_cmd, 10)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.path: Path | None = None
        node.create_subscription(Path, f'{NS}/reference/path', self._on_path, latched)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def _on_path(self, msg: Path) -> None:
        self.path = msg

    def _on_cmd(self, msg: TwistStamped) -> None:
        st = msg.header.stamp
        self.stamps.append((st.sec * 1_000_000_000 + st.nanosec,
                            self.node.get_clock().now().nanoseconds))
        self.cmd = (msg.twist.linear.x, msg.twist.angular.z)
        if self.cmd != (0.0, 0.0):
            self.nonzero += 1

    def _loop(self) -> None:
        msg = Odometry()
        msg.header.frame_id = 'odom'
        msg.child_frame_id = 'base_link'
        dt = 1.0 / RATE
        while not self._stop.is_set():
            v, w = self.cmd
            x, y, th = self.pose
            self.pose = [x + v * dt * math.cos(th), y + v * dt * math.sin(th), th + w * dt]
            ns_to_time(self.node.get_clock().now().nanoseconds, msg.header.stamp)
            msg.pose.pose.position.x = float(self.pose[0])
            msg.pose.pose.position.y = float(self.pose[1])
            set_quaternion(msg.pose.pose.orientation, self.pose[2])
            self.odom_pub.publish(msg)
            time.sleep(dt)

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)


def test_controller_drives_a_namespaced_robot_over_remapped_twist_stamped(
        probe: Any, start_node: Any) -> None:
    # the line starts at the origin heading pi/6; the robot starts 10 cm to its left
    robot = UnicycleRobot(probe.node, (-0.05, 0.0866, math.pi / 6))
    try:
        ns_args = ('-r', f'__ns:={NS}')
        ref = start_node('pkblc_ros.ros.reference_node',
                         {'trajectory': 'line', 'start': 'first_odom', 'delay': 0.5},
                         extra=ns_args)
        ctl = start_node('pkblc_ros.ros.controller_node',
                         {'law': 'pkblc', 'enable_stamped_cmd_vel': True, 'rate_hz': RATE},
                         extra=(*ns_args, '-r', 'cmd_vel:=diff_drive_controller/cmd_vel'))
        assert ctl.wait_log('/robot1/diff_drive_controller/cmd_vel'), ctl.text()
        assert wait_for(lambda: robot.path is not None, 30.0), ref.text()
        assert wait_for(lambda: robot.nonzero > 150, 30.0), ctl.text()   # 3 s of control
        path, origin = path_to_timed_path(robot.path)
        tau = (probe.node.get_clock().now().nanoseconds - origin) * 1e-9
        s = path.sample(np.array([tau])).row(0)
        x, y, th = robot.pose
        error = math.hypot(s.x - x, s.y - y)
        assert error < 0.05, error   # from 0.10 m at the start
        # fresh stamps: each command is stamped when it is sent (ROS time). Its receipt follows
        # within a loopback round trip (about 1 ms), so the median lag is a few ms; a stalled
        # thread on a shared machine may delay one receipt by tens of ms, never by a second.
        # A stamp taken from anything older (odometry, the path's time zero) fails the median.
        recent = robot.stamps[-100:]
        lags = sorted(recv - stamp for stamp, recv in recent)
        assert lags[0] >= 0 and lags[-1] < 1_000_000_000, (lags[0], lags[-1])
        assert lags[len(lags) // 2] < 10_000_000, lags[len(lags) // 2]
        stamps = [stamp for stamp, _ in recent]
        assert all(b > a for a, b in zip(stamps, stamps[1:]))
        assert abs(math.remainder(quaternion_to_yaw(0.0, 0.0, math.sin(th / 2), math.cos(th / 2))
                                  - s.theta, 2 * math.pi)) < 0.2
    finally:
        robot.close()
