"""Pure pursuit, and what the geometric laws share: progress, speed, the clock, path end."""
from __future__ import annotations

import numpy as np
import pytest

from pkblc_ros.core.disturbances import Disturbances, make_scenario
from pkblc_ros.core.laws import make_law, Reference
from pkblc_ros.core.metrics import sim_metrics
from pkblc_ros.core.robot import integrate_arc
from pkblc_ros.core.sim import initial_pose, LoopParams, n_steps, simulate
from pkblc_ros.core.trajectories import make_trajectory, window_kernel
from fresh_process import loaded_by_prepare  # noqa: I100 (test-local module)

DT = 0.02
TIMED = ['pure_pursuit', 'adaptive_pure_pursuit', 'stanley']
CLASSIC = [n + '_classic' for n in TIMED]
GEOMETRIC = TIMED + CLASSIC


def _state(law, segment):
    state = law.init_state(len(segment))
    state['segment'] = np.asarray(segment, dtype=np.intp)
    return state


def test_on_a_circle_the_pursuit_arc_is_the_circle():
    """Goal on the circle, robot on it and tangent: kappa = 2 y_l / l^2 = 1 / R."""
    traj = make_trajectory('circle')
    law = make_law('pure_pursuit', {'lookahead': 0.4})
    t = 11.0
    ref = Reference.of(traj, t)
    s = ref.sample
    cmd, _ = law.step(t, np.array([[s.x, s.y, s.theta]]), ref, law.init_state(1), DT)
    assert cmd[0, 0] == pytest.approx(s.v, rel=1e-6)
    assert cmd[0, 1] == pytest.approx(s.v / 2.0, rel=1e-4)


def test_goal_to_the_left_turns_left():
    traj = make_trajectory('line')
    law = make_law('pure_pursuit')
    ref = Reference.of(traj, 5.0)
    s = ref.sample
    c, sn = np.cos(s.theta), np.sin(s.theta)
    right_of_path = np.array([[s.x + 0.2 * sn, s.y - 0.2 * c, s.theta]])
    assert law.step(5.0, right_of_path, ref, law.init_state(1), DT)[0][0, 1] > 0.0
    left_of_path = np.array([[s.x - 0.2 * sn, s.y + 0.2 * c, s.theta]])
    assert law.step(5.0, left_of_path, ref, law.init_state(1), DT)[0][0, 1] < 0.0


@pytest.mark.parametrize('name', CLASSIC)
def test_classic_speed_is_the_reference_speed_at_the_closest_point_not_at_the_clock(name):
    traj = make_trajectory('ellipse')   # speed varies along the ellipse
    law = make_law(name)
    t_robot, t_clock = 5.0, 9.0
    s = traj.sample(np.array([t_robot])).row(0)
    pose = np.array([[s.x, s.y, s.theta]])
    ref = Reference.of(traj, t_clock)
    state = _state(law, [int(np.searchsorted(traj.geometry.t, t_robot))])
    cmd, new = law.step(t_clock, pose, ref, state, DT)
    assert cmd[0, 0] == pytest.approx(s.v, rel=1e-5)
    assert abs(cmd[0, 0] - ref.sample.v) > 1e-3
    assert traj.geometry.t[new['segment'][0]] == pytest.approx(t_robot, abs=0.05)


@pytest.mark.parametrize('name', TIMED)
def test_timed_speed_adds_the_lag_term_to_the_reference_speed_at_the_closest_point(name):
    traj = make_trajectory('ellipse')
    law = make_law(name, {'k_s': 0.5, 'k_i': 0.0})
    t_robot, t_clock = 5.0, 9.0
    s = traj.sample(np.array([t_robot])).row(0)
    ref = Reference.of(traj, t_clock)
    state = _state(law, [int(np.searchsorted(traj.geometry.t, t_robot))])
    cmd, new = law.step(t_clock, np.array([[s.x, s.y, s.theta]]), ref, state, DT)
    geom = traj.geometry
    lag = np.interp(t_clock, geom.t, geom.s) - np.interp(t_robot, geom.t, geom.s)
    assert lag > 0.5
    assert cmd[0, 0] == pytest.approx(s.v + 0.5 * lag, rel=1e-3)
    assert new['integral'][0] == pytest.approx(lag * DT, rel=1e-3)
    # ahead of the clock the robot slows down and waits; it never reverses
    state = _state(law, [int(np.searchsorted(traj.geometry.t, t_clock))])
    s9 = traj.sample(np.array([t_clock])).row(0)
    cmd, _ = law.step(t_robot, np.array([[s9.x, s9.y, s9.theta]]), Reference.of(traj, t_robot),
                      state, DT)
    assert cmd[0, 0] == 0.0


