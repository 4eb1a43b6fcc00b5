"""P-KBLC against the paper's section IV: feedforward, the Lyapunov function and its derivative."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from pkblc_ros.core.disturbances import Disturbances, make_scenario
from pkblc_ros.core.laws import make_law, Reference
from pkblc_ros.core.laws.pkblc import lyapunov, lyapunov_rate, PkblcParams
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.tracking import body_errors
from pkblc_ros.core.trajectories import make_trajectory, TRAJECTORIES
from pkblc_ros.errors import ConfigError

NOMINAL = {'k_x1': 0.0, 'k_theta1': 0.0}
SCHEDULED: dict[str, float] = {}
SMALL_OFFSET = LoopParams(initial_dx=-0.04, initial_dy=0.05, initial_dtheta=0.05)


def test_pkblc_zero_error_gives_feedforward():
    law = make_law('pkblc')
    traj = make_trajectory('figure_eight')
    for t in (0.0, 3.3, 17.0, 29.9):
        ref = Reference.of(traj, t)
        s = ref.sample
        cmd, _ = law.step(t, np.array([[s.x, s.y, s.theta]]), ref, {}, 0.02)
        assert cmd[0, 0] == s.v and cmd[0, 1] == s.omega


def test_pkblc_law_is_the_papers_expression():
    p = PkblcParams(k_x0=1.1, k_x1=0.7, k_y=20.0, k_theta0=5.0, k_theta1=1.5)
    law = make_law('pkblc', p)
    traj = make_trajectory('ellipse')
    ref = Reference.of(traj, 7.0)
    pose = np.array([[ref.sample.x - 0.2, ref.sample.y + 0.1, ref.sample.theta + 0.3]])
    cmd, _ = law.step(7.0, pose, ref, {}, 0.02)
    e_x, e_y, e_th = (float(e[0]) for e in body_errors(pose, ref.sample))
    k_x = 1.1 + 0.7 * abs(e_x)
    k_th = 5.0 + 1.5 * abs(e_th)
    v_d, w_d = ref.sample.v, ref.sample.omega
    assert cmd[0, 0] == pytest.approx(v_d * np.cos(e_th) + k_x * e_x, rel=1e-14)
    assert cmd[0, 1] == pytest.approx(w_d + v_d * (20.0 * e_y + k_th * np.sin(e_th)), rel=1e-14)


def _closed_loop_ode(traj, law):
    def f(t, q):
        ref = Reference.of(traj, t)
        cmd, _ = law.step(t, q[None, :], ref, {}, 0.0)
        v, w = cmd[0]
        return [v * np.cos(q[2]), v * np.sin(q[2]), w]
    return f


@pytest.mark.parametrize('gains', [NOMINAL, SCHEDULED], ids=['nominal', 'scheduled'])
@pytest.mark.parametrize('name', ['circle', 'figure_eight', 'sine'])
def test_v_dot_matches_the_papers_bound_along_the_continuous_closed_loop(name, gains):
    """Integrate the continuous closed loop tightly; compare dV/dt with the analytic V_dot."""
    law = make_law('pkblc', gains)
    traj = make_trajectory(name)
    q0 = initial_pose(traj, LoopParams(initial_dx=-0.3, initial_dy=0.2, initial_dtheta=0.4))[0]
    t_eval = np.linspace(0.0, 8.0, 8001)
    sol = solve_ivp(_closed_loop_ode(traj, law), (0.0, 8.0), q0, t_eval=t_eval, rtol=1e-11,
                    atol=1e-12, method='DOP853')
    poses = sol.y.T
    ref = traj.sample(t_eval)
    e_x, e_y, e_th = body_errors(poses, ref)
    V = lyapunov(e_x, e_y, e_th, law.params.k_y)
    rate = lyapunov_rate(e_x, e_th, ref.v, law.params)
    dV = np.gradient(V, t_eval, edge_order=2)
    np.testing.assert_allclose(dV[2:-2], rate[2:-2], atol=2e-5 * max(1.0, np.abs(rate).max()))
    assert np.all(np.diff(V) <= 1e-12)
    assert V[-1] < 0.05 * V[0]


@pytest.mark.parametrize('gains', [NOMINAL, SCHEDULED], ids=['nominal', 'scheduled'])
@pytest.mark.parametrize('name', sorted(TRAJECTORIES))
def test_v_is_non_increasing_along_simulated_nominal_runs(name, gains):
    """Sampled loop, ideal scenario, no saturation: V decreases up to the O(dt^2) hold error."""
    law = make_law('pkblc', gains)
    traj = make_trajectory(name)
    dt = 0.002
    res = simulate(law, traj, initial_pose(traj, SMALL_OFFSET), dt=dt,
                   steps=int(10.0 / dt), record='full')
    assert not res.saturated.any(), 'the nominal case needs an unsaturated run'
    V = res.V[0]
    e_x, e_th = res.errors[0, :, 0], res.errors[0, :, 2]
    rate = lyapunov_rate(e_x, e_th, res.ref[:, 3], law.params)
    dV = np.diff(V)
    # per-step change = integral of V_dot (<= 0) + the zero-order-hold defect, O(dt^2)
    np.testing.assert_allclose(dV, 0.5 * (rate[1:] + rate[:-1]) * dt, atol=5e-7)
    assert np.all(dV <= 5e-7)
    assert V[-1] < 1e-3 * V[0]


def test_noise_and_slip_break_the_nominal_decrease_as_expected():
    """Not a property of the law: a sanity check that the monitor can see disturbances."""
    traj = make_trajectory('line')
    law = make_law('pkblc')
    d = Disturbances(make_scenario('noise_slip'), trajectory='line', trials=[0])
    res = simulate(law, traj, initial_pose(traj, SMALL_OFFSET), disturbances=d, record='full')
    assert np.any(np.diff(res.V[0]) > 1e-4)


@pytest.mark.parametrize('field, value, rule', [
    ('k_y', -1.0, 'greater than 0.0'), ('k_x0', 0.0, 'greater than 0.0'),
    ('k_theta1', -0.5, 'greater than or equal to 0.0'), ('k_x0', float('nan'), 'finite'),
])
def test_bad_gains_name_the_field_value_and_rule(field, value, rule):
    with pytest.raises(ConfigError, match=rf'pkblc\.{field} with value .* must be {rule}'):
        PkblcParams(**{field: value})


def test_pkblc_i_without_integral_gains_is_pkblc_bit_for_bit():
    """Both laws run the one P-KBLC feedback; the integrators add nothing at k_iv = k_iw = 0
    (and something as soon as one is on)."""
    gains = {'k_x0': 1.1, 'k_x1': 0.7, 'k_y': 20.0, 'k_theta0': 5.0, 'k_theta1': 1.5}
    traj = make_trajectory('figure_eight')
    offsets = [LoopParams(initial_dx=-0.3, initial_dy=0.4, initial_dtheta=1.0), SMALL_OFFSET]
    pose0 = np.concatenate([initial_pose(traj, o) for o in offsets])
    laws = (('pkblc', gains), ('pkblc_i', {**gains, 'k_iv': 0.0, 'k_iw': 0.0}),
            ('pkblc_i', {**gains, 'k_iv': 0.9, 'k_iw': 0.0}))
    runs = [simulate(make_law(name, p), traj, pose0, steps=300,
                     disturbances=Disturbances(make_scenario('noise_slip'),
                                               trajectory='figure_eight', trials=[0, 1]))
            for name, p in laws]
    assert np.array_equal(runs[0].cmd, runs[1].cmd)
    assert not np.allclose(runs[0].cmd, runs[2].cmd)
