"""What the Lyapunov arguments guarantee and what is only observed: P-KBLC inside and outside
V(0) < 2 / k_y, and P-KBLC with integral action (pkblc_i) under a constant speed loss."""
from __future__ import annotations

import numpy as np
import pytest

from pkblc_ros.core.disturbances import Disturbances, make_scenario
from pkblc_ros.core.laws import make_law, Reference
from pkblc_ros.core.laws.pkblc import lyapunov
from pkblc_ros.core.laws.pkblc_i import lyapunov_speed_integral
from pkblc_ros.core.robot import integrate_arc
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.tracking import body_errors
from pkblc_ros.core.trajectories import make_trajectory

DT = 0.002   # a fine step: the discrete loop follows the continuous one the proofs are about


def _pose_with_errors(traj, t, e_x, e_y, e_th):
    """The pose whose body-frame errors against the reference at t are (e_x, e_y, e_th)."""
    r = traj.sample(np.array([t])).row(0)
    th = r.theta - e_th
    c, s = np.cos(th), np.sin(th)
    return np.array([[r.x - (c * e_x - s * e_y), r.y - (s * e_x + c * e_y), th]])


def _run(law, traj, pose, seconds, loss_v=0.0):
    """The closed loop with an additive loss on the executed speed; errors and V per step."""
    state = law.init_state(1)
    out = []
    for k in range(int(round(seconds / DT))):
        t = k * DT
        ref = Reference.of(traj, t)
        errs = [float(e[0]) for e in body_errors(pose, ref.sample)]
        cmd, state = law.step(t, pose, ref, state, DT)
        out.append((*errs, *np.asarray(state.get('z', np.zeros((1, 2))))[0]))
        exe = cmd - np.array([[loss_v, 0.0]])
        pose = integrate_arc(pose, exe, DT)
    return np.array(out)


def test_inside_v0_below_2_over_k_y_v_never_grows_and_the_heading_never_reaches_pi():
    """Guaranteed: V(0) < 2 / k_y = 0.08 (k_y = 25) with |e_theta(0)| = 2.6 rad, far from small."""
    law = make_law('pkblc', {'k_x1': 0.0, 'k_theta1': 0.0})
    k_y = law.params.k_y
    traj = make_trajectory('circle')
    e0 = (0.05, -0.05, 2.6)
    v0 = float(lyapunov(*(np.array([e]) for e in e0), k_y)[0])
    assert v0 < 2.0 / k_y
    rows = _run(law, traj, _pose_with_errors(traj, 0.0, *e0), 30.0)
    v = lyapunov(rows[:, 0], rows[:, 1], rows[:, 2], k_y)
    assert np.diff(v).max() <= 1e-6 * v0          # non-increasing (to the Euler-step rounding)
    assert np.abs(rows[:, 2]).max() < np.pi        # |e_theta| < pi all along
    assert np.abs(rows[-1, :3]).max() < 1e-3       # and, with v_d >= v_min > 0, convergence


def test_outside_v0_below_2_over_k_y_the_reversed_pose_is_an_equilibrium():
    """Not guaranteed: (0, 0, pi) has V = 2 / k_y and is an equilibrium of the closed loop (the
    law drives the reference backwards: v = v_d cos(pi) = -v_d, omega = omega_d, so e_x' = e_y' =
    e_theta' = 0), so no convergence holds from V(0) >= 2 / k_y in general. It is unstable: the
    loop holds it until rounding pushes it off. A start outside the bound that turns round and
    converges shows what is only observed there."""
    law = make_law('pkblc', {'k_x1': 0.0, 'k_theta1': 0.0})
    k_y = law.params.k_y
    traj = make_trajectory('circle')
    assert float(lyapunov(*(np.array([e]) for e in (0.0, 0.0, np.pi)), k_y)[0]) == 2.0 / k_y
    t = 5.0
    ref = Reference.of(traj, t)
    cmd, _ = law.step(t, _pose_with_errors(traj, t, 0.0, 0.0, np.pi), ref, {}, DT)
    assert cmd[0] == pytest.approx([-ref.sample.v, ref.sample.omega], abs=1e-12)
    stuck = _run(law, traj, _pose_with_errors(traj, 0.0, 0.0, 0.0, np.pi), 2.0)
    assert np.abs(stuck[:, :2]).max() < 1e-6                       # on the point, ...
    assert (np.abs(stuck[:, 2]) > np.pi - 1e-6).all()              # ... facing backwards
    e0 = (0.3, 0.3, 3.0)
    assert float(lyapunov(*(np.array([e]) for e in e0), k_y)[0]) > 2.0 / k_y
    turned = _run(law, traj, _pose_with_errors(traj, 0.0, *e0), 30.0)
    assert np.abs(turned[-1, :3]).max() < 1e-3


def test_pkblc_i_speed_integrator_keeps_v_i_non_increasing_and_removes_a_constant_loss():
    """Proven part: k_iw = 0, a constant additive speed loss d_v. V_I with the estimate error
    never grows; e_x -> 0, where P-KBLC keeps the offset e_x = d_v / k_x."""
    d_v = 0.05
    traj = make_trajectory('circle')
    law = make_law('pkblc_i', {'k_iw': 0.0, 'k_iv': 1.0, 'k_x0': 4.0, 'k_x1': 0.0, 'k_y': 25.0,
                               'k_theta0': 5.0, 'k_theta1': 0.0, 'u_v_max': 1.0})
    p = law.params
    pose0 = _pose_with_errors(traj, 0.0, -0.1, 0.15, 0.15)
    rows = _run(law, traj, pose0, 40.0, loss_v=d_v)
    v_i = lyapunov_speed_integral(rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 3], d_v, p)
    assert np.diff(v_i).max() <= 1e-6 * v_i[0]
    assert abs(rows[-1, 0]) < 1e-3
    assert rows[-1, 3] * p.k_iv == pytest.approx(d_v, rel=1e-2)    # the estimate of the loss
    plain = _run(make_law('pkblc', {'k_x0': 4.0, 'k_x1': 0.0, 'k_y': 25.0, 'k_theta0': 5.0,
                                    'k_theta1': 0.0}), traj, pose0, 40.0, loss_v=d_v)
    assert plain[-1, 0] == pytest.approx(d_v / p.k_x0, rel=0.1)


def test_pkblc_i_rejects_the_protocols_slip_better_than_pkblc_in_steady_state():
    """Observed (outside the proof: multiplicative, jittering slip; turn integrator on):
    the steady-state error (t >= 10 s) under slip without noise, circle and figure-eight, with
    the same P-KBLC gains and integral gains k_iv = 3, k_iw = 0.2 (what the structure can do; the
    tuned gains' result is the study's)."""
    gains = {'k_x0': 4.24, 'k_x1': 1.0, 'k_y': 25.0, 'k_theta0': 4.76, 'k_theta1': 2.0}
    sc = make_scenario('noise_slip', {'noise': False})
    for name in ('circle', 'figure_eight'):
        traj = make_trajectory(name)
        pose0 = initial_pose(traj, LoopParams(), 4)
        ss = {}
        for law, extra in (('pkblc', {}), ('pkblc_i', {'k_iv': 3.0, 'k_iw': 0.2})):
            res = simulate(make_law(law, {**gains, **extra}), traj, pose0,
                           disturbances=Disturbances(sc, trajectory=name, trials=range(4)))
            e = res.position_error()[:, res.t >= 10.0]
            ss[law] = np.sqrt((e * e).mean(axis=1))
        assert (ss['pkblc_i'] < 0.6 * ss['pkblc']).all(), (name, ss)
