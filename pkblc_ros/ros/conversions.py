"""Message <-> array conversions at the ROS boundary (integer nanoseconds appear only here).

* yaw <-> quaternion (planar: rotation about z),
* nav_msgs/Odometry -> pose ``[x, y, yaw]`` with a validity check,
* a core trajectory -> nav_msgs/Path with every pose stamped with the time the robot should be
  there, and a nav_msgs/Path -> core :class:`TimedPath` (times relative to the first pose's stamp),
* the controller's ``~/tracking`` std_msgs/Float64MultiArray in the layout of
  :data:`pkblc_ros.topics.TRACKING_FIELDS`.

Every float message field is assigned a Python ``float`` (``ROS_PYTHON_CHECK_FIELDS=1``).
"""
from __future__ import annotations

import math
from collections.abc import Sequence

from builtin_interfaces.msg import Time
from geometry_msgs.msg import PoseStamped, Quaternion
from nav_msgs.msg import Odometry, Path
import numpy as np
from std_msgs.msg import Float64MultiArray, MultiArrayDimension

from pkblc_ros.cdr import NS_PER_S
from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.trajectories import TimedPath, Trajectory
from pkblc_ros.errors import ConfigError
from pkblc_ros.topics import TRACKING_FIELDS


def yaw_to_quaternion(yaw: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation by ``yaw`` about z."""
    h = 0.5 * float(yaw)
    return 0.0, 0.0, math.sin(h), math.cos(h)


def quaternion_to_yaw(x: float, y: float, z: float, w: float) -> float:
    """Yaw (rotation about z) of a quaternion, in [-pi, pi], whatever the quaternion's scale."""
    return math.atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z)


def set_quaternion(q: Quaternion, yaw: float) -> None:
    """Write a yaw into a geometry_msgs/Quaternion in place."""
    h = 0.5 * float(yaw)
    q.x = 0.0
    q.y = 0.0
    q.z = math.sin(h)
    q.w = math.cos(h)


def ns_to_time(ns: int, msg: Time | None = None) -> Time:
    """Integer nanoseconds -> builtin_interfaces/Time (negative times are not representable)."""
    ns = int(ns)
    if ns < 0:
        raise ConfigError(f'a ROS time cannot be negative, got {ns} ns')
    out = msg if msg is not None else Time()
    out.sec, out.nanosec = divmod(ns, NS_PER_S)
    return out


def time_to_ns(stamp: Time) -> int:
    """builtin_interfaces/Time -> integer nanoseconds."""
    return int(stamp.sec) * NS_PER_S + int(stamp.nanosec)


def seconds_to_ns(t: float) -> int:
    """Float seconds -> integer nanoseconds (rounded to the nearest)."""
    return int(round(float(t) * NS_PER_S))


def odometry_pose(msg: Odometry) -> tuple[float, float, float] | None:
    """``(x, y, yaw)`` of an Odometry message, or None when it is non-finite or degenerate.

    Degenerate: a quaternion of norm below 1e-3 (no orientation), or far from planar is not
    rejected (its yaw is used), since a real robot's odometry may carry small roll and pitch.
    """
    p = msg.pose.pose.position
    q = msg.pose.pose.orientation
    vals = (p.x, p.y, q.x, q.y, q.z, q.w)
    if not all(math.isfinite(v) for v in vals):
        return None
    n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w
    if n2 < 1e-6:
        return None
    return float(p.x), float(p.y), quaternion_to_yaw(q.x, q.y, q.z, q.w)


def pose_covariance_6x6(diag_xy_theta: Sequence[float] | FloatArray) -> list[float]:
    """Row-major 6x6 covariance (x, y, z, roll, pitch, yaw) from the planar diagonal.

    z, roll and pitch are fixed for a planar robot: their variance is reported as 0.
    """
    cov = [0.0] * 36
    cov[0] = float(diag_xy_theta[0])
    cov[7] = float(diag_xy_theta[1])
    cov[35] = float(diag_xy_theta[2])
    return cov


