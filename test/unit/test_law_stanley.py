"""Stanley adapted to a unicycle: curvature feedforward, heading and cross-track terms, signs."""
from __future__ import annotations

import numpy as np
import pytest

from pkblc_ros.core.laws import make_law, Reference
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.trajectories import make_trajectory

DT = 0.02


def _offset(s, left, dtheta=0.0):
    c, sn = np.cos(s.theta), np.sin(s.theta)
    return np.array([[s.x - left * sn, s.y + left * c, s.theta + dtheta]])


def test_on_the_path_it_turns_at_the_paths_curvature():
    traj = make_trajectory('circle')
    law = make_law('stanley')
    ref = Reference.of(traj, 7.0)
    s = ref.sample
    cmd, _ = law.step(7.0, _offset(s, 0.0), ref, law.init_state(1), DT)
    assert cmd[0, 0] == pytest.approx(s.v, rel=1e-6)
    # polyline heading lags the tangent by half a segment: a few 1e-3 rad times k_delta
    assert cmd[0, 1] == pytest.approx(s.omega, abs=0.02)


def test_stanley_terms_and_signs_on_a_straight_path():
    traj = make_trajectory('line')
    p = {'k_e': 2.0, 'k_soft': 0.2, 'k_delta': 1.5}
    # the classic law softens with this step's speed (the timed one with the speed sent last step)
    law = make_law('stanley_classic', p)
    ref = Reference.of(traj, 10.0)
    s = ref.sample
    for left, dth in ((0.1, 0.0), (-0.1, 0.0), (0.0, 0.2), (0.05, -0.1)):
        cmd, _ = law.step(10.0, _offset(s, left, dth), ref, law.init_state(1), DT)
        expect = 1.5 * (-dth + np.arctan(2.0 * (-left) / (0.2 + s.v)))
        assert cmd[0, 1] == pytest.approx(expect, abs=1e-9)
    # left of the path turns right, right of it turns left
    assert law.step(10.0, _offset(s, 0.1), ref, law.init_state(1), DT)[0][0, 1] < 0.0
    assert law.step(10.0, _offset(s, -0.1), ref, law.init_state(1), DT)[0][0, 1] > 0.0


def test_cross_track_error_decays_from_an_offset():
    traj = make_trajectory('sine')
    law = make_law('stanley')
    pose0 = initial_pose(traj, LoopParams(initial_dx=0.0, initial_dy=0.4, initial_dtheta=0.3))
    res = simulate(law, traj, pose0)
    ct = traj.geometry.distance(res.pose[0, :, :2])
    assert ct[0] > 0.3
    assert ct[len(ct) // 2:].max() < 0.03
