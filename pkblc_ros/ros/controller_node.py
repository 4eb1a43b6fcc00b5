"""controller: any registered tracking law behind cmd_vel, usable on a real robot.

``ros2 run pkblc_ros controller --ros-args -p law:=pkblc``

* ``law`` selects the law (read-only); its gains are the parameters ``<law>.<field>`` declared from
  the law's params dataclass (description, unit, range), validated on set (a violation is rejected
  with its reason) and applied live; the robot limits are ``robot.<field>`` (``robot.accel_v``,
  ``robot.accel_omega``: the command's rate limits, 0 = off).
* The reference is ``reference/path`` (nav_msgs/Path, transient-local) from the reference node or
  any planner, read from its CDR bytes and turned into a core :class:`TimedPath` on a worker
  thread (:mod:`pkblc_ros.ros.path_ingest`): timed by its stamps, or by a velocity profile when
  they do not increase (``path_timing``); it is evaluated at the odometry stamp. A new path takes
  over as soon as it is ready; a rejected one stops the robot until a good one comes.
* Or, with ``trajectory`` set (e.g. ``trajectory:=figure_eight``, shape ``<trajectory>.*``), the
  reference is that core trajectory itself, evaluated analytically at the odometry stamp (pose,
  v_d and omega_d exact, the values the core simulator uses; held at its end like a path), from
  ``trajectory_start``: time zero (sim time) or the first odometry's stamp. ``reference/path`` is
  then not subscribed, and the reference never goes stale (``reference_timeout``).
* Output: ``cmd_vel`` (Twist, or TwistStamped with ``enable_stamped_cmd_vel``), optionally
  ``wheel_speeds`` ([left, right] rad/s), and ``~/tracking`` (layout
  :data:`pkblc_ros.core.tracking.TRACKING_FIELDS`) for every command while it has a subscriber;
  with ``report_path`` every command's row goes to that JSON file at exit.
* Every command goes through the core saturation, then the rate limit (zero commands too: a stop
  ramps down at the limits), except the final zero on SIGINT / SIGTERM. When the command is zero
  instead of the law's is decided in one place, :func:`pkblc_ros.core.commanding.zero_reason`.
* A managed node (:mod:`rclpy.lifecycle`): with ``autostart`` (default) it configures and
  activates itself at start-up; with ``autostart:=false`` it waits unconfigured for
  ``~/change_state`` (a lifecycle manager). Parameters are declared at start-up; configure builds
  the law, publishers and subscriptions; inactive, it sends nothing (deactivate sends one zero
  command). ``~/enable`` (std_srvs/SetBool) pauses (zero through the rate limit) and resumes;
  ``/diagnostics`` and ``~/local_plan`` report while configured
  (:mod:`pkblc_ros.ros.supervision`). Warnings are throttled per reason (``warn_period``).

Modes: ``realtime`` sends exactly one command per period of ``rate_hz`` from the latest odometry
(law dt = the period), phase-locked to the odometry with ``odom_trigger``; ``lockstep`` computes
on each odometry message immediately (law dt = ``dt``), stamps a TwistStamped with the odometry
stamp, answers a repeated odometry with the same command, and subscribes to the odometry only once
it holds a reference (so the simulator's wait for subscribers also waits for it).
"""
from __future__ import annotations

import array
import dataclasses
import json
import math
import os
import subprocess
import sys
import threading
import time
from collections.abc import Sequence
from pathlib import Path as FilePath
from typing import Any

from geometry_msgs.msg import Twist, TwistStamped
from nav_msgs.msg import Odometry, Path
import numpy as np
from rclpy.duration import Duration
from rclpy.executors import SingleThreadedExecutor
from rclpy.lifecycle import LifecycleNodeMixin, LifecycleState, TransitionCallbackReturn
from rclpy.qos_overriding_options import QoSOverridingOptions
from rclpy.serialization import deserialize_message
from rclpy.subscription import Subscription
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import SetBool

from pkblc_ros import topics
from pkblc_ros.core.commanding import PathState, Situation, zero_reason, ZeroReason
from pkblc_ros.core.health import DiagnosticsParams, INACTIVE, ZeroCommandLog
from pkblc_ros.core.laws import law_class, make_law
from pkblc_ros.cdr import odometry_from_cdr
from pkblc_ros.core.laws.base import Law, Reference
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.robot import rate_limit, RobotParams, saturate, twist_to_wheels, within_limits
from pkblc_ros.core.tracking import TRACKING_FIELDS, TRACKING_INPUTS, tracking_rows
from pkblc_ros.core.trajectories import (make_trajectory, PathSampler, Trajectory,
                                         TRAJECTORIES, TrajectorySampler)
from pkblc_ros.errors import ConfigError, PkblcError
from pkblc_ros.ros import qos
from pkblc_ros.ros.qos import DURABILITIES, path_qos
from pkblc_ros.ros.conversions import (ns_to_time, odometry_pose, quaternion_to_yaw, time_to_ns,
                                       tracking_message)
from pkblc_ros.ros.node_main import exit_now, main_for, PkblcNode, TICK
from pkblc_ros.ros.logs import ReasonThrottle
from pkblc_ros.ros.params import ParamsBinding
from pkblc_ros.ros.path_ingest import (FRAME_POLICIES, PathRules, PathWorker, prepare_path,
                                       PreparedPath, RejectedPath, TIMINGS)
from pkblc_ros.ros.path_receiver import read_messages
from pkblc_ros.ros.raw import try_template
from pkblc_ros.ros.supervision import Supervision
from pkblc_ros.ros.waiting import make_waiter

__all__ = ['Controller', 'ControllerNodeParams', 'main', 'TRACKING_INPUTS', 'tracking_rows']

