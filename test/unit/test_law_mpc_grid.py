"""Grid-search MPC: the grid, the closed-form cost against a step-by-step rollout, argmin."""
from __future__ import annotations

import numpy as np
import pytest

from pkblc_ros.core.arrays import wrap
from pkblc_ros.core.laws import make_law, mpc_grid_kernel, Reference
from pkblc_ros.core.laws.mpc_grid import grid_offsets, MpcGridParams
from pkblc_ros.core.robot import integrate_arc
from pkblc_ros.core.trajectories import make_trajectory
from pkblc_ros.errors import ConfigError
from fresh_process import loaded_by_prepare  # noqa: I100 (test-local module)

DT = 0.02


def test_grid_is_centred_on_the_feedforward_exactly():
    law = make_law('mpc_grid')
    v, w = law.candidates(0.3141592653589793, -0.15707963267948966)
    assert v.shape == (11,) and w.shape == (21,)
    assert v[5] == 0.3141592653589793 and w[10] == -0.15707963267948966
    off = grid_offsets(21, 2.0, 2.0)
    assert off[0] == -2.0 and off[-1] == 2.0 and np.all(np.diff(off) > 0)
    assert np.allclose(off, -off[::-1], atol=0.0)
    with pytest.raises(ConfigError, match='mpc_grid.n_omega with value 20 must be odd'):
        MpcGridParams(n_omega=20)


def _brute_force_cost(p, t, pose, traj, v, w):
    """Roll each candidate out with the robot model's step, then sum the documented cost."""
    r = Reference.of(traj, t).sample
    cand = np.array([[vi, wi] for vi in v for wi in w])
    q = np.repeat(pose, len(cand), axis=0)
    cost = p.w_v * (cand[:, 0] - r.v) ** 2 + p.w_omega * (cand[:, 1] - r.omega) ** 2
    for j in range(1, p.horizon + 1):
        q = integrate_arc(q, cand, DT)
        f = traj.sample(np.array([t + j * DT])).row(0)
        cost = cost + p.w_pos * ((q[:, 0] - f.x) ** 2 + (q[:, 1] - f.y) ** 2)
        cost = cost + p.w_theta * 2.0 * (1.0 - np.cos(wrap(q[:, 2] - f.theta)))
    return cost.reshape(len(v), len(w)), cand


@pytest.mark.parametrize('name, t', [('figure_eight', 7.3), ('line', 4.0), ('circle', 30.0)])
def test_closed_form_cost_equals_a_step_by_step_rollout(name, t):
    traj = make_trajectory(name)
    law = make_law('mpc_grid', {'w_theta': 0.3, 'w_v': 0.05, 'w_omega': 0.01})
    r = Reference.of(traj, t)
    s = r.sample
    pose = np.array([[s.x + 0.12, s.y - 0.07, s.theta + 0.4], [s.x - 0.3, s.y, s.theta - 1.0]])
    total, v_c, w_c = law.cost(t, pose, r, DT)
    for i in range(2):
        expect, cand = _brute_force_cost(law.params, t, pose[i:i + 1], traj, v_c[0], w_c[0])
        assert total[i] == pytest.approx(expect, rel=1e-9, abs=1e-12)
        cmd, _ = law.step(t, pose, r, {}, DT)
        assert cmd[i].tolist() == cand[np.argmin(expect)].tolist()


@pytest.mark.parametrize('name', ['circle', 'line'])
def test_zero_error_on_constant_curvature_picks_the_feedforward(name):
    """With constant (v_d, omega_d) the centre candidate reproduces the reference exactly."""
    traj = make_trajectory(name)
    law = make_law('mpc_grid')
    for t in (2.0, 11.0):
        r = Reference.of(traj, t)
        s = r.sample
        cmd, _ = law.step(t, np.array([[s.x, s.y, s.theta]]), r, {}, DT)
        assert cmd[0].tolist() == [s.v, s.omega]


def test_it_steers_towards_a_lateral_offset_reference():
    traj = make_trajectory('line')
    law = make_law('mpc_grid')
    r = Reference.of(traj, 5.0)
    s = r.sample
    c, sn = np.cos(s.theta), np.sin(s.theta)
    right_of_ref = np.array([[s.x + 0.2 * sn, s.y - 0.2 * c, s.theta]])
    assert law.step(5.0, right_of_ref, r, {}, DT)[0][0, 1] > 0.5
    behind = np.array([[s.x - 0.2 * c, s.y - 0.2 * sn, s.theta]])
    assert law.step(5.0, behind, r, {}, DT)[0][0, 0] > s.v + 0.2


@pytest.mark.skipif(mpc_grid_kernel.numba is None, reason='numba is not installed')
def test_compiled_choice_equals_argmin_of_the_cost_bit_for_bit(monkeypatch):
    """Robots near and far from the reference and non-finite ones, a grid of one candidate per
    axis, and synthetic horizon sums with exact ties and NaN at chosen places (candidates per
    robot and shared): the compiled choice is ``argmin`` of :meth:`cost` (first minimum, first
    NaN)."""
    traj = make_trajectory('figure_eight')
    rng = np.random.default_rng(2)
    for gains in ({}, {'n_v': 1, 'n_omega': 1}, {'w_theta': 0.0, 'w_v': 0.0}):
        law = make_law('mpc_grid', gains)
        for t in (0.0, 7.3, 21.9):
            r = Reference.of(traj, t)
            s = r.sample
            pose = np.array([s.x, s.y, s.theta]) + rng.normal(0.0, 0.3, (9, 3))
            pose[0] = [s.x, s.y, s.theta]
            pose[1:4] = [[np.nan, 0.0, 0.0], [np.inf, 0.0, 1.0], [0.0, -np.inf, np.inf]]
            with np.errstate(invalid='ignore'):
                want = law.choose(t, pose, r, DT, compiled=False)
                got = law.choose(t, pose, r, DT, compiled=True)
            for a, b in zip(got, want):
                assert np.array_equal(a, b, equal_nan=True)
    law = make_law('mpc_grid')
    v_n, w_n = law.params.n_v, law.params.n_omega
    n = 6
    cross = np.zeros((n, w_n))
    head = np.zeros((n, w_n))
    cross[1, 3] = np.nan                      # a NaN after the minimum
    cross[2, 0] = np.nan                      # a NaN first
    head[3] = -1.0                            # ties along a whole row of candidates
    head[4, 7:] = -5.0
    head[4, 9] = np.nan                       # a NaN after a tie
    terms = (rng.normal(size=(n, v_n)), np.zeros((1, w_n)), np.ones((1, w_n)), cross,
             np.zeros(n), head)
    for v_c in (terms[0], terms[0][:1]):
        monkeypatch.setattr(law, '_terms', lambda *a, v_c=v_c: (v_c,) + terms[1:])
        law._effort = np.zeros((v_n, w_n))
        want = law.choose(0.0, np.zeros((n, 3)), Reference.of(traj, 0.0), DT, compiled=False)
        got = law.choose(0.0, np.zeros((n, 3)), Reference.of(traj, 0.0), DT, compiled=True)
        assert np.array_equal(got[0], want[0])


def test_prepare_loads_the_compiled_choice_before_the_first_step():
    """A node calls prepare() when a path is installed: afterwards the compiled choice is ready
    (in a fresh process, it is not before)."""
    if mpc_grid_kernel.numba is None:
        pytest.skip('numba is not installed')
    before, after = loaded_by_prepare('mpc_grid', 'pkblc_ros.core.laws.mpc_grid_kernel',
                                      ['best_candidate'])
    assert before == [False] and after == [True]
