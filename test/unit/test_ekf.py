"""The batched EKF (core.ekf): consistency over Monte Carlo runs, accuracy, the delayed fix."""
from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from pkblc_ros.core.arrays import wrap
from pkblc_ros.core.disturbances import Disturbances, make_scenario
from pkblc_ros.core.ekf import BatchEkf
from pkblc_ros.core.plant import Encoders, PlantParams, SensorStreams
from pkblc_ros.core.robot import integrate_arc, RobotParams, twist_to_wheels

PLANT = PlantParams(odometry='encoders', estimator='ekf')
DT = 0.02


def _drive(plant, scenario, m, steps, d_s=0):
    """Open-loop Monte Carlo of m robots on a smooth command profile: the true pose, the
    encoders' dead reckoning, the last raw fix and the EKF (with its covariance), per step."""
    robot = RobotParams()
    trials = range(m)
    dist = Disturbances(make_scenario(scenario), trajectory='circle', trials=trials, base_seed=1)
    sens = SensorStreams(plant, trajectory='circle', trials=trials, base_seed=1)
    pose = np.zeros((m, 3))
    enc = Encoders(pose, plant, robot)
    ekf = BatchEkf(pose, plant, DT, history=d_s + 1)
    every = plant.fix_steps(DT)
    pending, last_fix = {}, pose.copy()
    out = {'nees': [], 'ekf': [], 'dead_reckoning': [], 'fix': []}
    for k in range(steps):
        if k % every == 0:
            pending[k] = sens.fix(k // every, pose)
        if k - d_s in pending:
            last_fix = pending.pop(k - d_s)
            ekf.correct(k - d_s, k, last_fix)
        x, p = ekf.state()
        e = x[:, :3] - pose
        e[:, 2] = wrap(e[:, 2])
        out['nees'].append(np.einsum('ni,nij,nj->n', e, np.linalg.inv(p[:, :3, :3]), e))
        out['ekf'].append(np.hypot(e[:, 0], e[:, 1]))
        out['dead_reckoning'].append(np.hypot(*(enc.pose[:, :2] - pose[:, :2]).T))
        out['fix'].append(np.hypot(*(last_fix[:, :2] - pose[:, :2]).T))
        t = k * DT
        cmd = np.tile([0.4 + 0.2 * np.sin(0.3 * t), 0.6 * np.sin(0.2 * t)], (m, 1))
        exe = dist.actuate(k, cmd)
        pose = integrate_arc(pose, exe, DT)
        ds, _ = enc.advance(twist_to_wheels(cmd, robot), DT)
        ekf.predict(k, ds, sens.gyro(k, exe[:, 1]))
    return {name: np.array(v) for name, v in out.items()}


@pytest.mark.parametrize('d_s', [0, 2])
def test_nees_within_its_chi_square_bounds_over_monte_carlo_runs(d_s):
    """Slip (the scale the filter estimates), gyro bias and noise, quantised encoders, 1 Hz fix,
    on time and two steps late: the average NEES of the pose over m runs is chi2(3 m) / m when the
    filter is consistent. The first 4 s are left out: the initial covariance is deliberately
    wide (the average NEES sits below its lower bound until the first fixes have taught the
    scale)."""
    m = 200
    run = _drive(PLANT, 'noise_slip', m, 1000, d_s=d_s)
    nees = run['nees'][200:].mean(axis=1)
    lo, hi = stats.chi2.ppf([0.005, 0.995], 3 * m) / m
    assert 2.7 < nees.mean() < 3.3
    assert np.mean((nees >= lo) & (nees <= hi)) >= 0.95


def test_ekf_beats_dead_reckoning_and_the_raw_fix():
    run = _drive(PLANT, 'noise_slip', 50, 1000)
    rmse = {name: float(np.sqrt(np.mean(run[name][100:] ** 2)))
            for name in ('ekf', 'dead_reckoning', 'fix')}
    assert rmse['ekf'] < 0.5 * rmse['dead_reckoning']
    assert rmse['ekf'] < 0.5 * rmse['fix']
    fix_only = float(np.sqrt(np.mean(run['fix'][100::50] ** 2)))   # at the fixes' own steps
    assert rmse['ekf'] < fix_only


def test_a_late_fix_re_run_from_history_equals_the_fix_on_time():
    """A fix of step j arriving at j + d equals taking it at j and then predicting."""
    rng = np.random.default_rng(0)
    pose0 = rng.normal(size=(4, 3))
    inputs = [(rng.uniform(0, 0.02, 4), rng.normal(0, 0.5, 4)) for _ in range(12)]
    z = pose0 + rng.normal(0, 0.05, (4, 3))
    on_time = BatchEkf(pose0, PLANT, DT, history=1)
    late = BatchEkf(pose0, PLANT, DT, history=6)
    for k, (ds, wg) in enumerate(inputs):
        if k == 3:
            on_time.correct(3, 3, z)
        if k == 8:
            late.correct(3, 8, z)
            for a, b in zip(on_time.state(), late.state()):
                np.testing.assert_allclose(a, b, rtol=0, atol=1e-14)
        on_time.predict(k, ds, wg)
        late.predict(k, ds, wg)
    x, p = late.state()
    assert np.all(np.linalg.eigvalsh(p) > 0)
    np.testing.assert_allclose(p, p.transpose(0, 2, 1), atol=0)


def test_the_filter_learns_the_slip_and_the_gyro_bias():
    m = 100
    plant = PLANT
    dist = Disturbances(make_scenario('noise_slip'), trajectory='circle', trials=range(m),
                        base_seed=1)
    sens = SensorStreams(plant, trajectory='circle', trials=range(m), base_seed=1)
    ekf = BatchEkf(np.zeros((m, 3)), plant, DT)
    pose = np.zeros((m, 3))
    enc = Encoders(pose, plant, RobotParams())
    for k in range(1500):
        if k % 50 == 0:
            ekf.correct(k, k, sens.fix(k // 50, pose))
        cmd = np.tile([0.5, 0.3 * np.sin(0.2 * k * DT)], (m, 1))
        exe = dist.actuate(k, cmd)
        pose = integrate_arc(pose, exe, DT)
        ds, _ = enc.advance(twist_to_wheels(cmd, RobotParams()), DT)
        ekf.predict(k, ds, sens.gyro(k, exe[:, 1]))
    x, _ = ekf.state()
    slip = dist.actuation[0].mean[:, 0]            # per-trial mean S_v
    np.testing.assert_allclose(x[:, 4], 1.0 - slip, atol=0.03)
    assert np.corrcoef(x[:, 3], sens.bias)[0, 1] > 0.5
