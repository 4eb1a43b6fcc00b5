"""Controller safety over real DDS: bad odometry, stale odometry, end of reference, bad gains,
unknown law, SIGTERM. The controller is a separate process; the test process plays the robot."""
from __future__ import annotations

import math
import signal
import subprocess
import sys
import threading
import time
from typing import Any

from geometry_msgs.msg import TwistStamped
from nav_msgs.msg import Odometry, Path
import pytest
from rcl_interfaces.msg import Parameter as ParameterMsg, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64MultiArray

from ros_helpers import wait_for  # noqa: I100 (test-local module)

from pkblc_ros.core.laws import LAW_NAMES, make_law
from pkblc_ros.core.trajectories import make_trajectory
from pkblc_ros.ros.conversions import ns_to_time, set_quaternion, trajectory_to_path
from pkblc_ros.topics import TRACKING_FIELDS

CONTROLLER = 'pkblc_ros.ros.controller_node'
RATE = 50.0
ODOM_TIMEOUT = 0.2
PARAMS = {'law': 'pkblc', 'mode': 'realtime', 'rate_hz': RATE, 'odom_timeout': ODOM_TIMEOUT,
          'enable_stamped_cmd_vel': True, 'publish_wheel_speeds': True}


class Robot:
    """The test's robot: publishes best-effort odometry on the reference, records commands."""

    def __init__(self, probe: Any, duration: float = 30.0) -> None:
        self.node = probe.node
        self.traj = make_trajectory('line', {'duration': duration})
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.path_pub = self.node.create_publisher(Path, 'reference/path', latched)
        best_effort = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)
        self.odom_pub = self.node.create_publisher(Odometry, 'odom', best_effort)
        self.cmds: list[tuple[float, float, float, int]] = []   # (received, v, omega, stamp)
        self.wheels: list[list[float]] = []
        self.node.create_subscription(TwistStamped, 'cmd_vel', self._on_cmd, 10)
        self.node.create_subscription(Float64MultiArray, 'wheel_speeds',
                                      lambda m: self.wheels.append(list(m.data)), 10)
        self.start_ns = self.node.get_clock().now().nanoseconds
        self.path_pub.publish(trajectory_to_path(self.traj, start_ns=self.start_ns,
                                                 spacing=0.02, frame_id='odom'))
        self.mode = 'good'
        self.sent: dict[int, tuple[float, float, float]] = {}   # odometry stamp -> pose
        self._stop = threading.Event()
        self.last_odom_ns = 0   # ROS time of the latest good odometry (the clock of the stamps)
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def _on_cmd(self, msg: TwistStamped) -> None:
        st = msg.header.stamp
        self.cmds.append((time.monotonic(), msg.twist.linear.x, msg.twist.angular.z,
                          st.sec * 1_000_000_000 + st.nanosec))

    def _loop(self) -> None:
        msg = Odometry()
        msg.header.frame_id = 'odom'
        msg.child_frame_id = 'base_link'
        while not self._stop.is_set():
            if self.mode in ('good', 'nan'):
                now = self.node.get_clock().now().nanoseconds
                t = (now - self.start_ns) * 1e-9
                s = self.traj.sample(min(max(t, 0.0), self.traj.t_end))
                ns_to_time(now, msg.header.stamp)
                # 5 cm to the right of the reference: a non-zero correction is expected
                msg.pose.pose.position.x = float(s.x) + 0.05 * math.sin(float(s.theta))
                msg.pose.pose.position.y = float(s.y) - 0.05 * math.cos(float(s.theta))
                set_quaternion(msg.pose.pose.orientation, float(s.theta))
                if self.mode == 'nan':
                    msg.pose.pose.position.x = float('nan')
                p = msg.pose.pose.position
                self.sent[now] = (p.x, p.y, float(s.theta))
                self.odom_pub.publish(msg)
                if self.mode == 'good':
                    self.last_odom_ns = now
            time.sleep(1.0 / RATE)

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)

    def commands_since(self, t: float) -> list[tuple[float, float, float, int]]:
        return [c for c in list(self.cmds) if c[0] >= t]


