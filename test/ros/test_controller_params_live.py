"""Integers for floats, and every writable parameter of the controller changed while it runs and
warns (real DDS): each set is accepted, applied, and the node stays up."""
from __future__ import annotations

import math
import signal
import threading
import time
from typing import Any

from nav_msgs.msg import Odometry, Path
from rcl_interfaces.msg import Parameter as ParameterMsg, ParameterType, ParameterValue
from rcl_interfaces.srv import DescribeParameters, GetParameters, ListParameters, SetParameters
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from ros_helpers import wait_for  # noqa: I100 (test-local module)

from pkblc_ros.core.trajectories import make_trajectory
from pkblc_ros.ros.conversions import ns_to_time, set_quaternion, trajectory_to_path

CONTROLLER = 'pkblc_ros.ros.controller_node'
# integers where floats are declared, as people type them; the path comes as a planner sends its
# plan (volatile, sent again every second), taken with path_durability:=volatile (docs/ros.md)
PARAMS = {'law': 'pkblc', 'rate_hz': 50, 'pkblc.k_y': 30, 'robot.v_max': 1, 'warn_period': 5,
          'path_durability': 'volatile'}


def _call(probe: Any, srv_type: Any, name: str, request: Any) -> Any:
    cli = probe.node.create_client(srv_type, name)
    assert cli.wait_for_service(timeout_sec=20.0), name
    fut = cli.call_async(request)
    assert wait_for(fut.done, 10.0), name
    probe.node.destroy_client(cli)
    return fut.result()


def _set(probe: Any, name: str, value: Any) -> Any:
    msg = Parameter(name, value=value).to_parameter_msg()
    return _call(probe, SetParameters, '/controller/set_parameters',
                 SetParameters.Request(parameters=[msg])).results[0]


def _set_int(probe: Any, name: str, value: int) -> Any:
    msg = ParameterMsg(name=name, value=ParameterValue(type=ParameterType.PARAMETER_INTEGER,
                                                       integer_value=value))
    return _call(probe, SetParameters, '/controller/set_parameters',
                 SetParameters.Request(parameters=[msg])).results[0]


def _get(probe: Any, name: str) -> Any:
    res = _call(probe, GetParameters, '/controller/get_parameters',
                GetParameters.Request(names=[name]))
    return Parameter.from_parameter_msg(ParameterMsg(name=name, value=res.values[0]))


def _new_value(desc: Any, value: Any) -> Any:
    """A valid different value for a writable parameter (from its type and rule)."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, int):
        return value + 1
    if isinstance(value, float):
        new = value * 1.25 if value > 0.0 else 0.5
        if desc.floating_point_range:
            new = min(new, desc.floating_point_range[0].to_value)
        return new
    if isinstance(value, str):
        rule = desc.additional_constraints
        if 'one of' in rule:
            choices = [c.strip().strip("'") for c in rule.split('one of', 1)[1].split(',')]
            return next(c for c in choices if c != value)
        return value + '_x'
    raise AssertionError(f'{desc.name}: no new value for {value!r}')


def test_integers_start_the_node_and_every_writable_parameter_changes_live(
        probe: Any, start_node: Any) -> None:
    node = probe.node
    traj = make_trajectory('line', {'duration': 60.0})
    plan_qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.VOLATILE)
    path_pub = node.create_publisher(Path, 'reference/path', plan_qos)
    odom_pub = node.create_publisher(Odometry, 'odom', QoSProfile(
        depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
    start_ns = node.get_clock().now().nanoseconds
    plan = trajectory_to_path(traj, start_ns=start_ns, spacing=0.05, frame_id='odom')
    stop = threading.Event()

    def robot() -> None:   # every other odometry message is NaN: a warning per message
        msg = Odometry()
        msg.header.frame_id = 'odom'
        k = 0
        while not stop.is_set():
            now = node.get_clock().now().nanoseconds
            s = traj.sample(max((now - start_ns) * 1e-9, 0.0))
            ns_to_time(now, msg.header.stamp)
            msg.pose.pose.position.x = float(s.x) if k % 2 else math.nan
            msg.pose.pose.position.y = float(s.y)
            set_quaternion(msg.pose.pose.orientation, float(s.theta))
            odom_pub.publish(msg)
            if k % 50 == 0:
                path_pub.publish(plan)
            k += 1
            time.sleep(0.02)

    thread = threading.Thread(target=robot, daemon=True)
    thread.start()
    try:
        ctl = start_node(CONTROLLER, PARAMS)
        assert ctl.wait_log('ready: law pkblc'), ctl.text()
        assert _get(probe, 'pkblc.k_y').value == 30.0
        assert _get(probe, 'rate_hz').type_ == Parameter.Type.DOUBLE
        assert ctl.wait_log('odometry rejected', timeout=10.0), ctl.text()
        assert ctl.wait_log('reference: ', timeout=10.0), ctl.text()   # the volatile plan came
        # integers at run time, for a gain and for warn_period (then a warning must follow)
        assert _set_int(probe, 'pkblc.k_y', 31).successful
        assert _get(probe, 'pkblc.k_y').value == 31.0
        assert _set_int(probe, 'warn_period', 1).successful
        bad = _set(probe, 'pkblc.k_y', 'fast')
        assert not bad.successful and 'type' in bad.reason.lower(), bad.reason
        names = _call(probe, ListParameters, '/controller/list_parameters',
                      ListParameters.Request()).result.names
        descs = _call(probe, DescribeParameters, '/controller/describe_parameters',
                      DescribeParameters.Request(names=list(names))).descriptors
        writable = [d for d in descs if not d.read_only and not d.name.startswith(
            ('qos_overrides.', 'use_sim_time', 'start_type_description_service'))]
        assert {'warn_period', 'odom_timeout', 'pkblc.k_y', 'robot.v_max'} <= {
            d.name for d in writable}
        changed = {}
        for desc in writable:
            old = _get(probe, desc.name).value
            new = _new_value(desc, old)
            res = _set(probe, desc.name, new)
            assert res.successful, (desc.name, new, res.reason)
            assert _get(probe, desc.name).value == new, desc.name
            changed[desc.name] = new
        assert changed['warn_period'] == 1.25
        n_before = ctl.text().count('odometry rejected')
        assert _set(probe, 'warn_period', 0.1).successful
        assert wait_for(lambda: ctl.text().count('odometry rejected') >= n_before + 3, 5.0), \
            ctl.text()[-2000:]
        assert ctl.proc.poll() is None, ctl.text()
        assert _get(probe, 'warn_period').value == 0.1
        assert ctl.stop(signal.SIGINT) == 0, ctl.text()
        assert 'Traceback' not in ctl.text(), ctl.text()
    finally:
        stop.set()
        thread.join(timeout=2.0)
