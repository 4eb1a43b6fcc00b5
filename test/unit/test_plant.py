"""The v3 plant chain (core.plant): properties from the protocol's order of operations."""
from __future__ import annotations

import numpy as np
import pytest

from pkblc_ros.core.disturbances import Disturbances, make_scenario
from pkblc_ros.core.laws import make_law
from pkblc_ros.core.plant import integrate_increment, PlantBlock, PlantParams, SensorStreams
from pkblc_ros.core.robot import integrate_arc, RobotParams
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.trajectories import make_trajectory
from pkblc_ros.errors import ConfigError

STEPS = 300


def _run(plant, scenario='ideal', law='pkblc', robot=None, trials=(0, 1, 2), traj='figure_eight',
         steps=STEPS, record='full'):
    tr = make_trajectory(traj)
    robot = robot or RobotParams()
    dist = Disturbances(make_scenario(scenario), trajectory=traj, trials=trials, base_seed=4)
    sensors = SensorStreams(plant or PlantParams(), trajectory=traj, trials=trials, base_seed=4)
    return simulate(make_law(law, robot=robot), tr, initial_pose(tr, LoopParams(), len(trials)),
                    disturbances=dist, robot=robot, steps=steps, record=record, plant=plant,
                    sensors=sensors)


def test_every_key_off_is_the_v2_loop():
    assert not PlantParams().active
    for key, value in (('sensing_delay', 0.02), ('actuation_delay', 0.02), ('lag_tau', 0.1),
                       ('odometry', 'encoders'), ('radius_error', 0.01),
                       ('separation_error', 0.01), ('predictor', 'model')):
        assert PlantParams(**{key: value}).active


@pytest.mark.parametrize('scenario', ['noise', 'noise_slip'])
def test_v3_chain_with_zero_delays_equals_v2_bit_for_bit(scenario):
    """The v3 loop (forced on by a predictor over a zero delay) reproduces the v2 loop exactly."""
    robot = RobotParams(accel_v=1.0, accel_omega=4.0)
    v2 = _run(None, scenario, robot=robot)
    v3 = _run(PlantParams(predictor='model'), scenario, robot=robot)
    for name in ('pose', 'cmd', 'saturated', 'final_pose', 'pose_meas', 'cmd_raw'):
        assert np.array_equal(getattr(v2, name), getattr(v3, name)), name


@pytest.mark.parametrize('d', [1, 3])
def test_actuation_delay_shifts_executed_commands_by_exactly_d_steps(d):
    res = _run(PlantParams(actuation_delay=0.02 * d), 'noise')
    assert np.array_equal(res.cmd_exec[:, d:], res.cmd[:, :-d])
    assert np.all(res.cmd_exec[:, :d] == 0.0)


def test_sensing_delay_shows_the_law_the_measurement_of_d_steps_ago():
    res = _run(PlantParams(sensing_delay=0.06))            # d_s = 3, no noise
    assert np.all(np.isnan(res.pose_meas[:, :3]))
    assert np.all(res.cmd[:, :3] == 0.0)
    assert np.array_equal(res.pose_meas[:, 3:], res.pose[:, :-3])


def test_rate_limit_never_exceeds_its_bound():
    robot = RobotParams(accel_v=0.5, accel_omega=2.0)
    res = _run(PlantParams(actuation_delay=0.04, lag_tau=0.05), 'noise', law='sliding_mode',
               robot=robot)
    cmd = np.concatenate([np.zeros((res.n, 1, 2)), res.cmd], axis=1)
    step = np.abs(np.diff(cmd, axis=1))
    assert np.all(step[:, :, 0] <= 0.5 * 0.02 * (1 + 1e-12))
    assert np.all(step[:, :, 1] <= 2.0 * 0.02 * (1 + 1e-12))
    assert step[:, :, 1].max() == pytest.approx(2.0 * 0.02)    # the limit does act


