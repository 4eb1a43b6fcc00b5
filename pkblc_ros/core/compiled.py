"""The switch and the jit of the core's compiled loops (numba), and the rules they keep.

A compiled loop here does the IEEE operations of the numpy code it stands for, on the same operands
(float64; float32 in MPPI's), in the same order (compiled without fast-math: no reordering, no
fused multiply-add), and follows numpy's rules where a rule decides a bit: ``np.maximum(a, b)`` /
``np.minimum(a, b)`` return their second operand on a tie (so ``-0.0`` clipped at ``0.0`` becomes
``+0.0``) and propagate NaN, a minimum propagates NaN, ``argmin`` gives the first minimum (the
first NaN if there is one); a NaN stays a NaN (its sign and payload are no part of a result).
Only exactly rounded operations (``+ - * /``, ``sqrt``, comparisons) run compiled; what numpy
rounds its own way (``sin``, ``cos``, ``log``, ``exp``, ...) stays in numpy. The results
therefore do not depend on whether numba is installed; :data:`ENABLED` says which path runs (the
environment variable ``PKBLC_NUMBA=0`` selects the numpy paths, e.g. to compare them).

Each module of loops (:mod:`pkblc_ros.core.trajectories.window_kernel`,
:mod:`pkblc_ros.core.robot_kernel`, :mod:`pkblc_ros.core.laws.mpc_grid_kernel`,
:mod:`pkblc_ros.core.laws.mppi_kernels`) is imported on first use, so a process that never runs
one never imports numba; the loops are compiled on first call and cached on disk by numba
(``cache=True``), so later processes load them.
"""
from __future__ import annotations

import os
from typing import Any, Callable

try:
    import numba
except ImportError:
    numba = None  # type: ignore[assignment]

ENABLED = numba is not None and os.environ.get('PKBLC_NUMBA', '1') != '0'
"""True when the compiled loops run (numba importable and ``PKBLC_NUMBA`` is not ``0``)."""

__all__ = ['ENABLED', 'jit', 'numba']

F = Callable[..., Any]


def jit(fn: F) -> F:
    """``numba.njit`` without fast-math (IEEE semantics), cached on disk where numba finds a
    writable cache directory (beside the module, or its user cache directory; else compiled in
    memory by every process that calls it, e.g. a read-only install with a read-only home, unless
    ``NUMBA_CACHE_DIR`` names a writable one); no-op without numba."""
    if numba is None:
        return fn
    try:
        compiled: F = numba.njit(cache=True, nogil=True, fastmath=False, error_model='numpy')(fn)
    except RuntimeError:                # "cannot cache function ...: no locator available"
        compiled = numba.njit(cache=False, nogil=True, fastmath=False, error_model='numpy')(fn)
    return compiled
