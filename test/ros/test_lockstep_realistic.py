"""Lock-step over ROS with the realistic plant (protocol v3) reproduces the core's plant chain.

The simulator node steps the core's plant (sensing and actuation delays, rate limits, wheel lag,
true geometry, slip, encoder odometry on ``odom``, gyro on ``imu``, fix on ``fix``); under
``realistic_ekf`` the estimator node runs the core's EKF on them and the controller reads its
``odometry/filtered``. The controller tracks the reference node's
timed path (a cubic spline through the trajectory's samples every dt). The core simulation of the
same seed and trial on that same timed path gives the same true poses; the core on the analytic
trajectory differs only by the spline's reference (printed, not asserted here).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ros_helpers import run_bringup  # noqa: I100 (test-local module)

from pkblc_ros.core.metrics import sim_metrics
from pkblc_ros.core.sim import simulate
from pkblc_ros.core.trajectories import TimedPath
from pkblc_ros.runconfig import resolve_run

STEPS = 600


@pytest.mark.parametrize(('law', 'scenario'), [('pkblc', 'realistic'), ('lqr', 'realistic'),
                                               ('pkblc', 'realistic_ekf')])
def test_lockstep_realistic_run_equals_the_core_plant(law: str, scenario: str,
                                                      tmp_path: Path) -> None:
    out = run_bringup(['--law', law, '--trajectory', 'figure_eight', '--scenario', scenario,
                       '--mode', 'lockstep', '--seed', '7', '--trial', '2', '--steps',
                       str(STEPS), '--quiet'], tmp_path / f'{law}_{scenario}.json')
    ekf = scenario == 'realistic_ekf'
    assert out['exit_codes'] == {'reference': 0, 'controller': 0, 'kinematic_sim': 0,
                                 **({'estimator': 0} if ekf else {})}
    report = json.loads(Path(out['sim_report']).read_text())
    assert report['steps'] == STEPS
    cfg = resolve_run(law, 'figure_eight', scenario, seed=7, trial=2)
    assert cfg.plant.active and cfg.robot.rate_limited and cfg.plant.odometry == 'encoders'
    assert (cfg.plant.estimator == 'ekf') == ekf
    assert report['plant'] == cfg.plant.as_dict()
    d_s, _ = cfg.plant.delay_steps(cfg.loop.dt)
    assert d_s == 2
    # the first d_s steps answer no odometry; then each answers the one of step k - d_s
    stamps = np.asarray(report['odom_stamp_ns'])
    assert (stamps[:d_s] == -1).all()
    assert (stamps[d_s:] == np.asarray(report['stamp_ns'])[:-d_s]).all()
    path = TimedPath.from_trajectory(cfg.trajectory, cfg.loop.dt)
    res = simulate(cfg.make_law(), path, cfg.initial_pose(1), disturbances=cfg.disturbances(),
                   robot=cfg.robot, dt=cfg.loop.dt, steps=STEPS, record='metrics',
                   plant=cfg.plant, sensors=cfg.sensors() if ekf else None)
    ros_pose = np.asarray(report['pose'])
    gap = np.hypot(*(res.pose[0, :, :2] - ros_pose[:, :2]).T)
    assert np.sqrt(np.mean(gap ** 2)) < 1e-6
    assert np.allclose(res.cmd[0], np.asarray(report['cmd']), rtol=0.0, atol=1e-9)
    core_rmse = float(sim_metrics(res, cfg.trajectory, cfg.metrics)['rmse'][0])
    assert abs(out['ros']['rmse'] - core_rmse) < 1e-6
    # the analytic reference and the timed path differ by the spline only
    assert abs(out['core']['rmse'] - core_rmse) < 1e-4
