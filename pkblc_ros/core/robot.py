"""Differential-drive robot model: parameters, twist <-> wheel speeds, saturation, integration.

Kinematics (paper section III, unicycle under no lateral slip)::

    x' = v cos(theta),  y' = v sin(theta),  theta' = omega
    v = r (w_R + w_L) / 2,          omega = r (w_R - w_L) / L
    w_R = (2 v + L omega) / (2 r),  w_L = (2 v - L omega) / (2 r)

Wheel-speed arrays are ordered ``[left, right]`` (rad/s), like ros2_control's
JointGroupVelocityController. Saturation (protocol step 6) is applied here, the same for every law.
"""
from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable

import numpy as np

from pkblc_ros.core import compiled as _compiled
from pkblc_ros.core.arrays import BoolArray, clip, FloatArray, sinc
from pkblc_ros.core.params import Params, spec


@dataclasses.dataclass(frozen=True)
class RobotParams(Params):
    """Differential-drive geometry and actuator limits (docs/protocol.md 'Robot and loop')."""

    PREFIX = 'robot'

    wheel_radius: float = spec(0.05, description='wheel radius r', unit='m', gt=0.0)
    wheel_separation: float = spec(0.30, description='distance between the wheels L', unit='m',
                                   gt=0.0)
    v_max: float = spec(1.0, description='limit on |v|', unit='m/s', gt=0.0)
    omega_max: float = spec(2.5, description='limit on |omega|', unit='rad/s', gt=0.0)
    wheel_speed_max: float = spec(25.0, description='limit on each |wheel speed|', unit='rad/s',
                                  gt=0.0)
    accel_v: float = spec(0.0, description='limit on |dv/dt| of the command (0 = off)',
                          unit='m/s^2', gt_eq=0.0)
    accel_omega: float = spec(0.0, description='limit on |domega/dt| of the command (0 = off)',
                              unit='rad/s^2', gt_eq=0.0)

    @property
    def rate_limited(self) -> bool:
        """True when either command rate limit is on."""
        return self.accel_v > 0.0 or self.accel_omega > 0.0


def twist_to_wheels(cmd: FloatArray, robot: RobotParams) -> FloatArray:
    """``(N, 2)`` [v, omega] -> ``(N, 2)`` [w_left, w_right] in rad/s."""
    v = cmd[:, 0]
    lw = robot.wheel_separation * cmd[:, 1]
    two_r = 2.0 * robot.wheel_radius
    return np.stack(((2.0 * v - lw) / two_r, (2.0 * v + lw) / two_r), axis=1)


def wheels_to_twist(wheels: FloatArray, robot: RobotParams) -> FloatArray:
    """``(N, 2)`` [w_left, w_right] rad/s -> ``(N, 2)`` [v, omega]."""
    r = robot.wheel_radius
    left, right = wheels[:, 0], wheels[:, 1]
    return np.stack((r * (right + left) / 2.0, r * (right - left) / robot.wheel_separation),
                    axis=1)


def saturate(cmd: FloatArray, robot: RobotParams) -> tuple[FloatArray, BoolArray]:
    """Protocol step 6: clip v and omega, then each wheel speed; return (command, saturated).

    ``saturated[i]`` is True when any clip acted on robot i. A command that no clip touches passes
    through bit for bit (the wheel round trip is only evaluated where a wheel limit acts).
    Non-finite inputs become a zero command, flagged as saturated, so nothing non-finite reaches
    the actuators (checked once for the whole batch; the per-robot mask only when one is found).
    """
    lo, hi = _limits(robot)
    mag = np.abs(cmd)
    if (mag <= hi).all():                 # finite and inside the box: no clip of v or omega acts
        out = cmd.copy()
        wheel_hit = _wheel_hit(mag, robot)
        if wheel_hit.any():
            _wheel_clip(out, wheel_hit, robot)
        return out, wheel_hit
    raw = cmd
    finite = None
    if not np.isfinite(cmd).all():
        finite = np.isfinite(cmd[:, 0]) & np.isfinite(cmd[:, 1])
        raw = np.where(finite[:, None], cmd, 0.0)
    out = clip(raw, lo, hi)                              # [v, omega] clipped
    touched = out != raw
    saturated = touched[:, 0] | touched[:, 1]
    wheel_hit = _wheel_hit(np.abs(out), robot)
    if wheel_hit.any():
        _wheel_clip(out, wheel_hit, robot)
        saturated |= wheel_hit
    if finite is not None:
        saturated |= ~finite
    return out, saturated


