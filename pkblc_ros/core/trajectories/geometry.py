"""Path geometry of a trajectory: a dense polyline answering the arc-length and closest-point
queries of the geometric laws and the contour error."""
from __future__ import annotations

import dataclasses
import functools
import math
from typing import Any, TYPE_CHECKING

import numpy as np
import numpy.typing as npt
from numpy.lib.stride_tricks import sliding_window_view
from scipy.spatial import cKDTree

from pkblc_ros.core import compiled as _compiled
from pkblc_ros.core.arrays import clip, FloatArray

if TYPE_CHECKING:
    from pkblc_ros.core.trajectories.base import Trajectory


@dataclasses.dataclass(frozen=True)
class Closest:
    """Closest points on the path for N robots."""

    index: npt.NDArray[np.intp]   # segment index (N,)
    s: FloatArray                 # arc length of the closest point (N,)
    point: FloatArray             # (N, 2)
    heading: FloatArray           # path tangent angle there (N,)
    cross_track: FloatArray       # signed lateral offset, + when left of the path (N,)
    t: FloatArray                 # reference time at the closest point (N,)


(_A_X, _A_Y, _D_X, _D_Y, _S, _LEN, _LEN_FLOOR, _T, _DT, _HEADING, _COS, _SIN) = range(12)
"""Columns of ``PathGeometry._table``: segment start (x, y), direction (x, y), arc length at the
start, length, length floored at 1e-24, time at the start, time span, heading and its cosine and
sine."""

_COLUMNS = (_A_X, _A_Y, _D_X, _D_Y, _S, _LEN, _LEN_FLOOR, _T, _DT, _HEADING, _COS, _SIN)
"""The column indices in the order :mod:`.window_kernel`'s loops take them."""


