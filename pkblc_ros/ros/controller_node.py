"""controller: any registered tracking law behind cmd_vel, usable on a real robot.

``ros2 run pkblc_ros controller --ros-args -p law:=pkblc``

* ``law`` selects the law (read-only); its gains are the parameters ``<law>.<field>`` declared from
  the law's params dataclass (description, unit, range), validated on set (a violation is rejected
  with its reason) and applied live; the robot limits are ``robot.<field>``.
* The reference is a stamped ``reference/path`` (nav_msgs/Path, transient-local) from the
  reference node or any planner, turned into a core :class:`TimedPath`; it is evaluated at the
  odometry stamp.
* Output: ``cmd_vel`` (Twist, or TwistStamped with ``enable_stamped_cmd_vel``), optionally
  ``wheel_speeds`` ([left, right] rad/s), and ``~/tracking`` (layout
  :data:`pkblc_ros.topics.TRACKING_FIELDS`) for every command while it has a subscriber; with
  ``report_path`` every command's row goes to that JSON file at exit.
* Safety: non-finite or degenerate odometry is rejected (counted, throttled warning); the command
  is zero when odometry is older than ``odom_timeout``, the reference is missing, stale
  (``reference_timeout``), not started or ended, and on SIGINT / SIGTERM before exit. Commands go
  through the core saturation, so nothing non-finite or beyond a limit is ever published.

Modes: ``realtime`` runs a timer at ``rate_hz`` from the latest odometry (law dt = 1 / rate_hz);
``lockstep`` computes on each odometry message immediately (law dt = ``dt``), stamps a TwistStamped
with the odometry stamp, answers a repeated odometry with the same command, and subscribes to the
odometry only once it holds a reference (so the simulator's wait for subscribers also waits for
it).
"""
from __future__ import annotations

import array
import dataclasses
import json
import math
import threading
import time
from collections.abc import Mapping, Sequence
from pathlib import Path as FilePath
from typing import Any

from geometry_msgs.msg import Twist, TwistStamped
from nav_msgs.msg import Odometry, Path
import numpy as np
from rclpy.duration import Duration
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.qos_overriding_options import QoSOverridingOptions
from rclpy.serialization import deserialize_message
from rclpy.subscription import Subscription
from rclpy.timer import Timer
from std_msgs.msg import Float64MultiArray

from pkblc_ros import topics
from pkblc_ros.core.laws import law_class, make_law
from pkblc_ros.cdr import odometry_from_cdr
from pkblc_ros.core.laws.base import Law, Reference
from pkblc_ros.core.laws.pkblc import lyapunov_rate
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.robot import RobotParams, saturate, twist_to_wheels
from pkblc_ros.core.tracking import body_errors
from pkblc_ros.core.trajectories import RefSample, TimedPath
from pkblc_ros.errors import ConfigError
from pkblc_ros.ros.conversions import (ns_to_time, odometry_pose, path_to_timed_path,
                                       PathSampler, quaternion_to_yaw, time_to_ns,
                                       tracking_message)
from pkblc_ros.ros.node_main import main_for, PkblcNode, SubscriptionWaiter, TICK
from pkblc_ros.ros.params import ParamsBinding
from pkblc_ros.ros.raw import try_template
from pkblc_ros.topics import TRACKING_FIELDS

_NAN = float('nan')
_IDX = {name: i for i, name in enumerate(TRACKING_FIELDS)}

TRACKING_INPUTS = ('odom_stamp', 't_ref', 'x', 'y', 'theta', 'x_d', 'y_d', 'theta_d', 'v_d',
                   'v_raw', 'omega_raw', 'saturated', 'v', 'omega', 'law')
"""What a command's ``~/tracking`` row is computed from (:func:`tracking_rows`): odometry stamp
(s), reference time, measured pose, reference pose and speed, law output, saturation flag, command
sent, and the index of the law (gains) in force. A zero command has NaN for the pose, reference
and law output (and for odom_stamp when it answers no odometry)."""
_IN = {name: i for i, name in enumerate(TRACKING_INPUTS)}


