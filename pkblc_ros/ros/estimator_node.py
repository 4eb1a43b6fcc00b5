"""estimator: the core's batched EKF (:class:`pkblc_ros.core.ekf.BatchEkf`, N = 1) over ROS.

Subscribes to ``odom`` (wheel-encoder odometry), ``imu`` (the gyro's rate, angular_velocity.z)
and ``fix`` (geometry_msgs/PoseWithCovarianceStamped, the absolute fix); publishes the estimate
as nav_msgs/Odometry on ``odometry/filtered`` (robot_localization's name), stamped like the
odometry it answers, with the pose covariance of the filter.

Steps are the odometry's: step j is the message stamped t_j = t_0 + j dt, t_0 the stamp of the
first odometry (0 in lock-step; the run's start in real time). For step j the filter needs
the gyro sample of step j - 1 (stamped t_{j-1}: the rate over that step) and, when a fix was
taken at step i = j - d_s (d_s = round(plant.sensing_delay / dt), every plant.fix_period), that
fix: the odometry of step j waits until both have come (the three topics are not ordered). Then,
as the core does at step j: the motion of step j - 1 (the encoders' distance from the two
odometry poses, the gyro's rate), and the fix of step i by re-running from the buffered state of
step i. A message that never comes does not hold the filter up for ever: a gyro sample or a fix
is taken as lost once a later one of its topic, or the odometry of LOST_AFTER steps later, has
come (the step then uses the last gyro rate, or goes on without the fix; logged). Fixes are
expected at the steps the first fix shows (steps 0, n, 2n, ... of a filter started with the
simulator; another phase, learned from the first fix that comes and logged, when it started
later). The first odometry starts the filter at its pose. An odometry stamp seen already is
answered again with the same estimate (lock-step re-sends), without stepping the filter. While
the filter has seen only its first step, an odometry stamped more than one step later starts it
again there (a real-time simulator announcing its step 0 again, later).
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
import numpy as np
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu

from pkblc_ros import topics
from pkblc_ros.core.arrays import wrap
from pkblc_ros.core.ekf import BatchEkf
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.plant import PlantParams
from pkblc_ros.ros.conversions import ns_to_time, odometry_pose, time_to_ns
from pkblc_ros.ros.node_main import main_for, PkblcNode
from pkblc_ros.ros.params import ParamsBinding
from pkblc_ros.runconfig import realistic_scenarios, scenario_names


LOST_AFTER = 3
"""A gyro sample or fix the odometry of step j waits for is taken as lost once the odometry of
step j + LOST_AFTER has come (or a later sample of its own topic): in real time 60 ms at 50 Hz;
in lock-step the simulator sends step j + 1 only after step j was answered, so it waits."""


@dataclasses.dataclass(frozen=True)
class EstimatorParams(Params):
    """estimator's own parameters (plant.* come from core)."""

    PREFIX = ''

    scenario: str = spec('realistic_ekf', description='a realistic scenario of '
                         'config/study_realistic.yaml: its plant keys are the defaults of plant.*',
                         one_of=scenario_names(), read_only=True)
    dt: float = spec(0.02, description='odometry step: stamps are multiples of it', unit='s',
                     gt=0.0, read_only=True)
    odom_frame: str = spec('odom', description='frame of the estimate', read_only=True)
    base_frame: str = spec('base_link', description='child frame of the estimate',
                           read_only=True)


def _yaw(z: float, w: float) -> float:
    return 2.0 * math.atan2(z, w)


def encoder_distance(prev: Sequence[float], pose: Sequence[float]) -> float:
    """The distance ds of the exact arc from ``prev`` to ``pose`` (x, y, theta): the inverse of
    x' = x + ds sinc(h) cos(theta + h), y' likewise, h = (theta' - theta) / 2."""
    h = 0.5 * float(wrap(np.asarray(pose[2] - prev[2])))
    dx, dy = pose[0] - prev[0], pose[1] - prev[1]
    along = dx * math.cos(prev[2] + h) + dy * math.sin(prev[2] + h)
    sinc = math.sin(h) / h if h != 0.0 else 1.0
    return math.copysign(math.hypot(dx, dy), along) / sinc


