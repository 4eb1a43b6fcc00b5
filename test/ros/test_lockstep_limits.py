"""Lock-step over ROS with rate limits equals the core simulation with the same limits, for every
law (the controller limits each command, the core simulator applies the same limit after
saturation). The bring-up's controller takes the trajectory itself as its reference, so every
law, MPPI's sampled softmax too, sees the core's reference exactly."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ros_helpers import run_bringup  # noqa: I100 (test-local module)

from pkblc_ros.core.laws import LAW_NAMES, make_law, Reference
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.trajectories import make_trajectory
from pkblc_ros.runconfig import resolve_run

STEPS = 250
LIMITS = ('--set', 'robot.accel_v=0.5', '--set', 'robot.accel_omega=1.0')


def test_the_limits_act_in_this_run() -> None:
    traj = make_trajectory('figure_eight')
    pose0 = initial_pose(traj, LoopParams())
    on = RobotParams(accel_v=0.5, accel_omega=1.0)
    runs = [simulate(make_law('pkblc', None, robot), traj, pose0, robot=robot, steps=STEPS,
                     record='full') for robot in (RobotParams(), on)]
    assert not np.allclose(runs[0].cmd, runs[1].cmd)
    dv = np.abs(np.diff(runs[1].cmd[0], axis=0))
    assert (dv[:, 0] <= 0.5 * 0.02 + 1e-12).all() and (dv[:, 1] <= 1.0 * 0.02 + 1e-12).all()


REPLAYED = ('nmpc',)
"""Laws whose node is also replayed: a fresh core law fed the node's own inputs (the odometry it
received, its reference time on the trajectory, the commands it sent) reproduces the node's raw
commands."""


@pytest.mark.parametrize('law', LAW_NAMES)
def test_lockstep_with_rate_limits_reproduces_the_core(law: str, tmp_path: Path) -> None:
    out = run_bringup(['--law', law, '--trajectory', 'figure_eight', '--scenario', 'noise_slip',
                       '--mode', 'lockstep', '--seed', '3', '--steps', str(STEPS), *LIMITS,
                       '--quiet'], tmp_path / f'{law}.json')
    assert out['steps'] == STEPS
    if law in REPLAYED:
        _replay(law, Path(out['sim_report']))
    ros, core = out['ros'], out['core']
    assert abs(ros['rmse'] - core['rmse']) < 1e-6
    for name in ('max_error', 'final_error', 'cross_track_rmse', 'heading_rmse'):
        assert abs(ros[name] - core[name]) < 1e-6, name
    assert abs(ros['energy'] - core['energy']) < 1e-6 * max(core['energy'], 1.0)


def _replay(law: str, sim_report: Path) -> None:
    cfg = resolve_run(law, 'figure_eight', 'noise_slip', seed=3, trial=0,
                      sets={'robot.accel_v': 0.5, 'robot.accel_omega': 1.0})
    sim = json.loads(sim_report.read_text())
    ctl = json.loads((sim_report.parent / 'controller_report.json').read_text())
    rows = np.asarray(ctl['rows'])
    col = {name: i for i, name in enumerate(ctl['fields'])}
    meas = np.asarray(sim['pose_meas'])
    assert rows.shape[0] == meas.shape[0] == STEPS
    fresh = cfg.make_law()
    state = fresh.init_state(1)
    worst = 0.0
    for k in range(STEPS):
        tau = float(rows[k, col['t_ref']])
        ref = Reference.of(cfg.trajectory, tau)
        raw, state = fresh.step(tau, meas[k:k + 1], ref, state, cfg.loop.dt)
        node_raw = rows[k, [col['v_raw'], col['omega_raw']]]
        worst = max(worst, float(np.abs(raw[0] - node_raw).max()))
        state = fresh.commanded(state, rows[k:k + 1, [col['v'], col['omega']]])
    assert worst < 1e-9