def test_lag_with_tau_to_zero_tends_to_no_lag():
    base = PlantParams(radius_error=0.003)                   # the wheel path in both
    ref = _run(base, 'noise')
    gaps = []
    for tau in (1e-2, 1e-3, 1e-4):
        res = _run(base.replace(lag_tau=tau), 'noise')
        gaps.append(np.abs(res.pose - ref.pose).max())
    assert gaps[0] > gaps[1] > gaps[2] and gaps[2] < 1e-12
    lagged = _run(base.replace(lag_tau=0.2), 'noise')
    assert np.abs(lagged.pose - ref.pose).max() > 1e-2


def test_lag_is_a_first_order_response_of_each_wheel():
    res = _run(PlantParams(lag_tau=0.1, radius_error=1e-12), steps=60, trials=(0,))
    a = np.exp(-0.02 / 0.1)
    robot = RobotParams()
    phi = np.zeros(2)
    for k in range(60):
        v, w = res.cmd[0, k]
        target = np.array([(2 * v - 0.3 * w) / 0.1, (2 * v + 0.3 * w) / 0.1])
        phi = a * phi + (1 - a) * target
        r_r, r_l = robot.wheel_radius * (1 + 1e-12), robot.wheel_radius * (1 - 1e-12)  # true radii
        twist = np.array([(r_r * phi[1] + r_l * phi[0]) / 2, (r_r * phi[1] - r_l * phi[0]) / 0.3])
        np.testing.assert_allclose(res.cmd_exec[0, k], twist, rtol=1e-9, atol=1e-12)


def test_true_geometry_changes_the_ground_motion():
    res = _run(PlantParams(separation_error=0.1), steps=100, trials=(0,))
    nominal = res.cmd_exec[0, 10:]
    np.testing.assert_allclose(nominal[:, 1], res.cmd[0, 10:, 1] / 1.1, rtol=1e-12)
    np.testing.assert_allclose(nominal[:, 0], res.cmd[0, 10:, 0], rtol=1e-12)


def test_encoders_with_exact_geometry_and_infinite_resolution_equal_the_true_pose():
    res = _run(PlantParams(odometry='encoders', encoder_ticks=0, lag_tau=0.05), 'noise')
    np.testing.assert_allclose(res.pose_meas, res.pose, atol=1e-12)
    ticks = _run(PlantParams(odometry='encoders', encoder_ticks=4096, lag_tau=0.05), 'noise')
    gap = np.abs(ticks.pose_meas[:, :, :2] - ticks.pose[:, :, :2]).max()
    assert 1e-6 < gap < 5e-3                                  # quantisation, bounded


def test_with_slip_encoders_see_the_wheel_not_the_ground():
    res = _run(PlantParams(odometry='encoders', encoder_ticks=0), 'noise_slip')
    # the encoders integrate the wheel's (commanded) twist ...
    odo = res.pose[:, 0]
    for k in range(STEPS - 1):
        odo = integrate_arc(odo, res.cmd[:, k], 0.02)
        np.testing.assert_allclose(res.pose_meas[:, k + 1], odo, atol=1e-9)
    # ... while the ground moved less (the executed twist is the slipped one)
    ground, wheel = np.abs(res.cmd_exec[:, 50:, 0]), np.abs(res.cmd[:, 50:, 0])
    assert np.all(ground <= wheel) and ground.sum() < 0.97 * wheel.sum()
    assert np.abs(res.pose_meas[:, -1, :2] - res.pose[:, -1, :2]).max() > 0.05


def test_predictor_sees_the_pose_the_command_lands_on():
    """No noise, no lag: the predicted pose is the true pose at k + d_a, exactly."""
    res = _run(PlantParams(sensing_delay=0.04, actuation_delay=0.06, predictor='model'))
    assert np.array_equal(res.pose_meas[:, 2:STEPS - 3], res.pose[:, 5:])


def test_predictor_reduces_the_error_of_a_long_delay():
    plain = PlantParams(sensing_delay=0.1, actuation_delay=0.1)
    off = _run(plain, 'noise', law='lqr', steps=1000)
    on = _run(plain.replace(predictor='model'), 'noise', law='lqr', steps=1000)
    assert on.position_error()[:, 500:].mean() < 0.8 * off.position_error()[:, 500:].mean()


