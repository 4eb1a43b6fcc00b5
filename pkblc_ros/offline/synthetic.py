"""A bag of a core simulation run, message for message as the closed loop publishes it.

For tests and benchmarks that must not depend on a running ROS graph: the core simulator runs the
loop, and each step k becomes the messages the nodes would publish (``odom`` measured,
``ground_truth/odom``, ``controller/tracking``, ``cmd_vel``, ``wheel_speeds``, ``/clock``), plus
the latched ``reference/path``, serialised to CDR with rosbags and written by
:class:`~pkblc_ros.offline.writer.BagWriter`.
"""
from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from pkblc_ros import topics as T
from pkblc_ros.core.robot import RobotParams, twist_to_wheels
from pkblc_ros.core.sim import SimResult
from pkblc_ros.core.trajectories import Trajectory
from pkblc_ros.offline.writer import BagWriter, WriterParams, qos_profile
from pkblc_ros.offline.writer import _typestore as typestore

NS = 1_000_000_000
RELIABLE = qos_profile(depth=10)
LATCHED = qos_profile(depth=1, durability='transient_local')
TOPIC_TYPES = {
    T.REFERENCE_PATH: 'nav_msgs/msg/Path', T.ODOM: 'nav_msgs/msg/Odometry',
    T.GROUND_TRUTH: 'nav_msgs/msg/Odometry', T.TRACKING: 'std_msgs/msg/Float64MultiArray',
    T.CMD_VEL: 'geometry_msgs/msg/Twist', T.WHEEL_SPEEDS: 'std_msgs/msg/Float64MultiArray',
    T.CLOCK: 'rosgraph_msgs/msg/Clock',
}


class Serializer:
    """CDR bytes of the closed loop's messages (rosbags' Jazzy typestore)."""

    def __init__(self) -> None:
        self.store = typestore()
        ty = self.store.types
        self.Time = ty['builtin_interfaces/msg/Time']
        self.Header = ty['std_msgs/msg/Header']
        self.Odometry = ty['nav_msgs/msg/Odometry']
        self.PoseWithCovariance = ty['geometry_msgs/msg/PoseWithCovariance']
        self.TwistWithCovariance = ty['geometry_msgs/msg/TwistWithCovariance']
        self.Pose = ty['geometry_msgs/msg/Pose']
        self.PoseStamped = ty['geometry_msgs/msg/PoseStamped']
        self.Point = ty['geometry_msgs/msg/Point']
        self.Quaternion = ty['geometry_msgs/msg/Quaternion']
        self.Twist = ty['geometry_msgs/msg/Twist']
        self.Vector3 = ty['geometry_msgs/msg/Vector3']
        self.Path = ty['nav_msgs/msg/Path']
        self.MultiArray = ty['std_msgs/msg/Float64MultiArray']
        self.Layout = ty['std_msgs/msg/MultiArrayLayout']
        self.Dim = ty['std_msgs/msg/MultiArrayDimension']
        self.Clock = ty['rosgraph_msgs/msg/Clock']

    def time(self, ns: int) -> Any:
        sec, nsec = divmod(int(ns), NS)
        return self.Time(sec=sec, nanosec=nsec)

    def quat(self, yaw: float) -> Any:
        return self.Quaternion(x=0.0, y=0.0, z=math.sin(0.5 * yaw), w=math.cos(0.5 * yaw))

    def odometry(self, ns: int, pose: Any, v: float = 0.0, omega: float = 0.0) -> bytes:
        msg = self.Odometry(
            header=self.Header(stamp=self.time(ns), frame_id='odom'), child_frame_id='base_link',
            pose=self.PoseWithCovariance(
                pose=self.Pose(position=self.Point(x=float(pose[0]), y=float(pose[1]), z=0.0),
                               orientation=self.quat(float(pose[2]))),
                covariance=np.zeros(36)),
            twist=self.TwistWithCovariance(
                twist=self.Twist(linear=self.Vector3(x=float(v), y=0.0, z=0.0),
                                 angular=self.Vector3(x=0.0, y=0.0, z=float(omega))),
                covariance=np.zeros(36)))
        return bytes(self.store.serialize_cdr(msg, 'nav_msgs/msg/Odometry'))

    def twist(self, v: float, omega: float) -> bytes:
        msg = self.Twist(linear=self.Vector3(x=float(v), y=0.0, z=0.0),
                         angular=self.Vector3(x=0.0, y=0.0, z=float(omega)))
        return bytes(self.store.serialize_cdr(msg, 'geometry_msgs/msg/Twist'))

    def multi_array(self, values: Any, label: str = '') -> bytes:
        vals = np.asarray(values, dtype=np.float64)
        dims = [self.Dim(label=label, size=len(vals), stride=len(vals))] if label else []
        msg = self.MultiArray(layout=self.Layout(dim=dims, data_offset=0), data=vals)
        return bytes(self.store.serialize_cdr(msg, 'std_msgs/msg/Float64MultiArray'))

    def clock(self, ns: int) -> bytes:
        return bytes(self.store.serialize_cdr(self.Clock(clock=self.time(ns)),
                                              'rosgraph_msgs/msg/Clock'))

    def path(self, trajectory: Trajectory, start_ns: int, spacing: float) -> bytes:
        n = int(round(trajectory.span / spacing))
        t = trajectory.t_start + np.arange(n + 1) * spacing
        t[-1] = min(t[-1], trajectory.t_end)
        s = trajectory.sample(t)
        poses = [self.PoseStamped(
            header=self.Header(stamp=self.time(start_ns + round((ti - trajectory.t_start) * NS)),
                               frame_id='odom'),
            pose=self.Pose(position=self.Point(x=float(x), y=float(y), z=0.0),
                           orientation=self.quat(float(th))))
                 for ti, x, y, th in zip(t, np.asarray(s.x), np.asarray(s.y), np.asarray(s.theta))]
        msg = self.Path(header=self.Header(stamp=self.time(start_ns), frame_id='odom'),
                        poses=poses)
        return bytes(self.store.serialize_cdr(msg, 'nav_msgs/msg/Path'))


