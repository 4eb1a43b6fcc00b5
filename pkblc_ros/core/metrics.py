"""Every metric of docs/protocol.md, one definition, used by the study and the bag tools.

Per run (samples k = 0..K-1, TRUE pose against the timed reference)::

    e_k  = hypot(x_d - x_k, y_d - y_k)
    RMSE = sqrt(mean e_k^2),  MAE = mean |e_k|,  max_error = max e_k
    IAE  = sum e_k dt,        E_u = sum (v_k^2 + omega_k^2) dt   (commanded, after saturation)
    in_tolerance_pct = 100 * mean(e_k <= tolerance)
    accepted = in_tolerance_pct >= 100 * accept_fraction   (our rule; the paper defines none)

Beyond the paper: heading RMSE, cross-track (contour) RMSE = distance to the path as a set (fair
to the geometric laws, which do not follow the clock), final error, settling time into the band
(NaN if the run ends outside it), share of saturated steps, and omega's total variation per second
(chattering).

Protocol v3 reports the transient and the steady state apart (:data:`PHASE_METRIC_NAMES`), split at
``steady_after`` seconds after the first sample (10 s)::

    steady_rmse   = sqrt(mean of e_k^2 over t_k - t_0 >= steady_after)   (NaN if no such sample)
    transient_iae = sum of e_k dt over t_k - t_0 < steady_after
"""
from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from pkblc_ros.core.arrays import FloatArray, wrap
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.sim import SimResult
from pkblc_ros.core.trajectories import Trajectory

METRIC_NAMES: tuple[str, ...] = (
    'rmse', 'mae', 'max_error', 'iae', 'energy', 'in_tolerance_pct', 'accepted',
    'heading_rmse', 'cross_track_rmse', 'final_error', 'settling_time', 'saturated_pct',
    'omega_tv',
)
"""Per-run metric keys of the paper study (v2), in report order (all deterministic for a given
seed)."""

PHASE_METRIC_NAMES: tuple[str, ...] = ('steady_rmse', 'transient_iae')
"""Protocol v3's steady-state / transient split (Table 2), computed with every other metric."""

ALL_METRIC_NAMES: tuple[str, ...] = METRIC_NAMES + PHASE_METRIC_NAMES
"""Every per-run metric key: the v2 ones first, in their order, then the v3 ones."""


@dataclasses.dataclass(frozen=True)
class MetricParams(Params):
    """The tolerance band and the acceptance rule."""

    PREFIX = 'metrics'

    tolerance: float = spec(0.05, description='tolerance band on the position error', unit='m',
                            gt=0.0)
    accept_fraction: float = spec(0.9, description='a run is accepted when at least this share '
                                  'of its samples is inside the band (our rule)', gt=0.0,
                                  lt_eq=1.0)
    steady_after: float = spec(10.0, description='steady state starts this long after the first '
                               'sample (steady_rmse over t >= it, transient_iae over t < it)',
                               unit='s', gt_eq=0.0)


