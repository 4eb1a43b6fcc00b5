"""The body-frame tracking error of the paper's section III, shared by every law and tool, and
the controller's tracking rows (the layout of its ``~/tracking`` topic and report)."""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TYPE_CHECKING

import numpy as np

from pkblc_ros.core.arrays import FloatArray, wrap
from pkblc_ros.core.trajectories import RefSample

if TYPE_CHECKING:
    from pkblc_ros.core.laws.base import Law

TRACKING_FIELDS: tuple[str, ...] = (
    'odom_stamp',   # s, stamp of the odometry the command was computed from
    't_ref',        # s, reference time evaluated
    'e_x', 'e_y', 'e_theta',   # body-frame errors from the measured pose (m, m, rad)
    'distance',     # m, hypot of the position error (measured pose)
    'V',            # law's Lyapunov function (NaN when the law has none)
    'V_dot_bound',  # nominal V_dot of the law's proof (NaN for laws without one)
    'saturated',    # 1.0 when saturation acted on this command
    'v_raw', 'omega_raw',   # law output before saturation
    'v', 'omega',   # command sent
)
"""Layout of a tracking row (the controller's ``~/tracking`` Float64MultiArray, whose
``layout.dim[0].label`` carries these names joined by ',' so a bag is self-describing)."""

TRACKING_INPUTS = ('odom_stamp', 't_ref', 'x', 'y', 'theta', 'x_d', 'y_d', 'theta_d', 'v_d',
                   'v_raw', 'omega_raw', 'saturated', 'v', 'omega', 'law')
"""What a command's tracking row is computed from (:func:`tracking_rows`): odometry stamp (s),
reference time, measured pose, reference pose and speed, law output, saturation flag, command
sent, and the index of the law (gains) in force. A zero command has NaN for the pose, reference
and law output (and for odom_stamp when it answers no odometry)."""

_IDX = {name: i for i, name in enumerate(TRACKING_FIELDS)}
_IN = {name: i for i, name in enumerate(TRACKING_INPUTS)}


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


def tracking_rows(inputs: FloatArray, laws: Mapping[int, Law[Any]]) -> FloatArray:
    """Tracking rows ``(N, len(TRACKING_FIELDS))`` of N commands' ``inputs``
    ``(N, len(TRACKING_INPUTS))``.

    ``laws[i]`` is the law whose V (:meth:`Law.lyapunov`) and nominal V_dot
    (:meth:`Law.lyapunov_rate`) the rows with ``law == i`` get. One vectorised evaluation for a
    whole run (a report) or one row (a live topic), so both give the same bits.
    """
    n = inputs.shape[0]
    col = inputs.T
    pose = inputs[:, _IN['x']:_IN['theta'] + 1]
    ref = RefSample(t=col[_IN['t_ref']], x=col[_IN['x_d']], y=col[_IN['y_d']],
                    theta=col[_IN['theta_d']], v=col[_IN['v_d']], omega=None, dx=None, dy=None,
                    ddx=None, ddy=None)   # body_errors reads the pose only
    e_x, e_y, e_th = body_errors(pose, ref)
    out = np.full((n, len(TRACKING_FIELDS)), np.nan)
    for name in ('odom_stamp', 't_ref', 'saturated', 'v_raw', 'omega_raw', 'v', 'omega'):
        out[:, _IDX[name]] = col[_IN[name]]
    out[:, _IDX['e_x']] = e_x
    out[:, _IDX['e_y']] = e_y
    out[:, _IDX['e_theta']] = e_th
    out[:, _IDX['distance']] = np.hypot(col[_IN['x_d']] - col[_IN['x']],
                                        col[_IN['y_d']] - col[_IN['y']])
    which = col[_IN['law']]
    for i, law in laws.items():
        rows = which == i
        if not rows.any():
            continue
        errors = (e_x[rows], e_y[rows], e_th[rows])
        lyap = law.lyapunov(errors)
        if lyap is not None:
            out[rows, _IDX['V']] = lyap
        rate = law.lyapunov_rate(errors, col[_IN['v_d']][rows])
        if rate is not None:
            out[rows, _IDX['V_dot_bound']] = rate
    return out