def test_batch_equals_single_runs_with_the_whole_chain():
    plant = PlantParams(sensing_delay=0.04, actuation_delay=0.02, lag_tau=0.08,
                        odometry='encoders', radius_error=0.002, separation_error=0.01,
                        estimator='ekf')
    robot = RobotParams(accel_v=1.0, accel_omega=4.0)
    batch = _run(plant, 'noise_slip', robot=robot, trials=(0, 1, 2), record='metrics')
    for i, j in enumerate((0, 1, 2)):
        one = _run(plant, 'noise_slip', robot=robot, trials=(j,), record='metrics')
        assert np.array_equal(batch.pose[i], one.pose[0])
        assert np.array_equal(batch.cmd[i], one.cmd[0])


@pytest.mark.parametrize('law', ['lqr', 'pkblc', 'pure_pursuit'])
def test_blocks_of_different_delays_and_predictors_equal_each_block_alone(law):
    """One batch whose rows have different loop delays, with and without the predictor (the
    sweep's case: every predictor window at once), gives every block's rows bit for bit as that
    block run alone. LQR is called once per delay group, P-KBLC and pure pursuit once per step
    for every group (``row_times``)."""
    plants = [PlantParams(sensing_delay=0.06, actuation_delay=0.02, predictor='model'),
              PlantParams(sensing_delay=0.02),
              PlantParams(sensing_delay=0.2, actuation_delay=0.1, predictor='model'),
              PlantParams(actuation_delay=0.04, predictor='model'),
              PlantParams(sensing_delay=0.06, actuation_delay=0.02)]
    tr = make_trajectory('figure_eight')
    robot = RobotParams(accel_v=1.0, accel_omega=4.0)
    trials = (0, 1)
    blocks = [PlantBlock(slice(2 * i, 2 * i + 2), p, robot) for i, p in enumerate(plants)]
    n = 2 * len(plants)
    dist = Disturbances(make_scenario('noise'), trajectory='figure_eight', trials=trials * 5,
                        base_seed=4)
    batch = simulate(make_law(law, robot=robot), tr, initial_pose(tr, LoopParams(), n),
                     disturbances=dist, robot=robot, steps=STEPS, record='full', plant=blocks)
    for i, p in enumerate(plants):
        one = _run(p, 'noise', law=law, robot=robot, trials=trials)
        rows = slice(2 * i, 2 * i + 2)
        assert np.array_equal(batch.pose[rows], one.pose)
        assert np.array_equal(batch.cmd[rows], one.cmd)
        assert np.array_equal(batch.pose_meas[rows], one.pose_meas, equal_nan=True)


def test_sensor_streams_are_per_trial_and_seeded():
    plant = PlantParams()
    a = SensorStreams(plant, trajectory='circle', trials=[0, 1, 2], base_seed=5)
    b = SensorStreams(plant, trajectory='circle', trials=[2], base_seed=5)
    w = np.zeros(3)
    assert a.gyro(0, w)[2] == b.gyro(0, w[:1])[0]
    assert a.fix(3, np.zeros((3, 3)))[2].tolist() == b.fix(3, np.zeros((1, 3)))[0].tolist()
    assert a.bias[0] != a.bias[1]


def test_integrate_increment_is_the_arc_of_the_twist():
    pose = np.array([[0.3, -0.2, 1.0], [0.0, 0.0, -2.0]])
    cmd = np.array([[0.5, 1.2], [0.3, 0.0]])
    got = integrate_increment(pose, cmd[:, 0] * 0.02, cmd[:, 1] * 0.02)
    np.testing.assert_allclose(got, integrate_arc(pose, cmd, 0.02), atol=1e-15)


def test_bad_plant_keys():
    with pytest.raises(ConfigError, match='plant.odometry'):
        PlantParams(odometry='gps')
    with pytest.raises(ConfigError, match='needs plant.odometry encoders'):
        PlantParams(estimator='ekf')
    with pytest.raises(ConfigError, match='plant.sensing_delay with value -0.1'):
        PlantParams(sensing_delay=-0.1)
