from __future__ import annotations

import numpy as np
import pytest

from pkblc_ros.core.disturbances import Disturbances, make_scenario
from pkblc_ros.core.laws import make_law, Reference
from pkblc_ros.core.robot import integrate_arc, RobotParams, saturate
from pkblc_ros.core.sim import initial_pose, LoopParams, n_steps, simulate
from pkblc_ros.core.trajectories import make_trajectory
from pkblc_ros.errors import ShapeError


def test_initial_pose_is_the_protocol_offset_in_the_reference_frame():
    traj = make_trajectory('line')      # heading pi/6 at the origin
    pose = initial_pose(traj, LoopParams(), 2)
    c, s = np.cos(np.pi / 6), np.sin(np.pi / 6)
    expect = [-0.10 * c - 0.15 * s, -0.10 * s + 0.15 * c, np.pi / 6 + 0.15]
    np.testing.assert_allclose(pose, [expect, expect], atol=1e-15)


def test_step_count_and_times_are_computed_not_accumulated():
    traj = make_trajectory('figure_eight')
    res = simulate(make_law('pkblc'), traj, initial_pose(traj, LoopParams()), steps=None)
    assert n_steps(traj, 0.02) == 2000 == len(res.t)
    assert np.array_equal(res.t, np.arange(2000) * 0.02)


def test_one_step_follows_the_protocols_order_of_operations():
    traj = make_trajectory('circle')
    robot = RobotParams()
    law = make_law('pkblc')
    sc = make_scenario('noise_slip')
    pose0 = initial_pose(traj, LoopParams())
    res = simulate(law, traj, pose0, robot=robot, dt=0.02, steps=2, record='full',
                   disturbances=Disturbances(sc, trajectory='circle', trials=[5], base_seed=3))
    d = Disturbances(sc, trajectory='circle', trials=[5], base_seed=3)
    meas = d.measure(0, pose0)
    raw, _ = law.step(0.0, meas, Reference.of(traj, 0.0), {}, 0.02)
    cmd, _ = saturate(raw, robot)
    pose1 = integrate_arc(pose0, d.actuate(0, cmd), 0.02)
    assert np.array_equal(res.pose[:, 0], pose0)
    assert np.array_equal(res.pose_meas[:, 0], meas)
    assert np.array_equal(res.cmd_raw[:, 0], raw)
    assert np.array_equal(res.cmd[:, 0], cmd)
    assert np.array_equal(res.pose[:, 1], pose1)


@pytest.mark.parametrize('scenario', ['ideal', 'noise_slip'])
def test_a_batch_of_n_robots_equals_n_single_runs_bit_for_bit(scenario):
    traj = make_trajectory('sine')
    law = make_law('pkblc')
    sc = make_scenario(scenario)
    pose0 = initial_pose(traj, LoopParams(), 4) + np.linspace(0.0, 0.3, 4)[:, None]
    batch = simulate(law, traj, pose0, record='full',
                     disturbances=Disturbances(sc, trajectory='sine', trials=range(4)))
    for i in range(4):
        one = simulate(law, traj, pose0[i:i + 1], record='full',
                       disturbances=Disturbances(sc, trajectory='sine', trials=[i]))
        for name in ('pose', 'pose_meas', 'cmd', 'cmd_raw', 'saturated', 'errors', 'final_pose'):
            assert np.array_equal(getattr(batch.robot(i), name), getattr(one, name)), name
        assert np.array_equal(batch.robot(i).V, one.V, equal_nan=True)


def test_record_modes_agree_on_what_they_share():
    traj = make_trajectory('ellipse')
    law = make_law('pkblc')
    pose0 = initial_pose(traj, LoopParams(), 2)
    kw = dict(steps=300)
    full = simulate(law, traj, pose0, record='full', **kw)
    lean = simulate(law, traj, pose0, record='metrics', **kw)
    bare = simulate(law, traj, pose0, record='none', **kw)
    assert np.array_equal(full.pose, lean.pose) and np.array_equal(full.cmd, lean.cmd)
    assert lean.pose_meas is None and bare.pose is None
    assert np.array_equal(full.final_pose, bare.final_pose)


def test_simulate_rejects_wrong_shapes():
    traj = make_trajectory('line')
    with pytest.raises(ShapeError, match=r'pose0 must have shape \(N, 3\)'):
        simulate(make_law('pkblc'), traj, np.zeros((2, 2)))
    d = Disturbances(make_scenario('noise'), trajectory='line', trials=[0, 1, 2])
    with pytest.raises(ShapeError, match='disturbances are for 3 robots, pose0 has 2'):
        simulate(make_law('pkblc'), traj, np.zeros((2, 3)), disturbances=d)