Saturator = Callable[[FloatArray], tuple[FloatArray, BoolArray]]
"""``cmd (N, 2) -> (command, saturated)`` of one robot model (:func:`saturator`)."""


_SATURATORS: dict[tuple[RobotParams, bool], Saturator] = {}


def saturator(robot: RobotParams, *, compiled: bool | None = None) -> Saturator:
    """:func:`saturate` for ``robot`` as a function of the command alone, for a loop that
    saturates every step: the compiled loop of :mod:`.robot_kernel` (``compiled`` True, or None
    when the loops run: :data:`pkblc_ros.core.compiled.ENABLED`, read now) for float64
    ``(N, 2)`` commands, else :func:`saturate` itself. Both give the same values. Made once per
    robot model and path (cached: params are frozen)."""
    use = _compiled.ENABLED if compiled is None else compiled
    key = (robot, use)
    made = _SATURATORS.get(key)
    if made is None:
        made = _SATURATORS.setdefault(key, _make_saturator(robot, use))
    return made


def _make_saturator(robot: RobotParams, compiled: bool) -> Saturator:
    """The function :func:`saturator` hands out."""
    robot_kernel = _compiled.loops('pkblc_ros.core.robot_kernel', compiled,
                                   'the compiled saturation')
    if robot_kernel is None:
        return functools.partial(saturate, robot=robot)
    kernel = robot_kernel.saturate
    limits = (robot.v_max, robot.omega_max, robot.wheel_separation, robot.wheel_radius,
              2.0 * robot.wheel_radius, robot.wheel_speed_max)

    def run(cmd: FloatArray) -> tuple[FloatArray, BoolArray]:
        if cmd.ndim != 2 or cmd.shape[1] != 2 or cmd.dtype != np.float64:
            return saturate(cmd, robot)
        out = np.empty(cmd.shape)
        hit = np.empty(cmd.shape[0], dtype=bool)
        kernel(cmd, *limits, out, hit)
        return out, hit
    return run


def _wheel_hit(mag: FloatArray, robot: RobotParams) -> BoolArray:
    """The rows whose larger wheel speed exceeds the limit, from ``|[v, omega]| (N, 2)``:
    max(|2v + L w|, |2v - L w|) / 2r = (2 |v| + L |w|) / 2r exactly in floating point (rounding
    is monotonic and sign-symmetric, and |2v| = 2 |v|, |L w| = L |w| exactly)."""
    hit: BoolArray = ((2.0 * mag[:, 0] + robot.wheel_separation * mag[:, 1])
                      / (2.0 * robot.wheel_radius) > robot.wheel_speed_max)
    return hit


def _wheel_clip(out: FloatArray, wheel_hit: BoolArray, robot: RobotParams) -> None:
    """Rows ``wheel_hit`` of the box-clipped ``out (N, 2)``, in place: each wheel speed clipped,
    back to (v, omega)."""
    two_v = 2.0 * out[:, 0]
    lw = robot.wheel_separation * out[:, 1]
    two_r = 2.0 * robot.wheel_radius
    wmax = robot.wheel_speed_max
    w_right = clip((two_v + lw) / two_r, -wmax, wmax)
    w_left = clip((two_v - lw) / two_r, -wmax, wmax)
    r = robot.wheel_radius
    v_w = (r * (w_right + w_left) * 0.5)[wheel_hit]
    w_w = (r * (w_right - w_left) / robot.wheel_separation)[wheel_hit]
    out[wheel_hit, 0] = v_w
    out[wheel_hit, 1] = w_w