def _window_kernel(compiled: bool | None) -> Any:
    """:mod:`.window_kernel` for ``compiled`` True (an error without numba) or None when its
    loops run (:data:`pkblc_ros.core.compiled.ENABLED`, read now); else None (the numpy path)."""
    return _compiled.loops('pkblc_ros.core.trajectories.window_kernel', compiled,
                           'the compiled path queries')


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
        # one row per segment of every per-segment value a query reads (columns: _A_X .. _SIN),
        # so a query gathers its segments' values in one indexing call
        self._table = np.stack((self.points[:-1, 0], self.points[:-1, 1], seg[:, 0], seg[:, 1],
                                self.s[:-1], self.seg_len, np.maximum(self.seg_len, 1e-24),
                                self.t[:-1], self.t[1:] - self.t[:-1], self.seg_heading,
                                np.cos(self.seg_heading), np.sin(self.seg_heading)), axis=1)
        self._windows: dict[tuple[int, int], tuple[FloatArray, FloatArray]] = {}
        self._reach: dict[tuple[float, float], tuple[int, int]] = {}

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
        row = self._table[idx]
        ax = row[:, _A_X] + u * row[:, _D_X]
        ay = row[:, _A_Y] + u * row[:, _D_Y]
        point = np.empty((len(idx), 2))
        point[:, 0] = ax
        point[:, 1] = ay
        cross = row[:, _COS] * (xy[:, 1] - ay) - row[:, _SIN] * (xy[:, 0] - ax)
        return Closest(index=idx, s=row[:, _S] + u * row[:, _LEN], point=point,
                       heading=row[:, _HEADING], cross_track=cross,
                       t=row[:, _T] + u * row[:, _DT])

    def _window_table(self, nb: int, na: int) -> tuple[FloatArray, FloatArray]:
        """The edge-padded columns ``(5, nseg + nb + na)`` (a_x, a_y, d_x, d_y, den) of segments
        clip(-nb .. nseg - 1 + na, 0, nseg - 1), and their (5, M, W) view: for hint segment h,
        row h holds the columns h .. h + W - 1, i.e. segments clip(h - nb .. h + na, 0,
        nseg - 1), W = nb + na + 1 (so one gather reads a robot's whole window; the same
        candidates, in the same order, as clipping the indices)."""
        key = (nb, na)
        tables = self._windows.get(key)
        if tables is None:
            nseg = len(self.seg)
            cols = np.stack((self.points[:-1, 0], self.points[:-1, 1], self.seg[:, 0],
                             self.seg[:, 1], self._den))
            padded = np.ascontiguousarray(cols[:, np.clip(np.arange(-nb, nseg + na), 0,
                                                          nseg - 1)])
            tables = (padded, sliding_window_view(padded, nb + na + 1, axis=1))
            self._windows[key] = tables
        return tables

    def _window_numpy(self, xy: FloatArray, h: npt.NDArray[np.intp], nb: int,
                      na: int) -> tuple[npt.NDArray[np.intp], FloatArray]:
        """The hinted search of :meth:`closest` in numpy: for robots ``xy (N, 2)`` and hint
        segments ``h (N,)`` (in range), the window position j (0 .. nb + na) of the closest
        candidate (segment ``clip(h + j - nb, 0, nseg - 1)``) and its projection u."""
        table = self._window_table(nb, na)[1]
        a_x, a_y, d_x, d_y, den = table[:, h]
        px, py = xy[:, 0:1], xy[:, 1:2]
        # the expressions of closest's docstring, evaluated in place on the (N, W) window:
        # u = clip(((px - a_x) d_x + (py - a_y) d_y) / den, 0, 1), d2 = ex^2 + ey^2 with
        # ex = a_x + u d_x - px, ey = a_y + u d_y - py (the same operations, so the same bits)
        u = px - a_x
        u *= d_x
        dot_y = py - a_y
        dot_y *= d_y
        u += dot_y
        u /= den
        np.maximum(u, 0.0, out=u)
        np.minimum(u, 1.0, out=u)
        d2 = u * d_x
        d2 += a_x
        d2 -= px
        d2 *= d2
        ey = u * d_y
        ey += a_y
        ey -= py
        ey *= ey
        d2 += ey
        j = np.argmax(d2 <= d2.min(axis=1, keepdims=True) + 1e-18, axis=1)
        return j, u[np.arange(len(h)), j]

    def closest(self, xy: FloatArray, hint: npt.NDArray[np.intp] | None = None, *,
                back: float = 0.1, ahead: float = 0.25, compiled: bool | None = None) -> Closest:
        """Closest point for each robot ``xy (N, 2)``.

        With ``hint`` (segment indices from the previous step) the search is limited to the
        segments ``hint - ceil(back / spacing) .. hint + ceil(ahead / spacing)`` (about
        ``[s_hint - back, s_hint + ahead]`` metres; ``spacing`` is the mean segment length), which
        keeps progress along a self-crossing path (the figure-eight) on the right branch; without
        it the search is global. Per candidate segment (start a, direction d):
        ``u = clip((p - a) . d / max(|d|^2, 1e-24), 0, 1)`` and the squared distance
        ``|a + u d - p|^2``; the first candidate within 1e-18 of the minimum wins (ties go to the
        earliest segment). Hints are clipped to the path's segments.

        ``compiled`` chooses how a hinted search runs: the compiled loop of
        :mod:`.window_kernel` (True), numpy (False) or the loop when it runs (None); both give
        the same values.
        """
        nseg = len(self.seg)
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
            rows = np.arange(len(xy))
            return self._result(xy, cand[rows, j], u[rows, j])
        reach = self._reach.get((back, ahead))
        if reach is None:
            reach = self._reach[(back, ahead)] = (int(math.ceil(back / max(self.spacing, 1e-9))),
                                                  int(math.ceil(ahead / max(self.spacing, 1e-9))))
        nb, na = reach
        h = clip(np.asarray(hint), 0, nseg - 1)
        kernel = _window_kernel(compiled)
        if kernel is None:
            j, u_j = self._window_numpy(xy, h, nb, na)
            return self._result(xy, clip(h + (j - nb), 0, nseg - 1), u_j)
        n = len(h)
        out = Closest(index=np.empty(n, dtype=np.intp), s=np.empty(n), point=np.empty((n, 2)),
                      heading=np.empty(n), cross_track=np.empty(n), t=np.empty(n))
        kernel.window_closest(self._window_table(nb, na)[0], h, xy, nb + na + 1, nb,
                              self._table, _COLUMNS, out.index, out.s, out.point, out.heading,
                              out.cross_track, out.t)
        return out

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
        """Point (N, 2), tangent heading (N,) and reference time (N,) at arc length s (N,)
        (clamped): for a float64 vector, by the compiled loop of :mod:`.window_kernel` when the
        loops run, the same values as numpy's."""
        if isinstance(s, np.ndarray) and s.ndim == 1 and s.dtype == np.float64:
            kernel = _window_kernel(None)
            if kernel is not None:
                n = len(s)
                point, heading, t = np.empty((n, 2)), np.empty(n), np.empty(n)
                kernel.at_arclength(self.s, self._table, _COLUMNS, self.length, s, point,
                                    heading, t)
                return point, heading, t
        sc = clip(s, 0.0, self.length)
        idx = clip(np.searchsorted(self.s, sc, side='right') - 1, 0, len(self.seg) - 1)
        row = self._table[idx]
        u = (sc - row[:, _S]) / row[:, _LEN_FLOOR]
        point = np.empty((len(idx), 2))
        point[:, 0] = row[:, _A_X] + u * row[:, _D_X]
        point[:, 1] = row[:, _A_Y] + u * row[:, _D_Y]
        t = row[:, _T] + u * row[:, _DT]
        return point, row[:, _HEADING], t