def tracking_rows(inputs: np.ndarray, laws: Mapping[int, Law]) -> np.ndarray:
    """``~/tracking`` rows (N, len(TRACKING_FIELDS)) of N commands' ``inputs`` (N,
    len(TRACKING_INPUTS)); ``laws[i]`` is the law whose V (and, for P-KBLC, nominal V_dot) the
    rows with ``law == i`` get. One vectorised evaluation for a whole run (the report) or one row
    (the live topic), so both give the same bits."""
    n = inputs.shape[0]
    col = inputs.T
    pose = inputs[:, _IN['x']:_IN['theta'] + 1]
    ref = RefSample(t=col[_IN['t_ref']], x=col[_IN['x_d']], y=col[_IN['y_d']],
                    theta=col[_IN['theta_d']], v=col[_IN['v_d']], omega=None, dx=None, dy=None,
                    ddx=None, ddy=None)   # body_errors reads the pose only
    e_x, e_y, e_th = body_errors(pose, ref)
    out = np.full((n, len(TRACKING_FIELDS)), np.nan)
    for name in ('odom_stamp', 't_ref', 'saturated', 'v_raw', 'omega_raw', 'v', 'omega'):
        out[:, _IDX[name]] = col[_IN[name]]
    out[:, _IDX['e_x']] = e_x
    out[:, _IDX['e_y']] = e_y
    out[:, _IDX['e_theta']] = e_th
    out[:, _IDX['distance']] = np.hypot(col[_IN['x_d']] - col[_IN['x']],
                                        col[_IN['y_d']] - col[_IN['y']])
    which = col[_IN['law']]
    for i, law in laws.items():
        rows = which == i
        if not rows.any():
            continue
        lyap = law.lyapunov((e_x[rows], e_y[rows], e_th[rows]))
        if lyap is not None:
            out[rows, _IDX['V']] = lyap
        if law.name == 'pkblc':
            out[rows, _IDX['V_dot_bound']] = lyapunov_rate(e_x[rows], e_th[rows],
                                                           col[_IN['v_d']][rows], law.params)
    return out


@dataclasses.dataclass(frozen=True)
class ControllerNodeParams(Params):
    """The controller node's own parameters (gains are ``<law>.*``, limits ``robot.*``)."""

    PREFIX = ''

    law: str = spec('pkblc', description='tracking law (see pkblc_ros.core.laws.LAW_NAMES)',
                    read_only=True)
    mode: str = spec('realtime', description='realtime: timer at rate_hz from the latest '
                     'odometry; lockstep: compute on each odometry message',
                     one_of=('realtime', 'lockstep'), read_only=True)
    rate_hz: float = spec(50.0, description='real-time control rate', unit='Hz', gt=0.0,
                          read_only=True)
    dt: float = spec(0.02, description='control period given to the law in lock-step mode',
                     unit='s', gt=0.0, read_only=True)
    odom_timeout: float = spec(0.25, description='zero command when the latest odometry is '
                               'older than this (by arrival)', unit='s', gt=0.0)
    reference_timeout: float = spec(0.0, description='zero command when the reference path is '
                                    'older than this (by arrival); 0 = a path never goes stale',
                                    unit='s', gt_eq=0.0)
    enable_stamped_cmd_vel: bool = spec(False, description='publish geometry_msgs/TwistStamped '
                                        '(ros2_control Jazzy diff_drive_controller) instead of '
                                        'Twist', read_only=True)
    publish_wheel_speeds: bool = spec(False, description='also publish wheel_speeds [left, '
                                      'right] rad/s', read_only=True)
    odom_frame: str = spec('odom', description='expected frame of odometry and reference',
                           read_only=True)
    base_frame: str = spec('base_link', description='frame of the robot (TwistStamped header)',
                           read_only=True)
    odom_trigger: bool = spec(True, description='real time: a new odometry message runs the '
                              'control step at once and re-phases the timer to it; the timer runs '
                              'the step from the latest odometry when none came for a period',
                              read_only=True)
    warn_period: float = spec(2.0, description='minimum time between repeated warnings',
                              unit='s', gt=0.0)
    report_path: str = spec('', description='at exit, write every ~/tracking row of the run '
                            'and the counters to this JSON file (empty = none; for finite runs: '
                            'the rows are kept in memory, 120 bytes a command)',
                            read_only=True)