def _run(law, traj, pose, steps):
    state = law.init_state(len(pose))
    segments = []
    for k in range(steps):
        t = k * DT
        cmd, state = law.step(t, pose, Reference.of(traj, t), state, DT)
        segments.append(state['segment'].copy())
        pose = integrate_arc(pose, cmd, DT)
    return pose, np.array(segments)


@pytest.mark.parametrize('name', GEOMETRIC)
def test_progress_stays_on_its_branch_through_the_figure_eight_crossing(name):
    traj = make_trajectory('figure_eight')
    law = make_law(name)
    geom = traj.geometry
    pose0 = initial_pose(traj, LoopParams())
    steps = n_steps(traj, DT)
    _, seg = _run(law, traj, pose0, steps)
    s = geom.s[seg[:, 0]]
    assert np.diff(s).min() > -0.05                  # progress never jumps back
    assert s[-1] > 0.9 * geom.length                 # and goes round the whole eight
    res = simulate(law, traj, pose0)
    assert sim_metrics(res, traj)['cross_track_rmse'][0] < 0.05


def test_first_step_clock_search_picks_the_right_branch_where_global_does_not():
    """The protocol start of the figure-eight is its crossing: the robot is nearer the t = 20 s
    branch, which a global search takes; the default seeds progress at the clock."""
    traj = make_trajectory('figure_eight')
    pose0 = initial_pose(traj, LoopParams())
    ref = Reference.of(traj, 0.0)
    t_of = traj.geometry.t
    clock = make_law('pure_pursuit')
    glob = make_law('pure_pursuit', {'initial_search': 'global'})
    assert t_of[clock.step(0.0, pose0, ref, clock.init_state(1), DT)[1]['segment'][0]] < 1.0
    assert abs(t_of[glob.step(0.0, pose0, ref, glob.init_state(1), DT)[1]['segment'][0]]
               - 20.0) < 1.0


@pytest.mark.parametrize('name', TIMED)
def test_the_timed_laws_keep_to_the_clock_under_slip_where_the_classic_ones_lag(name):
    traj = make_trajectory('circle')
    pose0 = initial_pose(traj, LoopParams(), 2)
    sc = make_scenario('noise_slip')
    rmse = {}
    for law_name in (name, name + '_classic'):
        res = simulate(make_law(law_name), traj, pose0,
                       disturbances=Disturbances(sc, trajectory='circle', trials=[0, 1]))
        rmse[law_name] = sim_metrics(res, traj)['rmse']
    assert (rmse[name + '_classic'] > 0.3).all()     # no clock: the robot falls behind
    assert (rmse[name] < 0.1).all()


@pytest.mark.parametrize('name', TIMED)
def test_the_integrator_removes_the_lag_of_a_constant_speed_loss(name):
    """A constant 20 % speed loss on the line: (1 - s)(v_d + k_s ds) = v_d leaves a steady lag
    ds = v_d s / ((1 - s) k_s) = 0.3 x 0.2 / 0.8 = 7.5 cm without the integrator, none with it."""
    traj = make_trajectory('line')
    sc = make_scenario('noise_slip', {'noise': False, 'slip_low': 0.2, 'slip_high': 0.2,
                                      'slip_jitter': 0.0})
    geom = traj.geometry
    lag = {}
    for k_i in (0.0, 1.0):
        law = make_law(name, {'k_s': 1.0, 'k_i': k_i})
        res = simulate(law, traj, initial_pose(traj, LoopParams()), record='full',
                       disturbances=Disturbances(sc, trajectory='line', trials=[0]))
        end = res.pose[0, -1]
        s_robot = geom.closest(end[None, :2]).s[0]
        lag[k_i] = float(np.interp(res.t[-1], geom.t, geom.s) - s_robot)
    assert lag[0.0] == pytest.approx(0.3 * 0.2 / (0.8 * 1.0), rel=0.02)
    assert abs(lag[1.0]) < 0.005


@pytest.mark.parametrize('name', TIMED)
def test_anti_windup_takes_back_the_increment_the_sent_command_did_not_carry(name):
    traj = make_trajectory('line')
    law = make_law(name, {'k_s': 3.0, 'k_i': 1.0})
    t = 10.0
    s = traj.sample(np.array([t - 2.0])).row(0)    # 2 s behind the clock
    pose = np.array([[s.x, s.y, s.theta]] * 2)
    cmd, state = law.step(t, pose, Reference.of(traj, t), law.init_state(2), DT)
    assert (state['increment'] > 0.0).all() and (cmd[:, 0] > 0.5).all()
    sent = cmd.copy()
    sent[1, 0] = 0.4                             # robot 1 saturated (or rate limited)
    told = law.commanded(state, sent)
    assert told['integral'][0] == state['integral'][0]
    assert told['integral'][1] == state['integral'][1] - state['increment'][1] == 0.0
    assert told['v_meas'].tolist() == [cmd[0, 0], 0.4]


