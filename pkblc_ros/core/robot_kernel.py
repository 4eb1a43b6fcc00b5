"""Compiled loop (numba) of :func:`~pkblc_ros.core.robot.saturate`, the same values (the rules it
keeps: :mod:`pkblc_ros.core.compiled`); :func:`~pkblc_ros.core.robot.saturator` hands it out."""
from __future__ import annotations

from typing import Any

import numpy as np

from pkblc_ros.core.compiled import ENABLED, jit, numba

__all__ = ['ENABLED', 'numba', 'saturate']


@jit
def saturate(cmd: Any, v_max: float, omega_max: float, separation: float, radius: float,
             two_r: float, wheel_max: float, out: Any, saturated: Any) -> None:
    """Protocol step 6 per robot of ``cmd (N, 2)``: a non-finite command becomes (0, 0); v and
    omega clipped to ``[-v_max, v_max]``, ``[-omega_max, omega_max]``; where
    ``(2 |v| + L |omega|) / 2r > wheel_max`` each wheel speed ``(2 v +- L omega) / 2r`` clipped
    to ``[-wheel_max, wheel_max]`` and back to ``v = r (w_R + w_L) 0.5``,
    ``omega = r (w_R - w_L) / L``. ``out (N, 2)`` gets the command, ``saturated (N,)`` whether
    any of these acted."""
    for i in range(cmd.shape[0]):
        raw_v = cmd[i, 0]
        raw_w = cmd[i, 1]
        hit = False
        if not (np.isfinite(raw_v) and np.isfinite(raw_w)):
            raw_v = 0.0
            raw_w = 0.0
            hit = True
        v = raw_v
        if v <= -v_max:
            v = -v_max
        if v >= v_max:
            v = v_max
        w = raw_w
        if w <= -omega_max:
            w = -omega_max
        if w >= omega_max:
            w = omega_max
        if v != raw_v or w != raw_w:
            hit = True
        if (2.0 * abs(v) + separation * abs(w)) / two_r > wheel_max:
            two_v = 2.0 * v
            lw = separation * w
            right = (two_v + lw) / two_r
            if right <= -wheel_max:
                right = -wheel_max
            if right >= wheel_max:
                right = wheel_max
            left = (two_v - lw) / two_r
            if left <= -wheel_max:
                left = -wheel_max
            if left >= wheel_max:
                left = wheel_max
            v = radius * (right + left) * 0.5
            w = radius * (right - left) / separation
            hit = True
        out[i, 0] = v
        out[i, 1] = w
        saturated[i] = hit
