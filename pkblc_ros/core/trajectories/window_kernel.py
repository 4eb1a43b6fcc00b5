"""Compiled loop (numba) of :meth:`PathGeometry.closest`'s window search, the same values as its
numpy path.

Per robot and candidate segment of its window the loop does the numpy path's IEEE operations on
the same float64 operands in the same order (compiled without fast-math: no reordering, no fused
multiply-add), and it follows numpy's rules where a rule decides a bit: ``np.maximum(u, 0.0)`` and
``np.minimum(u, 1.0)`` return their second operand on a tie (``-0.0`` clips to ``+0.0``) and
propagate NaN, as does the row minimum; no candidate within 1e-18 of a NaN minimum gives the
first one (``argmax`` of an all-False row). The search's results therefore do not depend on
whether numba is installed; :data:`ENABLED` says which path runs (the environment variable
``PKBLC_NUMBA=0`` selects the numpy path, e.g. to compare them).

The loop is compiled on first use and cached on disk by numba (``cache=True``), so later
processes load it.
"""
from __future__ import annotations

import os
from typing import Any, Callable

import numpy as np

try:
    import numba
except ImportError:
    numba = None  # type: ignore[assignment]

ENABLED = numba is not None and os.environ.get('PKBLC_NUMBA', '1') != '0'
"""True when the compiled loop runs (numba importable and ``PKBLC_NUMBA`` is not ``0``)."""

F = Callable[..., Any]


def _jit(fn: F) -> F:
    """``numba.njit`` without fast-math (IEEE semantics), cached on disk; no-op without numba."""
    if numba is None:
        return fn
    compiled: F = numba.njit(cache=True, nogil=True, fastmath=False, error_model='numpy')(fn)
    return compiled


@_jit
def window_search(cols: Any, start: Any, xy: Any, width: int, j_out: Any, u_out: Any) -> None:
    """Closest candidate of each robot's window.

    ``cols (5, P)`` holds the edge-padded (a_x, a_y, d_x, d_y, den) of the path's segments;
    robot i's window is columns ``start[i] .. start[i] + width - 1`` and its position
    ``xy[i]``. Per candidate ``u = clip(((px - a_x) d_x + (py - a_y) d_y) / den, 0, 1)`` and
    ``d2 = (a_x + u d_x - px)^2 + (a_y + u d_y - py)^2``; ``j_out[i]`` gets the first candidate
    with ``d2 <= min d2 + 1e-18`` (0 when the minimum is NaN) and ``u_out[i]`` its u."""
    d2 = np.empty(width)
    u = np.empty(width)
    zero = 0.0
    one = 1.0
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
            if uk <= zero:
                uk = zero
            if uk >= one:
                uk = one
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
        j_out[i] = j
        u_out[i] = u[j]