@pytest.fixture
def rig(probe: Any, start_node: Any) -> Any:
    robot = Robot(probe)
    ctl = start_node(CONTROLLER, PARAMS)
    assert ctl.wait_log('ready: law pkblc'), ctl.text()
    assert wait_for(lambda: any(c[1] != 0.0 for c in robot.cmds), 20.0), ctl.text()
    yield robot, ctl
    robot.close()


def _zero(c: tuple[float, float, float, int]) -> bool:
    return c[1] == 0.0 and c[2] == 0.0


def test_nan_odometry_is_rejected_counted_and_stops_the_robot(rig: Any) -> None:
    robot, ctl = rig
    robot.mode = 'nan'
    t_nan = time.monotonic()
    assert wait_for(lambda: any(_zero(c) for c in robot.commands_since(t_nan)), 2.0)
    time.sleep(0.3)
    assert all(math.isfinite(c[1]) and math.isfinite(c[2]) for c in robot.cmds)
    assert all(math.isfinite(w) for pair in robot.wheels for w in pair)
    assert 'odometry rejected' in ctl.text()
    assert ctl.proc.poll() is None
    robot.mode = 'good'
    t_back = time.monotonic()
    assert wait_for(lambda: any(not _zero(c) for c in robot.commands_since(t_back)), 2.0)


def test_stale_odometry_gives_zero_within_timeout_plus_one_period(rig: Any) -> None:
    robot, ctl = rig
    robot.mode = 'silent'
    time.sleep(0.05)
    t_last = robot.last_odom_ns

    # judged by each command's stamp (when the controller sent it, the odometry's clock), not by
    # when this process got round to receiving it (a loaded box may hold its executor back)
    def sent_since(t_ns: int) -> list[tuple[float, float, float, int]]:
        return [c for c in list(robot.cmds) if c[3] >= t_ns]
    assert wait_for(lambda: any(_zero(c) for c in sent_since(t_last)), 2.0)
    first_zero = next(c[3] for c in sent_since(t_last) if _zero(c))
    # scheduling slack of 30 ms on top of the bound (a loaded 2-core box)
    assert (first_zero - t_last) * 1e-9 <= ODOM_TIMEOUT + 1.0 / RATE + 0.03
    assert all(not _zero(c) for c in sent_since(t_last) if c[3] < t_last + 100_000_000)
    time.sleep(0.2)
    assert all(_zero(c) for c in sent_since(first_zero))


def test_reference_end_gives_zero_command(probe: Any, start_node: Any) -> None:
    robot = Robot(probe, duration=1.5)
    try:
        ctl = start_node(CONTROLLER, PARAMS)
        assert ctl.wait_log('reference has ended', timeout=30.0), ctl.text()
        t = time.monotonic()
        time.sleep(0.3)
        late = robot.commands_since(t)
        assert late and all(_zero(c) for c in late)
    finally:
        robot.close()


def _set(probe: Any, name: str, value: float) -> Any:
    cli = probe.node.create_client(SetParameters, '/controller/set_parameters')
    assert cli.wait_for_service(timeout_sec=10.0)
    req = SetParameters.Request()
    req.parameters = [ParameterMsg(name=name, value=ParameterValue(
        type=ParameterType.PARAMETER_DOUBLE, double_value=float(value)))]
    fut = cli.call_async(req)
    assert wait_for(fut.done, 10.0)
    return fut.result().results[0]


def _get(probe: Any, name: str) -> float:
    cli = probe.node.create_client(GetParameters, '/controller/get_parameters')
    assert cli.wait_for_service(timeout_sec=10.0)
    fut = cli.call_async(GetParameters.Request(names=[name]))
    assert wait_for(fut.done, 10.0)
    return fut.result().values[0].double_value


