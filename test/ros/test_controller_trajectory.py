"""The controller's built-in reference (``trajectory``): the core trajectory itself, in real time
from the first odometry's stamp, without a reference/path subscription."""
from __future__ import annotations

import threading
import time
from collections.abc import Callable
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


class OnReference:
    """A robot whose odometry is exactly on the circle, stamped by ``stamp(t)`` (its own clock,
    trajectory time t), at rest at the start (the same odometry again) until the controller has
    started on it; the controller's tracking rows are collected."""

    def __init__(self, probe: Any, start_node: Any) -> None:
        self.node = probe.node
        self.rows: list[dict[str, float]] = []
        self.node.create_subscription(Float64MultiArray, '/controller/tracking',
                                      lambda m: self.rows.append(tracking_fields(m)),
                                      QoSProfile(depth=200))
        self.odom = self.node.create_publisher(Odometry, 'odom', 10)
        self.ctl = start_node('pkblc_ros.ros.controller_node',
                              {'law': 'pkblc', 'mode': 'realtime', 'rate_hz': 50.0,
                               'trajectory': 'circle', 'trajectory_start': 'first_odom',
                               **{f'circle.{k}': v for k, v in SHAPE.items()}})
        assert self.ctl.wait_log('reference: trajectory circle over 30.000 s from the first '
                                 'odometry'), self.ctl.text()
        assert wait_for(lambda: self.odom.get_subscription_count() > 0, 20.0), self.ctl.text()
        self.traj = make_trajectory('circle', SHAPE)

    def drive(self, stamp: Callable[[float], int], until: Callable[[], bool]) -> None:
        stop = threading.Event()

        def robot() -> None:
            msg = Odometry()
            msg.header.frame_id = 'odom'
            k = 0
            while not stop.is_set():
                t = k * 0.02
                ref = self.traj.sample(np.array([t])).row(0)
                ns_to_time(stamp(t), msg.header.stamp)
                msg.pose.pose.position.x, msg.pose.pose.position.y = ref.x, ref.y
                set_quaternion(msg.pose.pose.orientation, ref.theta)
                self.odom.publish(msg)
                time.sleep(0.02)
                if k or any(np.isfinite(r['t_ref']) for r in self.rows):
                    k += 1
        th = threading.Thread(target=robot, daemon=True)
        th.start()
        try:
            assert wait_for(until, 20.0), self.ctl.text()
        finally:
            stop.set()
            th.join()


def test_builtin_trajectory_starts_on_the_first_odometry_and_gives_the_feedforward(
        probe: Any, start_node: Any) -> None:
    cmds: list[tuple[float, float]] = []
    probe.node.create_subscription(Twist, 'cmd_vel',
                                   lambda m: cmds.append((m.linear.x, m.angular.z)), 200)
    rig = OnReference(probe, start_node)
    assert probe.node.count_subscribers('/reference/path') == 0   # no path taken
    rows = rig.rows
    rig.drive(lambda t: START_NS + round(t * 1e9), lambda: len(rows) >= 50)
    tracked = [r for r in rows if np.isfinite(r['t_ref'])]
    assert len(tracked) >= 30
    assert tracked[0]['t_ref'] == 0.0 and tracked[0]['odom_stamp'] == START_NS * 1e-9
    assert tracked[-1]['t_ref'] > 0.5   # it moved on with the robot's clock
    ref = rig.traj.sample(np.array([0.0])).row(0)   # a circle: the same v_d, omega_d all along
    for r in tracked:   # trajectory time = stamp - the first odometry's stamp
        assert abs(r['t_ref'] - (r['odom_stamp'] - START_NS * 1e-9)) < 1e-6, r
        assert abs(r['v'] - ref.v) < 1e-9 and abs(r['omega'] - ref.omega) < 1e-9, r
    assert any(abs(v - ref.v) < 1e-9 for v, _ in cmds)   # the feedforward, on cmd_vel


def test_builtin_trajectory_keeps_its_place_when_the_odometry_clock_steps_back(
        probe: Any, start_node: Any) -> None:
    # the robot's clock steps back by 5 s after 1 s of tracking (a bag loop, a sim reset): the
    # law restarts, and the reference, whose origin came from the first odometry, goes on from
    # where it was (it does not wait 5 s at "reference has not started")
    rig = OnReference(probe, start_node)
    rows, ctl = rig.rows, rig.ctl
    jump_at, back_ns = 1.0, 5_000_000_000
    times: dict[int, float] = {}   # odometry stamp -> the robot's trajectory time

    def stamp(t: float) -> int:
        ns = START_NS + round(t * 1e9) - (back_ns if t >= jump_at else 0)
        times[ns] = t
        return ns
    # the stamps after the jump are the only ones before START_NS (for 4 s)
    rig.drive(stamp, lambda: any(r['odom_stamp'] * 1e9 < START_NS and r['t_ref'] > jump_at + 1.0
                                 for r in rows))
    assert ctl.wait_log('odometry time jumped back by'), ctl.text()
    # the origin moves by the jump the controller saw (5 s less the period between the two
    # odometry messages it compared; logged to 1 ms): the reference time is the robot's
    back = float(ctl.text().split('odometry time jumped back by ')[1].split(' s')[0])
    assert 4.9 <= back <= 5.0, back
    after = [r for r in rows if r['odom_stamp'] * 1e9 < START_NS]
    assert after and all(np.isfinite(r['t_ref']) for r in after)
    for r in after:
        t = times[min(times, key=lambda s: abs(s - r['odom_stamp'] * 1e9))]
        assert abs(r['t_ref'] - (t - back_ns * 1e-9 + back)) <= 1e-3, (r['t_ref'], t, back)
