"""Lock-step over ROS with the realistic plant (protocol v3) reproduces the core's plant chain.

The simulator node steps the core's plant (sensing and actuation delays, rate limits, wheel lag,
true geometry, slip, encoder odometry on ``odom``, gyro on ``imu``, fix on ``fix``); under
``realistic_ekf`` the estimator node runs the core's EKF on them and the controller reads its
``odometry/filtered``.

* The bring-up's default reference in lock-step is the trajectory itself (the controller's
  ``trajectory`` parameter): the run equals the core simulation on the analytic trajectory, the
  one the study and ``pkblc-sim`` run.
* ``--reference path``: the controller tracks the reference node's timed path (a cubic spline
  through the trajectory's samples every dt); the run equals the core simulation on that same
  timed path, and differs from the analytic one by the spline's reference only.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ros_helpers import run_bringup  # noqa: I100 (test-local module)

from pkblc_ros.core.metrics import sim_metrics
from pkblc_ros.core.sim import simulate, SimResult
from pkblc_ros.core.trajectories import TimedPath, Trajectory
from pkblc_ros.runconfig import resolve_run, RunConfig

STEPS = 600


def _lockstep(law: str, scenario: str, tmp_path: Path, *extra: str
              ) -> tuple[dict[str, Any], dict[str, Any], RunConfig]:
    """A lock-step bring-up run (seed 7, trial 2): its JSON, the simulator's report, the config;
    the plant facts every route shares checked on the way."""
    out = run_bringup(['--law', law, '--trajectory', 'figure_eight', '--scenario', scenario,
                       '--mode', 'lockstep', '--seed', '7', '--trial', '2', '--steps',
                       str(STEPS), '--quiet', *extra], tmp_path / f'{law}_{scenario}.json')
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
    return out, report, cfg


def _core(cfg: RunConfig, reference: Trajectory) -> SimResult:
    """The core simulation of the run's seed and trial, tracking ``reference``."""
    ekf = cfg.plant.estimator == 'ekf'
    return simulate(cfg.make_law(), reference, cfg.initial_pose(1),
                    disturbances=cfg.disturbances(), robot=cfg.robot, dt=cfg.loop.dt,
                    steps=STEPS, record='metrics', plant=cfg.plant,
                    sensors=cfg.sensors() if ekf else None)


def _pose_rmse(res: SimResult, report: dict[str, Any]) -> float:
    assert res.pose is not None
    gap = np.hypot(*(res.pose[0, :, :2] - np.asarray(report['pose'])[:, :2]).T)
    return float(np.sqrt(np.mean(gap ** 2)))


@pytest.mark.parametrize(('law', 'scenario'), [('pkblc', 'realistic'), ('lqr', 'realistic'),
                                               ('mppi', 'realistic'),
                                               ('pkblc', 'realistic_ekf'),
                                               ('lqr', 'realistic_ekf')])
def test_lockstep_realistic_run_equals_the_core_on_the_analytic_trajectory(
        law: str, scenario: str, tmp_path: Path) -> None:
    out, report, cfg = _lockstep(law, scenario, tmp_path)
    res = _core(cfg, cfg.trajectory)
    assert _pose_rmse(res, report) < 1e-6
    assert res.cmd is not None
    assert np.allclose(res.cmd[0], np.asarray(report['cmd']), rtol=0.0, atol=1e-9)
    core_rmse = float(sim_metrics(res, cfg.trajectory, cfg.metrics)['rmse'][0])
    ros, core = out['ros'], out['core']
    assert abs(core['rmse'] - core_rmse) < 1e-12   # the bring-up's core run is this one
    for name in ('rmse', 'mae', 'max_error', 'final_error', 'cross_track_rmse', 'heading_rmse'):
        assert abs(ros[name] - core[name]) < 1e-6, name
    assert abs(ros['energy'] - core['energy']) < 1e-6 * core['energy']
    assert ros['saturated_pct'] == core['saturated_pct']


def test_lockstep_realistic_run_on_the_path_topic_equals_the_core_on_that_path(
        tmp_path: Path) -> None:
    out, report, cfg = _lockstep('lqr', 'realistic', tmp_path, '--reference', 'path')
    path = TimedPath.from_trajectory(cfg.trajectory, cfg.loop.dt)
    res = _core(cfg, path)
    assert _pose_rmse(res, report) < 1e-6
    assert res.cmd is not None
    assert np.allclose(res.cmd[0], np.asarray(report['cmd']), rtol=0.0, atol=1e-9)
    core_rmse = float(sim_metrics(res, cfg.trajectory, cfg.metrics)['rmse'][0])
    assert abs(out['ros']['rmse'] - core_rmse) < 1e-6
    # the analytic reference and the timed path differ by the spline only
    assert abs(out['core']['rmse'] - core_rmse) < 1e-4
