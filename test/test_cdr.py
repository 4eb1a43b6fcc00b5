"""The wire-format readers (pkblc_ros.cdr) agree with rosbags' and rclpy's deserialisers, and the
scalar and vectorised views of the layout table agree with each other."""
from __future__ import annotations

import math

from geometry_msgs.msg import PoseStamped, Twist, TwistStamped
from hypothesis import given, settings, strategies as st
from nav_msgs.msg import Odometry, Path
import numpy as np
import pytest
from rclpy.serialization import serialize_message

from pkblc_ros import cdr
from pkblc_ros.offline.synthetic import Serializer

SER = Serializer()
frame = st.text(alphabet='abcdefghijklmnopqrstuvwxyz_/', max_size=13)
finite = st.floats(-1e6, 1e6, allow_nan=False)
sec_st = st.integers(0, 2**31 - 1)
nsec_st = st.integers(0, 999_999_999)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(frame, frame, finite, finite, st.floats(-3.1, 3.1), sec_st, nsec_st),
                min_size=1, max_size=6))
def test_odometry_fields_match_rosbags(rows: list) -> None:
    store = SER.store
    msgs = []
    for fr, child, x, y, yaw, sec, nsec in rows:
        m = SER.Odometry(
            header=SER.Header(stamp=SER.Time(sec=sec, nanosec=nsec), frame_id=fr),
            child_frame_id=child,
            pose=SER.PoseWithCovariance(
                pose=SER.Pose(position=SER.Point(x=x, y=y, z=0.0), orientation=SER.quat(yaw)),
                covariance=np.arange(36.0)),
            twist=SER.TwistWithCovariance(
                twist=SER.Twist(linear=SER.Vector3(x=x, y=0.0, z=0.0),
                                angular=SER.Vector3(x=0.0, y=0.0, z=y)),
                covariance=np.zeros(36)))
        msgs.append(bytes(store.serialize_cdr(m, 'nav_msgs/msg/Odometry')))
    out = cdr.odometry(msgs)
    for i, (fr, _, x, y, yaw, sec, nsec) in enumerate(rows):
        d = store.deserialize_cdr(msgs[i], 'nav_msgs/msg/Odometry')
        assert out['x'][i] == d.pose.pose.position.x and out['y'][i] == d.pose.pose.position.y
        assert out['stamp_ns'][i] == sec * 1_000_000_000 + nsec
        assert math.isclose(out['theta'][i], yaw, abs_tol=1e-12)
        assert out['v'][i] == x and out['omega'][i] == y
        # the scalar view of the same layout reads the same fields
        stamp, frame_id, pose = cdr.odometry_from_cdr(msgs[i])
        q = d.pose.pose.orientation
        assert (stamp, frame_id) == (out['stamp_ns'][i], fr)
        assert pose == (x, y, 0.0, q.x, q.y, q.z, q.w)


def test_odometry_scalar_reader_matches_rclpy() -> None:
    rng = np.random.default_rng(3)
    for i in range(100):
        msg = Odometry()
        msg.header.frame_id = 'o' * int(rng.integers(0, 14))
        msg.child_frame_id = 'b' * int(rng.integers(0, 14))
        msg.header.stamp.sec = int(rng.integers(0, 2**31 - 1))
        msg.header.stamp.nanosec = int(rng.integers(0, 10**9))
        vals = [float(v) for v in rng.uniform(-1e3, 1e3, 7)]
        p = msg.pose.pose
        p.position.x, p.position.y, p.position.z = vals[:3]
        p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w = vals[3:]
        raw = serialize_message(msg)
        stamp = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
        assert cdr.odometry_from_cdr(raw) == (stamp, msg.header.frame_id, tuple(vals)), i
        assert cdr.odometry([raw])['stamp_ns'][0] == stamp
    assert cdr.odometry_from_cdr(b'\x00\x00\x00\x00' + bytes(200)) is None   # big-endian
    short = serialize_message(Odometry())[:-8]
    assert cdr.odometry_from_cdr(short) is None
    with pytest.raises(ValueError, match='shorter'):
        cdr.odometry([short])


def test_twist_readers_match_rclpy() -> None:
    rng = np.random.default_rng(4)
    for i in range(100):
        stamped = TwistStamped()
        stamped.header.frame_id = 'b' * int(rng.integers(0, 14))   # every padding length
        stamped.header.stamp.sec = int(rng.integers(0, 2**31 - 1))
        stamped.header.stamp.nanosec = int(rng.integers(0, 10**9))
        vals = [float(v) for v in rng.uniform(-1e3, 1e3, 6)]
        t = stamped.twist
        t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z = vals
        stamp = stamped.header.stamp.sec * 1_000_000_000 + stamped.header.stamp.nanosec
        raw_s, raw = serialize_message(stamped), serialize_message(t)
        assert cdr.twist_from_cdr(raw_s, True) == (vals[0], vals[5], stamp), i
        assert cdr.twist_from_cdr(raw, False) == (vals[0], vals[5], None), i
        many = cdr.twist_stamped([raw_s, raw_s])
        assert many['stamp_ns'].tolist() == [stamp, stamp]
        assert many['v'].tolist() == [vals[0]] * 2 and many['omega'].tolist() == [vals[5]] * 2
        assert cdr.twist([raw])['v'][0] == vals[0] and cdr.twist([raw])['omega'][0] == vals[5]
    assert cdr.twist_from_cdr(serialize_message(TwistStamped())[:20], True) is None
    assert cdr.twist_from_cdr(serialize_message(Twist())[:40], False) is None
    assert cdr.twist_from_cdr(b'\x00\x00\x00\x00' + bytes(60), False) is None   # big-endian
    with pytest.raises(ValueError, match='little-endian'):
        cdr.twist([b'\x00\x00\x00\x00' + bytes(60)])


