"""Timed reference trajectories with analytic first and second derivatives.

Every trajectory gives the position and its first two time derivatives; the reference heading,
speed and turn rate follow the paper's section III::

    theta_d = atan2(yd', xd'),  v_d = sqrt(xd'^2 + yd'^2),
    omega_d = (xd' yd'' - yd' xd'') / (xd'^2 + yd'^2 + eps),  eps = 1e-9

The five analytic trajectories of STUDY_PROTOCOL.md are parameterised dataclasses;
:class:`TimedPath` gives the same interface for timed waypoints (a stamped nav_msgs/Path, a CSV)
through a C2 cubic spline. :class:`PathGeometry` answers the arc-length and closest-point queries
of the geometric laws.
"""
from __future__ import annotations

import dataclasses
import functools
import math
import zlib
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np
import numpy.typing as npt
from numpy.lib.stride_tricks import sliding_window_view
from scipy.spatial import cKDTree

from pkblc_ros.core.arrays import clip, FloatArray
from pkblc_ros.core.params import Params, spec
from pkblc_ros.errors import ConfigError, ShapeError

OMEGA_EPS = 1e-9
"""epsilon of the omega_d denominator (paper section III, protocol step 1)."""


@dataclasses.dataclass(frozen=True)
class RefSample:
    """The reference at time(s) t: floats, or arrays of t's shape (broadcast over robots)."""

    t: Any
    x: Any
    y: Any
    theta: Any
    v: Any
    omega: Any
    dx: Any
    dy: Any
    ddx: Any
    ddy: Any

    def row(self, k: int) -> RefSample:
        """Row k of a table sampled at many times, as plain floats."""
        return RefSample(*(float(np.asarray(getattr(self, f.name))[k])
                           for f in dataclasses.fields(self)))

    def rows(self) -> list[RefSample]:
        """Every row of a table, as plain floats (fast path for the simulator)."""
        cols = [np.asarray(getattr(self, f.name), dtype=np.float64).tolist()
                for f in dataclasses.fields(self)]
        return [RefSample(*vals) for vals in zip(*cols)]


def sample_from_derivatives(t: FloatArray, x: FloatArray, y: FloatArray, dx: FloatArray,
                            dy: FloatArray, ddx: FloatArray, ddy: FloatArray) -> RefSample:
    """Section III: theta_d, v_d, omega_d from the first and second derivatives."""
    speed2 = dx * dx + dy * dy
    return RefSample(t=t, x=x, y=y, theta=np.arctan2(dy, dx), v=np.sqrt(speed2),
                     omega=(dx * ddy - dy * ddx) / (speed2 + OMEGA_EPS),
                     dx=dx, dy=dy, ddx=ddx, ddy=ddy)


