"""The bare numpy ceilings of benchmarks/bare.py are the core laws, not cheaper stand-ins.

The benchmarks divide a throughput by that of hand-written numpy loops, one per law
(``benchmarks.bare.BARE``). The ratio is only honest if each loop computes exactly what the core
computes: here, in the ideal case (no noise, no slip), every bare loop must end at the final poses
of ``simulate(make_law(name), ...)`` from the same initial poses. The loops repeat the core's
floating-point operations in the same order, so the poses agree bit for bit; the test allows
1e-9 m (rad) so that a harmless reassociation in either would not fail it, while any different
algorithm (a smaller search window, another gain, a missing clip) moves the poses by millimetres.
The initial poses include three far off the path (one turned almost backwards), so the clipped
branch of the saturation (v, omega, wheel speeds) and the PID's integrator freeze are exercised
for every law that reaches a limit from them: all but the classic pure-pursuit pair and the
grid MPC (its tuned grid, (v_d, omega_d) +- (0.42 m/s, 2.24 rad/s), stays inside the default
robot's limits on these trajectories), whose commands stay within the limits from these starts
(test_the_far_robots_saturate checks both halves of that sentence).
"""
from __future__ import annotations

import numpy as np
import pytest

from benchmarks.bare import BARE
from pkblc_ros.core.laws import LAW_NAMES, make_law
from pkblc_ros.core.sim import initial_pose, LoopParams, n_steps, simulate
from pkblc_ros.core.trajectories import make_trajectory

TOL = 1e-9


def _poses(trajectory):
    base = initial_pose(trajectory, LoopParams(), 7)
    offsets = np.array([[0.0, 0.0, 0.0], [0.05, -0.03, 0.1], [-0.04, 0.06, -0.2],
                        [0.02, 0.02, 0.4], [0.8, -0.6, 1.2],   # the last three saturate
                        [0.3, 0.3, 2.8], [-0.5, 0.4, -2.5]])
    return base + offsets


PAPER = ('pkblc', 'lqr', 'sliding_mode', 'pid', 'pure_pursuit_classic',
         'adaptive_pure_pursuit_classic', 'stanley_classic', 'mpc_grid')


def test_the_papers_eight_laws_have_a_bare_ceiling():
    assert set(BARE) == set(PAPER) and set(PAPER) <= set(LAW_NAMES)


@pytest.mark.parametrize('trajectory', ['figure_eight', 'circle', 'sine'])
@pytest.mark.parametrize('law', PAPER)
def test_bare_loop_is_the_core_law(law, trajectory):
    traj = make_trajectory(trajectory)
    pose0 = _poses(traj)
    steps = n_steps(traj, 0.02)
    core = simulate(make_law(law), traj, pose0, dt=0.02, steps=steps, record='none')
    rate, bare = BARE[law](len(pose0), steps, False, trajectory, 0.02, pose0)
    assert rate > 0.0
    assert bare.shape == core.final_pose.shape
    assert np.abs(bare - core.final_pose).max() <= TOL


NEVER_SATURATE = {'pure_pursuit_classic', 'adaptive_pure_pursuit_classic', 'mpc_grid'}


@pytest.mark.parametrize('law', PAPER)
def test_the_far_robots_saturate(law):
    """The check above covers the clipped branch: from the far starts of _poses, the law's
    commands reach a limit on at least one of the trajectories it is checked on, except for the
    laws of NEVER_SATURATE, which never do."""
    hit = False
    for name in ('figure_eight', 'circle', 'sine'):
        traj = make_trajectory(name)
        res = simulate(make_law(law), traj, _poses(traj)[4:], dt=0.02, steps=200, record='all')
        hit = hit or bool(res.saturated.any())
    assert hit == (law not in NEVER_SATURATE)


@pytest.mark.parametrize('law', PAPER)
def test_noisy_bare_loop_runs(law):
    """With noise and slip the loop runs the same law on disturbed poses and commands: finite,
    and not the ideal run."""
    rate, pose = BARE[law](4, 50, True)
    _, ideal = BARE[law](4, 50, False)
    assert rate > 0.0 and pose.shape == (4, 3) and np.isfinite(pose).all()
    assert np.abs(pose - ideal).min() > 0.0
