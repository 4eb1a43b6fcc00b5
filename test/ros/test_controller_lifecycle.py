"""The controller as a managed node over real DDS: lifecycle transitions, ~/enable, /diagnostics.

One controller process (``autostart:=false``) is walked through its states while the test process
plays the robot: odometry on the reference (or off it, or silent), commands recorded.
"""
from __future__ import annotations

import math
import signal
import threading
import time
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import TwistStamped
from lifecycle_msgs.msg import Transition
from lifecycle_msgs.srv import ChangeState, GetState
from nav_msgs.msg import Odometry, Path
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_srvs.srv import SetBool

from ros_helpers import wait_for  # noqa: I100 (test-local module)

from pkblc_ros.core.trajectories import make_trajectory
from pkblc_ros.ros.conversions import ns_to_time, set_quaternion, trajectory_to_path

CONTROLLER = 'pkblc_ros.ros.controller_node'
RATE = 50
ACCEL = 1.0
PARAMS = {'law': 'pkblc', 'mode': 'realtime', 'rate_hz': RATE, 'autostart': False,
          'enable_stamped_cmd_vel': True, 'odom_timeout': 0.2, 'robot.accel_v': ACCEL,
          'robot.accel_omega': 5.0, 'diagnostics.period': 0.2}


class Robot:
    """Odometry on the reference (``offset`` m to its right; ``silent``: none), commands kept."""

    def __init__(self, probe: Any) -> None:
        node = probe.node
        self.node = node
        self.traj = make_trajectory('line', {'duration': 60.0, 'speed': 0.4})
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.path_pub = node.create_publisher(Path, 'reference/path', latched)
        self.odom_pub = node.create_publisher(
            Odometry, 'odom', QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
        self.cmds: list[tuple[float, float, float]] = []   # (received, v, omega)
        self.diags: list[tuple[float, dict[str, DiagnosticStatus]]] = []
        node.create_subscription(TwistStamped, 'cmd_vel', self._on_cmd, 10)
        node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diag, 10)
        self.start_ns = node.get_clock().now().nanoseconds
        self.path_pub.publish(trajectory_to_path(self.traj, start_ns=self.start_ns,
                                                 spacing=0.05, frame_id='odom'))
        self.offset = 0.0
        self.silent = False
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def _on_cmd(self, msg: TwistStamped) -> None:
        self.cmds.append((time.monotonic(), msg.twist.linear.x, msg.twist.angular.z))

    def _on_diag(self, msg: DiagnosticArray) -> None:
        self.diags.append((time.monotonic(), {s.name: s for s in msg.status}))

    def _loop(self) -> None:
        msg = Odometry()
        msg.header.frame_id = 'odom'
        while not self._stop.is_set():
            if not self.silent:
                now = self.node.get_clock().now().nanoseconds
                s = self.traj.sample(max((now - self.start_ns) * 1e-9, 0.0))
                ns_to_time(now, msg.header.stamp)
                th = float(s.theta)
                msg.pose.pose.position.x = float(s.x) + self.offset * math.sin(th)
                msg.pose.pose.position.y = float(s.y) - self.offset * math.cos(th)
                set_quaternion(msg.pose.pose.orientation, th)
                self.odom_pub.publish(msg)
            time.sleep(1.0 / RATE)

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)

    def since(self, t: float) -> list[tuple[float, float, float]]:
        return [c for c in list(self.cmds) if c[0] >= t]

    def level(self, item: str, since: float) -> list[int]:
        return [ord(d[f'controller: {item}'].level) for t, d in list(self.diags)
                if t >= since and f'controller: {item}' in d]


def _call(probe: Any, srv_type: Any, name: str, request: Any) -> Any:
    cli = probe.node.create_client(srv_type, name)
    assert cli.wait_for_service(timeout_sec=20.0), name
    fut = cli.call_async(request)
    assert wait_for(fut.done, 10.0), name
    probe.node.destroy_client(cli)
    return fut.result()


def _state(probe: Any) -> str:
    return _call(probe, GetState, '/controller/get_state', GetState.Request()).current_state.label


def _transition(probe: Any, tid: int) -> bool:
    req = ChangeState.Request()
    req.transition.id = tid
    return bool(_call(probe, ChangeState, '/controller/change_state', req).success)


def _enable(probe: Any, on: bool) -> Any:
    return _call(probe, SetBool, '/controller/enable', SetBool.Request(data=on))


def _moving(robot: Robot, t: float) -> bool:
    return any(c[1] > 0.1 for c in robot.since(t))


