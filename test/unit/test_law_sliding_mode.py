"""Sliding mode: the documented law, a continuous boundary layer, reaching it and staying."""
from __future__ import annotations

import numpy as np
import pytest

from pkblc_ros.core.laws import make_law, Reference
from pkblc_ros.core.laws.sliding_mode import sat, surfaces, SlidingModeParams
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.tracking import body_errors
from pkblc_ros.core.trajectories import make_trajectory

DT = 0.02


def _pose_at(s, e_x, e_y, e_th):
    """A pose whose body-frame errors w.r.t. sample s are (e_x, e_y, e_th)."""
    th = s.theta - e_th
    c, sn = np.cos(th), np.sin(th)
    return np.array([[s.x - (c * e_x - sn * e_y), s.y - (sn * e_x + c * e_y), th]])


def test_sliding_mode_is_the_documented_law():
    p = SlidingModeParams(k_0=3.0, q_1=1.2, p_1=0.1, phi_1=0.04, q_2=2.5, p_2=0.3, phi_2=0.08)
    law = make_law('sliding_mode', p)
    traj = make_trajectory('figure_eight')
    ref = Reference.of(traj, 4.0)
    s = ref.sample
    pose = _pose_at(s, 0.03, -0.2, 0.25)
    e_x, e_y, e_th = (float(e[0]) for e in body_errors(pose, s))
    assert (e_x, e_y, e_th) == pytest.approx((0.03, -0.2, 0.25), abs=1e-12)
    s2 = e_th + np.arctan(3.0 * e_y)
    omega = (s.omega + 3.0 / (1.0 + 9.0 * e_y ** 2) * s.v * np.sin(e_th) + 2.5 * s2
             + 0.3 * np.clip(s2 / 0.08, -1, 1))
    v = s.v * np.cos(e_th) + omega * e_y + 1.2 * e_x + 0.1 * np.clip(e_x / 0.04, -1, 1)
    cmd, _ = law.step(4.0, pose, ref, {}, DT)
    assert cmd[0] == pytest.approx([v, omega], rel=1e-13)


def test_boundary_layer_makes_the_command_continuous_across_the_surface():
    law = make_law('sliding_mode')
    traj = make_trajectory('circle')
    ref = Reference.of(traj, 10.0)
    s = ref.sample
    eps = 1e-9
    above = law.step(10.0, _pose_at(s, eps, 0.0, eps), ref, {}, DT)[0]
    below = law.step(10.0, _pose_at(s, -eps, 0.0, -eps), ref, {}, DT)[0]
    # sign(s) would jump by 2 p_i here; sat(s / phi) moves by O(eps / phi)
    assert np.abs(above - below).max() < 1e-6


def test_switching_term_is_bounded_by_its_gain_outside_the_layer():
    base = SlidingModeParams(p_2=0.0, q_2=0.0)
    law0 = make_law('sliding_mode', base)
    law1 = make_law('sliding_mode', base.replace(p_2=0.4))
    traj = make_trajectory('ellipse')
    ref = Reference.of(traj, 3.0)
    s = ref.sample
    for e_th in (-0.6, -0.2, 0.2, 0.6):   # |s_2| = |e_theta| >> phi_2
        pose = _pose_at(s, 0.0, 0.0, e_th)
        d = law1.step(3.0, pose, ref, {}, DT)[0][0, 1] - law0.step(3.0, pose, ref, {}, DT)[0][0, 1]
        assert d == pytest.approx(0.4 * np.sign(e_th), rel=1e-12)
    assert sat(np.array([-5.0, -0.5, 0.0, 0.5, 5.0])).tolist() == [-1.0, -0.5, 0.0, 0.5, 1.0]


def test_reference_to_the_left_turns_left_and_ahead_speeds_up():
    law = make_law('sliding_mode')
    traj = make_trajectory('line')
    ref = Reference.of(traj, 5.0)
    s = ref.sample
    assert law.step(5.0, _pose_at(s, 0.0, 0.1, 0.0), ref, {}, DT)[0][0, 1] > s.omega
    assert law.step(5.0, _pose_at(s, 0.1, 0.0, 0.0), ref, {}, DT)[0][0, 0] > s.v


@pytest.mark.parametrize('name', ['circle', 'figure_eight'])
def test_surfaces_reach_the_boundary_layer_and_stay(name):
    """With the tuning's documented starting gains (the reaching law's structure; the tuned gains
    trade the boundary layer against RMSE and energy)."""
    traj = make_trajectory(name)
    law = make_law('sliding_mode', {'k_0': 3.0, 'q_1': 1.5, 'p_1': 0.05, 'phi_1': 0.05,
                                    'q_2': 1.5, 'p_2': 0.2, 'phi_2': 0.1})
    p = law.params
    pose0 = initial_pose(traj, LoopParams(initial_dx=-0.4, initial_dy=0.4, initial_dtheta=-0.4))
    res = simulate(law, traj, pose0, record='full')
    e = res.errors[0]
    s1, s2 = surfaces(e[:, 0], e[:, 1], e[:, 2], p.k_0)
    assert abs(s1[0]) > p.phi_1 and abs(s2[0]) > p.phi_2
    inside = (np.abs(s1) <= p.phi_1) & (np.abs(s2) <= p.phi_2)
    first = int(np.argmax(inside))
    assert inside[first] and res.t[first] < 10.0
    assert inside[first:].all()
