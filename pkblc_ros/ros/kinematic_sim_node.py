"""kinematic_sim: the core robot model and the protocol's disturbance streams behind ROS topics.

Per step k (the order of operations of docs/protocol.md, t_k = k dt computed, never accumulated)::

    measured_k = Disturbances.measure(k, true_k)           -> odom (stamp t_k), ground_truth/odom
    cmd_k      = saturate(command received for step k)    (the robot model's limits)
    true_k+1   = integrate_arc(true_k, Disturbances.actuate(k, cmd_k), dt)

The streams are keyed by ``(seed, trajectory, trial)`` exactly as in the study, so a lock-step run
reproduces :func:`pkblc_ros.core.sim.simulate` of the same seed.

Modes
-----
``lockstep``: publish ``/clock`` (t_k, when ``use_clock``) and the odometry of step k, wait for the
command of step k (a TwistStamped whose stamp is t_k; with Twist or wheel speeds, the first command
after the odometry), integrate, repeat, as fast as the loop allows. The odometry of a step is sent
again every ``resend_timeout`` until its command arrives (best-effort subscribers may miss one).

``realtime``: a timer at ``rate_hz``; the command in force is held (zero-order) and a command that
arrives within a period takes effect from its arrival (the period is integrated piecewise); a
command older than ``cmd_timeout`` stops the robot. Odometry of step k is stamped
``start + k dt`` (start = the wall/ROS time of step 0).

Realistic plant: the node steps the core's plant (:class:`~pkblc_ros.core.plant.
PlantStepper`, protocol v3) with the ``plant.*`` parameters, or the plant and rate limits of a
realistic ``scenario`` of ``config/study_realistic.yaml``. Step k: the robot senses (odometry,
the EKF's estimate with ``plant.estimator: ekf``); from step d_s on it publishes on ``odom`` the
measurement of step k - d_s stamped t_{k-d_s} and (lock-step) waits for the command answering
that stamp (before, the command is (0, 0)); in real time the command of step k is the last one
received by the end of its period (held while younger than ``cmd_timeout``, else (0, 0)), so a
command that misses its period counts one step later, as on a robot. Then saturation and the
robot's rate limits (``robot.accel_*``, as diff_drive_controller's limiter: a command the
controller has limited already passes unchanged); actuation delay, wheel lag, true geometry,
slip, arc. With the odometry of step j come ``imu``
(sensor_msgs/Imu, the gyro's rate over step j - 1 in angular_velocity.z, stamped t_{j-1}) and,
when one was taken then, ``fix`` (geometry_msgs/PoseWithCovarianceStamped, the absolute fix of
step j - d_s, every ``plant.fix_period``, stamped t_{j-d_s}: the fix's own delay on top of the
odometry's, as the core's EKF receives it), all sent again with a re-sent odometry;
``ground_truth/odom`` carries the true pose of step k at t_k.

At the end (``steps``, 0 = the trajectory's length) the node writes ``report_path`` (JSON: times,
true and measured poses, commands, counts) and, with ``exit_on_end``, exits.
"""
from __future__ import annotations

import dataclasses
import json
import math
import os
import threading
import time
from collections.abc import Sequence
from pathlib import Path as FilePath
from typing import Any

from geometry_msgs.msg import PoseWithCovarianceStamped, Twist, TwistStamped
from nav_msgs.msg import Odometry, Path
import numpy as np
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy)
from rclpy.qos_overriding_options import QoSOverridingOptions
from rclpy.serialization import deserialize_message
from rclpy.timer import Timer
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64MultiArray

from pkblc_ros import topics
from pkblc_ros.cdr import twist_from_cdr
from pkblc_ros.core.disturbances import Disturbances, make_scenario, ScenarioParams
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.plant import PlantBlock, PlantParams, PlantStepper, SensorStreams
from pkblc_ros.core.robot import integrate_arc, RobotParams, saturate, wheels_to_twist
from pkblc_ros.core.sim import initial_pose, LoopParams, n_steps
from pkblc_ros.core.trajectories import make_trajectory, TRAJECTORIES
from pkblc_ros.errors import ConfigError
from pkblc_ros.runconfig import realistic_scenarios, scenario_names
from pkblc_ros.ros.conversions import ns_to_time, pose_covariance_6x6, seconds_to_ns, time_to_ns
from pkblc_ros.ros.node_main import main_for, PkblcNode, SubscriptionWaiter, TICK
from pkblc_ros.ros.params import ParamsBinding
from pkblc_ros.ros.raw import RawTemplate, try_template

ODOM_FIELDS = ('pose.pose.position.x', 'pose.pose.position.y', 'pose.pose.orientation.z',
               'pose.pose.orientation.w', 'twist.twist.linear.x', 'twist.twist.angular.z')
