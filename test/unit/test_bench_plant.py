"""The bare ceilings of benchmarks/bare_plant.py compute what the core computes."""
from __future__ import annotations

import numpy as np

from benchmarks.bare_plant import bare_ekf, bare_plant_pkblc, REALISTIC, ROBOT
from pkblc_ros.core.ekf import BatchEkf
from pkblc_ros.core.laws import make_law
from pkblc_ros.core.plant import PlantParams
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.trajectories import make_trajectory

TOL = 1e-9


def test_bare_realistic_plant_loop_is_the_core_plant():
    traj = make_trajectory('figure_eight')
    pose0 = initial_pose(traj, LoopParams(), 4) + np.array(
        [[0.0, 0.0, 0.0], [0.1, -0.05, 0.2], [-0.3, 0.2, 1.0], [0.5, 0.5, -2.5]])
    core = simulate(make_law('pkblc', robot=ROBOT), traj, pose0, robot=ROBOT, steps=1500,
                    record='none', plant=REALISTIC)
    rate, bare = bare_plant_pkblc(4, 1500, False, 'figure_eight', 0.02, pose0)
    assert rate > 0.0
    assert np.abs(bare - core.final_pose).max() <= TOL
    # a different plant (no lag) moves the robot by far more than the tolerance
    other = simulate(make_law('pkblc', robot=ROBOT), traj, pose0, robot=ROBOT, steps=1500,
                     record='none', plant=REALISTIC.replace(lag_tau=0.0))
    assert np.abs(other.final_pose - core.final_pose).max() > 1e-4


def test_bare_ekf_is_the_core_filter():
    plant = PlantParams(odometry='encoders', estimator='ekf')
    rng = np.random.default_rng(3)
    n, steps, every = 6, 400, 50
    pose0 = rng.normal(size=(n, 3))
    inputs = np.stack([rng.uniform(0.0, 0.02, (steps, n)), rng.normal(0, 0.5, (steps, n))],
                      axis=2)
    fixes = pose0 + rng.normal(0, 0.2, (steps // every, n, 3))
    ekf = BatchEkf(pose0, plant, 0.02)
    for k in range(steps):
        if k % every == 0:
            ekf.correct(k, k, fixes[k // every])
        ekf.predict(k, inputs[k, :, 0], inputs[k, :, 1])
    rate, x, p = bare_ekf(pose0, inputs, fixes, every, plant, 0.02)
    cx, cp = ekf.state()
    assert rate > 0.0
    assert np.abs(x - cx).max() <= TOL and np.abs(p - cp).max() <= TOL
