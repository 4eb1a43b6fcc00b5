"""The body-frame tracking error of the paper's section III, shared by every law and tool."""
from __future__ import annotations

import numpy as np

from pkblc_ros.core.arrays import FloatArray, wrap
from pkblc_ros.core.trajectories import RefSample


def body_errors(pose: FloatArray, ref: RefSample) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Section III errors of ``pose (N, 3)`` w.r.t. the reference sample::

        e_x = cos(theta)(x_d - x) + sin(theta)(y_d - y)
        e_y = -sin(theta)(x_d - x) + cos(theta)(y_d - y)
        e_theta = wrap(theta_d - theta)
    """
    th = pose[:, 2]
    c, s = np.cos(th), np.sin(th)
    dx = ref.x - pose[:, 0]
    dy = ref.y - pose[:, 1]
    return c * dx + s * dy, c * dy - s * dx, wrap(ref.theta - th)
