"""Compiled loops (numba) of :class:`~pkblc_ros.core.trajectories.PathGeometry`'s per-step
queries: the hinted closest-point search and the point at an arc length, the same values as the
numpy paths (the rules they keep: :mod:`pkblc_ros.core.compiled`)."""
from __future__ import annotations

from typing import Any

import numpy as np

from pkblc_ros.core.compiled import jit, numba

__all__ = ['at_arclength', 'numba', 'window_closest']


@jit
def window_closest(cols: Any, start: Any, xy: Any, width: int, nb: int, table: Any,
                   columns: Any, index: Any, s: Any, point: Any, heading: Any, cross: Any,
                   t: Any) -> None:
    """Closest point of each robot on its window of segments, and its fields.

    ``cols (5, P)`` holds the edge-padded (a_x, a_y, d_x, d_y, den) of the path's segments;
    robot i's window is columns ``start[i] .. start[i] + width - 1`` (segments
    ``clip(start[i] - nb .. start[i] - nb + width - 1, 0, nseg - 1)``) and its position
    ``xy[i]``. Per candidate ``u = clip(((px - a_x) d_x + (py - a_y) d_y) / den, 0, 1)`` and
    ``d2 = (a_x + u d_x - px)^2 + (a_y + u d_y - py)^2``; the first candidate with
    ``d2 <= min d2 + 1e-18`` wins (the first one when the minimum is NaN). Its segment goes to
    ``index[i]`` and, from the segment's row of ``table`` (the columns of ``PathGeometry``),
    arc length, point, heading, signed cross-track offset and time to the other outputs.
    ``columns``: the indices of ``table``'s columns (``PathGeometry``'s ``_COLUMNS``; an
    argument, not a global of another module, which numba would freeze into its cached code)."""
    _A_X, _A_Y, _D_X, _D_Y, _S, _LEN, _LEN_FLOOR, _T, _DT, _HEADING, _COS, _SIN = columns
    nseg = table.shape[0]
    d2 = np.empty(width)
    u = np.empty(width)
    for i in range(start.shape[0]):
        px = xy[i, 0]
        py = xy[i, 1]
        c0 = start[i]
        low = 0.0
        for k in range(width):
            c = c0 + k
            a_x = cols[0, c]
            a_y = cols[1, c]
            d_x = cols[2, c]
            d_y = cols[3, c]
            uk = ((px - a_x) * d_x + (py - a_y) * d_y) / cols[4, c]
            if uk <= 0.0:
                uk = 0.0
            if uk >= 1.0:
                uk = 1.0
            ex = (a_x + uk * d_x) - px
            ey = (a_y + uk * d_y) - py
            dk = ex * ex + ey * ey
            d2[k] = dk
            u[k] = uk
            if k == 0 or dk < low or dk != dk:      # after a NaN only a NaN: it stays
                low = dk
        limit = low + 1e-18
        j = 0
        for k in range(width):
            if d2[k] <= limit:
                j = k
                break
        uj = u[j]
        seg = min(max(c0 + j - nb, 0), nseg - 1)
        index[i] = seg
        ax = table[seg, _A_X] + uj * table[seg, _D_X]
        ay = table[seg, _A_Y] + uj * table[seg, _D_Y]
        point[i, 0] = ax
        point[i, 1] = ay
        cross[i] = table[seg, _COS] * (py - ay) - table[seg, _SIN] * (px - ax)
        s[i] = table[seg, _S] + uj * table[seg, _LEN]
        heading[i] = table[seg, _HEADING]
        t[i] = table[seg, _T] + uj * table[seg, _DT]


@jit
def at_arclength(vertex_s: Any, table: Any, columns: Any, length: float, s: Any, point: Any,
                 heading: Any, t: Any) -> None:
    """Point, tangent heading and time at each arc length ``s[i]``: ``s`` clipped to
    ``[0, length]``, the segment ``clip(searchsorted(vertex_s, s, 'right') - 1, 0, nseg - 1)``
    (a NaN sorts after every arc length, as in numpy), ``u = (s - s_seg) / max(len, 1e-24)``;
    ``columns`` as in :func:`window_closest`."""
    _A_X, _A_Y, _D_X, _D_Y, _S, _LEN, _LEN_FLOOR, _T, _DT, _HEADING, _COS, _SIN = columns
    nseg = table.shape[0]
    m = vertex_s.shape[0]
    for i in range(s.shape[0]):
        v = s[i]
        if v <= 0.0:
            v = 0.0
        if v >= length:
            v = length
        if v != v:
            pos = m
        else:
            lo = 0
            hi = m
            while lo < hi:
                mid = (lo + hi) >> 1
                if vertex_s[mid] <= v:
                    lo = mid + 1
                else:
                    hi = mid
            pos = lo
        seg = min(max(pos - 1, 0), nseg - 1)
        u = (v - table[seg, _S]) / table[seg, _LEN_FLOOR]
        point[i, 0] = table[seg, _A_X] + u * table[seg, _D_X]
        point[i, 1] = table[seg, _A_Y] + u * table[seg, _D_Y]
        heading[i] = table[seg, _HEADING]
        t[i] = table[seg, _T] + u * table[seg, _DT]
