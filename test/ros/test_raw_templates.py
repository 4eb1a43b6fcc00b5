"""Pre-serialized messages (ros.raw): the patched bytes are the message rclpy would send."""
from __future__ import annotations

import array
import math

from geometry_msgs.msg import Twist, TwistStamped
from hypothesis import given, settings, strategies as st
from nav_msgs.msg import Odometry
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from std_msgs.msg import Float64MultiArray

from pkblc_ros.ros.conversions import ns_to_time, tracking_message
from pkblc_ros.ros.kinematic_sim_node import ODOM_FIELDS
from pkblc_ros.ros.raw import RawTemplate, RawTemplateError, try_template
from pkblc_ros.topics import TRACKING_FIELDS

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
stamps = st.integers(min_value=0, max_value=2 ** 31 * 1_000_000_000 - 1)


def _odometry() -> Odometry:
    msg = Odometry()
    msg.header.frame_id = 'odom'
    msg.child_frame_id = 'robot1/base_link'
    msg.pose.covariance = [0.001 * i for i in range(36)]
    msg.twist.covariance = [-0.5] * 36
    return msg


def _set(msg: object, path: str, value: float) -> None:
    *parents, name = path.split('.')
    for part in parents:
        msg = getattr(msg, part)
    setattr(msg, name, value)


@settings(max_examples=60, deadline=None)
@given(st.lists(finite, min_size=6, max_size=6), stamps)
def test_odometry_template_equals_the_message(values: list[float], stamp_ns: int) -> None:
    template = RawTemplate(_odometry(), ODOM_FIELDS, ('header.stamp',))
    expected = _odometry()
    for path, v in zip(ODOM_FIELDS, values):
        _set(expected, path, v)
    ns_to_time(stamp_ns, expected.header.stamp)
    got = deserialize_message(template.bytes(values, (stamp_ns,)), Odometry)
    assert got == expected
    # and it is the size rclpy serializes (only padding bytes may differ)
    assert len(template.bytes(values, (stamp_ns,))) == len(serialize_message(expected))


@settings(max_examples=40, deadline=None)
@given(finite, finite, stamps)
def test_twist_templates_equal_the_messages(v: float, w: float, stamp_ns: int) -> None:
    stamped = TwistStamped()
    stamped.header.frame_id = 'base_link'
    t = RawTemplate(stamped, ('twist.linear.x', 'twist.angular.z'), ('header.stamp',))
    got = deserialize_message(t.bytes((v, w), (stamp_ns,)), TwistStamped)
    assert (got.twist.linear.x, got.twist.angular.z) == (v, w)
    assert got.header.stamp.sec * 1_000_000_000 + got.header.stamp.nanosec == stamp_ns
    assert got.header.frame_id == 'base_link'
    assert (got.twist.linear.y, got.twist.linear.z, got.twist.angular.x) == (0.0, 0.0, 0.0)
    plain = RawTemplate(Twist(), ('linear.x', 'angular.z'))
    got2 = deserialize_message(plain.bytes((v, w)), Twist)
    assert (got2.linear.x, got2.angular.z) == (v, w)


def test_tracking_template_keeps_the_layout_and_writes_every_value() -> None:
    msg = tracking_message()
    msg.data = array.array('d', [0.0] * len(TRACKING_FIELDS))
    t = RawTemplate(msg, [f'data[{i}]' for i in range(len(TRACKING_FIELDS))])
    values = [float(i) - 3.5 for i in range(len(TRACKING_FIELDS))]
    values[2] = math.nan
    got = deserialize_message(t.bytes(values), Float64MultiArray)
    assert got.layout == msg.layout
    assert [v for i, v in enumerate(got.data) if i != 2] == \
        [v for i, v in enumerate(values) if i != 2]
    assert math.isnan(got.data[2])


@settings(max_examples=40, deadline=None)
@given(finite, finite)
def test_wheel_speeds_template_equals_the_message(left: float, right: float) -> None:
    msg = Float64MultiArray()
    msg.data = [0.0, 0.0]   # as the controller builds it
    t = RawTemplate(msg, ('data[0]', 'data[1]'))
    expected = Float64MultiArray()
    expected.data = [left, right]
    got = deserialize_message(t.bytes((left, right)), Float64MultiArray)
    assert got == expected
    assert len(t.bytes((left, right))) == len(serialize_message(expected))


def test_a_template_is_reused_without_leaking_earlier_values() -> None:
    t = RawTemplate(Twist(), ('linear.x', 'angular.z'))
    t.bytes((1.0, 2.0))
    got = deserialize_message(t.bytes((-1.0, 0.25)), Twist)
    assert (got.linear.x, got.angular.z) == (-1.0, 0.25)


def test_bad_templates_are_refused() -> None:
    with pytest.raises(RawTemplateError, match='holds 0 values'):
        RawTemplate(Float64MultiArray(), ('data[0]',))
    with pytest.raises(RawTemplateError, match='not name'):
        RawTemplate(Twist(), ('linear.x[',))
    assert try_template(Float64MultiArray(), ('data[3]',)) is None
    t = RawTemplate(TwistStamped(), ('twist.linear.x',), ('header.stamp',))
    with pytest.raises(RawTemplateError, match='negative'):
        t.bytes((0.0,), (-1,))
