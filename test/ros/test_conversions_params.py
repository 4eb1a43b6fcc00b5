"""Message conversions and Params-backed ROS parameters (real messages, one in-process node)."""
from __future__ import annotations

import math
from typing import Any

from nav_msgs.msg import Odometry
import numpy as np
import pytest
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from rclpy.parameter import Parameter

from pkblc_ros.core.laws.pkblc import PkblcParams
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.trajectories import make_trajectory
from pkblc_ros.errors import ConfigError
from pkblc_ros.ros.conversions import (odometry_pose, path_to_timed_path, quaternion_to_yaw,
                                       set_quaternion, tracking_fields, tracking_message,
                                       trajectory_to_path, yaw_to_quaternion)
from pkblc_ros.ros.params import ParamsBinding
from pkblc_ros.topics import TRACKING_FIELDS


@pytest.mark.parametrize('yaw', [0.0, 0.3, -2.9, math.pi, 7.0])
def test_yaw_quaternion_round_trip(yaw: float) -> None:
    q = yaw_to_quaternion(yaw)
    assert abs(math.remainder(quaternion_to_yaw(*q) - yaw, 2 * math.pi)) < 1e-12
    scaled = [3.0 * c for c in q]   # yaw does not depend on the scale
    assert abs(math.remainder(quaternion_to_yaw(*scaled) - yaw, 2 * math.pi)) < 1e-12


@pytest.mark.parametrize('start_ns', [0, 1_797_000_000_123_456_789])
@pytest.mark.parametrize('name', ['figure_eight', 'circle', 'sine'])
def test_path_message_spline_reproduces_the_analytic_reference(name: str, start_ns: int) -> None:
    traj = make_trajectory(name)
    msg = trajectory_to_path(traj, start_ns=start_ns, spacing=0.02, frame_id='odom')
    assert len(msg.poses) == int(round(traj.span / 0.02)) + 1
    path, origin = path_to_timed_path(msg)
    assert origin == start_ns
    sampler = path.sampler
    t = np.linspace(0.0, traj.t_end - 0.02, 997)   # the control steps' range
    exact = traj.sample(t)
    for i in range(0, len(t), 7):
        s = sampler.sample(float(t[i]))
        for field, tol in (('x', 1e-9), ('y', 1e-9), ('theta', 1e-7), ('v', 1e-7),
                           ('omega', 1e-5)):
            assert abs(getattr(s, field) - float(np.asarray(getattr(exact, field))[i])) < tol
    # the fast sampler is the core spline, to rounding
    core = path.sample(t[::50])
    for j, ti in enumerate(t[::50]):
        assert abs(sampler.sample(float(ti)).omega - float(core.omega[j])) < 1e-12


def test_path_with_non_increasing_stamps_is_a_config_error() -> None:
    msg = trajectory_to_path(make_trajectory('line'), start_ns=0, spacing=0.5, frame_id='odom')
    msg.poses[3].header.stamp = msg.poses[2].header.stamp
    with pytest.raises(ConfigError, match='strictly increasing'):
        path_to_timed_path(msg)


def test_odometry_pose_rejects_nan_and_zero_quaternion() -> None:
    msg = Odometry()
    set_quaternion(msg.pose.pose.orientation, 0.4)
    msg.pose.pose.position.x = 1.0
    assert odometry_pose(msg) == pytest.approx((1.0, 0.0, 0.4))
    msg.pose.pose.position.y = float('nan')
    assert odometry_pose(msg) is None
    msg.pose.pose.position.y = 0.0
    msg.pose.pose.orientation.z = 0.0
    msg.pose.pose.orientation.w = 0.0
    assert odometry_pose(msg) is None


def test_tracking_message_is_self_describing() -> None:
    msg = tracking_message()
    assert msg.layout.dim[0].label == ','.join(TRACKING_FIELDS)
    msg.data = [float(i) for i in range(len(TRACKING_FIELDS))]
    fields = tracking_fields(msg)
    assert list(fields) == list(TRACKING_FIELDS)
    assert fields['V'] == float(TRACKING_FIELDS.index('V'))