def _classic_oracle(name, params, t, pose, ref, segment):
    """The classic laws from their equations (Coulter 1992; Hoffmann et al. 2007), written out
    again here: one step of one robot."""
    geom = ref.geometry
    if segment < 0:
        segment = int(np.clip(np.searchsorted(geom.t, t, side='right') - 1, 0, len(geom.seg) - 1))
    cl = geom.closest(pose[None, :2], np.array([segment]))
    v = ref.trajectory.speed_and_turn_rate(cl.t)[0][0]
    if name == 'stanley_classic':
        omega_d = ref.trajectory.speed_and_turn_rate(cl.t)[1][0]
        delta = ((cl.heading[0] - pose[2] + np.pi) % (2 * np.pi) - np.pi) + np.arctan(
            params['k_e'] * -cl.cross_track[0] / (params['k_soft'] + abs(v)))
        omega = params['k_ff'] * v * omega_d / max(v, 1e-6) + params['k_delta'] * delta
        return np.array([v, omega]), int(cl.index[0])
    if name == 'pure_pursuit_classic':
        dist = params['lookahead']
    else:
        dist = min(max(params['lookahead_0'] + params['k_v'] * abs(v), params['lookahead_min']),
                   params['lookahead_max'])
    goal = geom.at_arclength(cl.s + dist)[0][0]
    c, sn = np.cos(pose[2]), np.sin(pose[2])
    dx, dy = goal[0] - pose[0], goal[1] - pose[1]
    x_l, y_l = c * dx + sn * dy, c * dy - sn * dx
    kappa = 2.0 * y_l / max(x_l * x_l + y_l * y_l, (0.5 * dist) ** 2)
    return np.array([v, v * kappa]), int(cl.index[0])


@pytest.mark.parametrize('name', CLASSIC)
def test_the_classic_laws_are_todays_laws_with_todays_frozen_gains(name):
    """Step by step along a noise + slip run: the commands of the equations, to rounding."""
    tuned = {'pure_pursuit_classic': {'lookahead': 0.4242640687119285},
             'adaptive_pure_pursuit_classic': {'lookahead_0': 0.3, 'k_v': 0.5,
                                               'lookahead_min': 0.15, 'lookahead_max': 0.5},
             'stanley_classic': {'k_e': 1.0, 'k_soft': 0.11892071150027211, 'k_delta': 0.75,
                                 'k_ff': 1.0}}[name]
    law = make_law(name)
    assert {k: getattr(law.params, k) for k in tuned} == tuned
    traj = make_trajectory('figure_eight')
    sc = make_scenario('noise_slip')
    res = simulate(law, traj, initial_pose(traj, LoopParams()), record='full', steps=400,
                   disturbances=Disturbances(sc, trajectory='figure_eight', trials=[0]))
    segment = -1
    for k in range(0, 400):
        t = float(res.t[k])
        want, segment = _classic_oracle(name, tuned, t, res.pose_meas[0, k],
                                        Reference.of(traj, t), segment)
        np.testing.assert_allclose(res.cmd_raw[0, k], want, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize('name', GEOMETRIC)
def test_near_the_path_end_the_command_stays_bounded(name):
    traj = make_trajectory('sine')
    law = make_law(name)
    geom = traj.geometry
    end = geom.points[-1]
    poses = np.array([[end[0], end[1], geom.seg_heading[-1]],
                      [end[0] - 0.02, end[1] + 0.01, geom.seg_heading[-1] + 0.3]])
    state = _state(law, np.full(2, len(geom.seg) - 1))
    t = traj.t_end
    cmd, new = law.step(t, poses, Reference.of(traj, t), state, DT)
    assert np.isfinite(cmd).all()
    assert (np.abs(cmd[:, 1]) < 10.0).all()
    assert (new['segment'] >= len(geom.seg) - 10).all()


@pytest.mark.parametrize('initial_search', ['clock', 'global'])
def test_prepare_loads_the_compiled_path_queries_before_the_first_step(initial_search):
    """A node calls prepare() when a path is installed: afterwards the path queries a step runs
    (the first step's and the hinted search of the next ones) are compiled for the node's arrays
    (in a fresh process, none is before), whatever the first step's search."""
    if window_kernel.numba is None:
        pytest.skip('numba is not installed')
    before, after = loaded_by_prepare('pure_pursuit', 'pkblc_ros.core.trajectories.window_kernel',
                                      ['window_closest', 'at_arclength'],
                                      {'initial_search': initial_search})
    assert before == [False, False] and after == [True, True]