_NAN = float('nan')
_IN = {name: i for i, name in enumerate(TRACKING_INPUTS)}
ACK_WAIT = 0.05
"""Longest wait at exit for the final zero to be acknowledged (s): it is published first, and a
reader that does not acknowledge (best-effort, or gone) must not hold the exit up."""
LOCKSTEP_ACK_WAIT = 5.0
"""At the end of a lock-step run, the longest wait for the reliable subscribers' acknowledgements
of the tracking rows and commands (s): a recorder lags a lock-step run on a loaded machine."""
SWITCH_INTERVAL = 0.0005
"""The interpreter's thread switch interval in the controller (s)."""
PLL_GAIN = 0.05
"""Phase lock: each odometry message moves the schedule by this share of its phase error..."""
PLL_SLEW = 0.01
"""... at most this share of a period (so the command interval stays the period)."""
PAUSE = 3.0
"""Phase lock: an odometry interval longer than this many periods is a pause, not the rate."""
LOCK_RANGE = 0.2
"""Phase lock: only to an odometry whose mean interval is within this share of the period."""
GRACE = 0.9
"""Phase lock: when the step is due and this period's odometry has not come yet, wait for it up
to this share of a period (then step from the latest)."""
MARGIN_MIN = 0.025
MARGIN_MAX = 0.3
"""Phase lock: the step is due three standard deviations of the odometry's arrival phase after
its arrival, at least MARGIN_MIN and at most MARGIN_MAX of a period."""


@dataclasses.dataclass(frozen=True)
class ControllerNodeParams(Params):
    """The controller node's own parameters (gains are ``<law>.*``, limits ``robot.*``)."""

    PREFIX = ''

    law: str = spec('pkblc', description='tracking law (see pkblc_ros.core.laws.LAW_NAMES)',
                    read_only=True)
    mode: str = spec('realtime', description='realtime: one command per period of rate_hz from '
                     'the latest odometry; lockstep: compute on each odometry message',
                     one_of=('realtime', 'lockstep'), read_only=True)
    rate_hz: float = spec(50.0, description='real-time control rate', unit='Hz', gt=0.0,
                          read_only=True)
    dt: float = spec(0.02, description='control period given to the law in lock-step mode',
                     unit='s', gt=0.0, read_only=True)
    odom_timeout: float = spec(0.25, description='zero command when the latest odometry is '
                               'older than this (by arrival)', unit='s', gt=0.0)
    reference_timeout: float = spec(0.0, description='zero command when the reference path is '
                                    'older than this (by arrival); 0 = a path never goes stale '
                                    '(a built-in trajectory never does)',
                                    unit='s', gt_eq=0.0)
    enable_stamped_cmd_vel: bool = spec(False, description='publish geometry_msgs/TwistStamped '
                                        '(ros2_control Jazzy diff_drive_controller) instead of '
                                        'Twist', read_only=True)
    publish_wheel_speeds: bool = spec(False, description='also publish wheel_speeds [left, '
                                      'right] rad/s', read_only=True)
    odom_frame: str = spec('odom', description='expected frame of the odometry (and of the '
                           'reference when the odometry names none)', read_only=True)
    base_frame: str = spec('base_link', description='frame of the robot (TwistStamped header)',
                           read_only=True)
    odom_trigger: bool = spec(True, description='real time: phase-lock the control period to the '
                              'odometry (the step is due just after a message arrives; one step '
                              'per period whatever the odometry does)', read_only=True)
    warn_period: float = spec(2.0, description='minimum time between repeated warnings',
                              unit='s', gt=0.0)
    report_path: str = spec('', description='at exit, write every ~/tracking row of the run '
                            'and the counters to this JSON file (empty = none; for finite runs: '
                            'the rows are kept in memory, 120 bytes a command)',
                            read_only=True)
    max_path_poses: int = spec(200_000, description='reject reference paths with more poses',
                               gt=1)
    path_timing: str = spec('auto', description='stamps: the poses\' stamps (strictly '
                            'increasing); profile: a velocity profile along the geometry; auto: '
                            'the stamps when they increase, else a profile', one_of=TIMINGS)
    path_speed: float = spec(0.5, description='cruise speed of a profiled (untimed) path',
                             unit='m/s', gt=0.0)
    path_accel: float = spec(0.5, description='speed change of a profiled path when '
                             'robot.accel_v is 0 (off)', unit='m/s^2', gt=0.0)
    frame_policy: str = spec('reject', description='reject: a path in another frame than the '
                             'odometry is rejected; ignore: taken as is', one_of=FRAME_POLICIES)
    time_jump_threshold: float = spec(1.0, description='odometry time going back by more than '
                                      'this resets the controller (smaller steps back are '
                                      'dropped)', unit='s', gt=0.0)
    clock_offset_warning: float = spec(3.0, description='warn when the odometry is this far '
                                       'outside the span of a new path', unit='s', gt=0.0)
    goal_tolerance: float = spec(0.05, description='after the path\'s end, the robot is at the '
                                 'goal within this distance of its last pose', unit='m', gt=0.0)
    trajectory: str = spec('', description='a core trajectory as the reference instead of '
                           'reference/path (its shape: the parameters named after it), evaluated '
                           'exactly at each odometry stamp; empty = reference/path',
                           one_of=('', *TRAJECTORIES), read_only=True)
    trajectory_start: str = spec('zero', description='time 0 of trajectory: zero (time 0, the '
                                 'sim time of a lock-step run) or first_odom (the stamp of the '
                                 'first odometry)', one_of=('zero', 'first_odom'),
                                 read_only=True)
    path_receiver: bool = spec(True, description='take reference/path in a helper process and '
                               'read it from a pipe (the take of a large plan would stall the '
                               'control loop); false: in this process', read_only=True)
    end_timeout: float = spec(10.0, description='after the path\'s end, stop converging onto its '
                              'last pose after this long', unit='s', gt_eq=0.0)
    path_durability: str = spec('transient_local', description='durability of the path '
                                'subscription: transient_local (a latched reference published '
                                'before the controller started still arrives) or volatile (a '
                                "planner's plan topic, e.g. Nav2's, which a transient-local "
                                'reader does not match)', one_of=DURABILITIES, read_only=True)
    autostart: bool = spec(True, description='configure and activate at start-up; false: stay '
                           'unconfigured until ~/change_state (a lifecycle manager)',
                           read_only=True)
    local_plan_horizon: float = spec(2.0, description='~/local_plan: how far ahead of the '
                                     'reference time', unit='s', gt=0.0)
    local_plan_period: float = spec(0.2, description='time between ~/local_plan messages (built '
                                    'only while it has a subscriber)', unit='s', gt=0.0,
                                    read_only=True)