class Controller(PkblcNode):
    """The controller node (see the module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__('controller', **kwargs)
        self.cfg = ParamsBinding(self, ControllerNodeParams, prefix='',
                                 on_change=self._on_node_params).value
        cfg = self.cfg
        self.law_name = cfg.law
        law_cls = law_class(cfg.law)   # unknown law -> ConfigError listing the valid ones
        self._robot_params = ParamsBinding(self, RobotParams, prefix='robot',
                                           on_change=self._on_robot)
        self._gains = ParamsBinding(self, law_cls.Params, prefix=cfg.law,
                                    on_change=self._on_gains)
        self.robot: RobotParams = self._robot_params.value
        self.law: Law = make_law(cfg.law, self._gains.value, self.robot)  # the current one
        self.state = self.law.init_state(1)
        self.lockstep = cfg.mode == 'lockstep'
        self.period = 1.0 / cfg.rate_hz
        self.law_dt = cfg.dt if self.lockstep else self.period

        self.path: TimedPath | None = None
        self.sampler: PathSampler | None = None
        self.path_origin_ns = 0
        self.path_received = 0.0
        self.odom: tuple[float, float, float] | None = None
        self.odom_ns = 0
        self.odom_received = 0.0
        self.rejected = 0
        self.out_of_order = 0
        self.commands = 0
        self.zero_commands = 0
        self.missed = 0
        self._last_tick = 0.0
        self._last_key: int | None = None
        self._last_cmd = (0.0, 0.0)
        self._pose = np.zeros((1, 3))
        self._zero_reason = ''

        reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                              durability=DurabilityPolicy.VOLATILE,
                              history=HistoryPolicy.KEEP_LAST)
        qos_opts = QoSOverridingOptions.with_default_policies()
        # every message of the hot path is serialized once and patched per publish (ros.raw)
        log = self.get_logger()
        if cfg.enable_stamped_cmd_vel:
            self.cmd_msg: Twist | TwistStamped = TwistStamped()
            self.cmd_msg.header.frame_id = cfg.base_frame
            self._twist = self.cmd_msg.twist
            self.cmd_pub = self.create_publisher(TwistStamped, topics.CMD_VEL, reliable,
                                                 qos_overriding_options=qos_opts)
            self._cmd_raw = try_template(self.cmd_msg, ('twist.linear.x', 'twist.angular.z'),
                                         ('header.stamp',), logger=log)
        else:
            self.cmd_msg = Twist()
            self._twist = self.cmd_msg
            self.cmd_pub = self.create_publisher(Twist, topics.CMD_VEL, reliable,
                                                 qos_overriding_options=qos_opts)
            self._cmd_raw = try_template(self.cmd_msg, ('linear.x', 'angular.z'), logger=log)
        self.wheel_pub = None
        if cfg.publish_wheel_speeds:
            self.wheel_msg = Float64MultiArray()
            self.wheel_msg.data = [0.0, 0.0]
            self.wheel_pub = self.create_publisher(Float64MultiArray, topics.WHEEL_SPEEDS,
                                                   reliable, qos_overriding_options=qos_opts)
            self._wheel_raw = try_template(self.wheel_msg, ('data[0]', 'data[1]'), logger=log)
        track_qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                               durability=DurabilityPolicy.VOLATILE,
                               history=HistoryPolicy.KEEP_LAST)
        self.tracking_pub = self.create_publisher(Float64MultiArray, '~/tracking', track_qos)
        self.tracking_msg = tracking_message()
        # an array.array('d') takes the generated setter's fast path (no per-element checks)
        self.tracking_msg.data = array.array('d', [_NAN] * len(TRACKING_FIELDS))
        # report_path: the inputs of every command's row, evaluated at exit (tracking_rows)
        self._report_inputs: array.array[float] | None = (
            array.array('d') if cfg.report_path else None)
        self._inputs = array.array('d', [_NAN] * len(TRACKING_INPUTS))
        self._laws: list[Law] = [self.law]   # every law (gains) in force during the run
        self._tracking_raw = try_template(
            self.tracking_msg, [f'data[{i}]' for i in range(len(TRACKING_FIELDS))], logger=log)

        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL,
                             history=HistoryPolicy.KEEP_LAST)
        self.create_subscription(Path, topics.REFERENCE_PATH, self._on_path, latched)
        # sensor-compatible: a best-effort subscription matches reliable and best-effort writers
        self._odom_qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT,
                                    durability=DurabilityPolicy.VOLATILE,
                                    history=HistoryPolicy.KEEP_LAST)
        self._odom_sub: Subscription | None = None
        self._timer: Timer | None = None
        self._last_odom_step = 0.0
        if not self.lockstep:
            self._subscribe_odom()
            self._last_tick = time.monotonic()
            self._timer = self.create_timer(self.period, self._on_timer)
        self.get_logger().info(
            f'ready: law {cfg.law}, {cfg.mode}'
            + ('' if self.lockstep else f' at {cfg.rate_hz} Hz')
            + f', {"TwistStamped" if cfg.enable_stamped_cmd_vel else "Twist"} on '
            f'{self.cmd_pub.topic_name}')

    # ---- parameters -----------------------------------------------------------------------
    def _on_gains(self, old: Params, new: Params) -> None:
        self.law = make_law(self.law_name, new, self.robot)
        self._new_law()
        self.get_logger().info(f'{self.law_name} gains: {new.as_dict()}')

    def _on_robot(self, old: RobotParams, new: RobotParams) -> None:
        self.robot = new
        self.law = make_law(self.law_name, self._gains.value, new)
        self._new_law()

    def _new_law(self) -> None:
        """The report keeps every law in force (its rows' V use their own gains); without a
        report only the current one is kept."""
        if self._report_inputs is not None:
            self._laws.append(self.law)
        else:
            self._laws = [self.law]

    def _on_node_params(self, old: ControllerNodeParams, new: ControllerNodeParams) -> None:
        self.cfg = new

    # ---- inputs ---------------------------------------------------------------------------
    def _subscribe_odom(self) -> None:
        # raw: the few fields needed are read from the CDR bytes (odometry_from_cdr)
        self._odom_sub = self.create_subscription(
            Odometry, topics.ODOM, self._on_odom_raw, self._odom_qos,
            qos_overriding_options=QoSOverridingOptions.with_default_policies(), raw=True)

    def _warn(self, text: str) -> None:
        self.get_logger().warning(text, throttle_duration_sec=self.cfg.warn_period)

    def _on_path(self, msg: Path) -> None:
        try:
            path, origin = path_to_timed_path(msg)
        except ConfigError as err:
            self._warn(f'reference path rejected: {err}')
            return
        if msg.header.frame_id and msg.header.frame_id != self.cfg.odom_frame:
            self._warn(f'reference path is in frame {msg.header.frame_id!r}, expected '
                       f'{self.cfg.odom_frame!r} (no transform is applied)')
        self.path, self.path_origin_ns = path, origin
        self.sampler = PathSampler(path)
        self.path_received = time.monotonic()
        self.get_logger().info(
            f'reference: {len(msg.poses)} poses over {path.span:.3f} s, starting at '
            f'{origin * 1e-9:.9f} s')
        if self.lockstep and self._odom_sub is None:
            self._subscribe_odom()

    def _on_odom_raw(self, raw: bytes) -> None:
        fast = odometry_from_cdr(raw)
        if fast is None:
            msg = deserialize_message(raw, Odometry)
            self._on_odom(time_to_ns(msg.header.stamp), msg.header.frame_id, odometry_pose(msg))
            return
        stamp_ns, frame, (x, y, _, qx, qy, qz, qw) = fast
        pose: tuple[float, float, float] | None = None
        if all(math.isfinite(v) for v in (x, y, qx, qy, qz, qw)) \
                and qx * qx + qy * qy + qz * qz + qw * qw >= 1e-6:
            pose = (x, y, quaternion_to_yaw(qx, qy, qz, qw))
        self._on_odom(stamp_ns, frame, pose)

    def _on_odom(self, stamp_ns: int, frame: str,
                 pose: tuple[float, float, float] | None) -> None:
        """One odometry message: its stamp, frame and pose (None = non-finite or degenerate)."""
        if pose is None:
            self.rejected += 1
            self._warn(f'odometry rejected (non-finite or degenerate pose); {self.rejected} '
                       'so far')
            return
        if frame and frame != self.cfg.odom_frame:
            self._warn(f'odometry is in frame {frame!r}, expected {self.cfg.odom_frame!r}')
        if self.lockstep:
            if stamp_ns == self._last_key:   # the simulator sent this step again
                self._publish(self._last_cmd[0], self._last_cmd[1], stamp_ns)
                return
            self._last_key = stamp_ns
            self.odom, self.odom_ns = pose, stamp_ns
            self._control(pose, stamp_ns, stamp_ns)
            return
        if self.odom is not None and stamp_ns < self.odom_ns:
            self.out_of_order += 1
            self._warn(f'odometry older than the previous one ignored; {self.out_of_order} '
                       'so far')
            return
        self.odom, self.odom_ns = pose, stamp_ns
        now = time.monotonic()
        self.odom_received = now
        if self.cfg.odom_trigger and now - self._last_odom_step >= 0.5 * self.period:
            # the step runs now, and the timer is re-phased so that it only steps (from the
            # latest odometry) when the next odometry is more than a period late
            self._last_odom_step = now
            if self._timer is not None:
                self._timer.reset()
            self._step(now)

    def _on_timer(self) -> None:
        self._step(time.monotonic())

    def _step(self, now: float) -> None:
        """One real-time control period from the latest odometry."""
        gap = now - self._last_tick
        if gap > 1.5 * self.period:
            self.missed += int(round(gap / self.period)) - 1
        self._last_tick = now
        cmd_stamp = self.get_clock().now().nanoseconds
        if self.odom is None:
            self._zero('no odometry yet', cmd_stamp)
            return
        if now - self.odom_received > self.cfg.odom_timeout:
            self._zero('odometry is stale', cmd_stamp)
            return
        self._control(self.odom, self.odom_ns, cmd_stamp)

    # ---- control --------------------------------------------------------------------------
    def _control(self, pose: tuple[float, float, float], odom_ns: int, cmd_ns: int) -> None:
        path = self.path
        if path is None:
            self._zero('no reference path', cmd_ns, odom_ns)
            return
        rt = self.cfg.reference_timeout
        if rt > 0.0 and time.monotonic() - self.path_received > rt:
            self._zero('reference path is stale', cmd_ns, odom_ns)
            return
        tau = (odom_ns - self.path_origin_ns) * 1e-9
        if tau < path.t_start:
            self._zero('reference has not started', cmd_ns, odom_ns)
            return
        if tau > path.t_end:
            self._zero('reference has ended', cmd_ns, odom_ns)
            return
        assert self.sampler is not None   # set with the path
        sample = self.sampler.sample(tau)
        ref = Reference(t=tau, sample=sample, trajectory=path)
        p = self._pose
        p[0, 0], p[0, 1], p[0, 2] = pose
        raw, self.state = self.law.step(tau, p, ref, self.state, self.law_dt)
        cmd, sat = saturate(raw, self.robot)
        v, w = float(cmd[0, 0]), float(cmd[0, 1])
        if not self._within_limits(v, w):   # defence in depth; saturate already guarantees it
            v, w = 0.0, 0.0
        self._zero_reason = ''
        self._publish(v, w, cmd_ns)
        self._last_cmd = (v, w)
        self.commands += 1
        self._track_inputs(odom_ns * 1e-9, tau, pose, (sample.x, sample.y, sample.theta, sample.v),
                           (float(raw[0, 0]), float(raw[0, 1])), 1.0 if bool(sat[0]) else 0.0,
                           v, w)

    def _track_inputs(self, odom_s: float, tau: float, pose: Sequence[float],
                      ref: Sequence[float], raw: Sequence[float], saturated: float, v: float,
                      w: float) -> None:
        """Keep this command's row inputs for the report; compute and publish the row only when
        ``~/tracking`` has a subscriber (a bag recorder or a monitor would be counted)."""
        inp = self._inputs
        inp[_IN['odom_stamp']], inp[_IN['t_ref']] = odom_s, tau
        inp[_IN['x']], inp[_IN['y']], inp[_IN['theta']] = pose
        inp[_IN['x_d']], inp[_IN['y_d']], inp[_IN['theta_d']], inp[_IN['v_d']] = ref
        inp[_IN['v_raw']], inp[_IN['omega_raw']] = raw
        inp[_IN['saturated']], inp[_IN['v']], inp[_IN['omega']] = saturated, v, w
        inp[_IN['law']] = float(len(self._laws) - 1)
        if self._report_inputs is not None:
            self._report_inputs.extend(inp)
        if not self.tracking_pub.get_subscription_count():
            return
        row = tracking_rows(np.frombuffer(inp, dtype=np.float64)[None, :],
                            {len(self._laws) - 1: self.law})[0].tolist()
        if self._tracking_raw is None:
            self.tracking_msg.data = array.array('d', row)
            self.tracking_pub.publish(self.tracking_msg)
        else:
            self.tracking_pub.publish(self._tracking_raw.bytes(row))

    def _within_limits(self, v: float, w: float) -> bool:
        r = self.robot
        if not (math.isfinite(v) and math.isfinite(w)):
            return False
        lim = 1.0 + 1e-9
        if abs(v) > r.v_max * lim or abs(w) > r.omega_max * lim:
            return False
        lw, two_r = r.wheel_separation * w, 2.0 * r.wheel_radius
        wmax = r.wheel_speed_max * lim
        return abs((2.0 * v - lw) / two_r) <= wmax and abs((2.0 * v + lw) / two_r) <= wmax

    def _zero(self, reason: str, cmd_ns: int, odom_ns: int | None = None) -> None:
        if reason != self._zero_reason:
            self.get_logger().info(f'zero command: {reason}')
            self._zero_reason = reason
        self._publish(0.0, 0.0, cmd_ns)
        self._last_cmd = (0.0, 0.0)
        self.zero_commands += 1
        nan3 = (_NAN, _NAN, _NAN)
        self._track_inputs(odom_ns * 1e-9 if odom_ns is not None else _NAN, _NAN, nan3,
                           nan3 + (_NAN,), nan3[:2], 0.0, 0.0, 0.0)

    def _publish(self, v: float, w: float, stamp_ns: int) -> None:
        stamp_ns = max(stamp_ns, 0)
        if self._cmd_raw is not None:
            self.cmd_pub.publish(self._cmd_raw.bytes((v, w), (stamp_ns,)))
        else:
            self._twist.linear.x = v
            self._twist.angular.z = w
            if isinstance(self.cmd_msg, TwistStamped):
                ns_to_time(stamp_ns, self.cmd_msg.header.stamp)
            self.cmd_pub.publish(self.cmd_msg)
        if self.wheel_pub is not None:
            wheels = twist_to_wheels(np.array([[v, w]]), self.robot)
            left, right = float(wheels[0, 0]), float(wheels[0, 1])
            if self._wheel_raw is not None:
                self.wheel_pub.publish(self._wheel_raw.bytes((left, right)))
            else:
                self.wheel_msg.data = array.array('d', (left, right))
                self.wheel_pub.publish(self.wheel_msg)

    def run(self, executor: SingleThreadedExecutor, stop: threading.Event) -> None:
        """A lean wait on the odometry (and the control timer in real time): the hot loop."""
        while not stop.is_set() and self._odom_sub is None:   # lock-step: until the path came
            executor.spin_once()
        if stop.is_set():
            return
        timers = [self._timer] if self._timer is not None else []
        waiter = SubscriptionWaiter(self, [self._odom_sub], executor, timers=timers)
        while not stop.is_set():
            waiter.wait(TICK)

    # ---- stop -----------------------------------------------------------------------------
    def on_stop(self) -> None:
        """Zero command on SIGINT / SIGTERM, delivered (acknowledged) before the node goes."""
        stamp = self.get_clock().now().nanoseconds
        if self.lockstep and self.odom_ns:
            stamp = max(stamp, self.odom_ns)
        self._publish(0.0, 0.0, stamp)
        self.cmd_pub.wait_for_all_acked(Duration(seconds=1.0))
        if self.wheel_pub is not None:
            self.wheel_pub.wait_for_all_acked(Duration(seconds=1.0))
        self.get_logger().info(
            f'stopped with a zero command: {self.commands} commands, {self.zero_commands} zero, '
            f'{self.missed} missed periods, {self.rejected} odometry rejected')
        if self._report_inputs is not None:
            self._write_report(self.cfg.report_path)

    def _write_report(self, path: str) -> None:
        """The run's ~/tracking rows (the zero command at exit is not one) and counters, as
        JSON, written atomically (a temporary file renamed)."""
        assert self._report_inputs is not None   # called only when there are rows
        inputs = np.frombuffer(self._report_inputs, dtype=np.float64)
        rows = tracking_rows(inputs.reshape(-1, len(TRACKING_INPUTS)),
                             dict(enumerate(self._laws)))
        report = {'law': self.law_name, 'fields': list(TRACKING_FIELDS), 'rows': rows.tolist(),
                  'commands': self.commands, 'zero_commands': self.zero_commands,
                  'missed': self.missed, 'rejected': self.rejected,
                  'out_of_order': self.out_of_order}
        out = FilePath(path)
        tmp = out.with_name(out.name + '.tmp')
        try:
            tmp.write_text(json.dumps(report))
            tmp.replace(out)
        except OSError as err:
            self.get_logger().error(f'report not written to {path}: {err}')


def main(args: Sequence[str] | None = None) -> int:
    return main_for(Controller, args, prog='controller')


if __name__ == '__main__':
    raise SystemExit(main())
