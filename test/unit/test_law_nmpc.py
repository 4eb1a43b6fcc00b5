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


def _lockstep_case():
    """The lock-step test's run: figure-eight, noise and slip, rate limits that act."""
    from pkblc_ros.runconfig import resolve_run
    return resolve_run('nmpc', 'figure_eight', 'noise_slip', seed=3, trial=0,
                       sets={'robot.accel_v': 0.5, 'robot.accel_omega': 1.0})


def test_the_closed_loop_is_continuous_in_its_inputs():
    """A 1e-12 m change of the start moves every command by about as much: no solve stops short
    of its QP's solution (a point that jumps with the last bits of the data, which is what a
    node's odometry and spline reference differ from the core's by)."""
    cfg = _lockstep_case()
    runs = []
    for eps in (0.0, 1e-12):
        pose0 = cfg.initial_pose(1)
        pose0[0, 0] += eps
        runs.append(simulate(cfg.make_law(), cfg.trajectory, pose0,
                             disturbances=cfg.disturbances(), robot=cfg.robot, dt=cfg.loop.dt,
                             steps=150, record='full'))
    assert not np.array_equal(runs[0].cmd, runs[1].cmd)
    assert np.abs(runs[0].cmd - runs[1].cmd).max() < 1e-9


def test_the_command_depends_on_the_call_only_not_on_earlier_solves():
    """The same inputs and state give the same command, bit for bit, whatever the solvers did
    before in this process (another robot, another path), and a fresh law fed the history of a
    run reproduces its commands."""
    robot = RobotParams(accel_v=0.5, accel_omega=1.0)
    traj = make_trajectory('figure_eight')
    pose0 = initial_pose(traj, LoopParams())
    res = simulate(make_law('nmpc', robot=robot), traj, pose0, robot=robot, steps=60,
                   record='full')
    used = make_law('nmpc', robot=robot)
    other = initial_pose(make_trajectory('circle'), LoopParams(initial_dtheta=2.0))
    fresh = make_law('nmpc', robot=robot)
    s_used, s_fresh = used.init_state(1), fresh.init_state(1)
    for k in range(60):
        ref = Reference.of(traj, DT * k)
        meas = res.pose[:, k]
        simulate(used, make_trajectory('circle'), other, robot=robot, steps=2)  # unrelated solves
        a, s_used = used.step(DT * k, meas, ref, s_used, DT)
        b, s_fresh = fresh.step(DT * k, meas, ref, s_fresh, DT)
        assert np.array_equal(a, b) and np.array_equal(a, res.cmd_raw[:, k])
        s_used = used.commanded(s_used, res.cmd[:, k])
        s_fresh = fresh.commanded(s_fresh, res.cmd[:, k])


def test_a_batch_row_is_the_robot_run_alone_bit_for_bit():
    robot = RobotParams(accel_v=1.0, accel_omega=4.0)
    traj = make_trajectory('figure_eight')
    offsets = [LoopParams(), LoopParams(initial_dx=-1.0, initial_dy=0.8, initial_dtheta=2.5),
               LoopParams(initial_dx=0.3, initial_dy=-0.2, initial_dtheta=-0.5)]
    pose0 = np.concatenate([initial_pose(traj, o) for o in offsets])
    batch = simulate(make_law('nmpc', robot=robot), traj, pose0, robot=robot, steps=100)
    for i in (2, 0, 1):
        one = simulate(make_law('nmpc', robot=robot), traj, pose0[i:i + 1], robot=robot,
                       steps=100)
        assert np.array_equal(one.cmd[0], batch.cmd[i])


def test_a_wrapped_heading_gives_the_same_command():
    """Odometry wraps the heading into (-pi, pi], the core's integrator does not: on a circle
    lapped in 8 s (the heading turns past pi at 4 s) both give the same commands."""
    from pkblc_ros.core.robot import integrate_arc
    robot = RobotParams(accel_v=0.5, accel_omega=1.0)
    traj = make_trajectory('circle', {'radius': 1.0, 'period': 8.0, 'duration': 8.0})
    law = make_law('nmpc', robot=robot)
    pose = initial_pose(traj, LoopParams())
    s_a, s_b = law.init_state(1), law.init_state(1)
    wrapped_once = False
    for k in range(300):
        ref = Reference.of(traj, DT * k)
        wrapped = pose.copy()
        wrapped[0, 2] = np.arctan2(np.sin(pose[0, 2]), np.cos(pose[0, 2]))
        wrapped_once |= abs(wrapped[0, 2] - pose[0, 2]) > 1.0
        a, s_a = law.step(DT * k, pose, ref, s_a, DT)
        b, s_b = law.step(DT * k, wrapped, ref, s_b, DT)
        assert np.abs(a - b).max() < 1e-9, k
        s_a, s_b = law.commanded(s_a, a), law.commanded(s_b, a)
        pose = integrate_arc(pose, a, DT)
    assert wrapped_once
