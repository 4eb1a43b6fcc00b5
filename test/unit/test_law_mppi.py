"""MPPI: deterministic sampling keyed by (seed, call), samples inside the robot's limits, and the
timed reference tracked."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

from pkblc_ros.core import compiled
from pkblc_ros.core.laws import make_law, Reference
from pkblc_ros.core.laws.mppi import bound_commands, NOISE_KEPT
from pkblc_ros.core.robot import RobotParams, saturate
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.trajectories import make_trajectory
from fresh_process import loaded_by_prepare  # noqa: I100 (test-local module)

SMALL = {'samples': 64, 'horizon': 15}


@settings(max_examples=60, deadline=None)
@given(v=st.floats(-5.0, 5.0), w=st.floats(-10.0, 10.0))
def test_samples_are_bounded_like_the_robot_bounds_a_command(v, w):
    robot = RobotParams()
    want = saturate(np.array([[v, w]]), robot)[0][0]
    got = bound_commands(np.array([v]), np.array([w]), robot)
    np.testing.assert_allclose([got[0][0], got[1][0]], want, rtol=1e-12, atol=1e-12)


def test_the_noise_is_a_function_of_seed_and_call_only():
    law = make_law('mppi', SMALL)
    assert np.array_equal(law.noise(3), make_law('mppi', SMALL).noise(3))
    assert not np.array_equal(law.noise(3), law.noise(4))
    assert not np.array_equal(law.noise(3), make_law('mppi', {**SMALL, 'seed': 1}).noise(3))


def test_rows_running_behind_each_other_draw_each_call_number_once():
    """Rows whose call counters differ (the plant's delay groups) share the kept draws: the same
    numbers as a fresh draw, read-only, and no more than NOISE_KEPT of them held."""
    law = make_law('mppi', {'samples': 50, 'horizon': 5})
    traj = make_trajectory('circle')
    pose = initial_pose(traj, LoopParams(), 3)
    state = law.init_state(3)
    state['count'] = np.array([7, 5, 0])
    drawn = []
    law.noise = lambda c, out=None, draw=law.noise: drawn.append(c) or draw(c, out)
    for k in range(3):
        law.step(0.02 * k, pose, Reference.of(traj, 0.02 * k), state, 0.02)
        state['count'] = state['count'] + 1
    assert sorted(drawn) == [0, 1, 2, 5, 6, 7, 8, 9]
    kept = law._noise_kept(5)
    assert not kept.flags.writeable
    law._noise_kept(200, keep=False)
    assert 200 not in law._kept
    assert np.array_equal(kept, make_law('mppi', {'samples': 50, 'horizon': 5}).noise(5))
    for c in range(100, 100 + 2 * NOISE_KEPT):
        law._noise_kept(c)
    assert len(law._kept) == NOISE_KEPT


def test_noise_into_an_array_that_cannot_hold_it_is_an_error():
    law = make_law('mppi', {'samples': 5, 'horizon': 3})
    with pytest.raises(ValueError, match='C-contiguous float32'):
        law.noise(0, np.empty((2, 5, 3), dtype=np.float32).transpose(0, 2, 1))
    out = np.empty((2, 3, 5), dtype=np.float32)
    assert law.noise(0, out) is out and np.array_equal(out, law.noise(0))


def test_the_noise_is_gaussian_with_the_configured_spread():
    law = make_law('mppi')
    p = law.params
    eps = np.concatenate([law.noise(c).reshape(2, -1) for c in range(4)], axis=1)
    assert eps.dtype == np.float32 and np.isfinite(eps).all()
    z = eps.astype(np.float64) / np.array([[p.std_v], [p.std_omega]])
    for row in z:                                  # 120 000 draws each
        assert abs(row.mean()) < 0.02 and abs(row.std() - 1.0) < 0.01
        assert stats.kstest(row, 'norm').pvalue > 1e-3
    assert abs(np.corrcoef(z)[0, 1]) < 0.02        # v and omega independent
    steps = law.noise(0).astype(np.float64)[0]     # (H, K): successive horizon steps independent
    assert abs(np.corrcoef(steps[:-1].ravel(), steps[1:].ravel())[0, 1]) < 0.02


def test_a_step_leaves_the_callers_ufunc_buffer_size_as_it_was(monkeypatch):
    monkeypatch.setattr(compiled, 'ENABLED', False)     # the numpy stages set it
    law = make_law('mppi', SMALL)
    traj = make_trajectory('circle')
    pose = initial_pose(traj, LoopParams(), 2)
    with np.errstate():                               # restores numpy's own setting on exit
        np.setbufsize(4096)
        law.step(0.0, pose, Reference.of(traj, 0.0), law.init_state(2), 0.02)
        assert np.getbufsize() == 4096

        def fail(*args):
            assert np.getbufsize() != 4096            # the law's own, while it works
            raise FloatingPointError('stop')
        monkeypatch.setattr(law, '_stage', fail)
        with pytest.raises(FloatingPointError):       # restored when the work fails too
            law.step(0.0, pose, Reference.of(traj, 0.0), law.init_state(2), 0.02)
        assert np.getbufsize() == 4096


def test_runs_repeat_bit_for_bit_and_the_seed_changes_them():
    traj = make_trajectory('circle', {'duration': 2.0})
    pose0 = initial_pose(traj, LoopParams())
    a = simulate(make_law('mppi', SMALL), traj, pose0, record='full')
    b = simulate(make_law('mppi', SMALL), traj, pose0, record='full')
    c = simulate(make_law('mppi', {**SMALL, 'seed': 7}), traj, pose0, record='full')
    assert np.array_equal(a.cmd_raw, b.cmd_raw)
    assert not np.array_equal(a.cmd_raw, c.cmd_raw)


def test_on_the_reference_the_command_stays_near_the_feedforward():
    traj = make_trajectory('figure_eight')
    law = make_law('mppi')
    t = 7.0
    ref = Reference.of(traj, t)
    s = ref.sample
    cmd, state = law.step(t, np.array([[s.x, s.y, s.theta]]), ref, law.init_state(1), 0.02)
    assert abs(cmd[0, 0] - s.v) < 0.02 and abs(cmd[0, 1] - s.omega) < 0.1
    assert state['count'][0] == 1 and state['sequence'].shape == (1, 30, 2)


@settings(max_examples=20, deadline=None)
@given(t=st.floats(0.0, 39.0), dx=st.floats(-0.3, 0.3), dy=st.floats(-0.3, 0.3),
       dth=st.floats(-1.0, 1.0), turns=st.sampled_from([-2, -1, 1, 3]))
def test_the_command_does_not_depend_on_the_branch_of_the_heading(t, dx, dy, dth, turns):
    """A wrapped heading (odometry's quaternion) and the unwrapped one (the core's) give the same
    command bit for bit: the float32 rollouts run in the measured pose's own frame."""
    traj = make_trajectory('figure_eight')
    law = make_law('mppi', SMALL)
    s = traj.sample(np.array([t]))
    pose = np.array([[float(s.x[0]) + dx, float(s.y[0]) + dy, float(s.theta[0]) + dth]])
    turned = pose.copy()
    turned[0, 2] += 2.0 * np.pi * turns
    ref = Reference.of(traj, t)
    a, _ = law.step(t, pose, ref, law.init_state(1), 0.02)
    b, _ = law.step(t, turned, ref, law.init_state(1), 0.02)
    assert np.array_equal(a, b)


# The compiled sample loops (numba) and the numpy stages: the same values, bit for bit.

ODD_ROBOT = RobotParams(wheel_radius=0.033, wheel_separation=0.287, wheel_speed_max=21.7,
                        v_max=0.9, omega_max=3.1)
"""Limits that are not float32 numbers (each is rounded as the numpy stages round it)."""

CORNER_ROBOT = RobotParams(wheel_radius=0.05, wheel_separation=0.3, v_max=0.1, omega_max=0.5,
                           wheel_speed_max=3.5)
"""The box's corner on the wheel limit in float64 (no wheel test), a float32 rounding over it."""


def _both_paths(monkeypatch, run):
    """``run()`` with the compiled loops, then with the numpy stages."""
    if compiled.numba is None:
        pytest.skip('numba is not installed')
    monkeypatch.setattr(compiled, 'ENABLED', True)
    fast = run()
    monkeypatch.setattr(compiled, 'ENABLED', False)
    return fast, run()


@pytest.mark.parametrize('params', [
    {'samples': 1000, 'horizon': 30},
    {'samples': 37, 'horizon': 7, 'w_effort': 0.0},                # gamma u . U, odd H K
    {'samples': 64, 'horizon': 9, 'w_effort': 0.0, 'gamma': 0.0, 'w_theta': 0.0,
     'w_smooth': 0.0},                                              # position only
])
@pytest.mark.parametrize('robot', [RobotParams(), ODD_ROBOT, CORNER_ROBOT],
                         ids=['default', 'odd', 'corner'])
def test_the_compiled_loops_give_the_numpy_stages_values(monkeypatch, params, robot):
    """A closed loop of robots at different call numbers (rows behind each other) and far from
    the reference (samples on the wheel limit) runs the same with either path; so do the noise
    draws of any size."""
    traj = make_trajectory('figure_eight')

    def run():
        law = make_law('mppi', params, robot)
        pose = initial_pose(traj, LoopParams(), 4)
        pose[1] += [0.4, -0.3, 1.2]
        pose[2, 2] += np.pi
        state = law.init_state(4)
        state['count'] = np.array([0, 0, 3, 11])
        out = [law.noise(5)]
        for k in range(40):
            t = 0.02 * k
            cmd, state = law.step(t, pose, Reference.of(traj, t), state, 0.02)
            pose = pose + 0.02 * np.stack([cmd[:, 0] * np.cos(pose[:, 2]),
                                           cmd[:, 0] * np.sin(pose[:, 2]), cmd[:, 1]], axis=1)
            out += [cmd, state['sequence']]
        return out

    compiled, numpy_ = _both_paths(monkeypatch, run)
    for a, b in zip(compiled, numpy_):
        assert np.array_equal(a, b)


def test_the_compiled_bound_acts_where_the_numpy_bound_acts(monkeypatch):
    """A nominal sequence at the box corner: most samples leave the wheel limit, and both paths
    bring them back to the same values (on the limit)."""
    from pkblc_ros.core.laws import mppi
    robot = RobotParams()
    law = make_law('mppi', {'samples': 200, 'horizon': 6}, robot)
    traj = make_trajectory('circle')
    pose = initial_pose(traj, LoopParams(), 1)
    state = law.init_state(1)
    state['fresh'][:] = False
    state['sequence'][:] = [robot.v_max, robot.omega_max]

    def run():
        seen = {}
        update = law._update

        def spy(rows, eps, dt, kernels):
            new = update(rows, eps, dt, kernels)
            seen['vw'] = mppi._scratch('vw', (2, 1, 6, 200)).copy()
            return new
        law._update = spy
        try:
            cmd, _ = law.step(0.0, pose, Reference.of(traj, 0.0), state, 0.02)
        finally:
            del law._update
        return cmd, seen['vw']

    (cmd_c, vw_c), (cmd_n, vw_n) = _both_paths(monkeypatch, run)
    assert np.array_equal(cmd_c, cmd_n) and np.array_equal(vw_c, vw_n)
    rim = np.abs(vw_c[0]) + np.abs(vw_c[1]) * np.float32(0.5 * robot.wheel_separation)
    lim = robot.wheel_speed_max * robot.wheel_radius
    assert np.mean(np.abs(rim - lim) < 1e-5) > 0.3            # on the wheel limit
    assert np.all(rim <= lim * (1 + 1e-6))


def test_prepare_loads_the_compiled_loops_before_the_first_step():
    """A node calls prepare() when a path is installed: afterwards every kernel is ready (in a
    fresh process, none is before)."""
    if compiled.numba is None:
        pytest.skip('numba is not installed')
    before, after = loaded_by_prepare('mppi', 'pkblc_ros.core.laws.mppi_kernels',
                                      ['samples', 'costs', 'noise_inputs', 'noise_finish'])
    assert before == [False] * 4 and after == [True] * 4