def rate_limit(cmd: FloatArray, prev: FloatArray, robot: RobotParams,
               dt: float) -> tuple[FloatArray, BoolArray]:
    """Protocol v3 step 6b: limit each command component's change per step; return (cmd, limited).

    ``v_k = v_{k-1} + clip(v_s - v_{k-1}, -accel_v dt, +accel_v dt)``, the same for omega with
    ``accel_omega`` (a limit of 0 is off), as ros2_control's diff_drive_controller limits each of
    linear and angular velocity on its own. ``cmd`` (the saturated command) and ``prev`` are
    ``(N, 2)`` [v, omega]; the previous command of the first step is (0, 0). With both limits off
    ``cmd`` is returned as is (bit for bit v2). ``limited[i]`` is True when a limit acted on
    robot i.

    Limiting the components one at a time can leave the wheel-speed limit (the set of commands
    within it is a diamond, not a box): from (0.95, 2.0) towards (0.97, 1.8) at 1 m/s^2 and
    4 rad/s^2 over 20 ms it gives (0.97, 1.92), 25.16 rad/s on a 25 rad/s wheel. Such rows (only
    those) are brought back inside both limits by :func:`_keep_wheels`.
    """
    if not robot.rate_limited:
        return cmd, np.zeros(cmd.shape[0], dtype=bool)
    out = cmd.copy()
    limited = np.zeros(cmd.shape[0], dtype=bool)
    for j, accel in ((0, robot.accel_v), (1, robot.accel_omega)):
        if accel > 0.0:
            step = accel * dt
            delta = cmd[:, j] - prev[:, j]
            lim = clip(delta, -step, step)
            hit = lim != delta
            out[hit, j] = prev[hit, j] + lim[hit]
            limited |= hit
    if limited.any():
        over = limited & _wheel_hit(np.abs(out), robot)
        if over.any():
            out[over] = _keep_wheels(cmd[over], prev[over], out[over], robot, dt)
    return out, limited


WHEEL_TOL = 1e-9
"""Relative excess over the wheel limit taken as rounding (a previous command on the limit)."""


def _keep_wheels(target: FloatArray, prev: FloatArray, per_axis: FloatArray, robot: RobotParams,
                 dt: float) -> FloatArray:
    """Commands within both the rate limit and the wheel-speed limit, for rows whose
    per-component rate limit ``per_axis`` left the wheel limit (``target``: the saturated command,
    inside the wheel limit).

    ``q = prev + mu (target - prev)`` is the largest step towards the target along the straight
    line that the rate limit allows (mu <= 1): inside both limits when ``prev`` is (both sets are
    convex and hold ``prev`` and ``target``, resp. ``prev`` and ``per_axis``). The command is
    then the point of the segment from ``q`` to ``per_axis`` (both inside the rate limit) where
    the first wheel reaches its limit: as close to the per-component result as the wheels allow,
    and never held at ``prev`` while the target moves inside the limits. When ``prev`` itself is
    outside the wheel limit (by more than :data:`WHEEL_TOL`, not by rounding), the wheels win:
    ``per_axis`` with each wheel speed clipped."""
    inf = np.inf
    steps = np.array([robot.accel_v * dt if robot.accel_v > 0.0 else inf,
                      robot.accel_omega * dt if robot.accel_omega > 0.0 else inf])
    d = target - prev
    with np.errstate(divide='ignore', invalid='ignore'):
        mu = np.minimum(1.0, np.min(np.where(d != 0.0, steps / np.abs(d), inf), axis=1))
    q = prev + mu[:, None] * d
    wmax = robot.wheel_speed_max
    at_q, at_r = twist_to_wheels(q, robot), twist_to_wheels(per_axis, robot)   # (left, right)
    with np.errstate(divide='ignore', invalid='ignore'):
        lam_w = (np.where(at_r > 0.0, wmax, -wmax) - at_q) / (at_r - at_q)
    lam = np.min(np.where(np.abs(at_r) > wmax, lam_w, 1.0), axis=1)   # the first wheel to reach it
    out: FloatArray = q + np.clip(lam, 0.0, 1.0)[:, None] * (per_axis - q)
    prev_out = np.abs(twist_to_wheels(prev, robot)).max(axis=1) > wmax * (1.0 + WHEEL_TOL)
    if prev_out.any():                                    # not just rounding off the limit
        clipped = per_axis[prev_out].copy()
        _wheel_clip(clipped, np.ones(len(clipped), dtype=bool), robot)
        out[prev_out] = clipped
    return out