def test_params_binding_declares_validates_and_applies(probe: Any) -> None:
    node = probe.node
    changes: list[tuple[Any, Any]] = []
    binding = ParamsBinding(node, PkblcParams, on_change=lambda a, b: changes.append((a, b)))
    desc = node.describe_parameter('pkblc.k_y')
    assert 'lateral gain' in desc.description and '1/m^2' in desc.description
    assert desc.additional_constraints == '> 0.0'
    default = PkblcParams().k_y
    assert node.get_parameter('pkblc.k_y').value == default
    bad = node.set_parameters([Parameter('pkblc.k_y', value=-1.0)])[0]
    assert isinstance(bad, SetParametersResult) and not bad.successful
    assert bad.reason == 'pkblc.k_y with value -1.0 must be greater than 0.0'
    assert binding.value.k_y == default and not changes
    good = node.set_parameters([Parameter('pkblc.k_y', value=30.0)])[0]
    assert good.successful
    assert binding.value.k_y == 30.0
    assert changes and changes[-1][1].k_y == 30.0
    wrong_type = node.set_parameters([Parameter('pkblc.k_y', value='fast')])[0]
    assert not wrong_type.successful


def test_params_binding_start_up_violation_is_a_config_error(probe: Any) -> None:
    node = Node('bad_overrides', context=probe.context,
                parameter_overrides=[Parameter('pkblc.k_theta0', value=-2.0),
                                     Parameter('pkblc.k_y', value='fast')])
    try:
        with pytest.raises(ConfigError, match="pkblc.k_y must be of type float .*'fast'"):
            ParamsBinding(node, PkblcParams)
    finally:
        node.destroy_node()
    node = Node('bad_values', context=probe.context,
                parameter_overrides=[Parameter('pkblc.k_theta0', value=-2.0)])
    try:
        with pytest.raises(ConfigError, match='pkblc.k_theta0 with value -2.0'):
            ParamsBinding(node, PkblcParams)
    finally:
        node.destroy_node()
    node = Node('bool_for_float', context=probe.context,
                parameter_overrides=[Parameter('pkblc.k_y', value=True)])
    try:
        with pytest.raises(ConfigError, match='pkblc.k_y must be of type float'):
            ParamsBinding(node, PkblcParams)
    finally:
        node.destroy_node()


def test_integers_are_taken_for_floats_at_start_up_and_at_run_time(probe: Any) -> None:
    """`-p rate_hz:=500`, `ros2 param set ... pkblc.k_y 30`: coerced, then validated; the
    parameter stays a double; other wrong types are refused with rclpy's reason."""
    node = Node('int_overrides', context=probe.context,
                parameter_overrides=[Parameter('pkblc.k_y', value=30),
                                     Parameter('robot.v_max', value=2)])
    try:
        gains = ParamsBinding(node, PkblcParams)
        robot = ParamsBinding(node, RobotParams, prefix='robot',
                              read_only=('wheel_radius',))   # two bindings: one pre-set hook
        assert gains.value.k_y == 30.0 and isinstance(gains.value.k_y, float)
        assert robot.value.v_max == 2.0
        got = node.get_parameter('pkblc.k_y')
        assert got.type_ == Parameter.Type.DOUBLE and got.value == 30.0
        assert node.describe_parameter('pkblc.k_y').type == Parameter.Type.DOUBLE.value
        res = node.set_parameters([Parameter('pkblc.k_y', value=40),
                                   Parameter('robot.v_max', value=3)])
        assert all(r.successful for r in res), res
        assert gains.value.k_y == 40.0 and robot.value.v_max == 3.0
        assert node.get_parameter('pkblc.k_y').type_ == Parameter.Type.DOUBLE
        atomic = node.set_parameters_atomically([Parameter('pkblc.k_x0', value=2),
                                                 Parameter('robot.omega_max', value=4)])
        assert atomic.successful and gains.value.k_x0 == 2.0 and robot.value.omega_max == 4.0
        neg = node.set_parameters([Parameter('pkblc.k_y', value=-3)])[0]
        assert not neg.successful and neg.reason == ('pkblc.k_y with value -3.0 must be greater '
                                                     'than 0.0')
        for value in ('30', True, [1.0, 2.0]):
            bad = node.set_parameters([Parameter('pkblc.k_y', value=value)])[0]
            assert not bad.successful and 'Wrong parameter type' in bad.reason, bad
        assert gains.value.k_y == 40.0
    finally:
        node.destroy_node()
    node = Node('int_read_only', context=probe.context,
                parameter_overrides=[Parameter('robot.wheel_radius', value=1)])
    try:   # a read-only float given as an integer at start-up
        robot = ParamsBinding(node, RobotParams, prefix='robot', read_only=('wheel_radius',))
        assert robot.value.wheel_radius == 1.0
        assert node.get_parameter('robot.wheel_radius').type_ == Parameter.Type.DOUBLE
    finally:
        node.destroy_node()