def tracking_metrics(*, t: FloatArray, dt: float | FloatArray, error: FloatArray,
                     heading_error: FloatArray, cmd: FloatArray,
                     saturated: npt.NDArray[np.bool_] | None = None,
                     cross_track: FloatArray | None = None,
                     params: MetricParams | None = None) -> dict[str, FloatArray]:
    """Metrics of N runs of K samples.

    Parameters
    ----------
    t : (K,) sample times, s.
    dt : scalar or (K,) sample weights for the sums, s.
    error : (N, K) position error e_k, m.
    heading_error : (N, K) wrapped heading error, rad.
    cmd : (N, K, 2) commanded [v, omega] after saturation.
    saturated : (N, K) saturation flags, optional.
    cross_track : (N, K) distance to the path, m, optional.

    Returns
    -------
    dict of (N,) arrays keyed by :data:`ALL_METRIC_NAMES` (accepted as 0.0 / 1.0).
    """
    p = params or MetricParams()
    e = np.asarray(error, dtype=np.float64)
    n, k = e.shape
    w = np.broadcast_to(np.asarray(dt, dtype=np.float64), (k,))
    total_time = float(w.sum())
    inside = e <= p.tolerance
    in_tol = 100.0 * inside.mean(axis=1)
    outside_any = ~inside
    last_out = np.where(outside_any.any(axis=1), k - 1 - np.argmax(outside_any[:, ::-1], axis=1),
                        -1)
    settle = np.where(last_out < 0, 0.0, np.nan)
    ok = (last_out >= 0) & (last_out < k - 1)
    settle[ok] = t[last_out[ok] + 1] - t[0]
    omega = cmd[:, :, 1]
    since = np.asarray(t, dtype=np.float64) - float(t[0]) if k else np.zeros(0)
    split = int(np.argmax(since >= p.steady_after)) if (since >= p.steady_after).any() else k
    e_steady = e[:, split:]    # slices, not masks: a row's sums do not depend on the batch
    out = {
        'rmse': np.sqrt(np.mean(e * e, axis=1)),
        'mae': np.mean(np.abs(e), axis=1),
        'max_error': e.max(axis=1),
        'iae': (np.abs(e) * w).sum(axis=1),
        'energy': ((cmd[:, :, 0] ** 2 + omega ** 2) * w).sum(axis=1),
        'in_tolerance_pct': in_tol,
        'accepted': (in_tol >= 100.0 * p.accept_fraction).astype(np.float64),
        'heading_rmse': np.sqrt(np.mean(heading_error * heading_error, axis=1)),
        'cross_track_rmse': (np.sqrt(np.mean(cross_track * cross_track, axis=1))
                             if cross_track is not None else np.full(n, np.nan)),
        'final_error': e[:, -1],
        'settling_time': settle,
        'saturated_pct': (100.0 * saturated.mean(axis=1) if saturated is not None
                          else np.full(n, np.nan)),
        'omega_tv': (np.abs(np.diff(omega, axis=1)).sum(axis=1) / total_time
                     if total_time > 0 else np.zeros(n)),
        'steady_rmse': (np.sqrt(np.mean(e_steady * e_steady, axis=1)) if split < k
                        else np.full(n, np.nan)),
        'transient_iae': (np.abs(e[:, :split]) * w[:split]).sum(axis=1),
    }
    return out


def sim_metrics(result: SimResult, trajectory: Trajectory,
                params: MetricParams | None = None) -> dict[str, FloatArray]:
    """Metrics of a recorded simulator batch (``record`` was 'metrics' or 'full')."""
    if result.pose is None or result.cmd is None:
        raise ValueError('metrics need a run recorded with record="metrics" or "full"')
    heading = wrap(result.ref[None, :, 2] - result.pose[:, :, 2])
    return tracking_metrics(
        t=result.t, dt=result.dt, error=result.position_error(), heading_error=heading,
        cmd=result.cmd, saturated=result.saturated,
        cross_track=trajectory.geometry.distance(result.pose[:, :, :2]), params=params)


def run_record(metrics: Mapping[str, FloatArray], i: int) -> dict[str, Any]:
    """Run i of a metrics dict as a JSON-ready dict (NaN -> None, accepted -> bool), keyed by
    :data:`ALL_METRIC_NAMES`."""
    out: dict[str, Any] = {}
    for name in ALL_METRIC_NAMES:
        val = float(metrics[name][i])
        if name == 'accepted':
            out[name] = bool(val)
        else:
            out[name] = val if np.isfinite(val) else None
    return out


def summarize(runs: Sequence[Mapping[str, Any]]) -> dict[str, float]:
    """Table-1 row over runs: runs, rmse_mean, rmse_std (population), mae_mean,
    in_tolerance_mean, acceptance_pct."""
    rmse = np.array([r['rmse'] for r in runs], dtype=np.float64)
    return {
        'runs': len(runs),
        'rmse_mean': float(rmse.mean()) if len(runs) else float('nan'),
        'rmse_std': float(rmse.std()) if len(runs) else float('nan'),
        'mae_mean': float(np.mean([r['mae'] for r in runs])) if len(runs) else float('nan'),
        'in_tolerance_mean': (float(np.mean([r['in_tolerance_pct'] for r in runs]))
                              if len(runs) else float('nan')),
        'acceptance_pct': (100.0 * float(np.mean([bool(r['accepted']) for r in runs]))
                           if len(runs) else float('nan')),
    }