class Trajectory:
    """Interface: ``derivatives(t)`` and a time span; everything else is derived from them."""

    name: ClassVar[str] = ''

    @property
    def t_start(self) -> float:
        return 0.0

    @property
    def t_end(self) -> float:
        raise NotImplementedError

    @property
    def span(self) -> float:
        return self.t_end - self.t_start

    def derivatives(self, t: FloatArray) -> tuple[FloatArray, ...]:
        """(x, y, dx, dy, ddx, ddy) at times t (any shape)."""
        raise NotImplementedError

    def sample(self, t: npt.ArrayLike) -> RefSample:
        """The reference (pose, v_d, omega_d and derivatives) at time(s) t."""
        tt = np.asarray(t, dtype=np.float64)
        return sample_from_derivatives(tt, *self.derivatives(tt))

    def speed_and_turn_rate(self, t: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(v_d, omega_d) at time(s) t: the ``v`` and ``omega`` of :meth:`sample`, bit for bit,
        without the rest of the sample (the geometric laws' reference speed at the closest
        point)."""
        _, _, dx, dy, ddx, ddy = self.derivatives(np.asarray(t, dtype=np.float64))
        speed2 = dx * dx + dy * dy
        return np.sqrt(speed2), (dx * ddy - dy * ddx) / (speed2 + OMEGA_EPS)

    def pose_at(self, t: npt.ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(x_d, y_d, theta_d) at time(s) t: those fields of :meth:`sample`, bit for bit."""
        x, y, dx, dy = self.derivatives(np.asarray(t, dtype=np.float64))[:4]
        return x, y, np.arctan2(dy, dx)

    def positions(self, t: npt.ArrayLike) -> FloatArray:
        tt = np.asarray(t, dtype=np.float64)
        x, y = self.derivatives(tt)[:2]
        return np.stack((x, y), axis=-1)

    @functools.cached_property
    def geometry(self) -> PathGeometry:
        """Dense arc-length parameterisation of [t_start, t_end] (cached)."""
        return PathGeometry.from_trajectory(self)


def _phase(w: float, t: FloatArray, offset: float = 0.0) -> FloatArray:
    return w * t + offset


@dataclasses.dataclass(frozen=True, eq=False)
class Circle(Params, Trajectory):
    """x = R cos(W t - pi/2), y = R sin(W t - pi/2) + R, W = 2 pi / period (counter-clockwise)."""

    PREFIX = 'circle'
    name = 'circle'
    radius: float = spec(2.0, description='radius R', unit='m', gt=0.0)
    period: float = spec(40.0, description='time for one lap', unit='s', gt=0.0)
    duration: float = spec(40.0, description='length of the timed reference', unit='s', gt=0.0)

    @property
    def t_end(self) -> float:
        return self.duration

    def derivatives(self, t: FloatArray) -> tuple[FloatArray, ...]:
        r, w = self.radius, 2.0 * math.pi / self.period
        c, s = np.cos(_phase(w, t, -0.5 * math.pi)), np.sin(_phase(w, t, -0.5 * math.pi))
        return (r * c, r * s + r, -r * w * s, r * w * c, -r * w * w * c, -r * w * w * s)


@dataclasses.dataclass(frozen=True, eq=False)
class Ellipse(Params, Trajectory):
    """x = a sin(W t), y = b (1 - cos(W t)), W = 2 pi / period."""

    PREFIX = 'ellipse'
    name = 'ellipse'
    a: float = spec(2.5, description='semi-axis along x', unit='m', gt=0.0)
    b: float = spec(1.5, description='semi-axis along y', unit='m', gt=0.0)
    period: float = spec(40.0, description='time for one lap', unit='s', gt=0.0)
    duration: float = spec(40.0, description='length of the timed reference', unit='s', gt=0.0)

    @property
    def t_end(self) -> float:
        return self.duration

    def derivatives(self, t: FloatArray) -> tuple[FloatArray, ...]:
        w = 2.0 * math.pi / self.period
        s, c = np.sin(w * t), np.cos(w * t)
        a, b = self.a, self.b
        return (a * s, b * (1.0 - c), a * w * c, b * w * s, -a * w * w * s, b * w * w * c)


@dataclasses.dataclass(frozen=True, eq=False)
class FigureEight(Params, Trajectory):
    """Gerono lemniscate: x = A sin(W t), y = (A/2) sin(2 W t), W = 2 pi / period."""

    PREFIX = 'figure_eight'
    name = 'figure_eight'
    amplitude: float = spec(2.0, description='half-width A along x', unit='m', gt=0.0)
    period: float = spec(40.0, description='time for one full eight', unit='s', gt=0.0)
    duration: float = spec(40.0, description='length of the timed reference', unit='s', gt=0.0)

    @property
    def t_end(self) -> float:
        return self.duration

    def derivatives(self, t: FloatArray) -> tuple[FloatArray, ...]:
        a, w = self.amplitude, 2.0 * math.pi / self.period
        s1, c1 = np.sin(w * t), np.cos(w * t)
        s2, c2 = np.sin(2.0 * w * t), np.cos(2.0 * w * t)
        return (a * s1, 0.5 * a * s2, a * w * c1, a * w * c2, -a * w * w * s1,
                -2.0 * a * w * w * s2)


@dataclasses.dataclass(frozen=True, eq=False)
class Sine(Params, Trajectory):
    """x = v0 t, y = A sin(2 pi x / lambda)."""

    PREFIX = 'sine'
    name = 'sine'
    speed: float = spec(0.3, description='forward speed v0 along x', unit='m/s', gt=0.0)
    amplitude: float = spec(0.5, description='lateral amplitude A', unit='m', gt_eq=0.0)
    wavelength: float = spec(3.0, description='spatial wavelength lambda', unit='m', gt=0.0)
    duration: float = spec(30.0, description='length of the timed reference', unit='s', gt=0.0)

    @property
    def t_end(self) -> float:
        return self.duration

    def derivatives(self, t: FloatArray) -> tuple[FloatArray, ...]:
        v0, a, k = self.speed, self.amplitude, 2.0 * math.pi / self.wavelength
        x = v0 * t
        s, c = np.sin(k * x), np.cos(k * x)
        zero = np.zeros_like(x)
        return (x, a * s, zero + v0, a * k * v0 * c, zero, -a * k * k * v0 * v0 * s)


@dataclasses.dataclass(frozen=True, eq=False)
class Line(Params, Trajectory):
    """x = v0 t cos(psi), y = v0 t sin(psi)."""

    PREFIX = 'line'
    name = 'line'
    speed: float = spec(0.3, description='speed v0', unit='m/s', gt=0.0)
    heading: float = spec(math.pi / 6.0, description='direction psi', unit='rad')
    duration: float = spec(30.0, description='length of the timed reference', unit='s', gt=0.0)

    @property
    def t_end(self) -> float:
        return self.duration

    def derivatives(self, t: FloatArray) -> tuple[FloatArray, ...]:
        vx, vy = self.speed * math.cos(self.heading), self.speed * math.sin(self.heading)
        zero = np.zeros_like(t)
        return (vx * t, vy * t, zero + vx, zero + vy, zero, zero)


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
        from scipy.interpolate import CubicSpline   # here: its import takes ~0.6 s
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


@dataclasses.dataclass(frozen=True)
class Closest:
    """Closest points on the path for N robots."""

    index: npt.NDArray[np.intp]   # segment index (N,)
    s: FloatArray                 # arc length of the closest point (N,)
    point: FloatArray             # (N, 2)
    heading: FloatArray           # path tangent angle there (N,)
    cross_track: FloatArray       # signed lateral offset, + when left of the path (N,)
    t: FloatArray                 # reference time at the closest point (N,)


class PathGeometry:
    """A dense polyline of a trajectory with arc length, time and tangent at every vertex."""

    def __init__(self, t: FloatArray, points: FloatArray) -> None:
        seg = np.diff(points, axis=0)
        seg_len = np.hypot(seg[:, 0], seg[:, 1])
        keep = np.concatenate(([True], seg_len > 1e-12))
        self.t = t[keep]
        self.points = points[keep]
        seg = np.diff(self.points, axis=0)
        if len(seg) == 0:
            seg = np.array([[1e-12, 0.0]])
            self.points = np.vstack((self.points, self.points[-1] + seg[0]))
            self.t = np.append(self.t, self.t[-1])
        self.seg = seg
        self.seg_len = np.hypot(seg[:, 0], seg[:, 1])
        self.s = np.concatenate(([0.0], np.cumsum(self.seg_len)))
        self.seg_heading = np.arctan2(seg[:, 1], seg[:, 0])
        self.length = float(self.s[-1])
        self.spacing = self.length / max(len(self.seg), 1)
        # per-segment values the queries would otherwise recompute for every candidate (each is
        # the same elementwise expression, so the same bits)
        self._den = np.maximum(self.seg_len ** 2, 1e-24)
        self._len_floor = np.maximum(self.seg_len, 1e-24)
        self._seg_dt = self.t[1:] - self.t[:-1]
        self._cos_heading = np.cos(self.seg_heading)
        self._sin_heading = np.sin(self.seg_heading)
        self._windows: dict[tuple[int, int], FloatArray] = {}

    @classmethod
    def from_trajectory(cls, traj: Trajectory, spacing: float = 0.005) -> PathGeometry:
        """Sample so that vertices are about ``spacing`` metres apart (at the top speed)."""
        t_probe = np.linspace(traj.t_start, traj.t_end, 2001)
        v_max = float(np.max(traj.sample(t_probe).v)) if traj.span > 0 else 0.0
        n = int(min(max(200, math.ceil(traj.span * v_max / spacing)), 200_000)) + 1
        t = np.linspace(traj.t_start, traj.t_end, n)
        return cls(t, traj.positions(t))

    @functools.cached_property
    def _tree(self) -> cKDTree:
        return cKDTree(self.points)

    def _project(self, xy: FloatArray, idx: npt.NDArray[np.intp]) -> tuple[FloatArray, FloatArray]:
        """Projection of xy (..., 2) onto segments idx (...): (u in [0, 1], squared distance)."""
        a = self.points[idx]
        d = self.seg[idx]
        rel = xy - a
        den = np.maximum(self.seg_len[idx] ** 2, 1e-24)
        u = np.clip((rel[..., 0] * d[..., 0] + rel[..., 1] * d[..., 1]) / den, 0.0, 1.0)
        px = a[..., 0] + u * d[..., 0] - xy[..., 0]
        py = a[..., 1] + u * d[..., 1] - xy[..., 1]
        return u, px * px + py * py

    def _result(self, xy: FloatArray, idx: npt.NDArray[np.intp], u: FloatArray) -> Closest:
        ax = self.points[idx, 0] + u * self.seg[idx, 0]
        ay = self.points[idx, 1] + u * self.seg[idx, 1]
        point = np.empty((len(idx), 2))
        point[:, 0] = ax
        point[:, 1] = ay
        cross = (self._cos_heading[idx] * (xy[:, 1] - ay)
                 - self._sin_heading[idx] * (xy[:, 0] - ax))
        return Closest(index=idx, s=self.s[idx] + u * self.seg_len[idx], point=point,
                       heading=self.seg_heading[idx], cross_track=cross,
                       t=self.t[idx] + u * self._seg_dt[idx])

    def _window_table(self, nb: int, na: int) -> FloatArray:
        """(5, M, W) view: for hint segment h, row h holds (a_x, a_y, d_x, d_y, den) of segments
        clip(h - nb .. h + na, 0, nseg - 1), W = nb + na + 1 (edge-padded, so one gather reads a
        robot's whole window; the same candidates, in the same order, as clipping the indices)."""
        key = (nb, na)
        table = self._windows.get(key)
        if table is None:
            nseg = len(self.seg)
            cols = np.stack((self.points[:-1, 0], self.points[:-1, 1], self.seg[:, 0],
                             self.seg[:, 1], self._den))
            padded = cols[:, np.clip(np.arange(-nb, nseg + na), 0, nseg - 1)]
            table = sliding_window_view(padded, nb + na + 1, axis=1)
            self._windows[key] = table
        return table

    def closest(self, xy: FloatArray, hint: npt.NDArray[np.intp] | None = None, *,
                back: float = 0.1, ahead: float = 0.25) -> Closest:
        """Closest point for each robot ``xy (N, 2)``.

        With ``hint`` (segment indices from the previous step) the search is limited to the window
        ``[s_hint - back, s_hint + ahead]`` metres, which keeps progress along a self-crossing path
        (the figure-eight) on the right branch; without it the search is global. Per candidate
        segment (start a, direction d): ``u = clip((p - a) . d / max(|d|^2, 1e-24), 0, 1)`` and
        the squared distance ``|a + u d - p|^2``; the first candidate within 1e-18 of the
        minimum wins (ties go to the earliest segment). Hints are clipped to the path's segments.
        """
        nseg = len(self.seg)
        rows = np.arange(len(xy))
        if hint is None:
            # global: the segments around the 8 nearest vertices; ties (a closed path's start and
            # end) go to the earliest point along the path
            kq = min(8, len(self.points))
            _, vert = self._tree.query(xy, k=kq)
            vert = np.asarray(vert).reshape(len(xy), kq)
            cand = np.concatenate((np.clip(vert - 1, 0, nseg - 1), np.clip(vert, 0, nseg - 1)),
                                  axis=1)
            cand.sort(axis=1)
            u, d2 = self._project(xy[:, None, :], cand)
            j = np.argmax(d2 <= d2.min(axis=1, keepdims=True) + 1e-18, axis=1)
            return self._result(xy, cand[rows, j], u[rows, j])
        nb = int(math.ceil(back / max(self.spacing, 1e-9)))
        na = int(math.ceil(ahead / max(self.spacing, 1e-9)))
        h = clip(np.asarray(hint), 0, nseg - 1)
        a_x, a_y, d_x, d_y, den = self._window_table(nb, na)[:, h]
        px, py = xy[:, 0:1], xy[:, 1:2]
        u = clip(((px - a_x) * d_x + (py - a_y) * d_y) / den, 0.0, 1.0)
        ex = a_x + u * d_x - px
        ey = a_y + u * d_y - py
        d2 = ex * ex + ey * ey
        j = np.argmax(d2 <= d2.min(axis=1, keepdims=True) + 1e-18, axis=1)
        idx = clip(h + (j - nb), 0, nseg - 1)
        return self._result(xy, idx, u[rows, j])

    def distance(self, xy: FloatArray) -> FloatArray:
        """Unsigned distance from points ``(..., 2)`` to the path as a set (the contour error).

        The nearest vertex (KD-tree), then the smaller squared distance to its two segments
        (projection as in :meth:`closest`), evaluated per segment column by column."""
        flat = xy.reshape(-1, 2)
        _, vert = self._tree.query(flat)
        last = len(self.seg) - 1
        x, y = flat[:, 0], flat[:, 1]
        d2 = np.minimum(self._seg_d2(x, y, clip(vert - 1, 0, last)),
                        self._seg_d2(x, y, clip(vert, 0, last)))
        return np.sqrt(d2).reshape(xy.shape[:-1])

    def _seg_d2(self, x: FloatArray, y: FloatArray, idx: npt.NDArray[np.intp]) -> FloatArray:
        """Squared distance from points (x, y) to segments idx: the values of :meth:`_project`."""
        ax, ay = self.points[:-1, 0][idx], self.points[:-1, 1][idx]
        dx, dy = self.seg[:, 0][idx], self.seg[:, 1][idx]
        u = clip(((x - ax) * dx + (y - ay) * dy) / self._den[idx], 0.0, 1.0)
        ex = ax + u * dx - x
        ey = ay + u * dy - y
        return ex * ex + ey * ey

    def at_arclength(self, s: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Point (N, 2), tangent heading (N,) and reference time (N,) at arc length s (clamped)."""
        sc = clip(s, 0.0, self.length)
        idx = clip(np.searchsorted(self.s, sc, side='right') - 1, 0, len(self.seg) - 1)
        u = (sc - self.s[idx]) / self._len_floor[idx]
        point = np.empty((len(idx), 2))
        point[:, 0] = self.points[idx, 0] + u * self.seg[idx, 0]
        point[:, 1] = self.points[idx, 1] + u * self.seg[idx, 1]
        t = self.t[idx] + u * self._seg_dt[idx]
        return point, self.seg_heading[idx], t


TRAJECTORIES: dict[str, type[Params]] = {
    'circle': Circle, 'ellipse': Ellipse, 'figure_eight': FigureEight, 'sine': Sine, 'line': Line,
}


def make_trajectory(name: str, params: Mapping[str, Any] | None = None) -> Trajectory:
    """An analytic trajectory by name; unknown names raise a ConfigError listing the valid ones."""
    cls = TRAJECTORIES.get(name)
    if cls is None:
        raise ConfigError(
            f'unknown trajectory {name!r}; valid: {", ".join(sorted(TRAJECTORIES))}')
    traj = cls.from_mapping(params or {})
    assert isinstance(traj, Trajectory)
    return traj


def trajectory_key(name: str) -> int:
    """A stable 32-bit key of a trajectory name, for seeding (crc32: same on every machine)."""
    return zlib.crc32(name.encode('utf-8'))