def test_clock_layout_reads_the_stamp() -> None:
    out = cdr.columns(cdr.CLOCK, [SER.clock(5), SER.clock(3 * 10**9 + 7)])
    assert out['stamp_ns'].tolist() == [5, 3 * 10**9 + 7]
    assert cdr.scan(cdr.CLOCK, SER.clock(42))[0] == 42


@settings(max_examples=40, deadline=None)
@given(st.text(max_size=40), st.lists(finite, min_size=1, max_size=14))
def test_float64_multi_array_matches_rosbags(label: str, values: list) -> None:
    raw = SER.multi_array(values, label)
    got = cdr.float64_multi_array([raw, raw], len(values))
    np.testing.assert_array_equal(got[1], SER.store.deserialize_cdr(
        raw, 'std_msgs/msg/Float64MultiArray').data)


def _yaw(q: object) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y),
                      q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z)


@settings(max_examples=40, deadline=None)
@given(frame, st.booleans(),
       st.lists(st.tuples(frame, sec_st, nsec_st, finite, finite, st.floats(-3.1, 3.1)),
                min_size=0, max_size=8))
def test_path_matches_rosbags(frame_id: str, uniform: bool, poses: list) -> None:
    """Equal pose frame ids (the spaced, vectorised offsets) and mixed ones (the walk)."""
    if uniform:
        poses = [(frame_id, *p[1:]) for p in poses]
    stamped = [SER.PoseStamped(
        header=SER.Header(stamp=SER.Time(sec=s, nanosec=ns), frame_id=fr),
        pose=SER.Pose(position=SER.Point(x=x, y=y, z=0.5), orientation=SER.quat(yaw)))
        for fr, s, ns, x, y, yaw in poses]
    msg = SER.Path(header=SER.Header(stamp=SER.Time(sec=1, nanosec=2), frame_id=frame_id),
                   poses=stamped)
    raw = bytes(SER.store.serialize_cdr(msg, 'nav_msgs/msg/Path'))
    got = cdr.path(raw)
    assert (got.stamp_ns, got.frame_id) == (1_000_000_002, frame_id)
    assert got.pose_stamp_ns.tolist() == [s * 1_000_000_000 + ns for _, s, ns, *_ in poses]
    assert got.x.tolist() == [p[3] for p in poses] and got.y.tolist() == [p[4] for p in poses]
    d = SER.store.deserialize_cdr(raw, 'nav_msgs/msg/Path')
    assert got.position.tolist() == [[p.pose.position.x, p.pose.position.y, p.pose.position.z]
                                     for p in d.poses]
    o = [p.pose.orientation for p in d.poses]
    assert got.orientation.tolist() == [[q.x, q.y, q.z, q.w] for q in o]
    np.testing.assert_allclose(got.yaw, [_yaw(q) for q in o], rtol=0, atol=1e-15)
    assert got.pose_frame_ids == tuple(dict.fromkeys(p[0] for p in poses))
    if poses:
        with pytest.raises(ValueError):
            cdr.path(raw[:-8])


def test_path_matches_rclpy() -> None:
    msg = Path()
    msg.header.frame_id = 'map'
    msg.header.stamp.sec = 12
    for i in range(300):
        ps = PoseStamped()
        ps.header.frame_id = 'map' if i % 100 else 'odom'
        ps.header.stamp.sec, ps.header.stamp.nanosec = 12 + i // 50, (i % 50) * 20_000_000
        ps.pose.position.x, ps.pose.position.y = 0.1 * i, -0.05 * i
        ps.pose.orientation.z, ps.pose.orientation.w = math.sin(0.01 * i), math.cos(0.01 * i)
        msg.poses.append(ps)
    got = cdr.path(serialize_message(msg))
    assert got.frame_id == 'map' and got.stamp_ns == 12 * 1_000_000_000
    assert got.pose_frame_ids == ('odom', 'map')
    assert got.pose_stamp_ns.tolist() == [p.header.stamp.sec * 1_000_000_000
                                          + p.header.stamp.nanosec for p in msg.poses]
    assert got.x.tolist() == [p.pose.position.x for p in msg.poses]
    np.testing.assert_allclose(got.yaw, [_yaw(p.pose.orientation) for p in msg.poses], rtol=0,
                               atol=1e-15)
    with pytest.raises(ValueError, match='little-endian'):
        cdr.path(b'\x00\x00\x00\x00' + bytes(40))
