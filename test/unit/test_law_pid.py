"""Kinematic PID: the documented law, anti-windup, integrator clamp, D filter, I action."""
from __future__ import annotations

import numpy as np
import pytest

from pkblc_ros.core.disturbances import Disturbances, ScenarioParams
from pkblc_ros.core.laws import make_law, Reference
from pkblc_ros.core.laws.pid import PidParams
from pkblc_ros.core.robot import RobotParams, saturate
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.tracking import body_errors
from pkblc_ros.core.trajectories import make_trajectory

DT = 0.02
WIDE = RobotParams(v_max=1e6, omega_max=1e6, wheel_speed_max=1e9)


def _pose_at(s, e_x, e_y, e_th):
    th = s.theta - e_th
    c, sn = np.cos(th), np.sin(th)
    return np.array([[s.x - (c * e_x - sn * e_y), s.y - (sn * e_x + c * e_y), th]])


def test_pid_is_the_documented_law_over_two_steps():
    p = PidParams(k_px=1.1, k_ix=0.4, k_dx=0.2, k_py=2.0, k_iy=0.6, k_ptheta=1.7,
                  k_dtheta=0.3, i_max=10.0, tau_d=0.05)
    law = make_law('pid', p, WIDE)
    traj = make_trajectory('ellipse')
    state = law.init_state(1)
    errs = [(0.1, -0.05, 0.2), (0.08, -0.04, 0.15)]
    i_x = i_y = d_x = d_th = 0.0
    prev = None
    a = 0.05 / (0.05 + DT)
    for k, (ex, ey, eth) in enumerate(errs):
        t = 5.0 + k * DT
        ref = Reference.of(traj, t)
        s = ref.sample
        cmd, state = law.step(t, _pose_at(s, ex, ey, eth), ref, state, DT)
        ex, ey, eth = (float(e[0]) for e in body_errors(_pose_at(s, ex, ey, eth), s))
        i_x += ex * DT
        i_y += ey * DT
        if prev is not None:
            d_x = a * d_x + (1 - a) * (ex - prev[0]) / DT
            d_th = a * d_th + (1 - a) * (eth - prev[2]) / DT
        prev = (ex, ey, eth)
        v = s.v * np.cos(eth) + 1.1 * ex + 0.4 * i_x + 0.2 * d_x
        w = s.omega + 2.0 * ey + 1.7 * eth + 0.6 * i_y + 0.3 * d_th
        assert cmd[0] == pytest.approx([v, w], rel=1e-12)
    assert state['integral'][0] == pytest.approx([i_x, i_y], rel=1e-12)


def _hold(law, traj, pose, steps, state=None, t0=5.0):
    state = law.init_state(len(pose)) if state is None else state
    for k in range(steps):
        t = t0 + k * DT
        cmd, state = law.step(t, pose, Reference.of(traj, t), state, DT)
    return cmd, state


def test_integrators_freeze_while_the_command_saturates():
    law = make_law('pid')
    traj = make_trajectory('line')
    s = Reference.of(traj, 5.0).sample
    far = _pose_at(s, 3.0, 2.0, 0.0)   # far behind and right: v and omega saturate
    cmd, state = _hold(law, traj, far, 100)
    assert saturate(cmd, law.robot)[1].all()
    assert np.array_equal(state['integral'], np.zeros((1, 2)))
    free = make_law('pid', robot=WIDE)
    _, state_free = _hold(free, traj, far, 100)
    assert (np.abs(state_free['integral']) > 0.1).all()   # without saturation they integrate


def test_a_saturated_integrator_may_still_unwind():
    law = make_law('pid')
    traj = make_trajectory('line')
    s = Reference.of(traj, 5.0).sample
    state = law.init_state(1)
    state['integral'] = np.array([[0.4, -0.4]])
    ahead = _pose_at(s, -3.0, -2.0, 0.0)   # saturates; e_x unwinds I_x, e_y would wind I_y
    cmd, new = law.step(5.0, ahead, Reference.of(traj, 5.0), state, DT)
    assert saturate(cmd, law.robot)[1].all()
    assert new['integral'][0, 0] == pytest.approx(0.4 - 3.0 * DT, abs=1e-9)
    assert new['integral'][0, 1] == -0.4


def test_integrators_are_clamped():
    law = make_law('pid', {'i_max': 0.05}, WIDE)
    traj = make_trajectory('line')
    s = Reference.of(traj, 5.0).sample
    _, state = _hold(law, traj, _pose_at(s, 0.3, -0.3, 0.0), 50)
    assert state['integral'][0].tolist() == [0.05, -0.05]


def test_derivative_is_zero_on_the_first_step_and_follows_a_ramp():
    law = make_law('pid', {'tau_d': 0.04}, WIDE)
    traj = make_trajectory('line')
    state = law.init_state(1)
    rate = 0.5   # e_theta grows 0.5 rad/s
    for k in range(60):
        t = 5.0 + k * DT
        ref = Reference.of(traj, t)
        _, state = law.step(t, _pose_at(ref.sample, 0.0, 0.0, rate * k * DT), ref, state, DT)
        if k == 0:
            assert state['deriv'][0].tolist() == [0.0, 0.0]
    assert state['deriv'][0, 1] == pytest.approx(rate, rel=1e-6)


def test_integral_action_reduces_the_error_under_persistent_slip():
    traj = make_trajectory('line')
    slip = ScenarioParams(slip=True, slip_jitter=0.0)
    pose0 = initial_pose(traj, LoopParams())
    final = {}
    for k_i in (0.0, 0.5):
        law = make_law('pid', {'k_ix': k_i, 'k_iy': k_i})
        res = simulate(law, traj, pose0,
                       disturbances=Disturbances(slip, trajectory='line', trials=[0]))
        final[k_i] = res.position_error()[0, -250:].mean()
    assert final[0.5] < 0.5 * final[0.0]
