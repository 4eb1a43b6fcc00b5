from __future__ import annotations

import math

import numpy as np
import pytest

from pkblc_ros.core.laws import make_law
from pkblc_ros.core.metrics import (ALL_METRIC_NAMES, METRIC_NAMES, MetricParams,
                                    PHASE_METRIC_NAMES, run_record, sim_metrics, summarize,
                                    tracking_metrics)
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.trajectories import make_trajectory
from pkblc_ros.errors import ConfigError


def _metrics(err, cmd=None, dt=0.1, **kw):
    err = np.atleast_2d(np.asarray(err, dtype=float))
    k = err.shape[1]
    cmd = np.zeros((err.shape[0], k, 2)) if cmd is None else cmd
    return tracking_metrics(t=np.arange(k) * dt, dt=dt, error=err,
                            heading_error=np.zeros_like(err), cmd=cmd, **kw)


def test_paper_metrics_on_a_known_series():
    err = [0.0, 0.03, 0.04, 0.12]
    cmd = np.array([[[1.0, 0.0], [0.0, 2.0], [1.0, 1.0], [0.5, -0.5]]])
    m = _metrics(err, cmd)
    assert m['rmse'][0] == pytest.approx(math.sqrt((0.03**2 + 0.04**2 + 0.12**2) / 4))
    assert m['mae'][0] == pytest.approx(0.19 / 4)
    assert m['max_error'][0] == pytest.approx(0.12)
    assert m['iae'][0] == pytest.approx(0.019)
    assert m['energy'][0] == pytest.approx((1 + 4 + 2 + 0.5) * 0.1)
    assert m['in_tolerance_pct'][0] == pytest.approx(75.0)
    assert m['accepted'][0] == 0.0
    assert m['final_error'][0] == pytest.approx(0.12)
    assert math.isnan(m['settling_time'][0])
    assert m['omega_tv'][0] == pytest.approx((2 + 1 + 1.5) / 0.4)


def test_settling_time_and_acceptance_rule():
    err = np.array([[0.2, 0.1, 0.04, 0.01, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                    [0.0] * 10,
                    [0.0] * 9 + [0.2]])
    m = _metrics(err)
    assert m['settling_time'][0] == pytest.approx(0.2)
    assert m['settling_time'][1] == 0.0
    assert math.isnan(m['settling_time'][2])
    assert m['in_tolerance_pct'].tolist() == pytest.approx([80.0, 100.0, 90.0])
    assert m['accepted'].tolist() == [0.0, 1.0, 1.0]           # >= 90 % in band
    strict = _metrics(err, params=MetricParams(accept_fraction=0.95))
    assert strict['accepted'].tolist() == [0.0, 1.0, 0.0]


def test_band_edge_counts_as_inside():
    assert _metrics([0.05, 0.05])['in_tolerance_pct'][0] == 100.0


def test_sim_metrics_use_the_true_pose_and_the_path_distance():
    traj = make_trajectory('circle')
    res = simulate(make_law('pkblc'), traj, initial_pose(traj, LoopParams()), record='metrics')
    m = sim_metrics(res, traj)
    e = res.position_error()[0]
    assert m['rmse'][0] == pytest.approx(np.sqrt(np.mean(e ** 2)))
    assert m['cross_track_rmse'][0] <= m['rmse'][0] + 1e-12   # distance to the set <= to the point
    assert m['saturated_pct'][0] >= 0.0
    rec = run_record(m, 0)
    assert list(rec) == list(ALL_METRIC_NAMES)
    assert isinstance(rec['accepted'], bool)


def test_summary_is_the_table_1_row():
    runs = [{'rmse': 0.1, 'mae': 0.05, 'in_tolerance_pct': 50.0, 'accepted': False},
            {'rmse': 0.3, 'mae': 0.15, 'in_tolerance_pct': 100.0, 'accepted': True}]
    row = summarize(runs)
    assert row == pytest.approx({'runs': 2, 'rmse_mean': 0.2, 'rmse_std': 0.1, 'mae_mean': 0.1,
                                 'in_tolerance_mean': 75.0, 'acceptance_pct': 50.0})


def test_bad_metric_params():
    with pytest.raises(ConfigError, match='metrics.tolerance with value -0.05 must be greater'):
        MetricParams(tolerance=-0.05)
    with pytest.raises(ConfigError, match='metrics.accept_fraction with value 1.5 must be less'):
        MetricParams(accept_fraction=1.5)


def test_steady_state_and_transient_split_at_steady_after():
    # t = 0, 0.1, ... 0.9 s; split at 0.5 s (samples 0-4 transient, 5-9 steady)
    err = np.array([[0.4, 0.3, 0.2, 0.1, 0.05, 0.01, 0.02, 0.0, 0.02, 0.01]])
    m = _metrics(err, params=MetricParams(steady_after=0.5))
    assert m['transient_iae'][0] == pytest.approx((0.4 + 0.3 + 0.2 + 0.1 + 0.05) * 0.1)
    assert m['steady_rmse'][0] == pytest.approx(math.sqrt((0.01**2 + 2 * 0.02**2 + 0.01**2) / 5))
    # transient + steady IAE is the whole IAE; the split is relative to the first sample
    steady_iae = float(np.sum(err[0, 5:]) * 0.1)
    assert m['transient_iae'][0] + steady_iae == pytest.approx(m['iae'][0])
    shifted = tracking_metrics(t=100.0 + np.arange(10) * 0.1, dt=0.1, error=err,
                               heading_error=np.zeros_like(err), cmd=np.zeros((1, 10, 2)),
                               params=MetricParams(steady_after=0.5))
    assert shifted['steady_rmse'][0] == m['steady_rmse'][0]
    assert shifted['transient_iae'][0] == m['transient_iae'][0]


def test_steady_state_of_a_run_shorter_than_the_transient_is_nan():
    m = _metrics([[0.1, 0.2]], params=MetricParams(steady_after=10.0))
    assert math.isnan(m['steady_rmse'][0])
    assert m['transient_iae'][0] == pytest.approx(m['iae'][0])
    assert METRIC_NAMES + PHASE_METRIC_NAMES == ALL_METRIC_NAMES