def test_managed_controller_lifecycle_enable_and_diagnostics(probe: Any, start_node: Any) -> None:
    robot = Robot(probe)
    try:
        ctl = start_node(CONTROLLER, PARAMS)
        # unconfigured: no command whatever the robot does
        assert _state(probe) == 'unconfigured', ctl.text()
        t = time.monotonic()
        time.sleep(0.5)
        assert not robot.since(t), ctl.text()
        assert _transition(probe, Transition.TRANSITION_CONFIGURE)
        assert _state(probe) == 'inactive'
        t = time.monotonic()
        time.sleep(0.4)
        assert not robot.since(t), ctl.text()
        # active: commanding
        assert _transition(probe, Transition.TRANSITION_ACTIVATE)
        assert _state(probe) == 'active'
        t_active = time.monotonic()
        assert wait_for(lambda: _moving(robot, t_active), 5.0), ctl.text()
        assert wait_for(lambda: robot.level('odometry', t_active), 5.0), ctl.text()
        assert wait_for(lambda: robot.level('tracking', t_active + 0.5)[-1:] == [0], 3.0)
        # off the path by 0.5 m: tracking WARN (error_warn 0.25 m), and back
        robot.offset = 0.5
        t = time.monotonic()
        assert wait_for(lambda: 1 in robot.level('tracking', t), 3.0), robot.diags[-1]
        robot.offset = 0.0
        # odometry stale: zero, odometry ERROR; back: tracking again, logged
        robot.silent = True
        t = time.monotonic()
        assert wait_for(lambda: 2 in robot.level('odometry', t), 3.0), ctl.text()
        assert wait_for(lambda: robot.since(t) and robot.since(t)[-1][1] == 0.0, 2.0)
        robot.silent = False
        t = time.monotonic()
        assert wait_for(lambda: robot.level('odometry', t)[-1:] == [0], 3.0)
        assert ctl.wait_log('tracking again after', timeout=3.0), ctl.text()
        assert wait_for(lambda: _moving(robot, t), 3.0)
        # ~/enable false: the command ramps down at accel_v and stays zero; true: moving again
        res = _enable(probe, False)
        assert res.success, res.message
        t = time.monotonic()
        assert wait_for(lambda: robot.since(t) and robot.since(t)[-1][1] == 0.0, 3.0)
        time.sleep(0.3)
        paused = robot.since(t)
        vs = [c[1] for c in paused]
        assert vs[-1] == 0.0 and all(v == 0.0 for v in vs[-10:])
        steps = [a - b for a, b in zip(vs, vs[1:])]
        assert max(steps) <= ACCEL / RATE + 1e-9 and vs[0] > ACCEL / RATE, vs[:10]   # a ramp
        assert ctl.wait_log('zero command: paused by ~/enable', timeout=2.0)
        assert _enable(probe, True).success
        t = time.monotonic()
        assert wait_for(lambda: _moving(robot, t), 3.0), ctl.text()
        # deactivate: one zero command within two periods, then silence
        t = time.monotonic()
        assert _transition(probe, Transition.TRANSITION_DEACTIVATE)
        t_done = time.monotonic()
        assert _state(probe) == 'inactive'
        assert wait_for(lambda: any(c[1] == 0.0 and c[2] == 0.0 for c in robot.since(t)), 1.0)
        first_zero = next(c[0] for c in robot.since(t) if c[1] == 0.0 and c[2] == 0.0)
        assert first_zero - t_done <= 2.0 / RATE, (first_zero - t_done)
        time.sleep(0.1)
        t = time.monotonic()
        time.sleep(0.5)
        assert not robot.since(t), robot.since(t)
        # reactivate: resumes on the current path
        assert _transition(probe, Transition.TRANSITION_ACTIVATE)
        t = time.monotonic()
        assert wait_for(lambda: _moving(robot, t), 3.0), ctl.text()
        # down and out: deactivate, cleanup, shutdown
        assert _transition(probe, Transition.TRANSITION_DEACTIVATE)
        assert _transition(probe, Transition.TRANSITION_CLEANUP)
        assert _state(probe) == 'unconfigured'
        t = time.monotonic()
        time.sleep(0.3)
        assert not robot.since(t)
        assert _transition(probe, Transition.TRANSITION_UNCONFIGURED_SHUTDOWN)
        assert _state(probe) == 'finalized'
        assert ctl.stop(signal.SIGINT) == 0, ctl.text()
        assert 'Traceback' not in ctl.text()
    finally:
        robot.close()
