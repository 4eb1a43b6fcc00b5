"""Timed waypoints (a stamped nav_msgs/Path, a CSV) as a trajectory, through a C2 cubic spline."""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np
import numpy.typing as npt

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.trajectories.base import (RefSample, sample_from_derivatives_scalar,
                                              Trajectory)
from pkblc_ros.errors import ConfigError, ShapeError


class TimedPath(Trajectory):
    """A C2 cubic spline through timed waypoints ``(t_i, x_i, y_i)``.

    Inside ``[t_0, t_n]`` the spline and its derivatives are used; outside, the reference holds the
    end point with zero velocity and the boundary heading (the path has not started / has ended).
    """

    name = 'timed_path'

    def __init__(self, t: npt.ArrayLike, x: npt.ArrayLike, y: npt.ArrayLike) -> None:
        tt = np.asarray(t, dtype=np.float64)
        xx = np.asarray(x, dtype=np.float64)
        yy = np.asarray(y, dtype=np.float64)
        if tt.ndim != 1 or xx.shape != tt.shape or yy.shape != tt.shape:
            raise ShapeError(
                f'timed path needs 1-D t, x, y of one length, got {tt.shape}, {xx.shape}, '
                f'{yy.shape}')
        if tt.size < 2:
            raise ConfigError(f'timed path needs at least 2 waypoints, got {tt.size}')
        if not (np.isfinite(tt).all() and np.isfinite(xx).all() and np.isfinite(yy).all()):
            raise ConfigError('timed path waypoints must be finite')
        if not (np.diff(tt) > 0.0).all():
            raise ConfigError('timed path stamps must be strictly increasing')
        self.waypoints = np.stack((tt, xx, yy), axis=1)
        bc = 'not-a-knot' if tt.size >= 4 else 'natural'
        from scipy.interpolate import CubicSpline   # here: a slow import, only when needed
        self._spline = CubicSpline(tt, np.stack((xx, yy), axis=1), axis=0, bc_type=bc)
        self._d1 = self._spline.derivative(1)
        self._d2 = self._spline.derivative(2)
        d_start, d_end = self._d1(tt[0]), self._d1(tt[-1])
        self._theta_bounds = (math.atan2(d_start[1], d_start[0]), math.atan2(d_end[1], d_end[0]))

    @classmethod
    def from_trajectory(cls, traj: Trajectory, spacing: float) -> TimedPath:
        """Waypoints of another trajectory every ``spacing`` seconds (end point included)."""
        n = max(2, int(math.ceil(traj.span / spacing)) + 1)
        t = np.linspace(traj.t_start, traj.t_end, n)
        xy = traj.positions(t)
        return cls(t, xy[:, 0], xy[:, 1])

    @property
    def t_start(self) -> float:
        return float(self.waypoints[0, 0])

    @property
    def t_end(self) -> float:
        return float(self.waypoints[-1, 0])

    def derivatives(self, t: FloatArray) -> tuple[FloatArray, ...]:
        t0, t1 = self.t_start, self.t_end
        tc = np.clip(t, t0, t1)
        p, d1, d2 = self._spline(tc), self._d1(tc), self._d2(tc)
        inside = ((t >= t0) & (t <= t1))[..., None]
        d1 = np.where(inside, d1, 0.0)
        d2 = np.where(inside, d2, 0.0)
        return (p[..., 0], p[..., 1], d1[..., 0], d1[..., 1], d2[..., 0], d2[..., 1])

    def pose_at(self, t: npt.ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        s = self.sample(t)      # the held boundary heading outside the stamps
        return s.x, s.y, s.theta

    def sample(self, t: npt.ArrayLike) -> RefSample:
        s = super().sample(t)
        tt = np.asarray(s.t)
        if np.any((tt < self.t_start) | (tt > self.t_end)):
            theta = np.where(tt < self.t_start, self._theta_bounds[0],
                             np.where(tt > self.t_end, self._theta_bounds[1], s.theta))
            s = dataclasses.replace(s, theta=theta)
        return s

    @functools.cached_property
    def sampler(self) -> PathSampler:
        """The scalar evaluator of this path (built once)."""
        return PathSampler(self)


class PathSampler:
    """Scalar evaluation of a :class:`TimedPath` at one time (a controller's hot path).

    ``TimedPath.sample`` goes through scipy and numpy for one time; this evaluates the path's own
    spline pieces (its knots and coefficients) with plain floats and returns the same
    :class:`RefSample` (:func:`sample_from_derivatives_scalar`), equal to ``TimedPath.sample`` to
    rounding. Outside the span it gives what ``TimedPath.sample`` gives: the end point held, zero
    velocity and turn rate, the boundary heading.
    """

    def __init__(self, path: TimedPath) -> None:
        spline = path._spline
        self.path = path
        self.knots = spline.x
        c = spline.c   # (4, n - 1, 2): cubic, quadratic, linear, constant
        self._coef = np.ascontiguousarray(
            np.concatenate((c[:, :, 0].T, c[:, :, 1].T), axis=1))   # (n - 1, 8)
        self._last = self._coef.shape[0] - 1
        self._t0, self._t1 = path.t_start, path.t_end
        self._held: dict[bool, RefSample] = {}

    def _boundary(self, after: bool) -> RefSample:
        held = self._held.get(after)
        if held is None:
            t = self._t1 + 1.0 if after else self._t0 - 1.0
            held = self.path.sample(np.array([t])).row(0)
            self._held[after] = held
        return held

    def sample(self, t: float) -> RefSample:
        """The reference at time ``t`` with plain-float fields."""
        if not self._t0 <= t <= self._t1:
            return dataclasses.replace(self._boundary(t > self._t1), t=t)
        i = int(self.knots.searchsorted(t, side='right')) - 1
        i = 0 if i < 0 else (self._last if i > self._last else i)
        d = t - float(self.knots[i])
        a0, a1, a2, a3, b0, b1, b2, b3 = self._coef[i].tolist()
        return sample_from_derivatives_scalar(
            t, ((a0 * d + a1) * d + a2) * d + a3, ((b0 * d + b1) * d + b2) * d + b3,
            (3.0 * a0 * d + 2.0 * a1) * d + a2, (3.0 * b0 * d + 2.0 * b1) * d + b2,
            6.0 * a0 * d + 2.0 * a1, 6.0 * b0 * d + 2.0 * b1)
