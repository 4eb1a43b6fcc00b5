"""Pure pursuit, and what the geometric laws share: progress, speed, timing term, path end."""
from __future__ import annotations

import numpy as np
import pytest

from pkblc_ros.core.disturbances import Disturbances, make_scenario
from pkblc_ros.core.laws import make_law, Reference
from pkblc_ros.core.metrics import sim_metrics
from pkblc_ros.core.robot import integrate_arc
from pkblc_ros.core.sim import initial_pose, LoopParams, n_steps, simulate
from pkblc_ros.core.trajectories import make_trajectory

DT = 0.02
GEOMETRIC = ['pure_pursuit', 'adaptive_pure_pursuit', 'stanley']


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


@pytest.mark.parametrize('name', GEOMETRIC)
def test_speed_is_the_reference_speed_at_the_closest_point_not_at_the_clock(name):
    traj = make_trajectory('ellipse')   # speed varies along the ellipse
    law = make_law(name)
    t_robot, t_clock = 5.0, 9.0
    s = traj.sample(np.array([t_robot])).row(0)
    pose = np.array([[s.x, s.y, s.theta]])
    ref = Reference.of(traj, t_clock)
    state = {'segment': np.array([int(np.searchsorted(traj.geometry.t, t_robot))])}
    cmd, new = law.step(t_clock, pose, ref, state, DT)
    assert cmd[0, 0] == pytest.approx(s.v, rel=1e-5)
    assert abs(cmd[0, 0] - ref.sample.v) > 1e-3
    assert traj.geometry.t[new['segment'][0]] == pytest.approx(t_robot, abs=0.05)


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


@pytest.mark.parametrize('name', GEOMETRIC)
def test_timing_term_keeps_the_geometric_laws_on_the_clock_under_slip(name):
    traj = make_trajectory('circle')
    pose0 = initial_pose(traj, LoopParams(), 2)
    sc = make_scenario('noise_slip')
    rmse = {}
    for k_s in (0.0, 1.0):
        law = make_law(name, {'k_s': k_s})
        res = simulate(law, traj, pose0,
                       disturbances=Disturbances(sc, trajectory='circle', trials=[0, 1]))
        rmse[k_s] = sim_metrics(res, traj)['rmse']
    assert (rmse[0.0] > 0.3).all()        # the classic law lags the clock under slip
    assert (rmse[1.0] < 0.1).all()


@pytest.mark.parametrize('name', GEOMETRIC)
def test_near_the_path_end_the_command_stays_bounded(name):
    traj = make_trajectory('sine')
    law = make_law(name)
    geom = traj.geometry
    end = geom.points[-1]
    poses = np.array([[end[0], end[1], geom.seg_heading[-1]],
                      [end[0] - 0.02, end[1] + 0.01, geom.seg_heading[-1] + 0.3]])
    state = {'segment': np.full(2, len(geom.seg) - 1)}
    t = traj.t_end
    cmd, new = law.step(t, poses, Reference.of(traj, t), state, DT)
    assert np.isfinite(cmd).all()
    assert (np.abs(cmd[:, 1]) < 10.0).all()
    assert (new['segment'] >= len(geom.seg) - 10).all()
