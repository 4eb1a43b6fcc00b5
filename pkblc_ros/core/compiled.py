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

Every path reads :data:`ENABLED` when it chooses (so setting it at run time switches them all;
set it True only where numba is importable). Each module of loops
(:mod:`pkblc_ros.core.trajectories.window_kernel`, :mod:`pkblc_ros.core.robot_kernel`,
:mod:`pkblc_ros.core.laws.mpc_grid_kernel`, :mod:`pkblc_ros.core.laws.mppi_kernels`) is imported
on the first use of its loops while :data:`ENABLED` is True, and this module imports numba only
when one asks for it (:data:`numba`, :func:`jit`), so a process that never runs a loop (one with
``PKBLC_NUMBA=0`` among them) never imports numba; the loops are compiled on first call and cached
on disk by numba (``cache=True``), so later processes load them. A loop reads no global of another
module (numba freezes globals into its cached code and checks only its own module's source):
what it needs from elsewhere is an argument.
"""
from __future__ import annotations

import importlib
import importlib.util
import os
import sys
from typing import Any, Callable

ENABLED = (os.environ.get('PKBLC_NUMBA', '1') != '0'
           and importlib.util.find_spec('numba') is not None)
"""True when the compiled loops run (numba installed and ``PKBLC_NUMBA`` is not ``0``)."""

__all__ = ['ENABLED', 'for_run', 'IMPORT_STEPS', 'jit', 'loops']

F = Callable[..., Any]

_NUMBA: list[Any] = []
"""numba's module, or None when it cannot be imported (empty until first asked for)."""


def _numba() -> Any:
    """numba's module (imported on first use), or None when it cannot be imported."""
    if not _NUMBA:
        try:
            _NUMBA.append(importlib.import_module('numba'))
        except ImportError:
            _NUMBA.append(None)
    return _NUMBA[0]


def __getattr__(name: str) -> Any:
    """:data:`numba`: numba's module, imported on first access, or None without numba."""
    if name == 'numba':
        return _numba()
    raise AttributeError(f'module {__name__!r} has no attribute {name!r}')


_LOOPS: dict[str, Any] = {}
"""The imported modules of loops by name."""


def loops(module: str, compiled: bool | None, what: str) -> Any:
    """The module of loops ``module`` for ``compiled`` True, or None when the loops run
    (:data:`ENABLED`, read now); else None (the numpy path). Imported once, on first use (so
    numba's import is paid only by a process that runs those loops); without numba a
    ``RuntimeError`` saying that ``what`` needs it."""
    if compiled is False or (compiled is None and not ENABLED):
        return None
    found = _LOOPS.get(module)
    if found is None:
        found = _LOOPS[module] = importlib.import_module(module)
    if _numba() is None:
        raise RuntimeError(f'{what} needs numba')
    return found


IMPORT_STEPS = 30_000
"""Steps from which a process's cheap per-step loops (saturation, arc integration) save more than
numba's import costs, in a process that has not imported it yet."""

_RUN_STEPS = [0]
"""Steps of the runs :func:`for_run` was asked about so far in this process."""


def for_run(steps: int | None) -> bool | None:
    """The ``compiled`` argument of a cheap per-step loop (saturation, arc integration) in a run
    of ``steps`` steps (None: not known, e.g. inside a law's step): None, i.e. compiled when the
    loops run (:data:`ENABLED`), where numba is imported already or the process's runs so far
    (this one included) have at least :data:`IMPORT_STEPS` steps; else False (numpy: the same
    values, without numba's import)."""
    if steps is not None:
        _RUN_STEPS[0] += steps
    if 'numba' in sys.modules or _RUN_STEPS[0] >= IMPORT_STEPS:
        return None
    return False


def jit(fn: F) -> F:
    """``numba.njit`` without fast-math (IEEE semantics), cached on disk where numba finds a
    writable cache directory (beside the module, or its user cache directory; else compiled in
    memory by every process that calls it, e.g. a read-only install with a read-only home, unless
    ``NUMBA_CACHE_DIR`` names a writable one); no-op without numba."""
    numba = _numba()
    if numba is None:
        return fn
    try:
        compiled: F = numba.njit(cache=True, nogil=True, fastmath=False, error_model='numpy')(fn)
    except RuntimeError:                # "cannot cache function ...: no locator available"
        compiled = numba.njit(cache=False, nogil=True, fastmath=False, error_model='numpy')(fn)
    return compiled