def trajectory_to_path(trajectory: Trajectory, *, start_ns: int, spacing: float,
                       frame_id: str) -> Path:
    """A nav_msgs/Path of ``trajectory`` sampled every ``spacing`` seconds (end included).

    Pose i is stamped ``start_ns + (t_i - t_start)`` with ``t_i = t_start + i spacing`` (computed,
    not accumulated) and oriented along the reference heading theta_d; the header is stamped with
    the start time.
    """
    if not spacing > 0.0:
        raise ConfigError(f'path spacing must be > 0, got {spacing!r}')
    n = int(round(trajectory.span / spacing))
    t = trajectory.t_start + np.arange(n + 1, dtype=np.float64) * spacing
    if t[-1] < trajectory.t_end - 1e-12:
        t = np.append(t, trajectory.t_end)
    t[-1] = min(t[-1], trajectory.t_end)
    sample = trajectory.sample(t)
    return waypoints_to_path(t - trajectory.t_start, np.asarray(sample.x), np.asarray(sample.y),
                             np.asarray(sample.theta), start_ns=start_ns, frame_id=frame_id)


def waypoints_to_path(t: FloatArray, x: FloatArray, y: FloatArray, yaw: FloatArray, *,
                      start_ns: int, frame_id: str) -> Path:
    """A nav_msgs/Path of timed waypoints; ``t`` in seconds relative to ``start_ns``."""
    msg = Path()
    msg.header.frame_id = frame_id
    ns_to_time(start_ns, msg.header.stamp)
    poses = []
    for ti, xi, yi, th in zip(t.tolist(), x.tolist(), y.tolist(), yaw.tolist()):
        ps = PoseStamped()
        ps.header.frame_id = frame_id
        ns_to_time(start_ns + seconds_to_ns(ti), ps.header.stamp)
        ps.pose.position.x = float(xi)
        ps.pose.position.y = float(yi)
        set_quaternion(ps.pose.orientation, th)
        poses.append(ps)
    msg.poses = poses
    return msg


def path_to_timed_path(msg: Path) -> tuple[TimedPath, int]:
    """A core :class:`TimedPath` from a stamped nav_msgs/Path, and its origin in nanoseconds.

    The spline's time is relative to the first pose's stamp (``origin_ns``), computed in integer
    nanoseconds so that absolute wall-clock stamps lose no precision: evaluate at
    ``(stamp_ns - origin_ns) * 1e-9``.

    Raises
    ------
    ConfigError
        Fewer than two poses, non-increasing stamps or non-finite positions.
    """
    if len(msg.poses) < 2:
        raise ConfigError(f'reference path needs at least 2 poses, got {len(msg.poses)}')
    ns = np.array([time_to_ns(p.header.stamp) for p in msg.poses], dtype=np.int64)
    origin = int(ns[0])
    t = (ns - origin).astype(np.float64) * 1e-9
    x = np.array([p.pose.position.x for p in msg.poses], dtype=np.float64)
    y = np.array([p.pose.position.y for p in msg.poses], dtype=np.float64)
    return TimedPath(t, x, y), origin


def tracking_message() -> Float64MultiArray:
    """An empty ``~/tracking`` message with its self-describing layout."""
    msg = Float64MultiArray()
    dim = MultiArrayDimension()
    dim.label = ','.join(TRACKING_FIELDS)
    dim.size = len(TRACKING_FIELDS)
    dim.stride = len(TRACKING_FIELDS)
    msg.layout.dim = [dim]
    msg.layout.data_offset = 0
    return msg


def tracking_fields(msg: Float64MultiArray) -> dict[str, float]:
    """A ``~/tracking`` message as a dict keyed by the labels it carries."""
    if not msg.layout.dim:
        raise ConfigError('tracking message has no layout')
    names = msg.layout.dim[0].label.split(',')
    if len(names) != len(msg.data):
        raise ConfigError(f'tracking message has {len(msg.data)} values for {len(names)} labels')
    return dict(zip(names, (float(v) for v in msg.data)))


def wheel_speeds_message(left: float, right: float) -> Float64MultiArray:
    """A ``wheel_speeds`` message ``[left, right]`` rad/s (JointGroupVelocityController shape)."""
    msg = Float64MultiArray()
    msg.data = [float(left), float(right)]
    return msg
