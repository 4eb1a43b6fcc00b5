"""Compiled loops (numba) of :func:`~pkblc_ros.core.robot.saturate` and of the arithmetic of
:func:`~pkblc_ros.core.robot.integrate_arc` around its sines and cosines (which stay numpy's), the
same values (the rules they keep: :mod:`pkblc_ros.core.compiled`);
:func:`~pkblc_ros.core.robot.saturator` and :func:`~pkblc_ros.core.robot.arc_integrator` hand them
out."""
from __future__ import annotations

from typing import Any

import numpy as np

from pkblc_ros.core.compiled import jit, numba

__all__ = ['arc_finish', 'arc_start', 'numba', 'saturate']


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


@jit
def arc_start(pose: Any, cmd: Any, half_dt: float, eps: float, h: Any, y: Any,
              mid: Any) -> None:
    """The exact arc's terms before its sines and cosines, per robot: ``h = (dt / 2) omega``,
    sinc's argument ``y = pi (h / pi)`` (``eps`` where it is zero) and the mid-step heading
    ``mid = theta + h``."""
    for i in range(cmd.shape[0]):
        hi = half_dt * cmd[i, 1]
        yi = np.pi * (hi / np.pi)
        if yi == 0.0:
            yi = eps
        h[i] = hi
        y[i] = yi
        mid[i] = pose[i, 2] + hi


@jit
def arc_finish(pose: Any, cmd: Any, dt: float, h: Any, y: Any, sin_y: Any, cos_mid: Any,
               sin_mid: Any, out: Any) -> None:
    """The pose after the arc from the terms of :func:`arc_start` and their sines and cosines:
    ``c = (dt v) (sin y / y)``, ``x += c cos(mid)``, ``y += c sin(mid)``,
    ``theta += 2 h``."""
    for i in range(cmd.shape[0]):
        c = (dt * cmd[i, 0]) * (sin_y[i] / y[i])
        out[i, 0] = pose[i, 0] + c * cos_mid[i]
        out[i, 1] = pose[i, 1] + c * sin_mid[i]
        out[i, 2] = pose[i, 2] + 2.0 * h[i]
