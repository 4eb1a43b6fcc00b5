"""reference: publishes a timed trajectory as ``reference/path`` (reliable, transient-local).

Every pose of the nav_msgs/Path is stamped with the time the robot should be there:
``start + t_i``, oriented along the reference heading. The source is any core trajectory
(``trajectory`` and its parameters ``<trajectory>.<field>``, sampled every ``spacing`` seconds: one
pose per control step lets the controller's C2 spline reproduce the analytic reference to ~1e-9)
or a file of timed waypoints (``file``: CSV with columns ``t,x,y`` or YAML
``waypoints: [[t, x, y], ...]``, read by :func:`pkblc_ros.waypoints.load_waypoints`; a bad file is
one line with its name and line, exit 2). A path beyond the robot's limits (``robot.*``: speed,
turn rate, wheel speed) is published with a warning naming the worst point of each.

``start``: ``now`` (the node's clock + ``delay``), ``first_odom`` (the stamp of the first odometry
message + ``delay``) or ``zero`` (time ``delay``: sim time of a lock-step run).
"""
from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

from nav_msgs.msg import Odometry, Path
import numpy as np
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from pkblc_ros import topics
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.plans import describe_excesses, limit_excesses
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.trajectories import make_trajectory, TimedPath, Trajectory, TRAJECTORIES
from pkblc_ros.ros.conversions import (seconds_to_ns, time_to_ns, trajectory_to_path,
                                       waypoints_to_path)
from pkblc_ros.ros.node_main import main_for, PkblcNode
from pkblc_ros.ros.params import ParamsBinding
from pkblc_ros.waypoints import load_waypoints

__all__ = ['load_waypoints', 'ReferenceNode', 'ReferenceNodeParams', 'main']


@dataclasses.dataclass(frozen=True)
class ReferenceNodeParams(Params):
    """The reference node's parameters (trajectory shape parameters are ``<trajectory>.*``)."""

    PREFIX = ''

    trajectory: str = spec('figure_eight', description='core trajectory (ignored when file is '
                           'set)', one_of=tuple(TRAJECTORIES), read_only=True)
    file: str = spec('', description='timed waypoints: CSV (t,x,y) or YAML (waypoints: '
                     '[[t, x, y], ...]); empty = use trajectory', read_only=True)
    start: str = spec('now', description='time origin: now + delay, first odometry stamp + '
                      'delay, or zero + delay (lock-step sim time)',
                      one_of=('now', 'first_odom', 'zero'), read_only=True)
    delay: float = spec(0.0, description='added to the start time', unit='s', gt_eq=0.0,
                        read_only=True)
    spacing: float = spec(0.02, description='time between poses of an analytic trajectory',
                          unit='s', gt=0.0, read_only=True)
    frame_id: str = spec('odom', description='frame of the path', read_only=True)


class ReferenceNode(PkblcNode):
    """The reference node (see the module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('reference', **kwargs)
        self.cfg = ParamsBinding(self, ReferenceNodeParams, prefix='').value
        cfg = self.cfg
        self.source: Trajectory
        if cfg.file:
            self.source = load_waypoints(cfg.file)
        else:
            cls = TRAJECTORIES[cfg.trajectory]
            shape = ParamsBinding(self, cls, prefix=cfg.trajectory,
                                  read_only=tuple(f.name for f in cls.fields())).value
            self.source = make_trajectory(cfg.trajectory, shape.as_dict())
        robot = ParamsBinding(self, RobotParams, prefix='robot',
                              read_only=tuple(f.name for f in RobotParams.fields())).value
        excesses = limit_excesses(self.source, robot)
        if excesses:
            self.get_logger().warning(describe_excesses(excesses))
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             history=HistoryPolicy.KEEP_LAST)
        self.pub = self.create_publisher(Path, topics.REFERENCE_PATH, latched)
        self.start_ns: int | None = None
        self._odom_sub = None
        delay_ns = seconds_to_ns(cfg.delay)
        if cfg.start == 'first_odom':
            qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT,
                             durability=DurabilityPolicy.VOLATILE,
                             history=HistoryPolicy.KEEP_LAST)
            self._odom_sub = self.create_subscription(Odometry, topics.ODOM, self._on_odom, qos)
            self.get_logger().info('ready: waiting for the first odometry to start the reference')
        elif cfg.start == 'zero':
            self._publish(delay_ns)
        else:
            self._publish(self.get_clock().now().nanoseconds + delay_ns)

    def _on_odom(self, msg: Odometry) -> None:
        if self.start_ns is not None:
            return
        self._publish(time_to_ns(msg.header.stamp) + seconds_to_ns(self.cfg.delay))
        if self._odom_sub is not None:
            self.destroy_subscription(self._odom_sub)
            self._odom_sub = None

    def _publish(self, start_ns: int) -> None:
        cfg = self.cfg
        if isinstance(self.source, TimedPath):
            wp = self.source.waypoints
            t = wp[:, 0] - wp[0, 0]
            theta = np.asarray(self.source.sample(wp[:, 0]).theta)
            msg = waypoints_to_path(t, wp[:, 1], wp[:, 2], theta, start_ns=start_ns,
                                    frame_id=cfg.frame_id)
        else:
            msg = trajectory_to_path(self.source, start_ns=start_ns, spacing=cfg.spacing,
                                     frame_id=cfg.frame_id)
        self.start_ns = start_ns
        self.pub.publish(msg)
        span = self.source.span
        self.get_logger().info(
            f'ready: reference/path with {len(msg.poses)} poses, {span:.3f} s from '
            f'{start_ns * 1e-9:.9f} s')


def main(args: Sequence[str] | None = None) -> int:
    return main_for(ReferenceNode, args, prog='reference')


if __name__ == '__main__':
    raise SystemExit(main())
