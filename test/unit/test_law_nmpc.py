"""NMPC: the command constraints (box, wheels, rate limits) hold by construction, the timed
reference is tracked as well as P-KBLC tracks it, and a batch row is the robot alone."""
from __future__ import annotations

import functools

import numpy as np
import pytest

from pkblc_ros.core.laws import make_law, Reference
from pkblc_ros.core.laws.nmpc import Nmpc
from pkblc_ros.core.metrics import sim_metrics
from pkblc_ros.core.robot import integrate_arc, RobotParams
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


@functools.lru_cache(maxsize=4)
def _full_nlp_sqp(law, iterations):
    """CasADi's sqpmethod on the full multiple-shooting NLP (states and controls) of ``law``,
    the reference (tq, tu, last) as parameters, the Gauss-Newton Hessian, DAQP on the
    uncondensed QP."""
    import casadi as ca
    p, r = law.params, law.robot
    hz, h = p.horizon, p.interval
    q, u = ca.SX.sym('q', 3, hz + 1), ca.SX.sym('u', 2, hz)
    tq, tu, last = ca.SX.sym('tq', 3, hz + 1), ca.SX.sym('tu', 2, hz), ca.SX.sym('last', 2)
    scale = np.sqrt([p.w_pos, p.w_theta, p.w_v, p.w_omega, p.w_dv, p.w_domega, p.w_terminal])
    res, g, u_last = [], [], last
    for k in range(hz + 1):
        sp, sh = (scale[0], scale[1]) if k < hz else (scale[6], scale[6])
        res += [sp * (q[0, k] - tq[0, k]), sp * (q[1, k] - tq[1, k]),
                sh * (ca.cos(q[2, k]) - ca.cos(tq[2, k])),
                sh * (ca.sin(q[2, k]) - ca.sin(tq[2, k]))]
        if k == hz:
            break
        res += [scale[2] * (u[0, k] - tu[0, k]), scale[3] * (u[1, k] - tu[1, k]),
                scale[4] * (u[0, k] - u_last[0]), scale[5] * (u[1, k] - u_last[1])]
        mid = q[2, k] + 0.5 * h * u[1, k]
        g.append(q[:, k + 1] - ca.vertcat(q[0, k] + h * u[0, k] * ca.cos(mid),
                                          q[1, k] + h * u[0, k] * ca.sin(mid),
                                          q[2, k] + h * u[1, k]))
        u_last = u[:, k]
    half = 0.5 * r.wheel_separation
    g += [ca.vertcat(u[0, k] + half * u[1, k], u[0, k] - half * u[1, k]) for k in range(hz)]
    if law._rate:
        g += [u[:, 0] - last] + [u[:, k] - u[:, k - 1] for k in range(1, hz)]
    z = ca.vertcat(ca.reshape(q, -1, 1), ca.reshape(u, -1, 1))
    par = ca.vertcat(ca.reshape(tq, -1, 1), ca.reshape(tu, -1, 1), last)
    res = ca.vertcat(*res)
    jac = ca.jacobian(res, z)
    lam_f, lam_g = ca.SX.sym('lam_f'), ca.SX.sym('lam_g', law._ng)
    hess = ca.Function('gn', [z, par, lam_f, lam_g], [2 * lam_f * ca.mtimes(jac.T, jac)])
    nlp = {'x': z, 'p': par, 'f': ca.dot(res, res), 'g': ca.vertcat(*g)}
    return ca.nlpsol('nmpc', 'sqpmethod', nlp, {
        'qpsol': 'daqp', 'hess_lag': hess, 'max_iter': iterations, 'tol_pr': 1e-9,
        'tol_du': 1e-9, 'min_step_size': 1e-12, 'print_header': False,
        'print_iteration': False, 'print_status': False, 'print_time': False,
        'error_on_fail': False, 'qpsol_options': {'error_on_fail': False}})


class _CasadiSqp(Nmpc):
    """The reference: the same law with every SQP iterate left to CasADi's own sqpmethod."""

    def _sqp(self, w, lam, iterations, rq, ru, last, lbz, ubz):
        nw = self._nw
        sol = _full_nlp_sqp(self, iterations)(
            x0=w, p=np.concatenate([rq.ravel(), ru.ravel(), last]), lbx=lbz[:nw],
            ubx=ubz[:nw], lbg=lbz[nw:], ubg=ubz[nw:], lam_x0=lam[:nw], lam_g0=lam[nw:])
        return (np.asarray(sol['x']).ravel(),
                np.concatenate([np.asarray(sol['lam_x']).ravel(),
                                np.asarray(sol['lam_g']).ravel()]))


@pytest.mark.parametrize('robot, offset, unique', [
    (RobotParams(), LoopParams(), True),
    (RobotParams(accel_v=1.0, accel_omega=4.0),
     LoopParams(initial_dx=-1.0, initial_dy=0.8, initial_dtheta=2.5), False)])
def test_the_condensed_solve_is_casadis_sqp_on_the_full_nlp(robot, offset, unique):
    """Along the reference's closed loop, from its states, the condensed iteration gives its
    commands and iterates to rounding: the cold start's line search backtracks from the far
    start (a full step there would be 0.1 m/s off), the warm starts' defects are carried, the
    rate limits act. The multipliers agree too where they are unique (with the rate limits a
    chain of rate rows can end on the box, a degenerate active set, and each solver splits the
    multiplier its own way)."""
    traj = make_trajectory('figure_eight')
    ref_law, law = _CasadiSqp(robot=robot), make_law('nmpc', robot=robot)
    state = ref_law.init_state(1)
    pose = initial_pose(traj, offset)
    worst = np.zeros(3)
    for k in range(120):
        ref = Reference.of(traj, DT * k)
        a, s_ref = ref_law.step(DT * k, pose, ref, state, DT)
        b, s_new = law.step(DT * k, pose, ref, state, DT)
        lam = np.concatenate([s_ref['lam_x'], s_ref['lam_g']], axis=1)
        lam_new = np.concatenate([s_new['lam_x'], s_new['lam_g']], axis=1)
        worst = np.maximum(worst, [np.abs(a - b).max(), np.abs(s_ref['w'] - s_new['w']).max(),
                                   np.abs(lam - lam_new).max() / (1.0 + np.abs(lam).max())])
        state = ref_law.commanded(s_ref, a)
        pose = integrate_arc(pose, a, DT)
    assert worst[0] < 1e-9 and worst[1] < 1e-9, worst
    assert worst[2] < 1e-9 or not unique, worst
