"""LQR: the gain solves the DARE, the linearised loop is stable, the batch reuses the gain."""
from __future__ import annotations

import numpy as np
import pytest

import pkblc_ros.core.laws.lqr as lqr_mod
from pkblc_ros.core.laws import make_law, Reference
from pkblc_ros.core.laws.lqr import discretize, error_model, lqr_design, LqrParams
from pkblc_ros.core.sim import n_steps, reference_table
from pkblc_ros.core.tracking import body_errors
from pkblc_ros.core.trajectories import make_trajectory, TRAJECTORIES

DT = 0.02


def _riccati_residual(p, a, b, q, r):
    bpb = r + b.T @ p @ b
    rhs = a.T @ p @ a - a.T @ p @ b @ np.linalg.solve(bpb, b.T @ p @ a) + q
    return np.linalg.norm(rhs - p) / np.linalg.norm(p)


@pytest.mark.parametrize('v_d, omega_d', [(0.3, 0.0), (0.31, 0.157), (0.45, -0.9), (1.0, 2.5),
                                          (0.0, 0.0), (0.02, 0.4)])
def test_lqr_gain_solves_the_dare(v_d, omega_d):
    p = LqrParams()
    k, pm, a_d, b_d = lqr_design(v_d, omega_d, DT, p)
    q = np.diag([p.q_x, p.q_y, p.q_theta])
    r = np.diag([p.r_v, p.r_omega])
    assert _riccati_residual(pm, a_d, b_d, q, r) < 1e-9
    assert np.allclose(pm, pm.T) and np.linalg.eigvalsh(pm).min() > 0.0
    assert np.allclose(k, np.linalg.solve(r + b_d.T @ pm @ b_d, b_d.T @ pm @ a_d), rtol=1e-12)


def test_zero_order_hold_matches_the_closed_form():
    """For omega_d = 0 the model is nilpotent: A_d = I + A dt, B_d = B dt + A B dt^2 / 2."""
    a, b = error_model(0.4, 0.0)
    a_d, b_d = discretize(a, b, DT)
    assert np.allclose(a_d, np.eye(3) + a * DT, atol=1e-15)
    assert np.allclose(b_d, b * DT + a @ b * DT * DT / 2.0, atol=1e-15)
    a, b = error_model(0.4, 0.8)   # rotation block: exact in closed form too
    a_d, _ = discretize(a, b, DT)
    c, s = np.cos(0.8 * DT), np.sin(0.8 * DT)
    assert np.allclose(a_d[:2, :2], [[c, s], [-s, c]], atol=1e-14)


def test_linearisation_floor_keeps_the_pair_controllable():
    a, b = error_model(0.0, 0.0)
    ctrb = np.hstack([b, a @ b, a @ a @ b])
    assert np.linalg.matrix_rank(ctrb) < 3          # the unfloored pair is not controllable
    k, _, a_d, b_d = lqr_design(0.0, 0.0, DT, LqrParams())
    assert np.isfinite(k).all()
    assert max(abs(np.linalg.eigvals(a_d - b_d @ k))) < 1.0


@pytest.mark.parametrize('name', sorted(TRAJECTORIES))
def test_lqr_closed_loop_of_the_linearised_model_is_stable_along_every_reference(name):
    traj = make_trajectory(name)
    table = reference_table(traj, DT, n_steps(traj, DT))
    v_all, w_all = np.asarray(table.v), np.asarray(table.omega)
    # every 10th step (0.2 s apart) plus the extremes of v_d and omega_d
    pick = np.unique(np.concatenate((np.arange(0, len(v_all), 10),
                                     [v_all.argmin(), v_all.argmax(), w_all.argmin(),
                                      w_all.argmax()])))
    p = LqrParams()
    worst = 0.0
    for v_d, omega_d in zip(v_all[pick].tolist(), w_all[pick].tolist()):
        k, _, a_d, b_d = lqr_design(v_d, omega_d, DT, p)
        worst = max(worst, float(max(abs(np.linalg.eigvals(a_d - b_d @ k)))))
    assert worst < 1.0, f'spectral radius {worst} on {name}'