"""The fields of an odometry message that change from step to step."""
CMD_INPUTS = ('twist', 'twist_stamped', 'wheel_speeds')
WAITING_FOR_REFERENCE = 'subscribers matched; step 0 announced, waiting for reference/path'
"""Logged (real time, sync_to_reference) once only the reference is missing for step 0."""
START_LEAD = 1.0
"""Real time with sync_to_reference: step 0 is announced this long (s) before it is taken."""
END_ACK_WAIT = 5.0
"""At the end, the longest wait for the reliable subscribers' acknowledgements (s)."""


@dataclasses.dataclass(frozen=True)
class SimNodeParams(Params):
    """kinematic_sim's own parameters (robot.*, scenario.* and <trajectory>.* come from core)."""

    PREFIX = ''

    mode: str = spec('realtime', description='realtime: timer at rate_hz; lockstep: wait for the '
                     'command of each step', one_of=('realtime', 'lockstep'), read_only=True)
    trajectory: str = spec('figure_eight', description='trajectory name: seed key, initial pose '
                           'and length', one_of=tuple(TRAJECTORIES), read_only=True)
    scenario: str = spec('ideal', description='disturbance scenario, or a realistic one of '
                         'config/study_realistic.yaml (its plant and rate limits the defaults of '
                         'plant.* and robot.*)', one_of=scenario_names(), read_only=True)
    seed: int = spec(0, description='base seed of the disturbance streams', gt_eq=0,
                     read_only=True)
    trial: int = spec(0, description='trial index (stream key)', gt_eq=0, read_only=True)
    dt: float = spec(0.02, description='model step (lock-step; real time uses 1 / rate_hz)',
                     unit='s', gt=0.0, read_only=True)
    rate_hz: float = spec(50.0, description='real-time step rate', unit='Hz', gt=0.0,
                          read_only=True)
    steps: int = spec(0, description='number of steps; 0 = round(trajectory length / dt)',
                      gt_eq=0, read_only=True)
    use_clock: bool = spec(False, description='publish /clock (sim time) at every step',
                           read_only=True)
    wait_for_subscribers: int = spec(1, description='odometry subscribers to wait for before '
                                     'step 0', gt_eq=0, read_only=True)
    wait_for_truth_subscribers: int = spec(0, description='ground_truth/odom subscribers to wait '
                                           'for before step 0', gt_eq=0, read_only=True)
    wait_for_sensor_subscribers: int = spec(0, description='imu and fix subscribers (each) to '
                                            'wait for before step 0 (an estimator)', gt_eq=0,
                                            read_only=True)
    wait_for_file: str = spec('', description='before step 0, also wait until these files exist '
                              "(separated by ':'; a recorder's matched_file: its subscriptions "
                              'have matched this node\'s publishers)', read_only=True)
    cmd_input: str = spec('twist', description='command input: Twist or TwistStamped on cmd_vel, '
                          'or Float64MultiArray [left, right] rad/s on wheel_speeds',
                          one_of=CMD_INPUTS, read_only=True)
    cmd_timeout: float = spec(0.5, description='real time: stop the robot when the last command '
                              'is older than this', unit='s', gt=0.0)
    resend_timeout: float = spec(0.25, description='lock-step: send the odometry of a step again '
                                 'when its command has not come within this', unit='s', gt=0.0)
    initial_pose: str = spec('', description="'x,y,theta' (m, m, rad); empty = the reference pose "
                             'at t=0 displaced by the initial offsets', read_only=True)
    initial_dx: float = spec(-0.10, description='initial offset along the reference heading',
                             unit='m', read_only=True)
    initial_dy: float = spec(0.15, description='initial offset left of the reference', unit='m',
                             read_only=True)
    initial_dtheta: float = spec(0.15, description='initial heading offset', unit='rad',
                                 read_only=True)
    sync_to_reference: bool = spec(False, description='real time: announce step 0 (odometry '
                                   'stamped 1 s ahead) to a reference that starts on the first '
                                   'odometry, wait for its path, take step 0 at its first stamp',
                                   read_only=True)
    odom_frame: str = spec('odom', description='frame of the odometry pose', read_only=True)
    base_frame: str = spec('base_link', description='child frame of the odometry',
                           read_only=True)
    fix_frame: str = spec('map', description='frame of the absolute fix', read_only=True)
    exit_on_end: bool = spec(False, description='exit when the last step is done',
                             read_only=True)
    report_path: str = spec('', description='JSON report written at the end (empty = none)',
                            read_only=True)


def _parse_pose(text: str) -> np.ndarray:
    parts = [p for p in text.replace(' ', '').split(',') if p]
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        vals = []
    if len(vals) != 3 or not all(math.isfinite(v) for v in vals):
        raise ConfigError(f"initial_pose with value {text!r} must be 'x,y,theta' (3 numbers)")
    return np.array([vals])


