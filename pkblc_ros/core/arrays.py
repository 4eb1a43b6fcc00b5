"""Array conventions: batch-first float64, one angle-wrapping function, shape checks."""
from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pkblc_ros.errors import ShapeError

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

_TWO_PI = 2.0 * np.pi
_EPS = float(np.finfo(np.float64).eps)


def wrap(a: npt.ArrayLike) -> FloatArray:
    """Wrap angles to [-pi, pi): ``(a + pi) mod 2pi - pi`` (the only wrapping in the package)."""
    return np.mod(np.asarray(a, dtype=np.float64) + np.pi, _TWO_PI) - np.pi


def clip(a: npt.ArrayLike, lo: npt.ArrayLike, hi: npt.ArrayLike) -> np.ndarray:
    """``min(max(a, lo), hi)``: the value of ``np.clip(a, lo, hi)`` (NaN stays NaN) except for
    the sign of a zero when a bound is a zero too (np.clip(-0.0, 0.0, 1.0) is -0.0, this is +0.0:
    equal as numbers), as two ufunc calls, without np.clip's Python-level dispatch (which
    dominates on the study's small batches)."""
    return np.minimum(np.maximum(a, lo), hi)


def sinc(x: FloatArray) -> FloatArray:
    """The normalised sinc, sin(pi x) / (pi x) (1 at x = 0): ``np.sinc(x)`` bit for bit for
    float64 arrays, without its Python-level overhead. numpy evaluates ``y = pi x``,
    ``y = where(y, y, eps)``, ``sin(y) / y``; any tiny eps gives exactly 1 at 0."""
    y = np.pi * x
    y = np.where(y, y, _EPS)
    return np.sin(y) / y


def as_batch(value: npt.ArrayLike, cols: int, name: str) -> FloatArray:
    """Return ``value`` as a float64 ``(N, cols)`` array; a ``(cols,)`` vector becomes
    ``(1, cols)``.

    Raises
    ------
    ShapeError
        If the shape is anything else.
    """
    arr = np.asarray(value, dtype=np.float64)
    if arr.ndim == 1 and arr.shape[0] == cols:
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != cols:
        raise ShapeError(f'{name} must have shape (N, {cols}), got {np.shape(value)}')
    return arr