class Controller(LifecycleNodeMixin, PkblcNode):
    """The controller node (see the module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        PkblcNode.__init__(self, 'controller', **kwargs)
        LifecycleNodeMixin.__init__(self)
        self.cfg = ParamsBinding(self, ControllerNodeParams, prefix='',
                                 on_change=self._on_node_params).value
        cfg = self.cfg
        self.law_name = cfg.law
        law_cls = law_class(cfg.law)   # unknown law -> ConfigError listing the valid ones
        self._robot_params = ParamsBinding(self, RobotParams, prefix='robot',
                                           on_change=self._on_robot)
        self._gains = ParamsBinding(self, law_cls.Params, prefix=cfg.law,
                                    on_change=self._on_gains)
        self._diag_params = ParamsBinding(self, DiagnosticsParams, prefix='diagnostics',
                                          on_change=self._on_diagnostics)
        self.robot: RobotParams = self._robot_params.value
        self.builtin: Trajectory | None = None
        """The core trajectory given by ``trajectory`` (None: the reference is reference/path)."""
        if cfg.trajectory:
            traj_cls = TRAJECTORIES[cfg.trajectory]
            shape = ParamsBinding(self, traj_cls, prefix=cfg.trajectory,
                                  read_only=tuple(f.name for f in traj_cls.fields())).value
            self.builtin = make_trajectory(cfg.trajectory, shape.as_dict())
        self.law: Law = make_law(cfg.law, self._gains.value, self.robot)  # the current one
        self._told = type(self.law).commanded is not Law.commanded
        self.state = self.law.init_state(1)
        self.lockstep = cfg.mode == 'lockstep'
        self.period = 1.0 / cfg.rate_hz
        self.law_dt = cfg.dt if self.lockstep else self.period

        # the reference in force (replaced atomically between two steps)
        self.path: Trajectory | None = None
        self.sampler: PathSampler | TrajectorySampler | None = None
        self.path_state = PathState.NONE
        self.path_origin_ns = 0
        self.path_received = 0.0
        self.path_timing = ''
        self.path_rejection = ''
        self._goal = (0.0, 0.0)
        self._anchor = False             # a profile's origin: set from the next odometry
        self._offset_checked = True
        # the latest odometry
        self.odom: tuple[float, float, float] | None = None
        self.odom_ns = 0
        self.odom_received: float | None = None
        self.odom_frame = ''
        self._odom_interval = 0.0        # smoothed arrival interval (s)
        self._intervals = 0
        self._warned_empty_frame = False
        # counters (read by diagnostics and the report)
        self.rejected = 0
        self.out_of_order = 0
        self.time_jumps = 0
        self.commands = 0
        self.zero_commands = 0
        self.missed = 0
        self.saturated_count = 0
        self.limited_count = 0
        self.paths_accepted = 0
        self.paths_rejected = 0
        self.last_error = _NAN           # position error of the latest law command (m)
        self.last_tau = _NAN
        self.zero_reason: ZeroReason | None = ZeroReason.NO_ODOMETRY
        self._last_key: int | None = None
        self._last_cmd = (0.0, 0.0)
        self._prev = np.zeros((1, 2))    # the command sent last (the rate limit's memory)
        self._pose = np.zeros((1, 3))
        self._logged_reason: ZeroReason | None = None
        self._due = 0.0
        self._phase_var = 0.0
        self._last_step = 0.0
        self.commanding = False
        """True only in the lifecycle's active state: otherwise the node sends nothing."""
        self.enabled = True
        """~/enable: False pauses (a zero command through the rate limit)."""
        self.configured = False
        self.generation = 0
        """Counts configure / cleanup: the hot loop rebuilds its wait set when it changes."""
        self._throttle = ReasonThrottle(self.get_logger(), lambda: self.cfg.warn_period)
        self._zlog = ZeroCommandLog()
        self._max_error = _NAN            # the largest position error since the diagnostics
        self.supervision: Supervision | None = None
        # what configure creates and cleanup destroys (None while unconfigured)
        self._odom_sub: Subscription | None = None
        self._path_sub: Subscription | None = None
        self._receiver: subprocess.Popen[bytes] | None = None
        self._receiver_gone = False
        self.cmd_pub: Any = None
        self.wheel_pub: Any = None
        self.tracking_pub: Any = None
        self._worker: PathWorker | None = None
        self._report_inputs: array.array[float] | None = (
            array.array('d') if cfg.report_path else None)
        self._laws: list[Law] = [self.law]   # every law (gains) in force during the run
        self._inputs = array.array('d', [_NAN] * len(TRACKING_INPUTS))
        self.create_service(SetBool, '~/enable', self._on_enable)
        if cfg.autostart:
            if self.trigger_configure() != TransitionCallbackReturn.SUCCESS:
                raise ConfigError(f'configure failed: {self._failure}')
            self.trigger_activate()

    # ---- lifecycle ------------------------------------------------------------------------
    _failure = ''

    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Parameters read, law built, publishers, subscriptions and reports created."""
        try:
            self._configure()
        except (PkblcError, ValueError) as err:
            self._failure = str(err)
            self.get_logger().error(f'configure failed: {err}')
            self._release()
            return TransitionCallbackReturn.FAILURE
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Commanding from the next control step, from rest (the rate limit's memory is zero)."""
        self._prev[0, 0] = self._prev[0, 1] = 0.0
        self._last_cmd = (0.0, 0.0)
        self.commanding = True
        self.get_logger().info('active: commanding')
        return TransitionCallbackReturn.SUCCESS

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        """One zero command at once, then silence."""
        self.commanding = False
        self._send_final_zero()
        self._logged_reason = None
        self._zlog = ZeroCommandLog()
        self.get_logger().info('inactive: one zero command sent, silent until activated')
        return TransitionCallbackReturn.SUCCESS

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Back to unconfigured: publishers, subscriptions and the path dropped."""
        self._release()
        self.get_logger().info('unconfigured')
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Finalized: a zero command if it was active, the report written, everything released
        (the process stays, answering get_state, until it is stopped)."""
        if self.commanding:
            self.commanding = False
            self._send_final_zero()
        self._finish()
        self._release()
        return TransitionCallbackReturn.SUCCESS

    def on_error(self, state: LifecycleState) -> TransitionCallbackReturn:
        self.commanding = False
        self._release()
        return TransitionCallbackReturn.SUCCESS

    def _on_enable(self, request: SetBool.Request, response: SetBool.Response) -> SetBool.Response:
        self.enabled = bool(request.data)
        what = 'enabled: tracking the current path' if self.enabled else \
            'disabled: zero command (through the rate limit)'
        if not self.commanding:
            what += ' (not active: applies once activated)'
        self.get_logger().info(f'~/enable: {what}')
        response.success = True
        response.message = what
        return response

    def _on_diagnostics(self, old: DiagnosticsParams, new: DiagnosticsParams) -> None:
        if self.supervision is not None:
            self.supervision.params = new

    def _configure(self) -> None:
        cfg = self.cfg
        self.law = make_law(cfg.law, self._gains.value, self.robot)
        self._new_law()
        self.state = self.law.init_state(1)
        self._told = type(self.law).commanded is not Law.commanded

        qos_opts = QoSOverridingOptions.with_default_policies()
        # every message of the hot path is serialized once and patched per publish (ros.raw)
        log = self.get_logger()
        if cfg.enable_stamped_cmd_vel:
            self.cmd_msg: Twist | TwistStamped = TwistStamped()
            self.cmd_msg.header.frame_id = cfg.base_frame
            self._twist = self.cmd_msg.twist
            self.cmd_pub = self.create_publisher(TwistStamped, topics.CMD_VEL, qos.COMMAND,
                                                 qos_overriding_options=qos_opts)
            self._cmd_raw = try_template(self.cmd_msg, ('twist.linear.x', 'twist.angular.z'),
                                         ('header.stamp',), logger=log)
        else:
            self.cmd_msg = Twist()
            self._twist = self.cmd_msg
            self.cmd_pub = self.create_publisher(Twist, topics.CMD_VEL, qos.COMMAND,
                                                 qos_overriding_options=qos_opts)
            self._cmd_raw = try_template(self.cmd_msg, ('linear.x', 'angular.z'), logger=log)
        self.wheel_pub = None
        if cfg.publish_wheel_speeds:
            self.wheel_msg = Float64MultiArray()
            self.wheel_msg.data = [0.0, 0.0]
            self.wheel_pub = self.create_publisher(Float64MultiArray, topics.WHEEL_SPEEDS,
                                                   qos.COMMAND, qos_overriding_options=qos_opts)
            self._wheel_raw = try_template(self.wheel_msg, ('data[0]', 'data[1]'), logger=log)
        self.tracking_pub = self.create_publisher(Float64MultiArray, '~/tracking', qos.TRACKING)
        self.tracking_msg = tracking_message()
        # an array.array('d') takes the generated setter's fast path (no per-element checks)
        self.tracking_msg.data = array.array('d', [_NAN] * len(TRACKING_FIELDS))
        self._tracking_raw = try_template(
            self.tracking_msg, [f'data[{i}]' for i in range(len(TRACKING_FIELDS))], logger=log)

        self._receiver_gone = False
        self._odom_sub = None
        if self.builtin is not None:
            self._install_trajectory(self.builtin)
        else:
            # the path worker runs Python between its numpy calls: the control thread takes the
            # interpreter lock back within a millisecond, not the default 5 ms
            sys.setswitchinterval(SWITCH_INTERVAL)
            self._worker = PathWorker(self._prepare, on_error=self.get_logger().error)
            # raw: the path is decoded from its CDR bytes on the worker (path_ingest), taken by
            # the receiver process when there is one (path_receiver)
            if cfg.path_receiver:
                self._receiver = self._start_receiver()
            if self._receiver is None:
                self._path_sub = self._subscribe_path()
        if not self.lockstep or self.builtin is not None:
            self._subscribe_odom()
        dp = self._diag_params.value
        self.supervision = Supervision(self, dp, plan_period=cfg.local_plan_period)
        self.configured = True
        self.generation += 1
        self.get_logger().info(
            f'ready: law {cfg.law}, {cfg.mode}'
            + ('' if self.lockstep else f' at {cfg.rate_hz} Hz')
            + f', {"TwistStamped" if cfg.enable_stamped_cmd_vel else "Twist"} on '
            f'{self.cmd_pub.topic_name}'
            + (f', rate limits {self.robot.accel_v} m/s^2, {self.robot.accel_omega} rad/s^2'
               if self.robot.rate_limited else ''))

    def _release(self) -> None:
        """Destroy what :meth:`_configure` created (what exists of it); the path is dropped."""
        if self.supervision is not None:
            self.supervision.destroy()
            self.supervision = None
        if self._worker is not None:
            self._worker.close()
            self._worker = None
        receiver, self._receiver = self._receiver, None
        if receiver is not None:
            receiver.kill()   # not waited for: it ends at once
        self._receiver_gone = False
        for sub in (self._odom_sub, self._path_sub):
            if sub is not None:
                self.destroy_subscription(sub)
        self._odom_sub = self._path_sub = None
        for pub in (self.cmd_pub, self.wheel_pub, self.tracking_pub):
            if pub is not None:
                self.destroy_publisher(pub)
        self.cmd_pub = self.wheel_pub = self.tracking_pub = None
        self.path, self.sampler, self.path_state = None, None, PathState.NONE
        self.odom, self.odom_received, self._last_key = None, None, None
        self.zero_reason = ZeroReason.NO_ODOMETRY
        self.configured = False
        self.generation += 1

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
        report only the current one is kept. The new law is prepared for the path in force."""
        if self._report_inputs is not None:
            self._laws.append(self.law)
        else:
            self._laws = [self.law]
        if self.path is not None:
            self.law.prepare(self.path, self.law_dt)

    def _on_node_params(self, old: ControllerNodeParams, new: ControllerNodeParams) -> None:
        self.cfg = new

    # ---- reference ------------------------------------------------------------------------
    def _install_trajectory(self, traj: Trajectory) -> None:
        """The built-in reference (``trajectory``): the core trajectory, sampled exactly."""
        self.law.prepare(traj, self.law_dt)
        self.path, self.sampler = traj, TrajectorySampler(traj)
        self.path_state = PathState.READY
        self.path_received = time.monotonic()
        self.path_timing = 'trajectory'
        self.path_rejection = ''
        end = traj.sample(np.array([traj.t_end])).row(0)
        self._goal = (end.x, end.y)
        self._anchor = self.cfg.trajectory_start == 'first_odom'   # set from the next odometry
        self.path_origin_ns = 0
        self._offset_checked = False
        self.get_logger().info(
            f'reference: trajectory {self.cfg.trajectory} over {traj.span:.3f} s from '
            + ('the first odometry' if self._anchor else 'time 0'))

    def _subscribe_path(self) -> Subscription:
        """The path subscription in this process (raw: decoded on the worker)."""
        return self.create_subscription(Path, topics.REFERENCE_PATH, self._path_bytes,
                                        path_qos(self.cfg.path_durability), raw=True)

    def _path_bytes(self, raw: bytes) -> None:
        if self._worker is not None:
            self._worker.submit(raw)

    def _start_receiver(self) -> subprocess.Popen[bytes] | None:
        """The path receiver process on this node's resolved path topic, and the thread that
        reads its pipe into the worker (None when it cannot start: the path is then taken in
        this process)."""
        topic = self.resolve_topic_name(topics.REFERENCE_PATH)
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
        try:
            proc = subprocess.Popen(
                [sys.executable, '-m', 'pkblc_ros.ros.path_receiver', topic,
                 f'{self.get_name()}_path_receiver', self.cfg.path_durability],
                stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=env)
        except OSError as err:
            self.get_logger().warning(f'no path receiver process ({err}): the path is taken in '
                                      'the control process')
            return None
        assert proc.stdout is not None
        stdout = proc.stdout

        worker = self._worker
        assert worker is not None   # created before the receiver

        def pipe() -> None:
            read_messages(stdout, worker.submit)
            if self._receiver is proc:   # not stopped on purpose (cleanup, stop)
                self._receiver_gone = True   # the control thread subscribes itself (poll_path)
        threading.Thread(target=pipe, name='path_pipe', daemon=True).start()
        return proc

    def _prepare(self, raw: bytes | bytearray, received: float) -> PreparedPath | RejectedPath:
        """The worker's job: one path message -> a prepared or rejected path."""
        cfg = self.cfg
        rules = PathRules(timing=cfg.path_timing, path_speed=cfg.path_speed,
                          default_accel=cfg.path_accel, max_poses=cfg.max_path_poses,
                          frame_policy=cfg.frame_policy)
        return prepare_path(raw, rules, robot=self.robot, odom_frame=self.odom_frame
                            or cfg.odom_frame, v0=float(self._prev[0, 0]), law=self.law,
                            dt=self.law_dt, received=received)

    def poll_path(self) -> bool:
        """Install the worker's latest result, if any (control thread; True when one came)."""
        if self._worker is None:
            return False
        if self._receiver_gone:
            self._receiver_gone = False
            self._receiver = None
            self.get_logger().warning('the path receiver process ended: the path is taken in '
                                      'the control process from now on')
            self._path_sub = self._subscribe_path()
        res = self._worker.take()
        if res is None:
            return False
        log = self.get_logger()
        if isinstance(res, RejectedPath):
            self.path, self.sampler = None, None
            self.path_state = PathState.REJECTED
            self.path_rejection = res.reason
            self.paths_rejected += 1
            log.error(f'reference path rejected: {res.reason}; the command is zero until a '
                      'good path comes')
            return True
        path = res.path
        if res.law is not self.law:
            self.law.prepare(path, self.law_dt)
        self.path, self.sampler = path, path.sampler
        self.path_state = PathState.READY
        self.path_received = res.received
        self.path_timing = res.timing
        self.path_rejection = ''
        self.paths_accepted += 1
        self._goal = (float(path.waypoints[-1, 1]), float(path.waypoints[-1, 2]))
        self._anchor = res.origin_ns is None
        if res.origin_ns is not None:
            self.path_origin_ns = int(res.origin_ns)
        elif self.odom is not None:
            self.path_origin_ns = self.odom_ns
            self._anchor = False
        self._offset_checked = False
        log.info(f'reference: {res.summary}')
        for note in res.notes:
            log.warning(note)
        if self.lockstep and self._odom_sub is None:
            self._subscribe_odom()
        return True

    # ---- odometry -------------------------------------------------------------------------
    def _subscribe_odom(self) -> None:
        # raw: the few fields needed are read from the CDR bytes (odometry_from_cdr)
        self._odom_sub = self.create_subscription(
            Odometry, topics.ODOM, self._on_odom_raw, qos.SENSOR,
            qos_overriding_options=QoSOverridingOptions.with_default_policies(), raw=True)

    def _warn(self, reason: str, text: str) -> None:
        """A warning throttled per ``reason`` (warn_period, read at each call)."""
        self._throttle.warn(reason, text)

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
            self._warn('rejected odometry', 'odometry rejected (non-finite or degenerate '
                       f'pose); {self.rejected} so far')
            return
        if frame != self.odom_frame:
            self._odom_frame_changed(frame)
        if self.odom is not None and stamp_ns < self.odom_ns:
            back = (self.odom_ns - stamp_ns) * 1e-9
            if back <= self.cfg.time_jump_threshold:
                if not self.lockstep:
                    self.out_of_order += 1
                    self._warn('odometry out of order', 'odometry older than the previous '
                               f'one ignored; {self.out_of_order} so far')
                    return
            else:
                self._time_jump(back)
        now = time.monotonic()
        if self.lockstep:
            if stamp_ns == self._last_key:   # the simulator sent this step again
                self._publish(self._last_cmd[0], self._last_cmd[1], stamp_ns)
                return
            self._last_key = stamp_ns
            self.odom, self.odom_ns, self.odom_received = pose, stamp_ns, now
            self._control(now, stamp_ns)
            return
        prev = self.odom_received
        first = prev is None
        if prev is not None:
            gap = now - prev
            if gap > PAUSE * self.period:
                self._intervals = 0   # a pause, not the rate: estimate it anew, lock anew
                first = True
            else:
                # the running mean of the first 50 intervals, then an exponential average
                self._intervals += 1
                a = max(1.0 / self._intervals, 0.02)
                self._odom_interval += a * (gap - self._odom_interval)
        self.odom, self.odom_ns, self.odom_received = pose, stamp_ns, now
        if self.cfg.odom_trigger:
            self._phase_lock(now, first)
            if self._due > 0.0 and now >= self._due:   # it came in the grace: step now
                self._tick(now)

    def _odom_frame_changed(self, frame: str) -> None:
        self.odom_frame = frame
        if not frame:
            if not self._warned_empty_frame:
                self._warned_empty_frame = True
                self.get_logger().warning(
                    f'odometry has an empty frame_id: taken as {self.cfg.odom_frame!r} '
                    '(odom_frame)')
        elif frame != self.cfg.odom_frame:
            self._warn('odometry frame', f'odometry is in frame {frame!r}, expected '
                       f'{self.cfg.odom_frame!r} (odom_frame); paths are checked against the '
                       'odometry\'s frame')

    def _time_jump(self, back: float) -> None:
        """Odometry time went back by more than the threshold: restart the law and the latest
        odometry; a reference whose origin we took from the odometry (a profiled path, a
        built-in trajectory started on the first odometry) keeps its place: its origin moves with
        the clock."""
        self.time_jumps += 1
        self.get_logger().warning(
            f'odometry time jumped back by {back:.3f} s (more than time_jump_threshold '
            f'{self.cfg.time_jump_threshold} s): law state and latest odometry reset')
        self.state = self.law.init_state(1)
        ours = self.path_timing == 'profile' or (self.builtin is not None
                                                 and self.cfg.trajectory_start == 'first_odom')
        if self.path is not None and ours and not self._anchor:
            self.path_origin_ns -= int(round(back * 1e9))
        self.odom = None
        self.odom_received = None
        self._last_key = None
        self._offset_checked = False

    # ---- real-time schedule ---------------------------------------------------------------
    def _phase_lock(self, now: float, first: bool) -> None:
        """Move the period's schedule so that the step is due shortly after the odometry
        arrives: a margin of three standard deviations of the arrival phase (at least
        MARGIN_MIN, at most MARGIN_MAX of a period). The steps stay on the schedule, one
        per period; the odometry only shifts its phase, by at most PLL_SLEW of a period a step
        (at once on the first message and after a pause)."""
        period = self.period
        if self._due <= 0.0:
            return
        if first:   # (re)lock at once, never within half a period of the last step
            self._due = max(now + MARGIN_MIN * period, self._last_step + 0.5 * period)
            self._phase_var = 0.0
            return
        if abs(self._odom_interval - period) >= LOCK_RANGE * period:
            return   # another rate: no phase to lock to
        margin = min(max(3.0 * math.sqrt(self._phase_var), MARGIN_MIN * period),
                     MARGIN_MAX * period)
        # 0 when the message came the margin before the step is due; wraps half a period away
        err = math.remainder(now + margin - self._due, period)
        self._phase_var = 0.95 * self._phase_var + 0.05 * err * err
        self._due += max(-PLL_SLEW * period, min(PLL_SLEW * period, PLL_GAIN * err))

    def _awaiting_odometry(self) -> bool:
        """None came since the last step, from an odometry locked to the control rate (or just
        (re)locked, its rate not measured yet)."""
        if self.odom_received is None or self.odom_received > self._last_step:
            return False
        return (self._intervals < 2
                or abs(self._odom_interval - self.period) < LOCK_RANGE * self.period)

    def _tick(self, now: float) -> None:
        """The one step of the current period; the next is due a period after this one was
        (periods missed entirely are counted, not made up)."""
        period = self.period
        late = now - self._due
        if late >= period:
            skipped = int(late // period)
            self.missed += skipped
            self._due += skipped * period
        self._due += period
        self._last_step = now
        self._control(now, self.get_clock().now().nanoseconds)

    def run(self, executor: SingleThreadedExecutor, stop: threading.Event) -> None:
        """The hot loop: wait on the odometry (and the path's arrival) until the next step is
        due, then step."""
        while not stop.is_set() and not self.done:
            if self._odom_sub is None:   # not configured, or lock-step before the first path
                executor.spin_once(timeout_sec=TICK)
                if self._worker is not None:
                    self.poll_path()
                continue
            self._hot_loop(executor, stop, self.generation)

    def _hot_loop(self, executor: SingleThreadedExecutor, stop: threading.Event,
                  generation: int) -> None:
        """Until stopped, or until a configure / cleanup changes the node's entities."""
        # the reports' timers are called by the waiter itself, without an executor pass
        timers = self.supervision.timers if self.supervision is not None else []
        waiter = make_waiter(self, [self._odom_sub], executor, timers=timers)
        if self.lockstep:
            while not stop.is_set() and self.generation == generation:
                waiter.wait(TICK)
            return
        self._due = time.monotonic() + self.period
        grace = GRACE * self.period if self.cfg.odom_trigger else 0.0
        while not stop.is_set() and self.generation == generation:
            now = time.monotonic()
            due = self._due
            if now >= due and (now >= due + grace or not self._awaiting_odometry()):
                self._tick(now)
                now = time.monotonic()
                due = self._due
            wake = due if now < due else due + grace
            waiter.wait(min(TICK, max(wake - now, 0.0)))

    # ---- control --------------------------------------------------------------------------
    def situation(self, now: float) -> Situation:
        """What the zero-command decision looks at, now."""
        path = self.path
        tau = (self.odom_ns - self.path_origin_ns) * 1e-9
        at_goal = False
        if path is not None and self.odom is not None and tau > path.t_end:
            at_goal = math.hypot(self.odom[0] - self._goal[0],
                                 self.odom[1] - self._goal[1]) <= self.cfg.goal_tolerance
        return Situation(
            now=now, odom_received=self.odom_received, odom_timeout=self.cfg.odom_timeout,
            path=self.path_state, path_received=self.path_received,
            reference_timeout=self.cfg.reference_timeout if self.builtin is None else 0.0,
            tau=tau,
            t_start=path.t_start if path is not None else 0.0,
            t_end=path.t_end if path is not None else 0.0, at_goal=at_goal,
            end_timeout=self.cfg.end_timeout)

    def _control(self, now: float, cmd_ns: int) -> None:
        """One control step: the law's command or zero (with its reason), saturated, rate
        limited, published."""
        if self._receiver_gone or (self._worker is not None and self._worker.has_result):
            self.poll_path()
        if not self.commanding:
            return
        if not self.enabled:
            self.zero_reason = ZeroReason.PAUSED
            self._zero(ZeroReason.PAUSED, cmd_ns)
            return
        if self._anchor and self.odom is not None:
            self.path_origin_ns = self.odom_ns
            self._anchor = False
        reason = zero_reason(self.situation(now))
        if reason is None and not self._offset_checked:
            self._offset_checked = True
        elif reason in (ZeroReason.NOT_STARTED, ZeroReason.ENDED) and not self._offset_checked:
            self._offset_checked = True
            self._check_offset()
        self.zero_reason = reason
        if reason is not None:
            self._zero(reason, cmd_ns)
            return
        path, sampler, pose = self.path, self.sampler, self.odom
        assert path is not None and sampler is not None and pose is not None   # zero_reason
        tau = (self.odom_ns - self.path_origin_ns) * 1e-9
        sample = sampler.sample(tau)
        ref = Reference(t=tau, sample=sample, trajectory=path)
        p = self._pose
        p[0, 0], p[0, 1], p[0, 2] = pose
        raw, self.state = self.law.step(tau, p, ref, self.state, self.law_dt)
        cmd, sat = saturate(raw, self.robot)
        cmd = self._limit(cmd)
        if self._told:
            self.state = self.law.commanded(self.state, cmd)
        v, w = float(cmd[0, 0]), float(cmd[0, 1])
        if not within_limits(v, w, self.robot):   # defence in depth: saturate, _limit keep it
            v, w = 0.0, 0.0
        if self._logged_reason is not None:
            self._logged_reason = None
            line = self._zlog.tracking(now)
            if line is not None:
                self.get_logger().info(line)
        self._publish(v, w, cmd_ns)
        self._last_cmd = (v, w)
        self._prev[0, 0], self._prev[0, 1] = v, w
        self.commands += 1
        saturated = bool(sat[0])
        self.saturated_count += saturated
        self.last_tau = tau
        err = math.hypot(sample.x - pose[0], sample.y - pose[1])
        self.last_error = err
        if not err <= self._max_error:   # NaN: the first since the diagnostics took it
            self._max_error = err
        self._track_inputs(self.odom_ns * 1e-9, tau, pose,
                           (sample.x, sample.y, sample.theta, sample.v),
                           (float(raw[0, 0]), float(raw[0, 1])), 1.0 if saturated else 0.0, v, w)

    def _limit(self, cmd: np.ndarray, tracking: bool = True) -> np.ndarray:
        """The rate limit over the step's period (core.robot.rate_limit); a tracking command it
        changes is counted (the rate-limited share is of the tracking commands)."""
        if not self.robot.rate_limited:
            return cmd
        out, limited = rate_limit(cmd, self._prev, self.robot, self.law_dt)
        if tracking:
            self.limited_count += bool(limited[0])
        return out

    def _check_offset(self) -> None:
        """A warning when the odometry is far outside a new path's span (a clock mismatch)."""
        path = self.path
        if path is None:
            return
        tau = (self.odom_ns - self.path_origin_ns) * 1e-9
        limit = self.cfg.clock_offset_warning
        if tau > path.t_end + limit:
            where = f'{tau - path.t_end:.1f} s after the path\'s end'
        elif tau < path.t_start - limit:
            where = f'{path.t_start - tau:.1f} s before the path\'s start'
        else:
            return
        self.get_logger().warning(f'odometry is {where}: do robot and planner share a clock?')

    def _zero(self, reason: ZeroReason, cmd_ns: int) -> None:
        if reason is not self._logged_reason:
            self._logged_reason = reason
            text = reason.value
            if reason is ZeroReason.PATH_REJECTED and self.path_rejection:
                text += f' ({self.path_rejection})'
            line = self._zlog.zero(text, time.monotonic())
            if line is not None:
                self.get_logger().info(line)
        v, w = self._stop_command()
        self._publish(v, w, cmd_ns)
        self._last_cmd = (v, w)
        self._prev[0, 0], self._prev[0, 1] = v, w
        self.zero_commands += 1
        nan3 = (_NAN, _NAN, _NAN)
        odom_s = self.odom_ns * 1e-9 if self.odom is not None else _NAN
        self._track_inputs(odom_s, _NAN, nan3, nan3 + (_NAN,), nan3[:2], 0.0, v, w)

    def _stop_command(self) -> tuple[float, float]:
        """Zero, through the rate limit (a stop ramps down)."""
        if not self.robot.rate_limited:
            return 0.0, 0.0
        cmd = self._limit(np.zeros((1, 2)), tracking=False)
        return float(cmd[0, 0]), float(cmd[0, 1])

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

    # ---- state for diagnostics ------------------------------------------------------------
    def status(self) -> dict[str, Any]:
        """The latest state, for diagnostics: odometry age and rate, reference, time left,
        saturation and rate-limit shares, tracking error, zero reason, counters."""
        now = time.monotonic()
        path = self.path
        sent = max(self.commands, 1)
        return {
            'odom_age': (now - self.odom_received) if self.odom_received is not None else _NAN,
            'odom_rate': 1.0 / self._odom_interval if self._odom_interval > 0.0 else _NAN,
            'path_state': self.path_state.value, 'path_timing': self.path_timing,
            'path_rejection': self.path_rejection,
            'time_left': (path.t_end - self.last_tau) if path is not None else _NAN,
            'saturated_share': self.saturated_count / sent,
            'rate_limited_share': self.limited_count / sent,
            'tracking_error': self.last_error,
            'zero_reason': self.zero_reason.value if self.zero_reason is not None else '',
            'commands': self.commands, 'zero_commands': self.zero_commands,
            'missed': self.missed, 'odometry_rejected': self.rejected,
            'out_of_order': self.out_of_order, 'time_jumps': self.time_jumps,
            'paths_accepted': self.paths_accepted, 'paths_rejected': self.paths_rejected,
        }

    def take_max_error(self) -> float:
        """The largest position error since the last call (NaN: no tracking command)."""
        err, self._max_error = self._max_error, _NAN
        return err

    def path_frame(self) -> str:
        """The frame the reference is taken in (the odometry's)."""
        return self.odom_frame or self.cfg.odom_frame

    def status_reason(self) -> str:
        """Why the command is zero now ('' while tracking; 'inactive' when not active)."""
        if not self.commanding:
            return INACTIVE
        return self.zero_reason.value if self.zero_reason is not None else ''

    # ---- stop -----------------------------------------------------------------------------
    def _send_final_zero(self) -> None:
        """A zero command now (not rate limited), briefly waited for to be acknowledged."""
        if self.cmd_pub is None:
            return
        stamp = self.get_clock().now().nanoseconds
        if self.lockstep and self.odom_ns:
            stamp = max(stamp, self.odom_ns)
        self._publish(0.0, 0.0, stamp)
        self._prev[0, 0] = self._prev[0, 1] = 0.0
        self._last_cmd = (0.0, 0.0)
        self.cmd_pub.wait_for_all_acked(Duration(seconds=ACK_WAIT))
        if self.wheel_pub is not None:
            self.wheel_pub.wait_for_all_acked(Duration(seconds=ACK_WAIT))

    def on_stop(self) -> None:
        """SIGINT / SIGTERM: a zero command when active (not rate limited), published first,
        then a short wait for its acknowledgement; the path worker is left behind (a daemon).
        Inactive, the node already sent its zero; finalized, it has reported."""
        if self._finished:
            return
        if self.commanding:
            self.commanding = False
            self._send_final_zero()
            what = 'stopped with a zero command'
        else:
            what = 'stopped (not active: no command)'
        if self.lockstep:
            self.wait_acknowledged([self.tracking_pub, self.cmd_pub, self.wheel_pub],
                                   LOCKSTEP_ACK_WAIT)
        if self._worker is not None:
            self._worker.close()
        receiver, self._receiver = self._receiver, None
        if receiver is not None:
            receiver.kill()   # not waited for: it ends at once
        self._finish(what)

    _finished = False

    def _finish(self, what: str = 'shut down') -> None:
        self._finished = True
        self.get_logger().info(
            f'{what}: {self.commands} commands, {self.zero_commands} zero, '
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
                  'out_of_order': self.out_of_order, 'time_jumps': self.time_jumps,
                  'paths_accepted': self.paths_accepted, 'paths_rejected': self.paths_rejected}
        out = FilePath(path)
        tmp = out.with_name(out.name + '.tmp')
        try:
            tmp.write_text(json.dumps(report))
            tmp.replace(out)
        except OSError as err:
            self.get_logger().error(f'report not written to {path}: {err}')


def main(args: Sequence[str] | None = None) -> int:
    """Run the controller; as a program (``args`` None) the process ends as soon as it has
    stopped (:func:`pkblc_ros.ros.node_main.exit_now`)."""
    code = main_for(Controller, args, prog='controller')
    if args is None:
        exit_now(code)
    return code


if __name__ == '__main__':
    raise SystemExit(main())
