"""NMPC: the command constraints (box, wheels, rate limits) hold by construction, the timed
reference is tracked as well as P-KBLC tracks it, and a batch row is the robot alone."""
from __future__ import annotations

import numpy as np
import pytest

from pkblc_ros.core.laws import make_law, Reference
from pkblc_ros.core.metrics import sim_metrics
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.trajectories import make_trajectory

DT = 0.02


def _limits_hold(cmd, robot, prev):
    v, w = cmd[:, 0], cmd[:, 1]
    rim = robot.wheel_speed_max * robot.wheel_radius
    ok = (np.abs(v) <= robot.v_max) & (np.abs(w) <= robot.omega_max)
    ok &= np.abs(v) + 0.5 * robot.wheel_separation * np.abs(w) <= rim * (1 + 1e-12)
    if robot.accel_v > 0.0:
        ok &= np.abs(v - prev[:, 0]) <= robot.accel_v * DT * (1 + 1e-9)
    if robot.accel_omega > 0.0:
        ok &= np.abs(w - prev[:, 1]) <= robot.accel_omega * DT * (1 + 1e-9)
    return ok


def test_far_starts_with_rate_limits_never_leave_the_constraint_set():
    """Large errors push every limit: the law's own output satisfies them (the robot's
    saturation and rate limit never have anything to do)."""
    robot = RobotParams(accel_v=1.0, accel_omega=4.0, v_max=0.6)
    traj = make_trajectory('figure_eight', {'duration': 6.0})
    offsets = [LoopParams(initial_dx=-1.0, initial_dy=0.8, initial_dtheta=2.5),
               LoopParams(initial_dx=0.8, initial_dy=-0.6, initial_dtheta=-1.5)]
    pose0 = np.concatenate([initial_pose(traj, o) for o in offsets])
    law = make_law('nmpc', robot=robot)
    res = simulate(law, traj, pose0, record='full', robot=robot)
    raw = res.cmd_raw
    prev = np.concatenate([np.zeros((2, 1, 2)), raw[:, :-1]], axis=1)
    for i in range(2):
        assert _limits_hold(raw[i], robot, prev[i]).all()
    assert np.array_equal(res.cmd, raw)                     # nothing clipped or rate limited
    assert np.abs(raw[:, :, 0]).max() == pytest.approx(0.6)  # and the limits were reached


def test_zero_error_on_a_straight_line_commands_the_feedforward_to_solver_accuracy():
    """On the line, moving at the reference speed (the last command sent was the feedforward),
    the optimum is the feedforward (from rest the smoothness term would slow the first step)."""
    traj = make_trajectory('line')
    law = make_law('nmpc')
    ref = Reference.of(traj, 5.0)
    s = ref.sample
    state = law.init_state(1)
    state['last'][0] = [s.v, s.omega]
    cmd, _ = law.step(5.0, np.array([[s.x, s.y, s.theta]]), ref, state, DT)
    assert cmd[0] == pytest.approx([s.v, s.omega], abs=1e-6)


@pytest.mark.parametrize('name', ['circle', 'line'])
def test_tracks_within_20_percent_of_pkblc_on_the_ideal_run(name):
    """The acceptance bound on two of the five trajectories (the study checks all five)."""
    traj = make_trajectory(name, {'duration': 15.0})
    pose0 = initial_pose(traj, LoopParams())
    law = make_law('nmpc')
    res = simulate(law, traj, pose0, record='full')
    nmpc = sim_metrics(res, traj)['rmse'][0]
    pkblc = sim_metrics(simulate(make_law('pkblc'), traj, pose0), traj)['rmse'][0]
    assert nmpc <= 1.2 * pkblc
    assert not res.saturated.any()
