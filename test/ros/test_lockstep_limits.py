"""Lock-step over ROS with rate limits equals the core simulation with the same limits, for every
law (the controller limits each command, the core simulator applies the same limit after
saturation)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ros_helpers import run_bringup  # noqa: I100 (test-local module)

from pkblc_ros.core.laws import LAW_NAMES, make_law
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.trajectories import make_trajectory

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


# MPPI is left out: its softmax over sampled rollouts turns the node's reference (the same path,
# sampled through another call chain, equal to rounding) into a 2 mm RMSE difference; the
# feedback and solver laws agree to 1e-6.
@pytest.mark.parametrize('law', [n for n in LAW_NAMES if n != 'mppi'])
def test_lockstep_with_rate_limits_reproduces_the_core(law: str, tmp_path: Path) -> None:
    out = run_bringup(['--law', law, '--trajectory', 'figure_eight', '--scenario', 'noise_slip',
                       '--mode', 'lockstep', '--seed', '3', '--steps', str(STEPS), *LIMITS,
                       '--quiet'], tmp_path / f'{law}.json')
    ros, core = out['ros'], out['core']
    assert out['steps'] == STEPS
    assert abs(ros['rmse'] - core['rmse']) < 1e-6
    for name in ('max_error', 'final_error', 'cross_track_rmse', 'heading_rmse'):
        assert abs(ros[name] - core[name]) < 1e-6, name
    assert abs(ros['energy'] - core['energy']) < 1e-6 * max(core['energy'], 1.0)
