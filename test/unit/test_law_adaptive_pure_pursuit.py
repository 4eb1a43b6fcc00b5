"""Adaptive pure pursuit: the speed-scheduled lookahead and its reduction to pure pursuit."""
from __future__ import annotations

import numpy as np
import pytest

from pkblc_ros.core.laws import make_law
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.trajectories import make_trajectory
from pkblc_ros.errors import ConfigError


def test_lookahead_is_clipped_affine_in_speed():
    law = make_law('adaptive_pure_pursuit', {'lookahead_0': 0.1, 'k_v': 0.8,
                                             'lookahead_min': 0.2, 'lookahead_max': 0.6})
    v = np.array([0.0, 0.2, 0.3, -0.3, 1.0])
    assert law.lookahead_distance(v) == pytest.approx([0.2, 0.26, 0.34, 0.34, 0.6], rel=1e-12)


def test_a_constant_lookahead_reduces_to_pure_pursuit_bit_for_bit():
    traj = make_trajectory('figure_eight')
    pose0 = initial_pose(traj, LoopParams(), 2) + np.array([[0.0, 0.0, 0.0], [0.1, -0.2, 0.3]])
    clock = {'k_s': 2.0, 'k_i': 0.5}
    app = make_law('adaptive_pure_pursuit', {'lookahead_0': 0.35, 'k_v': 0.0,
                                             'lookahead_min': 0.1, 'lookahead_max': 1.0, **clock})
    pp = make_law('pure_pursuit', {'lookahead': 0.35, **clock})
    a = simulate(app, traj, pose0, steps=300, record='full')
    b = simulate(pp, traj, pose0, steps=300, record='full')
    assert np.array_equal(a.cmd_raw, b.cmd_raw)


def test_faster_reference_looks_further_ahead_and_turns_less_sharply():
    """Same geometry, double the speed: the lookahead grows, so the curvature towards an offset
    path is gentler (the classic law schedules on this step's speed, the timed one on the speed
    it sent last step)."""
    slow = make_trajectory('line', {'speed': 0.2})
    fast = make_trajectory('line', {'speed': 0.8, 'duration': 7.5})
    for name, steps in (('adaptive_pure_pursuit_classic', 1), ('adaptive_pure_pursuit', 2)):
        law = make_law(name)
        kappa = []
        for traj in (slow, fast):
            pose = initial_pose(traj, LoopParams(initial_dx=0.0, initial_dy=0.2,
                                                 initial_dtheta=0.0))
            res = simulate(law, traj, pose, steps=steps, record='full')
            kappa.append(abs(res.cmd_raw[0, -1, 1] / res.cmd_raw[0, -1, 0]))
        assert kappa[1] < 0.7 * kappa[0], name


def test_inverted_lookahead_bounds_are_a_config_error():
    with pytest.raises(ConfigError, match='adaptive_pure_pursuit.lookahead_min with value 2.0'):
        make_law('adaptive_pure_pursuit', {'lookahead_min': 2.0, 'lookahead_max': 1.0})