class KinematicSim(PkblcNode):
    """The simulator node (see the module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('kinematic_sim', **kwargs)
        self.cfg = ParamsBinding(self, SimNodeParams, prefix='', on_change=self._on_params).value
        cfg = self.cfg
        realistic = realistic_scenarios().get(cfg.scenario)
        robot_defaults = RobotParams().as_dict()
        if realistic is not None:
            robot_defaults.update(dict(realistic.robot))
        self.robot = ParamsBinding(self, RobotParams, prefix='robot', defaults=robot_defaults,
                                   read_only=tuple(f.name for f in RobotParams.fields())).value
        self.plant: PlantParams = ParamsBinding(
            self, PlantParams, prefix='plant',
            defaults=(realistic.plant if realistic is not None else PlantParams()).as_dict(),
            read_only=tuple(f.name for f in PlantParams.fields())).value
        base = realistic.params if realistic is not None else make_scenario(cfg.scenario)
        self.scenario: ScenarioParams = ParamsBinding(
            self, ScenarioParams, prefix='scenario', defaults=base.as_dict(),
            read_only=tuple(f.name for f in ScenarioParams.fields())).value
        traj_cls = TRAJECTORIES[cfg.trajectory]
        traj_params = ParamsBinding(self, traj_cls, prefix=cfg.trajectory,
                                    read_only=tuple(f.name for f in traj_cls.fields())).value
        self.trajectory = make_trajectory(cfg.trajectory, traj_params.as_dict())
        self.realtime = cfg.mode == 'realtime'
        self.dt = 1.0 / cfg.rate_hz if self.realtime else cfg.dt
        self.steps = cfg.steps if cfg.steps > 0 else n_steps(self.trajectory, self.dt)
        if cfg.initial_pose:
            pose0 = _parse_pose(cfg.initial_pose)
        else:
            loop = LoopParams(dt=self.dt, initial_dx=cfg.initial_dx, initial_dy=cfg.initial_dy,
                              initial_dtheta=cfg.initial_dtheta)
            pose0 = initial_pose(self.trajectory, loop, 1)
        self.pose = pose0.astype(np.float64)
        self.disturbances = Disturbances(self.scenario, trajectory=cfg.trajectory,
                                         trials=[cfg.trial], base_seed=cfg.seed)
        cov = pose_covariance_6x6(self.disturbances.pose_covariance())
        plant = self.plant
        # real time: the plant's steps when a plant key or a rate limit is on (else the v2 robot,
        # whose commands take effect on arrival within a period)
        self.plant_rt = self.realtime and (plant.active or self.robot.rate_limited)
        self.sensors = SensorStreams(plant, trajectory=cfg.trajectory, trials=[cfg.trial],
                                     base_seed=cfg.seed)
        # the robot: with plant.estimator ekf the EKF is the estimator node's, the robot's odom
        # stays its encoders
        block = PlantBlock(slice(0, 1), plant.replace(estimator='none'), self.robot)
        self.stepper = PlantStepper(self.pose, [block], self.disturbances, self.robot, self.dt)
        self.d_s, _ = plant.delay_steps(self.dt)
        self.fix_every = plant.fix_steps(self.dt)

        reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                              durability=DurabilityPolicy.VOLATILE,
                              history=HistoryPolicy.KEEP_LAST)
        qos_opts = QoSOverridingOptions.with_default_policies()
        self.odom_pub = self.create_publisher(Odometry, topics.ODOM, reliable,
                                              qos_overriding_options=qos_opts)
        self.truth_pub = self.create_publisher(Odometry, topics.GROUND_TRUTH, reliable,
                                               qos_overriding_options=qos_opts)
        self.imu_pub = self.create_publisher(Imu, topics.IMU, reliable,
                                             qos_overriding_options=qos_opts)
        self.fix_pub = self.create_publisher(PoseWithCovarianceStamped, topics.FIX, reliable,
                                             qos_overriding_options=qos_opts)
        self.imu_msg = Imu()
        self.imu_msg.header.frame_id = cfg.base_frame
        self.imu_msg.orientation_covariance[0] = -1.0        # no orientation
        self.imu_msg.linear_acceleration_covariance[0] = -1.0
        self.imu_msg.angular_velocity_covariance[8] = float(plant.gyro_sigma ** 2)
        self.fix_msg = PoseWithCovarianceStamped()
        self.fix_msg.header.frame_id = cfg.fix_frame
        self.fix_msg.pose.covariance = [float(c) for c in pose_covariance_6x6(
            [plant.fix_sigma_xy ** 2, plant.fix_sigma_xy ** 2, plant.fix_sigma_theta ** 2])]
        self.clock_pub = (self.create_publisher(Clock, topics.CLOCK, reliable,
                                                qos_overriding_options=qos_opts)
                          if cfg.use_clock else None)
        self.odom_msg = self._odometry(cov)
        self.truth_msg = self._odometry([0.0] * 36)
        # serialized once; per step only the stamp, pose and twist are written (see ros.raw)
        log = self.get_logger()
        self._odom_raw = try_template(self.odom_msg, ODOM_FIELDS, ('header.stamp',), logger=log)
        self._truth_raw = try_template(self.truth_msg, ODOM_FIELDS, ('header.stamp',), logger=log)
        self.clock_msg = Clock()

        # latest command: (v, omega, stamp_ns or None, monotonic receipt time)
        self._cmd: tuple[float, float, int | None, float] | None = None
        self._arrivals: list[tuple[float, float, float]] = []   # (receipt, v, omega) this period
        self._held: tuple[float, float, float] | None = None     # the command in force
        self._cmd_event = False
        # raw: a Twist / TwistStamped is read from its CDR bytes (twist_from_cdr)
        kind, topic, callback, raw = {
            'twist': (Twist, topics.CMD_VEL, self._on_twist_raw, True),
            'twist_stamped': (TwistStamped, topics.CMD_VEL, self._on_twist_raw, True),
            'wheel_speeds': (Float64MultiArray, topics.WHEEL_SPEEDS, self._on_wheels, False),
        }[cfg.cmd_input]
        self._cmd_stamped = cfg.cmd_input == 'twist_stamped'
        self._cmd_sub = self.create_subscription(kind, topic, callback, reliable,
                                                 qos_overriding_options=qos_opts, raw=raw)

        n = self.steps
        self.hist_pose = np.full((n, 3), np.nan)
        self.hist_meas = np.full((n, 3), np.nan)
        self.hist_cmd = np.full((n, 2), np.nan)
        self.hist_stamp = np.zeros(n, dtype=np.int64)
        self.hist_odom_stamp = np.full(n, -1, dtype=np.int64)   # the odometry each step answered
        self.k = 0
        self.missed = 0
        self.resent = 0
        self.late = 0
        self.stale = 0      # real time, plant: steps run on a command older than their odometry
        self._sent_at = 0.0  # real time, plant: when this step's odometry went out
        self.start_ns = 0
        self.loop_s = 0.0
        self.wait_s = 0.0   # lock-step: time spent waiting for commands (the rest is this node's)
        self._last_exec = np.zeros((1, 2))
        self._announcing = False                 # real time: step 0 announced ahead
        self._fixes: dict[int, np.ndarray] = {}   # fixes taken, until published
        self._gyro: dict[int, float] = {}         # gyro samples of each step, until published
        self._timer: Timer | None = None
        self._path_origin: int | None = None
        if cfg.sync_to_reference:
            latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                 durability=DurabilityPolicy.TRANSIENT_LOCAL,
                                 history=HistoryPolicy.KEEP_LAST)
            self.create_subscription(Path, topics.REFERENCE_PATH, self._on_path, latched)
        self.get_logger().info(
            f'ready: {cfg.mode}, trajectory {cfg.trajectory}, scenario {cfg.scenario}, seed '
            f'{cfg.seed}, trial {cfg.trial}, {self.steps} steps of {self.dt} s')

    def _on_params(self, old: SimNodeParams, new: SimNodeParams) -> None:
        """A run-time change (cmd_timeout, resend_timeout) applies from the next step."""
        self.cfg = new
        self.get_logger().info(f'cmd_timeout {new.cmd_timeout} s, resend_timeout '
                               f'{new.resend_timeout} s')

    # ---- messages -------------------------------------------------------------------------
    def _odometry(self, cov: Sequence[float]) -> Odometry:
        msg = Odometry()
        msg.header.frame_id = self.cfg.odom_frame
        msg.child_frame_id = self.cfg.base_frame
        msg.pose.covariance = [float(c) for c in cov]
        return msg

    def _fill(self, msg: Odometry, pose: np.ndarray, stamp_ns: int) -> None:
        ns_to_time(stamp_ns, msg.header.stamp)
        p = msg.pose.pose
        p.position.x = float(pose[0])
        p.position.y = float(pose[1])
        h = 0.5 * float(pose[2])
        p.orientation.z = math.sin(h)
        p.orientation.w = math.cos(h)
        msg.twist.twist.linear.x = float(self._last_exec[0, 0])
        msg.twist.twist.angular.z = float(self._last_exec[0, 1])

    def _publish_step(self, k: int, stamp_ns: int) -> None:
        """Measure step k (exactly once per k), record, publish clock, odometry, ground truth."""
        if self.plant_rt:
            self._sense(k)
            self.hist_stamp[k] = stamp_ns
            self._send(k, stamp_ns)
            return
        meas = self.disturbances.measure(k, self.pose)
        self.hist_pose[k] = self.pose[0]
        self.hist_meas[k] = meas[0]
        self.hist_stamp[k] = stamp_ns
        self._send(k, stamp_ns)

    def _send(self, k: int, stamp_ns: int) -> None:
        """Publish the odometry (and ground truth, clock) of step k (recorded), at ``stamp_ns``."""
        if self.plant_rt:   # the plant's odometry is that of step k - d_s; step k is at stamp_ns
            origin = stamp_ns - seconds_to_ns(k * self.dt)
            j = k - self.d_s
            if self._announcing:
                self._send_step(k, k, origin)   # step 0 announced ahead: the robot at rest
                return
            self._send_step(k, j if j >= 0 else None, origin)
            self._sent_at = time.monotonic()
            if j >= 0:
                self.hist_odom_stamp[k] = origin + seconds_to_ns(j * self.dt)
                self._fixes.pop(j - self.d_s, None)
                self._gyro.pop(j - 1, None)
            return
        if self.clock_pub is not None and self.clock_pub.get_subscription_count():
            ns_to_time(stamp_ns, self.clock_msg.clock)
            self.clock_pub.publish(self.clock_msg)
        self._publish_odom(self.odom_pub, self.odom_msg, self._odom_raw, self.hist_meas[k],
                           stamp_ns)
        if self.truth_pub.get_subscription_count():
            self._publish_odom(self.truth_pub, self.truth_msg, self._truth_raw,
                               self.hist_pose[k], stamp_ns)

    def _publish_odom(self, pub: Any, msg: Odometry, raw: RawTemplate | None, pose: np.ndarray,
                      stamp_ns: int) -> None:
        if raw is None:
            self._fill(msg, pose, stamp_ns)
            pub.publish(msg)
            return
        h = 0.5 * float(pose[2])
        exe = self._last_exec
        pub.publish(raw.bytes((float(pose[0]), float(pose[1]), math.sin(h), math.cos(h),
                               float(exe[0, 0]), float(exe[0, 1])), (stamp_ns,)))

    def _on_path(self, msg: Path) -> None:
        if msg.poses and self._path_origin is None:
            self._path_origin = time_to_ns(msg.poses[0].header.stamp)

    # ---- commands -------------------------------------------------------------------------
    def _take(self, v: float, w: float, stamp_ns: int | None) -> None:
        now = time.monotonic()
        self._cmd = (v, w, stamp_ns, now)
        self._arrivals.append((now, v, w))
        self._cmd_event = True

    def _on_twist_raw(self, raw: bytes) -> None:
        cmd = twist_from_cdr(raw, self._cmd_stamped)
        if cmd is None:   # not little-endian CDR: the generated deserializer
            if self._cmd_stamped:
                msg = deserialize_message(raw, TwistStamped)
                cmd = (msg.twist.linear.x, msg.twist.angular.z, time_to_ns(msg.header.stamp))
            else:
                msg = deserialize_message(raw, Twist)
                cmd = (msg.linear.x, msg.angular.z, None)
        self._take(*cmd)

    def _on_wheels(self, msg: Float64MultiArray) -> None:
        if len(msg.data) != 2:
            self.get_logger().warning(f'wheel_speeds needs [left, right], got {len(msg.data)} '
                                      'values; ignored', throttle_duration_sec=2.0)
            return
        vw = wheels_to_twist(np.array([[msg.data[0], msg.data[1]]]), self.robot)
        self._take(float(vw[0, 0]), float(vw[0, 1]), None)

    def _apply(self, k: int, cmd: np.ndarray, duration: float) -> np.ndarray:
        """Saturate (robot model), slip of step k, exact arc over ``duration``."""
        sat, _ = saturate(cmd, self.robot)
        exe = self.disturbances.actuate(k, sat)
        self.pose = integrate_arc(self.pose, exe, duration)
        self._last_exec = exe
        return sat

    # ---- lock-step ------------------------------------------------------------------------
    def _waiting_for(self) -> str:
        """What step 0 still waits for ('' = nothing): subscribers (this node's side of the
        match) and files (a recorder's side)."""
        cfg = self.cfg
        missing = []
        have = self.odom_pub.get_subscription_count()
        if have < cfg.wait_for_subscribers:
            missing.append(f'{cfg.wait_for_subscribers} odometry subscriber(s), have {have}')
        have = self.truth_pub.get_subscription_count()
        if have < cfg.wait_for_truth_subscribers:
            missing.append(f'{cfg.wait_for_truth_subscribers} ground truth subscriber(s), '
                           f'have {have}')
        for pub, what in ((self.imu_pub, 'imu'), (self.fix_pub, 'fix')):
            have = pub.get_subscription_count()
            if have < cfg.wait_for_sensor_subscribers:
                missing.append(f'{cfg.wait_for_sensor_subscribers} {what} subscriber(s), have '
                               f'{have}')
        files = [f for f in cfg.wait_for_file.split(os.pathsep) if f and not os.path.exists(f)]
        if files:
            missing.append(f'file(s) {", ".join(files)}')
        return '; '.join(missing)

    def _wait_subscribers(self, executor: SingleThreadedExecutor,
                          stop: threading.Event) -> None:
        logged = time.monotonic()
        while not stop.is_set():
            missing = self._waiting_for()
            if not missing:
                return
            executor.spin_once(timeout_sec=0.01)
            if time.monotonic() - logged > 5.0:
                logged = time.monotonic()
                self.get_logger().info(f'before step 0, waiting for {missing}')

    def run(self, executor: SingleThreadedExecutor, stop: threading.Event) -> None:
        self._wait_subscribers(executor, stop)
        if stop.is_set():
            return
        self._loop_start = time.monotonic()
        if self.realtime:
            self._run_realtime(executor, stop)
        else:
            self._run_lockstep(executor, stop)
        self.loop_s = time.monotonic() - self._loop_start
        if self.k >= self.steps:
            self.wait_acknowledged([self.odom_pub, self.truth_pub, self.imu_pub, self.fix_pub,
                                    self.clock_pub], END_ACK_WAIT)
            self._finish()
        if self.cfg.exit_on_end:
            self.done = True
        super().run(executor, stop)

    def _take_fix(self, k: int) -> None:
        """Step k's fix, when one is taken, into the queue."""
        plant = self.stepper
        if k % self.fix_every == 0:
            if plant.fixes:
                self._fixes[k] = plant.fixes[0][2][0].copy()
            else:
                self._fixes[k] = self.sensors.fix(k // self.fix_every, plant.pose)[0]

    def _sense(self, k: int) -> None:
        """The plant's measurement of step k (exactly once per k), recorded with the true pose."""
        self.hist_pose[k] = self.stepper.pose[0]
        self.hist_meas[k] = self.stepper.sense(k)[0]
        self._take_fix(k)

    def _advance(self, k: int, raw: np.ndarray) -> None:
        """Step k of the plant with the raw command ``raw`` (1, 2): saturation and rate limits,
        actuation delay, lag, geometry, slip, motion; the gyro sample of the step."""
        plant = self.stepper
        limited, _ = plant.limit(raw)
        self.hist_cmd[k] = limited[0]
        exe = plant.actuate(k, limited)
        self._last_exec = exe
        self._gyro[k] = float(plant.gyro[0][1][0] if plant.gyro
                              else self.sensors.gyro(k, exe[:, 1])[0])
        self.k = k + 1

    def _publish_sensors(self, j: int, origin_ns: int = 0) -> None:
        """With the odometry of step j: the gyro sample of step j - 1 on ``imu`` and the fix
        taken at step i = j - d_s (when one was) on ``fix``, each stamped when taken (steps are
        counted from ``origin_ns``)."""
        i = j - self.d_s
        fix = self._fixes.get(i)
        if fix is not None:
            msg = self.fix_msg
            ns_to_time(origin_ns + seconds_to_ns(i * self.dt), msg.header.stamp)
            p = msg.pose.pose
            p.position.x, p.position.y = float(fix[0]), float(fix[1])
            p.orientation.z, p.orientation.w = math.sin(0.5 * fix[2]), math.cos(0.5 * fix[2])
            self.fix_pub.publish(msg)
        rate = self._gyro.get(j - 1)
        if rate is not None:
            ns_to_time(origin_ns + seconds_to_ns((j - 1) * self.dt), self.imu_msg.header.stamp)
            self.imu_msg.angular_velocity.z = float(rate)
            self.imu_pub.publish(self.imu_msg)

    def _send_step(self, k: int, j: int | None, origin_ns: int = 0) -> None:
        """Publish the clock (t_k), the odometry of step j (None: none yet) and the ground truth
        of step k (sent again, all of it, when the command is late); t_k = origin + k dt."""
        stamp_ns = origin_ns + seconds_to_ns(k * self.dt)
        if self.clock_pub is not None and self.clock_pub.get_subscription_count():
            ns_to_time(stamp_ns, self.clock_msg.clock)
            self.clock_pub.publish(self.clock_msg)
        if j is not None:
            self._publish_sensors(j, origin_ns)
            self._publish_odom(self.odom_pub, self.odom_msg, self._odom_raw, self.hist_meas[j],
                               origin_ns + seconds_to_ns(j * self.dt))
        if self.truth_pub.get_subscription_count():
            self._publish_odom(self.truth_pub, self.truth_msg, self._truth_raw,
                               self.hist_pose[k], stamp_ns)

    def _run_lockstep(self, executor: SingleThreadedExecutor, stop: threading.Event) -> None:
        dt = self.dt
        stamped = self._cmd_stamped
        plant = self.stepper
        d_s = self.d_s
        zero = np.zeros((1, 2))
        cmd = np.zeros((1, 2))
        waiter = SubscriptionWaiter(self, [self._cmd_sub], executor)
        clock = time.monotonic
        while self.k < self.steps and not stop.is_set():
            k = self.k
            self._sense(k)
            self.hist_stamp[k] = seconds_to_ns(k * dt)
            raw = zero
            if k >= d_s:
                j = k - d_s
                odom_ns = seconds_to_ns(j * dt)
                self.hist_odom_stamp[k] = odom_ns
                self._cmd = None
                self._cmd_event = False
                self._send_step(k, j)
                sent = clock()
                t_wait = sent
                while not stop.is_set():
                    if self._cmd_event:
                        self._cmd_event = False
                        c = self._cmd
                        if c is not None and (not stamped or c[2] == odom_ns):
                            break
                    waiter.wait(TICK)
                    if not self._cmd_event and clock() - sent > self.cfg.resend_timeout:
                        self.resent += 1
                        self._send_step(k, j)
                        sent = clock()
                else:
                    return
                self.wait_s += clock() - t_wait
                cmd[0, 0] = c[0]
                cmd[0, 1] = c[1]
                raw = cmd
                self._fixes.pop(j - d_s, None)
                self._gyro.pop(j - 1, None)
            else:
                self._send_step(k, None)
            self._advance(k, raw)
        self.pose = plant.pose

    # ---- real time ------------------------------------------------------------------------
    def _run_realtime(self, executor: SingleThreadedExecutor, stop: threading.Event) -> None:
        period = 1.0 / self.cfg.rate_hz
        if self.cfg.sync_to_reference:
            origin = self._prime(executor, stop)
            if origin is None:
                return
            self.start_ns = origin
            self._loop_start = time.monotonic()
            self._send(0, origin)   # step 0 again, at its time (measured once, in _prime)
        else:
            self.start_ns = self.get_clock().now().nanoseconds
            self._loop_start = time.monotonic()
            self._publish_step(0, self.start_ns)
        self._t_prev = time.monotonic()
        self._arrivals = []
        self._timer = self.create_timer(period, self._on_tick)
        while not stop.is_set() and self.k < self.steps:
            executor.spin_once()
        self.destroy_timer(self._timer)
        self._timer = None

    def _prime(self, executor: SingleThreadedExecutor, stop: threading.Event) -> int | None:
        """Agree on the time of step 0 with a reference that starts on the first odometry.

        The odometry of step 0 is sent ahead, stamped ``now + START_LEAD``; the reference answers
        with a path starting at that stamp (``start: first_odom``) and the controller holds both
        before step 0. If the path does not come in time, step 0 is announced again, later.
        Returns the origin (ns), or None when stopped.
        """
        self.get_logger().info(WAITING_FOR_REFERENCE)
        stamp = self.get_clock().now().nanoseconds + seconds_to_ns(START_LEAD)
        self._announcing = True
        try:
            return self._announce(executor, stop, stamp)
        finally:
            self._announcing = False

    def _announce(self, executor: SingleThreadedExecutor, stop: threading.Event,
                  stamp: int) -> int | None:
        """The handshake of :meth:`_prime` (while ``_announcing``): the origin, or None."""
        self._publish_step(0, stamp)
        while not stop.is_set():
            executor.spin_once()
            now = self.get_clock().now().nanoseconds
            origin = self._path_origin
            if origin is not None:
                if origin - now > seconds_to_ns(0.05):
                    break
                raise ConfigError(f'reference/path came {(now - origin) * 1e-9:.3f} s after '
                                  'its own start; cannot take step 0 at its time')
            if now > stamp - seconds_to_ns(0.2):   # no answer yet: announce step 0 again, later
                stamp = now + seconds_to_ns(START_LEAD)
                self.hist_stamp[0] = stamp
                self._send(0, stamp)
                self.get_logger().info('reference did not answer in time; step 0 announced '
                                       'again')
        else:
            return None
        origin = int(origin)
        if origin != stamp:
            self.hist_stamp[0] = origin
        end = time.monotonic() + (origin - self.get_clock().now().nanoseconds) * 1e-9
        while time.monotonic() < end - 0.002:
            executor.spin_once()   # the wake-up timer bounds each wait to TICK
            if stop.is_set():
                return None
            time.sleep(max(0.0, min(0.01, end - time.monotonic() - 0.002)))
        while self.get_clock().now().nanoseconds < origin:
            pass
        return origin

    def _on_tick(self) -> None:
        """Integrate the period that just ended, then measure and publish the next step."""
        if self.k >= self.steps:
            return
        if self.plant_rt:
            self._on_tick_plant()
            return
        now = time.monotonic()
        k = self.k
        period = 1.0 / self.cfg.rate_hz
        span = max(now - self._t_prev, 1e-9)
        if span > 1.5 * period:
            self.late += 1
        timeout = self.cfg.cmd_timeout
        # piecewise zero-order hold: the command in force at the start, then each arrival
        pieces: list[tuple[float, float, float]] = []
        prev = self._held
        arrivals = self._arrivals
        self._arrivals = []
        if not arrivals and k > 0 and self._cmd is not None:
            self.missed += 1
        start_cmd = prev if prev is not None and self._t_prev - prev[0] <= timeout else None
        pieces.append((self._t_prev, *(start_cmd[1:] if start_cmd else (0.0, 0.0))))
        for a in arrivals:
            pieces.append((min(max(a[0], self._t_prev), now), a[1], a[2]))
        if arrivals:
            self._held = arrivals[-1]
        cmd = np.zeros((1, 2))
        sat = np.zeros((1, 2))
        for i, (t0, v, w) in enumerate(pieces):
            t1 = pieces[i + 1][0] if i + 1 < len(pieces) else now
            if t1 <= t0:
                continue
            cmd[0, 0], cmd[0, 1] = v, w
            sat = self._apply(k, cmd, self.dt * (t1 - t0) / span)
        self.hist_cmd[k] = sat[0]
        self._t_prev = now
        self.k = k + 1
        if self.k < self.steps:
            self._publish_step(self.k, self.start_ns + seconds_to_ns(self.k * self.dt))

    def _on_tick_plant(self) -> None:
        """The plant's step k over the period that just ended, with the last command received by
        now (held while younger than cmd_timeout), then the measurement of step k + 1."""
        now = time.monotonic()
        k = self.k
        if now - self._t_prev > 1.5 / self.cfg.rate_hz:
            self.late += 1
        arrivals = self._arrivals
        self._arrivals = []
        if not arrivals and k > 0 and self._cmd is not None:
            self.missed += 1
        if arrivals:
            self._held = arrivals[-1]
        raw = np.zeros((1, 2))
        held = self._held
        if held is not None and now - held[0] <= self.cfg.cmd_timeout:
            raw[0, 0], raw[0, 1] = held[1], held[2]
        if self.hist_odom_stamp[k] >= 0 and (not arrivals or arrivals[-1][0] < self._sent_at):
            self.stale += 1          # no answer to this step's odometry within its period
        self._advance(k, raw)
        self.pose = self.stepper.pose
        self._t_prev = now
        if self.k < self.steps:
            self._publish_step(self.k, self.start_ns + seconds_to_ns(self.k * self.dt))

    # ---- end ------------------------------------------------------------------------------
    def _finish(self) -> None:
        self.get_logger().info(
            f'done: {self.steps} steps in {self.loop_s:.3f} s, resent {self.resent}, missed '
            f'{self.missed}, late {self.late}')
        path = self.cfg.report_path
        if not path:
            return
        cfg = self.cfg
        report = {
            'mode': cfg.mode, 'trajectory': cfg.trajectory, 'scenario': cfg.scenario,
            'seed': cfg.seed, 'trial': cfg.trial, 'dt': self.dt, 'steps': self.steps,
            'start_ns': self.start_ns, 'resent': self.resent, 'missed': self.missed,
            'late': self.late, 'stale': self.stale, 'loop_s': self.loop_s,
            'wait_s': self.wait_s,
            't': (np.arange(self.steps) * self.dt).tolist(),
            'stamp_ns': self.hist_stamp.tolist(),
            'odom_stamp_ns': (self.hist_odom_stamp if not self.realtime or self.plant_rt
                              else self.hist_stamp).tolist(),
            'plant': self.plant.as_dict(),
            'pose': self.hist_pose.tolist(), 'pose_meas': self.hist_meas.tolist(),
            'cmd': self.hist_cmd.tolist(), 'final_pose': self.pose[0].tolist(),
        }
        out = FilePath(path)
        tmp = out.with_name(out.name + '.tmp')
        tmp.write_text(json.dumps(report))
        tmp.replace(out)


def main(args: Sequence[str] | None = None) -> int:
    return main_for(KinematicSim, args, prog='kinematic_sim')


if __name__ == '__main__':
    raise SystemExit(main())
