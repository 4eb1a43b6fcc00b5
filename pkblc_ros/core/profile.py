"""Time along an untimed path: a velocity profile on arc length within the robot's limits.

A planner's path (Nav2's planners stamp every pose alike) has a geometry but no timing. This gives
each pose the time the robot should be there, for a cruise speed ``path_speed``:

1. consecutive duplicate poses are dropped; a segment longer than :data:`MAX_STEP` gets poses
   in between, equally spaced (a sparse plan is timed on its length, not on its few poses);
   arc length ``s_i`` accumulated;
2. the curvature ``kappa_i`` at every pose is the larger of the Menger curvature of it and its
   neighbours (``4 area / (a b c)``) and its turn angle over the arc around it
   (``|angle(a, b)| / ((|a| + |b|) / 2)``: a cusp, where the path doubles back on itself, has no
   Menger curvature), 0 at both ends; then the largest of its own and its two neighbours';
3. the speed cap at pose i is ``min(path_speed, v_max, omega_max / |kappa_i|,
   2 r w_max / (2 + L |kappa_i|))`` (the last one: both wheels within ``wheel_speed_max``);
4. a forward pass from the start speed ``v0`` and a backward pass from rest at the last pose
   bound ``v^2`` by ``2 accel`` per metre of arc: ``v_i+1^2 <= v_i^2 + 2 accel ds_i`` and
   ``v_i^2 <= v_i+1^2 + 2 accel ds_i`` (each pass one cumulative minimum, no Python loop:
   ``u = S + minimum.accumulate(c - S)`` with ``S`` the cumulative ``2 accel s``);
5. the time of each segment at constant acceleration, ``dt_i = 2 ds_i / (v_i + v_i+1)``
   (``2 sqrt(ds_i / accel)`` for a segment that starts and ends at rest).

So the speed never exceeds a limit at a pose, the speed changes by at most ``accel`` per second
between poses, the times increase strictly and the profile ends at rest on the last pose.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import numpy.typing as npt

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.errors import ConfigError

MIN_SEGMENT = 1e-9
"""Segments shorter than this (m) are duplicates: their second pose is dropped."""

MAX_STEP = 0.05
"""Longest segment of a profile (m): a longer one is split into equal segments (Nav2's planners
space their poses at the costmap's resolution, typically 0.05 m)."""


@dataclasses.dataclass(frozen=True)
class Profile:
    """A velocity profile: for its poses, their times, speeds and curvatures."""

    keep: npt.NDArray[np.bool_]
    """Which input poses are kept (consecutive duplicates dropped)."""
    x: FloatArray
    """The profile's poses: the kept ones, with those added on long segments (m)."""
    y: FloatArray
    t: FloatArray
    """Time of each of the profile's poses, from 0 at the first (s), strictly increasing."""
    v: FloatArray
    """Speed at each of the profile's poses (m/s); the last is 0."""
    kappa: FloatArray
    """Curvature used for the speed cap at each of the profile's poses (1/m)."""
    s: FloatArray
    """Arc length of each of the profile's poses (m)."""


def menger_curvature(x: FloatArray, y: FloatArray) -> FloatArray:
    """Signed curvature at every interior point of a polyline (1/m), 0 at the two ends."""
    kappa = np.zeros_like(x)
    if x.size < 3:
        return kappa
    ax, ay = x[1:-1] - x[:-2], y[1:-1] - y[:-2]
    bx, by = x[2:] - x[1:-1], y[2:] - y[1:-1]
    cross = ax * by - ay * bx
    den = np.hypot(ax, ay) * np.hypot(bx, by) * np.hypot(x[2:] - x[:-2], y[2:] - y[:-2])
    kappa[1:-1] = np.where(den > 0.0, 2.0 * cross / np.maximum(den, 1e-300), 0.0)
    return kappa


def turn_curvature(x: FloatArray, y: FloatArray) -> FloatArray:
    """Turn angle over the arc around every interior point of a polyline (1/m), 0 at the ends:
    ``|atan2(a x b, a . b)| / ((|a| + |b|) / 2)`` for the segments a, b either side (pi over
    the arc at a cusp)."""
    kappa = np.zeros_like(x)
    if x.size < 3:
        return kappa
    ax, ay = x[1:-1] - x[:-2], y[1:-1] - y[:-2]
    bx, by = x[2:] - x[1:-1], y[2:] - y[1:-1]
    angle = np.abs(np.arctan2(ax * by - ay * bx, ax * bx + ay * by))
    arc = 0.5 * (np.hypot(ax, ay) + np.hypot(bx, by))
    kappa[1:-1] = np.where(arc > 0.0, angle / np.maximum(arc, 1e-300), 0.0)
    return kappa


def densify(x: FloatArray, y: FloatArray, step: float = MAX_STEP) -> tuple[FloatArray, FloatArray]:
    """The polyline with every segment longer than ``step`` split into equal segments."""
    ds = np.hypot(np.diff(x), np.diff(y))
    parts = np.maximum(1, np.ceil(ds / step - 1e-9)).astype(np.intp)   # not on a rounding
    if (parts == 1).all():
        return x, y
    seg = np.repeat(np.arange(ds.size), parts)
    start = np.repeat(np.cumsum(parts) - parts, parts)
    frac = (np.arange(seg.size) - start) / np.repeat(parts, parts)
    xs = np.append(x[seg] + frac * (x[seg + 1] - x[seg]), x[-1])
    ys = np.append(y[seg] + frac * (y[seg + 1] - y[seg]), y[-1])
    return xs, ys


def velocity_profile(x: npt.ArrayLike, y: npt.ArrayLike, robot: RobotParams, *,
                     path_speed: float, accel: float, v0: float = 0.0) -> Profile:
    """The profile of the polyline ``(x, y)`` for ``robot`` (see the module docstring).

    ``accel`` (m/s^2, > 0) bounds the speed change; ``v0`` is the speed at the first pose
    (clipped to its cap). Raises :class:`ConfigError` when fewer than two distinct poses remain,
    or on non-finite input.
    """
    xx = np.asarray(x, dtype=np.float64)
    yy = np.asarray(y, dtype=np.float64)
    if not (path_speed > 0.0 and accel > 0.0):
        raise ConfigError(f'a velocity profile needs path_speed > 0 and accel > 0, got '
                          f'{path_speed!r} and {accel!r}')
    if xx.shape != yy.shape or xx.ndim != 1:
        raise ConfigError(f'a velocity profile needs 1-D x, y of one length, got {xx.shape}, '
                          f'{yy.shape}')
    if not (np.isfinite(xx).all() and np.isfinite(yy).all()):
        raise ConfigError('a velocity profile needs finite poses')
    seg = np.hypot(np.diff(xx), np.diff(yy))
    keep = np.concatenate(([True], seg > MIN_SEGMENT))
    if int(np.count_nonzero(keep)) < 2:
        raise ConfigError('the path cannot be timed: it has fewer than 2 distinct poses')
    xk, yk = densify(xx[keep], yy[keep])
    ds = np.hypot(np.diff(xk), np.diff(yk))
    s = np.concatenate(([0.0], np.cumsum(ds)))
    k_own = np.maximum(np.abs(menger_curvature(xk, yk)), turn_curvature(xk, yk))
    kappa = k_own.copy()
    kappa[1:] = np.maximum(kappa[1:], k_own[:-1])
    kappa[:-1] = np.maximum(kappa[:-1], k_own[1:])
    cap = np.full(xk.size, min(float(path_speed), robot.v_max))
    bend = kappa > 0.0
    cap[bend] = np.minimum(cap[bend], robot.omega_max / kappa[bend])
    wheel = 2.0 * robot.wheel_radius * robot.wheel_speed_max / (
        2.0 + robot.wheel_separation * kappa)
    cap = np.minimum(cap, wheel)
    c = cap * cap
    c[0] = min(c[0], float(v0) ** 2)
    c[-1] = 0.0
    two_a = 2.0 * float(accel)
    big_s = two_a * s
    fwd = big_s + np.minimum.accumulate(c - big_s)
    rev_s = two_a * (s[-1] - s)                        # distance to the end, scaled
    u = rev_s + np.minimum.accumulate((fwd - rev_s)[::-1])[::-1]
    u = np.minimum(u, c)        # the caps exactly, whatever the passes' rounding
    v = np.sqrt(np.maximum(u, 0.0))
    v[-1] = 0.0
    pair = v[:-1] + v[1:]
    rest = pair <= 0.0
    dt = np.where(rest, 2.0 * np.sqrt(ds / float(accel)), 2.0 * ds / np.where(rest, 1.0, pair))
    t = np.concatenate(([0.0], np.cumsum(dt)))
    return Profile(keep=keep, x=xk, y=yk, t=t, v=v, kappa=kappa, s=s)


def profile_for(x: npt.ArrayLike, y: npt.ArrayLike, robot: RobotParams, *, path_speed: float,
                default_accel: float, v0: float = 0.0) -> Profile:
    """:func:`velocity_profile` with the robot's ``accel_v`` as the bound on the speed change, or
    ``default_accel`` where the robot has no such limit (``accel_v`` = 0)."""
    accel = robot.accel_v if robot.accel_v > 0.0 else default_accel
    return velocity_profile(x, y, robot, path_speed=path_speed, accel=accel, v0=v0)
