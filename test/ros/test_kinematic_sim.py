"""kinematic_sim: wheel-speed input, covariance from the noise model, cmd_timeout; cmd_timeout and
resend_timeout changed at run time take effect."""
from __future__ import annotations

import math
import threading
import time
from typing import Any

from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rcl_interfaces.srv import SetParameters
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64MultiArray

from ros_helpers import wait_for  # noqa: I100 (test-local module)

from pkblc_ros.ros.conversions import quaternion_to_yaw

SIM = 'pkblc_ros.ros.kinematic_sim_node'


def test_wheel_speeds_drive_the_robot_and_cmd_timeout_stops_it(
        probe: Any, start_node: Any) -> None:
    truth: list[tuple[float, float, float, float]] = []   # (received, x, y, yaw)
    measured: list[Odometry] = []
    node = probe.node
    node.create_subscription(
        Odometry, 'ground_truth/odom',
        lambda m: truth.append((time.monotonic(), m.pose.pose.position.x,
                                m.pose.pose.position.y,
                                quaternion_to_yaw(m.pose.pose.orientation.x,
                                                  m.pose.pose.orientation.y,
                                                  m.pose.pose.orientation.z,
                                                  m.pose.pose.orientation.w))), 50)
    node.create_subscription(Odometry, 'odom', measured.append,
                             QoSProfile(depth=50, reliability=ReliabilityPolicy.BEST_EFFORT))
    wheels = node.create_publisher(Float64MultiArray, 'wheel_speeds', 10)
    sim = start_node(SIM, {'mode': 'realtime', 'rate_hz': 50.0, 'cmd_input': 'wheel_speeds',
                           'scenario': 'noise', 'initial_pose': '0,0,0', 'cmd_timeout': 0.3,
                           'wait_for_subscribers': 1, 'steps': 100000})
    assert sim.wait_log('ready: realtime'), sim.text()
    assert wait_for(lambda: len(truth) > 5, 20.0), sim.text()
    stop = threading.Event()

    def drive() -> None:   # 2 rad/s on both wheels of r = 0.05 m: v = 0.1 m/s straight ahead
        msg = Float64MultiArray()
        msg.data = [2.0, 2.0]
        while not stop.is_set():
            wheels.publish(msg)
            time.sleep(0.02)
    th = threading.Thread(target=drive, daemon=True)
    th.start()
    time.sleep(2.0)
    stop.set()
    th.join()
    t_stop = time.monotonic()
    x_at_stop = truth[-1][1]
    assert 0.15 < x_at_stop < 0.25, x_at_stop          # ~2 s at 0.1 m/s
    assert abs(truth[-1][2]) < 1e-9 and abs(truth[-1][3]) < 1e-9   # straight: no slip, no turn
    time.sleep(0.8)
    after = [p for p in truth if p[0] > t_stop + 0.3 + 0.1]
    assert after and max(p[1] for p in after) - min(p[1] for p in after) < 1e-12   # stopped
    assert after[0][1] - x_at_stop < 0.1 * (0.3 + 0.1) + 0.005
    # the measured odometry carries the noise model's covariance (sigma 0.02 m / 0.02 rad)
    cov = measured[-1].pose.covariance
    assert math.isclose(cov[0], 4e-4) and math.isclose(cov[7], 4e-4)
    assert math.isclose(cov[35], 4e-4)
    assert any(abs(m.pose.pose.position.y) > 1e-3 for m in measured[-20:])   # noisy


def _set(probe: Any, name: str, value: float) -> Any:
    cli = probe.node.create_client(SetParameters, '/kinematic_sim/set_parameters')
    assert cli.wait_for_service(timeout_sec=20.0)
    fut = cli.call_async(SetParameters.Request(
        parameters=[Parameter(name, value=value).to_parameter_msg()]))
    assert wait_for(fut.done, 10.0)
    probe.node.destroy_client(cli)
    return fut.result().results[0]


def test_resend_timeout_changed_at_run_time_takes_effect(probe: Any, start_node: Any) -> None:
    """Lock-step, no controller: step 0's odometry is sent again every resend_timeout."""
    sent: list[float] = []
    probe.node.create_subscription(Odometry, 'odom', lambda m: sent.append(time.monotonic()),
                                   QoSProfile(depth=100))
    sim = start_node(SIM, {'mode': 'lockstep', 'resend_timeout': 30.0, 'steps': 10,
                           'wait_for_subscribers': 1})
    assert wait_for(lambda: sent, 30.0), sim.text()
    time.sleep(0.6)
    assert len(sent) == 1   # 30 s: not sent again yet
    res = _set(probe, 'resend_timeout', 0.1)
    assert res.successful, res.reason
    t_set = time.monotonic()
    assert wait_for(lambda: len(sent) >= 6, 5.0), sim.text()
    assert sent[1] - t_set < 0.5 and sent[5] - sent[1] < 1.0   # every 0.1 s from now on
    assert 'resend_timeout 0.1 s' in sim.text()


def test_cmd_timeout_changed_at_run_time_takes_effect(probe: Any, start_node: Any) -> None:
    """Real time: one command, then silence; the robot stops after cmd_timeout, the new one."""
    truth: list[tuple[float, float]] = []   # (received, x)
    probe.node.create_subscription(
        Odometry, 'ground_truth/odom',
        lambda m: truth.append((time.monotonic(), m.pose.pose.position.x)), 50)
    cmd = probe.node.create_publisher(Twist, 'cmd_vel', 10)
    sim = start_node(SIM, {'mode': 'realtime', 'rate_hz': 50.0, 'initial_pose': '0,0,0',
                           'cmd_timeout': 0.2, 'wait_for_subscribers': 0, 'steps': 100000})
    assert wait_for(lambda: len(truth) > 5 and cmd.get_subscription_count() > 0, 20.0), \
        sim.text()
    res = _set(probe, 'cmd_timeout', 1.5)
    assert res.successful, res.reason
    msg = Twist()
    msg.linear.x = 0.2
    cmd.publish(msg)
    t_cmd = time.monotonic()
    time.sleep(1.2)
    moving = [x for t, x in truth if t_cmd + 0.6 < t < t_cmd + 1.1]
    # the old 0.2 s would have stopped it by t_cmd + 0.3
    assert moving and moving[-1] - moving[0] > 0.2 * 0.3, moving
    time.sleep(1.0)
    still = [x for t, x in truth if t > t_cmd + 1.9]
    assert still and max(still) - min(still) < 1e-12   # stopped after the new 1.5 s
