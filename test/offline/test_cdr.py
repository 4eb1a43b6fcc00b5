"""The vectorised CDR field readers agree with rosbags' full deserialiser."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings, strategies as st

from pkblc_ros.offline import cdr
from pkblc_ros.offline.synthetic import Serializer

SER = Serializer()
frame = st.text(alphabet='abcdefghijklmnopqrstuvwxyz_/', max_size=13)
finite = st.floats(-1e6, 1e6, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(frame, frame, finite, finite, st.floats(-3.1, 3.1),
                          st.integers(0, 2**31 - 1), st.integers(0, 999_999_999)),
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
    for i, (_, _, x, y, yaw, sec, nsec) in enumerate(rows):
        d = store.deserialize_cdr(msgs[i], 'nav_msgs/msg/Odometry')
        assert out['x'][i] == d.pose.pose.position.x and out['y'][i] == d.pose.pose.position.y
        assert out['stamp_ns'][i] == sec * 1_000_000_000 + nsec
        assert math.isclose(out['theta'][i], yaw, abs_tol=1e-12)
        assert out['v'][i] == x and out['omega'][i] == y


@settings(max_examples=40, deadline=None)
@given(st.text(max_size=40), st.lists(finite, min_size=1, max_size=14))
def test_float64_multi_array_matches_rosbags(label: str, values: list) -> None:
    raw = SER.multi_array(values, label)
    got = cdr.float64_multi_array([raw, raw], len(values))
    np.testing.assert_array_equal(got[1], SER.store.deserialize_cdr(
        raw, 'std_msgs/msg/Float64MultiArray').data)


def test_twist_reads_linear_x_and_angular_z() -> None:
    out = cdr.twist([SER.twist(0.25, -1.5), SER.twist(-0.1, 0.5)])
    np.testing.assert_array_equal(out['v'], [0.25, -0.1])
    np.testing.assert_array_equal(out['omega'], [-1.5, 0.5])


@settings(max_examples=30, deadline=None)
@given(frame, st.lists(st.tuples(frame, st.integers(0, 2**31 - 1), st.integers(0, 999_999_999),
                                 finite, finite), min_size=0, max_size=8))
def test_path_poses_match_rosbags(frame_id: str, poses: list) -> None:
    stamped = [SER.PoseStamped(
        header=SER.Header(stamp=SER.Time(sec=s, nanosec=ns), frame_id=fr),
        pose=SER.Pose(position=SER.Point(x=x, y=y, z=0.5), orientation=SER.quat(0.3)))
        for fr, s, ns, x, y in poses]
    msg = SER.Path(header=SER.Header(stamp=SER.Time(sec=1, nanosec=2), frame_id=frame_id),
                   poses=stamped)
    raw = bytes(SER.store.serialize_cdr(msg, 'nav_msgs/msg/Path'))
    got = cdr.path(raw)
    assert got['stamp_ns'].tolist() == [s * 1_000_000_000 + ns for _, s, ns, _, _ in poses]
    assert got['x'].tolist() == [p[3] for p in poses]
    assert got['y'].tolist() == [p[4] for p in poses]