def test_lqr_solves_once_per_reference_not_per_robot(monkeypatch):
    calls = []
    real = lqr_mod.solve_dare

    def counting(a_d, *args, **kwargs):
        calls.append(len(a_d))
        return real(a_d, *args, **kwargs)

    monkeypatch.setattr(lqr_mod, 'solve_dare', counting)
    lqr_mod._CACHE.clear()
    law = make_law('lqr')
    traj = make_trajectory('figure_eight')
    rng = np.random.default_rng(3)
    pose = np.column_stack([rng.normal(0.0, 0.3, (64, 2)), rng.normal(0.7, 0.3, 64)])
    times = [1.0, 1.02, 1.04]
    for t in times:
        law.step(t, pose, Reference.of(traj, t), {}, DT)
    # one batched solve of the whole sampled reference (2001 samples, fewer distinct (v_d,
    # omega_d) pairs), none per robot or step
    assert len(calls) == 1 and 1000 < calls[0] <= 2001
    for t in times:   # a second trial (another law instance) on the same reference reuses it
        make_law('lqr').step(t, pose[:5], Reference.of(traj, t), {}, DT)
    assert len(calls) == 1
    off_grid = 1.0123
    law.step(off_grid, pose, Reference.of(traj, off_grid), {}, DT)
    assert calls[1:] == [1]


def test_batched_riccati_solutions_are_bitwise_those_of_single_solves_and_match_scipy():
    from scipy.linalg import solve_discrete_are
    p = LqrParams()
    q, r = np.array([p.q_x, p.q_y, p.q_theta]), np.array([p.r_v, p.r_omega])
    refs = [(0.3, 0.0), (0.5, 1.2), (0.05, -2.0), (1.0, 0.3)]
    mats = [discretize(*error_model(v, w), DT) for v, w in refs]
    a_d = np.stack([a for a, _ in mats])
    b_d = np.stack([b for _, b in mats])
    batch = lqr_mod.solve_dare(a_d, b_d, q, r)
    for i, (a, b) in enumerate(mats):
        assert np.array_equal(lqr_mod.solve_dare(a[None], b[None], q, r)[0], batch[i])
        ref = solve_discrete_are(a, b, np.diag(q), np.diag(r))
        np.testing.assert_allclose(batch[i], ref, rtol=1e-10, atol=1e-12)


def test_lqr_law_is_feedforward_plus_gain_times_error_with_the_documented_signs():
    law = make_law('lqr')
    traj = make_trajectory('ellipse')
    t = 6.0
    ref = Reference.of(traj, t)
    s = ref.sample
    k = lqr_design(s.v, s.omega, DT, law.params)[0]
    pose = np.array([[s.x - 0.1, s.y + 0.2, s.theta - 0.15]])
    cmd, _ = law.step(t, pose, ref, {}, DT)
    e = np.array([float(x[0]) for x in body_errors(pose, s)])
    assert cmd[0, 0] == pytest.approx(s.v * np.cos(e[2]) + k[0] @ e, rel=1e-13)
    assert cmd[0, 1] == pytest.approx(s.omega + k[1] @ e, rel=1e-13)
    # a robot behind the reference speeds up; a reference to the left turns it left
    c, sn = np.cos(s.theta), np.sin(s.theta)
    behind = np.array([[s.x - 0.1 * c, s.y - 0.1 * sn, s.theta]])
    left_ref = np.array([[s.x + 0.1 * sn, s.y - 0.1 * c, s.theta]])
    assert law.step(t, behind, ref, {}, DT)[0][0, 0] > s.v
    assert law.step(t, left_ref, ref, {}, DT)[0][0, 1] > s.omega


def test_per_robot_references_use_each_robots_own_gain():
    law = make_law('lqr')
    traj = make_trajectory('figure_eight')
    t = np.array([2.0, 9.0, 2.0])
    table = traj.sample(t)
    pose = np.column_stack([table.x + 0.05, table.y - 0.03, table.theta + 0.1])
    both, _ = law.step(2.0, pose, Reference(t=2.0, sample=table, trajectory=traj), {}, DT)
    for i, ti in enumerate(t):
        one, _ = law.step(float(ti), pose[i:i + 1], Reference.of(traj, ti), {}, DT)
        assert np.array_equal(both[i], one[0])