def test_negative_gain_at_run_time_is_rejected_with_a_reason(rig: Any, probe: Any) -> None:
    robot, ctl = rig
    res = _set(probe, 'pkblc.k_y', -1.0)
    assert not res.successful
    assert 'pkblc.k_y' in res.reason and 'greater than 0.0' in res.reason
    assert _get(probe, 'pkblc.k_y') == make_law('pkblc').params.k_y   # the default, kept
    t = time.monotonic()
    assert wait_for(lambda: len(robot.commands_since(t)) > 5, 2.0)   # still controlling
    assert ctl.proc.poll() is None
    ok = _set(probe, 'pkblc.k_y', 20.0)
    assert ok.successful
    assert _get(probe, 'pkblc.k_y') == 20.0
    assert ctl.wait_log("'k_y': 20.0", timeout=5.0)   # applied live (the law was rebuilt)


def test_unknown_law_exits_non_zero_with_one_line_listing_laws() -> None:
    res = subprocess.run([sys.executable, '-m', CONTROLLER, '--ros-args', '-p', 'law:=nope'],
                         capture_output=True, text=True, timeout=60)
    assert res.returncode != 0
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, res.stderr
    assert "'nope'" in lines[0]
    assert all(name in lines[0] for name in LAW_NAMES)
    assert 'Traceback' not in res.stdout + res.stderr


def test_sigterm_sends_a_last_zero_command_and_exits_zero(rig: Any) -> None:
    robot, ctl = rig
    t = time.monotonic()
    assert wait_for(lambda: any(not _zero(c) for c in robot.commands_since(t)), 2.0)
    code = ctl.stop(signal.SIGTERM)
    assert code == 0, ctl.text()
    time.sleep(0.1)
    assert robot.cmds and _zero(robot.cmds[-1])
    assert robot.wheels and robot.wheels[-1] == [0.0, 0.0]
    assert 'stopped with a zero command' in ctl.text()


def test_report_file_holds_every_tracking_row_it_published(probe: Any, start_node: Any,
                                                           tmp_path: Any) -> None:
    import json

    import numpy as np

    robot = Robot(probe)
    live: list[list[float]] = []
    deep = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    probe.node.create_subscription(Float64MultiArray, 'controller/tracking',
                                   lambda m: live.append(list(m.data)), deep)
    report = tmp_path / 'controller_report.json'
    try:
        ctl = start_node(CONTROLLER, {**PARAMS, 'report_path': str(report)})
        assert wait_for(lambda: sum(not _zero(c) for c in robot.cmds) > 25, 20.0), ctl.text()
        assert ctl.stop() == 0, ctl.text()
    finally:
        robot.close()
    data = json.loads(report.read_text())
    rows = data['rows']
    assert data['fields'] == list(TRACKING_FIELDS)
    assert len(rows) == data['commands'] + data['zero_commands']
    assert data['commands'] > 25
    # the probe matched a little after the controller started publishing: a suffix of the rows
    assert wait_for(lambda: len(live) > 25, 2.0)
    assert np.array_equal(np.array(rows[-len(live):]), np.array(live), equal_nan=True)
    # the rows' contents: each command as the robot received it (the last one received is the
    # zero at exit, not a row), and the errors of the pose it was computed from
    field = {name: i for i, name in enumerate(TRACKING_FIELDS)}
    table = np.array(rows)
    got = [(c[1], c[2]) for c in robot.cmds[:-1]]
    assert got and [tuple(r) for r in table[-len(got):, [field['v'], field['omega']]]] == got
    stamps = np.array(sorted(robot.sent))
    done = table[np.isfinite(table[:, field['t_ref']])]
    assert len(done) == data['commands']
    from pkblc_ros.core.tracking import body_errors
    for r in done:
        k = int(np.argmin(np.abs(stamps * 1e-9 - r[field['odom_stamp']])))
        assert abs(stamps[k] * 1e-9 - r[field['odom_stamp']]) < 1e-6
        x, y, th = robot.sent[int(stamps[k])]
        e_x, e_y, e_th = body_errors(np.array([[x, y, th]]),
                                     robot.traj.sample(float(r[field['t_ref']])))
        np.testing.assert_allclose([r[field['e_x']], r[field['e_y']], r[field['e_theta']]],
                                   [e_x[0], e_y[0], e_th[0]], atol=1e-6)
        assert r[field['distance']] == pytest.approx(math.hypot(e_x[0], e_y[0]), abs=1e-6)
