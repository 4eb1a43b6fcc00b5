"""The controller's ~/tracking rows: one vectorised evaluation for the report, the same bits as
one row at a time (the live topic), each row's V with the gains in force for it."""
from __future__ import annotations

import numpy as np

from pkblc_ros.core.laws import make_law
from pkblc_ros.core.laws.pkblc import lyapunov, lyapunov_rate, PkblcParams
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.tracking import body_errors
from pkblc_ros.core.trajectories import make_trajectory
from pkblc_ros.core.tracking import TRACKING_INPUTS, tracking_rows
from pkblc_ros.topics import TRACKING_FIELDS

IN = {name: i for i, name in enumerate(TRACKING_INPUTS)}
OUT = {name: i for i, name in enumerate(TRACKING_FIELDS)}


def _inputs(n: int, rng: np.random.Generator) -> np.ndarray:
    traj = make_trajectory('figure_eight')
    t = np.sort(rng.uniform(0.0, traj.t_end, n))
    ref = traj.sample(t)
    inp = np.empty((n, len(TRACKING_INPUTS)))
    inp[:, IN['odom_stamp']] = 100.0 + t
    inp[:, IN['t_ref']] = t
    inp[:, IN['x']] = ref.x + rng.normal(0, 0.1, n)
    inp[:, IN['y']] = ref.y + rng.normal(0, 0.1, n)
    inp[:, IN['theta']] = ref.theta + rng.normal(0, 0.5, n)
    inp[:, IN['x_d']], inp[:, IN['y_d']] = ref.x, ref.y
    inp[:, IN['theta_d']], inp[:, IN['v_d']] = ref.theta, ref.v
    inp[:, IN['v_raw']:IN['omega_raw'] + 1] = rng.normal(0, 1, (n, 2))
    inp[:, IN['saturated']] = rng.integers(0, 2, n)
    inp[:, IN['v']:IN['omega'] + 1] = rng.normal(0, 1, (n, 2))
    inp[:, IN['law']] = (np.arange(n) >= n // 2).astype(float)   # gains changed half-way
    zero = rng.random(n) < 0.1   # zero commands: no pose, reference or law output
    for name in ('t_ref', 'x', 'y', 'theta', 'x_d', 'y_d', 'theta_d', 'v_d', 'v_raw',
                 'omega_raw'):
        inp[zero, IN[name]] = np.nan
    inp[zero, IN['saturated']] = inp[zero, IN['v']] = inp[zero, IN['omega']] = 0.0
    return inp


def test_batch_of_rows_equals_rows_one_at_a_time_and_uses_each_rows_gains() -> None:
    robot = RobotParams()
    laws = {0: make_law('pkblc', PkblcParams(), robot),
            1: make_law('pkblc', PkblcParams(k_y=3.0 * PkblcParams().k_y), robot)}
    inp = _inputs(301, np.random.default_rng(11))
    batch = tracking_rows(inp, laws)
    single = np.vstack([tracking_rows(inp[i:i + 1], {int(inp[i, IN['law']]):
                                                     laws[int(inp[i, IN['law']])]})
                        for i in range(len(inp))])
    assert np.array_equal(batch, single, equal_nan=True)
    # against the definitions, with the gains of each row's law
    pose = inp[:, IN['x']:IN['theta'] + 1]
    ref = make_trajectory('figure_eight').sample(np.nan_to_num(inp[:, IN['t_ref']]))
    e_x, e_y, e_th = body_errors(pose, ref)
    ok = np.isfinite(inp[:, IN['x']])
    np.testing.assert_allclose(batch[ok, OUT['e_x']], e_x[ok], atol=1e-12)
    np.testing.assert_allclose(batch[ok, OUT['e_y']], e_y[ok], atol=1e-12)
    for i, law in laws.items():
        rows = ok & (inp[:, IN['law']] == i)
        k_y = law.params.k_y
        np.testing.assert_allclose(batch[rows, OUT['V']],
                                   lyapunov(e_x[rows], e_y[rows], e_th[rows], k_y), atol=1e-12)
        np.testing.assert_allclose(
            batch[rows, OUT['V_dot_bound']],
            lyapunov_rate(e_x[rows], e_th[rows], inp[rows, IN['v_d']], law.params), atol=1e-12)
    np.testing.assert_allclose(batch[ok, OUT['distance']],
                               np.hypot(*(inp[ok][:, [IN['x_d'], IN['y_d']]]
                                          - pose[ok, :2]).T), atol=1e-12)
    for name in ('odom_stamp', 't_ref', 'saturated', 'v_raw', 'omega_raw', 'v', 'omega'):
        assert np.array_equal(batch[:, OUT[name]], inp[:, IN[name]], equal_nan=True)
    # a zero command's row: NaN errors and V, the zero command itself
    zero = ~ok
    assert zero.any() and np.isnan(batch[zero][:, [OUT['e_x'], OUT['V']]]).all()
    assert (batch[zero, OUT['v']] == 0.0).all()


def test_laws_without_a_lyapunov_function_give_nan_v() -> None:
    inp = _inputs(40, np.random.default_rng(2))
    inp[:, IN['law']] = 0.0
    rows = tracking_rows(inp, {0: make_law('pure_pursuit', None, RobotParams())})
    assert np.isnan(rows[:, [OUT['V'], OUT['V_dot_bound']]]).all()
    assert np.isfinite(rows[np.isfinite(inp[:, IN['x']]), OUT['e_x']]).all()