class Estimator(PkblcNode):
    """The estimator node (see the module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('estimator', **kwargs)
        self.cfg = ParamsBinding(self, EstimatorParams, prefix='').value
        realistic = realistic_scenarios().get(self.cfg.scenario)
        self.plant: PlantParams = ParamsBinding(
            self, PlantParams, prefix='plant',
            defaults=(realistic.plant if realistic is not None else PlantParams()).as_dict(),
            read_only=tuple(f.name for f in PlantParams.fields())).value
        self.dt = self.cfg.dt
        self.step_ns = int(round(self.dt * 1e9))
        self.d_s, _ = self.plant.delay_steps(self.dt)
        self.fix_every = self.plant.fix_steps(self.dt)
        reliable = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                              durability=DurabilityPolicy.VOLATILE,
                              history=HistoryPolicy.KEEP_LAST)
        self.pub = self.create_publisher(Odometry, topics.ODOM_FILTERED, reliable)
        self.create_subscription(Odometry, topics.ODOM, self._on_odom, reliable)
        self.create_subscription(Imu, topics.IMU, self._on_imu, reliable)
        self.create_subscription(PoseWithCovarianceStamped, topics.FIX, self._on_fix, reliable)
        self.ekf: BatchEkf | None = None
        self.origin: int | None = None         # t_0 (ns): the first odometry's stamp
        self.early: list[tuple[str, int, Any]] = []   # imu / fix before the first odometry
        self.next = 0                          # the step the filter answers next
        self.prev_pose: tuple[float, float, float] | None = None
        self.odoms: dict[int, tuple[float, float, float]] = {}
        self.gyro: dict[int, float] = {}
        self.fixes: dict[int, np.ndarray] = {}
        self.last: Odometry | None = None
        self.fix_phase = 0                     # fixes come at steps fix_phase + k fix_every
        self.last_rate = 0.0                   # the latest gyro rate used
        self.msg = Odometry()
        self.msg.header.frame_id = self.cfg.odom_frame
        self.msg.child_frame_id = self.cfg.base_frame
        self.get_logger().info(f'ready: EKF, d_s {self.d_s} steps, a fix every '
                               f'{self.fix_every} steps')

    def _step_of(self, stamp_ns: int) -> int:
        assert self.origin is not None
        return int(round((stamp_ns - self.origin) / self.step_ns))

    def _start(self, stamp_ns: int) -> None:
        """Steps count from ``stamp_ns`` (the first odometry's); a new start forgets the old."""
        self.origin = stamp_ns
        self.ekf, self.next, self.prev_pose, self.last = None, 0, None, None
        self.fix_phase, self.last_rate = 0, 0.0
        self.odoms.clear()
        self.gyro.clear()
        self.fixes.clear()
        early, self.early = self.early, []
        for kind, stamp, value in early:
            if stamp >= stamp_ns:
                self._store(kind, stamp, value)

    def _store(self, kind: str, stamp_ns: int, value: Any) -> None:
        i = self._step_of(stamp_ns)
        if kind == 'imu':
            self.gyro[i] = value
            return
        self.fixes[i] = value
        if i >= 0 and i % self.fix_every != self.fix_phase:
            self.fix_phase = i % self.fix_every
            self.get_logger().info(
                f'fixes come at steps {self.fix_phase} + k x {self.fix_every} of this filter '
                '(it started after the simulator\'s step 0): expected there from now on')

    def _on_odom(self, msg: Odometry) -> None:
        pose = odometry_pose(msg)
        if pose is None:
            self.get_logger().warning('odometry rejected (non-finite or degenerate pose)',
                                      throttle_duration_sec=2.0)
            return
        stamp = time_to_ns(msg.header.stamp)
        if self.origin is None:
            self._start(stamp)
        j = self._step_of(stamp)
        if self.next == 1 and j > 1 and 1 not in self.odoms:
            self.get_logger().info('odometry starts again later: the filter restarts there')
            self._start(stamp)
            j = 0
        if j < self.next:
            if self.last is not None and j == self.next - 1:
                self.pub.publish(self.last)
            return
        self.odoms[j] = pose
        self._drain()

    def _keep(self, kind: str, stamp_ns: int, value: Any) -> None:
        if self.origin is None:
            self.early.append((kind, stamp_ns, value))
            return
        self._store(kind, stamp_ns, value)
        self._drain()

    def _on_imu(self, msg: Imu) -> None:
        self._keep('imu', time_to_ns(msg.header.stamp), float(msg.angular_velocity.z))

    def _on_fix(self, msg: PoseWithCovarianceStamped) -> None:
        p = msg.pose.pose
        z = np.array([[p.position.x, p.position.y, _yaw(p.orientation.z, p.orientation.w)]])
        self._keep('fix', time_to_ns(msg.header.stamp), z)

    def _lost(self, held: dict[int, Any], step: int, j: int) -> bool:
        """The sample of ``step`` that step j waits for will not come: a later one of its topic,
        or the odometry of LOST_AFTER steps after j, has."""
        return (any(k > step for k in held)
                or any(k >= j + LOST_AFTER for k in self.odoms))

    def _drain(self) -> None:
        first = self.next
        while self.next in self.odoms:
            j = self.next
            i = j - self.d_s
            rate = None
            if j >= 1 and j - 1 not in self.gyro:
                if not self._lost(self.gyro, j - 1, j):
                    return                     # it may still come
                rate = self.last_rate
                self.get_logger().warning(
                    f'gyro sample of step {j - 1} never came (later messages did): that step '
                    f'uses the last rate, {rate:.4f} rad/s', throttle_duration_sec=2.0)
            fix_due = i >= 0 and i % self.fix_every == self.fix_phase
            if fix_due and i not in self.fixes:
                if not self._lost(self.fixes, i, j):
                    return                     # it may still come
                fix_due = False
                self.get_logger().warning(
                    f'fix of step {i} never came (later messages did): the filter goes on '
                    'without it', throttle_duration_sec=2.0)
            pose = self.odoms.pop(j)
            if self.ekf is None:
                self.ekf = BatchEkf(np.array([pose]), self.plant, self.dt,
                                    history=self.d_s + 1)
                self.ekf.k = j
            else:
                assert self.prev_pose is not None
                ds = encoder_distance(self.prev_pose, pose)
                if rate is None:
                    rate = self.gyro.pop(j - 1)
                self.last_rate = rate
                self.ekf.predict(j - 1, np.array([ds]), np.array([rate]))
            if fix_due:
                self.ekf.correct(i, j, self.fixes.pop(i))
            self.prev_pose = pose
            self.next = j + 1
            self._publish(j)
        if self.next == first:
            return
        # what can no longer be used (it came after its step was answered)
        for held, oldest in ((self.gyro, self.next - 1), (self.fixes, self.next - self.d_s)):
            for k in [k for k in held if k < oldest]:
                del held[k]

    def _publish(self, j: int) -> None:
        assert self.ekf is not None
        x, p = self.ekf.state(j)
        msg = self.msg
        assert self.origin is not None
        ns_to_time(self.origin + j * self.step_ns, msg.header.stamp)
        pp = msg.pose.pose
        pp.position.x, pp.position.y = float(x[0, 0]), float(x[0, 1])
        h = 0.5 * float(x[0, 2])
        pp.orientation.z, pp.orientation.w = math.sin(h), math.cos(h)
        cov = [0.0] * 36
        idx = (0, 1, 5)                        # x, y, yaw of the 6x6 (x, y, z, roll, pitch, yaw)
        for a in range(3):
            for b in range(3):
                cov[idx[a] * 6 + idx[b]] = float(p[0, a, b])
        msg.pose.covariance = cov
        self.pub.publish(msg)
        self.last = msg


def main(args: Sequence[str] | None = None) -> int:
    return main_for(Estimator, args, prog='estimator')


if __name__ == '__main__':
    raise SystemExit(main())
