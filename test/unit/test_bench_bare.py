"""The bare numpy ceilings of scripts/bench_core.py are the core laws, not cheaper stand-ins.

The study benchmark divides the study's throughput by that of hand-written numpy loops, one per
law (``bench_core.BARE``). The ratio is only honest if each loop computes exactly what the core
computes: here, in the ideal case (no noise, no slip), every bare loop must end at the final poses
of ``simulate(make_law(name), ...)`` from the same initial poses. The loops repeat the core's
floating-point operations in the same order, so the poses agree bit for bit; the test allows
1e-9 m (rad) so that a harmless reassociation in either would not fail it, while any different
algorithm (a smaller search window, another gain, a missing clip) moves the poses by millimetres.
The initial poses include one far off the path, so the saturation of v, omega and of the wheel
speeds and the PID's integrator freeze are exercised too.
"""
from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from pkblc_ros.core.laws import LAW_NAMES, make_law
from pkblc_ros.core.sim import initial_pose, LoopParams, n_steps, simulate
from pkblc_ros.core.trajectories import make_trajectory

ROOT = Path(__file__).resolve().parents[2]
TOL = 1e-9


def _bench_core():
    spec = importlib.util.spec_from_file_location('bench_core', ROOT / 'scripts' / 'bench_core.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


BENCH = _bench_core()


def _poses(trajectory):
    base = initial_pose(trajectory, LoopParams(), 5)
    offsets = np.array([[0.0, 0.0, 0.0], [0.05, -0.03, 0.1], [-0.04, 0.06, -0.2],
                        [0.02, 0.02, 0.4], [0.8, -0.6, 1.2]])   # the last one saturates
    return base + offsets


def test_every_law_has_a_bare_ceiling():
    assert set(BENCH.BARE) == set(LAW_NAMES)


@pytest.mark.parametrize('trajectory', ['figure_eight', 'circle', 'sine'])
@pytest.mark.parametrize('law', LAW_NAMES)
def test_bare_loop_is_the_core_law(law, trajectory):
    traj = make_trajectory(trajectory)
    pose0 = _poses(traj)
    steps = n_steps(traj, 0.02)
    core = simulate(make_law(law), traj, pose0, dt=0.02, steps=steps, record='none')
    rate, bare = BENCH.BARE[law](len(pose0), steps, False, trajectory, 0.02, pose0)
    assert rate > 0.0
    assert bare.shape == core.final_pose.shape
    assert np.abs(bare - core.final_pose).max() <= TOL


def test_the_far_robot_saturates():
    """The check above covers the clipped branch: the far robot's first commands saturate."""
    from pkblc_ros.core.robot import RobotParams, saturate
    from pkblc_ros.core.laws import Reference
    traj = make_trajectory('figure_eight')
    pose = _poses(traj)[-1:]
    law = make_law('pkblc')
    raw, _ = law.step(0.0, pose, Reference.of(traj, 0.0), law.init_state(1), 0.02)
    assert saturate(raw, RobotParams())[1].all()


@pytest.mark.parametrize('law', LAW_NAMES)
def test_noisy_bare_loop_runs(law):
    rate, pose = BENCH.BARE[law](4, 50, True)
    assert rate > 0.0 and pose.shape == (4, 3) and np.isfinite(pose).all()