def run_messages(result: SimResult, trajectory: Trajectory, *, start_ns: int = NS,
                 log_start_ns: int = 1_700_000_000 * NS, spacing: float = 0.02,
                 ser: Serializer | None = None,
                 robot: RobotParams | None = None) -> Iterator[tuple[str, int, bytes]]:
    """(topic, log_time, CDR) of robot 0 of a ``record='full'`` result, in publication order."""
    from pkblc_ros.topics import TRACKING_FIELDS
    s = ser or Serializer()
    if (result.pose_meas is None or result.errors is None or result.cmd_raw is None
            or result.pose is None or result.cmd is None or result.saturated is None):
        raise ValueError('synthetic bags need a simulation recorded with record="full"')
    label = ','.join(TRACKING_FIELDS)
    log = log_start_ns
    yield T.REFERENCE_PATH, log, s.path(trajectory, start_ns, spacing)
    dt_ns = round(result.dt * NS)
    for k in range(len(result.t)):
        stamp = start_ns + k * dt_ns
        log += 100_000
        yield T.CLOCK, log, s.clock(stamp)
        yield T.ODOM, log + 1000, s.odometry(stamp, result.pose_meas[0, k])
        yield T.GROUND_TRUTH, log + 2000, s.odometry(stamp, result.pose[0, k])
        cmd = result.cmd[0, k]
        e = result.errors[0, k]
        row = {'odom_stamp': stamp / NS, 't_ref': (stamp - start_ns) / NS,
               'e_x': e[0], 'e_y': e[1], 'e_theta': e[2], 'distance': math.hypot(e[0], e[1]),
               'V': result.V[0, k] if result.V is not None else math.nan,
               'V_dot_bound': math.nan, 'saturated': float(result.saturated[0, k]),
               'v_raw': result.cmd_raw[0, k, 0], 'omega_raw': result.cmd_raw[0, k, 1],
               'v': cmd[0], 'omega': cmd[1]}
        yield T.CMD_VEL, log + 50_000, s.twist(cmd[0], cmd[1])
        wheels = twist_to_wheels(cmd[None, :], robot or RobotParams())[0]
        yield T.WHEEL_SPEEDS, log + 50_500, s.multi_array(wheels)
        yield T.TRACKING, log + 51_000, s.multi_array([row[f] for f in TRACKING_FIELDS], label)


def write_run_bag(path: str | Path, result: SimResult, trajectory: Trajectory, *,
                  params: WriterParams | None = None,
                  run_description: dict[str, Any] | None = None) -> Path:
    """Write robot 0 of a full simulation result as a bag directory; returns its path."""
    bag = BagWriter(path, params, run_description=run_description)
    handles = {topic: bag.add_topic(topic if topic.startswith('/') else '/' + topic, msgtype,
                                    [LATCHED if topic == T.REFERENCE_PATH else RELIABLE])
               for topic, msgtype in TOPIC_TYPES.items()}
    counts: dict[str, int] = {}
    for topic, log, data in run_messages(result, trajectory):
        counts[topic] = counts.get(topic, 0) + 1
        bag.write(handles[topic], log, data, sequence=counts[topic])
    bag.close()
    return bag.path