def within_limits(v: float, omega: float, robot: RobotParams, *, rel_tol: float = 1e-9) -> bool:
    """True when the scalar command ``(v, omega)`` is finite and within every limit of ``robot``
    (|v|, |omega| and each wheel speed), up to the relative tolerance ``rel_tol``: the check a
    node makes on a command before it reaches the actuators (:func:`saturate` guarantees it)."""
    if not (math.isfinite(v) and math.isfinite(omega)):
        return False
    lim = 1.0 + rel_tol
    if abs(v) > robot.v_max * lim or abs(omega) > robot.omega_max * lim:
        return False
    lw, two_r = robot.wheel_separation * omega, 2.0 * robot.wheel_radius
    wmax = robot.wheel_speed_max * lim
    return abs((2.0 * v - lw) / two_r) <= wmax and abs((2.0 * v + lw) / two_r) <= wmax


_LIMITS: dict[RobotParams, tuple[FloatArray, FloatArray]] = {}


def _limits(robot: RobotParams) -> tuple[FloatArray, FloatArray]:
    """([-v_max, -omega_max], [v_max, omega_max]) of a robot (cached: params are frozen)."""
    lim = _LIMITS.get(robot)
    if lim is None:
        hi = np.array([robot.v_max, robot.omega_max])
        lim = _LIMITS.setdefault(robot, (-hi, hi))
    return lim


Integrator = Callable[[FloatArray, FloatArray], FloatArray]
"""``(pose (N, 3), cmd (N, 2)) -> pose after dt`` (:func:`arc_integrator`)."""


def arc_integrator(dt: float, *, compiled: bool | None = None) -> Integrator:
    """:func:`integrate_arc` over ``dt`` as a function of pose and command, for a loop that
    integrates every step: its arithmetic in the compiled loops of :mod:`.robot_kernel` around
    numpy's sines and cosines (``compiled`` True, or None when the loops run:
    :data:`pkblc_ros.core.compiled.ENABLED`, read now) for float64 ``(N, 3)`` poses and
    ``(N, 2)`` commands, else :func:`integrate_arc` itself. Both give the same values."""
    robot_kernel = _compiled.loops('pkblc_ros.core.robot_kernel', compiled,
                                   'the compiled integration')
    if robot_kernel is None:
        numpy_path: Integrator = functools.partial(integrate_arc, dt=dt)
        return numpy_path
    start, finish = robot_kernel.arc_start, robot_kernel.arc_finish
    half_dt = 0.5 * dt
    eps = float(np.finfo(np.float64).eps)

    def run(pose: FloatArray, cmd: FloatArray) -> FloatArray:
        if (pose.ndim != 2 or pose.shape[1] != 3 or cmd.shape != (pose.shape[0], 2)
                or pose.dtype != np.float64 or cmd.dtype != np.float64):
            return integrate_arc(pose, cmd, dt)
        n = pose.shape[0]
        h, y, mid = np.empty(n), np.empty(n), np.empty(n)
        start(pose, cmd, half_dt, eps, h, y, mid)
        out = np.empty((n, 3))
        finish(pose, cmd, dt, h, y, np.sin(y), np.cos(mid), np.sin(mid), out)
        return out
    return run


def integrate_arc(pose: FloatArray, cmd: FloatArray, dt: float) -> FloatArray:
    """Protocol step 9: exact integration of a constant (v, omega) over dt (zero-order hold).

    ``h = omega dt / 2``, ``c = v dt sinc(h)``, ``x += c cos(theta + h)``,
    ``y += c sin(theta + h)``, ``theta += omega dt``. The heading is not wrapped. Returns a new
    ``(N, 3)`` array.
    """
    h = 0.5 * dt * cmd[:, 1]
    c = dt * cmd[:, 0] * sinc(h / np.pi)
    mid = pose[:, 2] + h
    out = np.empty_like(pose)
    np.add(pose[:, 0], c * np.cos(mid), out=out[:, 0])
    np.add(pose[:, 1], c * np.sin(mid), out=out[:, 1])
    np.add(pose[:, 2], 2.0 * h, out=out[:, 2])
    return out
