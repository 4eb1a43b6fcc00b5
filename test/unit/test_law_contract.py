"""The one law contract (docs/design.md), checked for every registered law."""
from __future__ import annotations

import copy

import numpy as np
import pytest
from hypothesis import given, HealthCheck, settings
from hypothesis import strategies as st

from pkblc_ros.core.disturbances import Disturbances, make_scenario
from pkblc_ros.core.laws import LAW_NAMES, law_class, make_law, Reference
from pkblc_ros.core.metrics import sim_metrics
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.trajectories import make_trajectory, TimedPath, TRAJECTORIES
from pkblc_ros.errors import ConfigError

TRAJ = sorted(TRAJECTORIES)
MODEL_BASED = [n for n in LAW_NAMES if law_class(n).model_based]
# The sampling and solver laws cost a thousand times more per robot-step than the others: their
# band and timed-path tests run the first 8 s of each trajectory (inside by 4 s and staying),
# MPPI with 100 samples, NMPC with 10 shooting intervals of 0.1 s (the same 1 s horizon): the
# structure, not the sample count or the grid, is under test.
COSTLY = {'mppi': ({'samples': 100}, 8.0), 'nmpc': ({'horizon': 10, 'interval': 0.1}, 8.0)}
WITH_FF = [n for n in LAW_NAMES if law_class(n).has_feedforward]


def test_registry_knows_the_papers_eight_laws_and_the_classic_geometric_ones():
    assert LAW_NAMES[:8] == ('pkblc', 'lqr', 'sliding_mode', 'pid', 'pure_pursuit',
                             'adaptive_pure_pursuit', 'stanley', 'mpc_grid')
    assert {'pure_pursuit_classic', 'adaptive_pure_pursuit_classic',
            'stanley_classic'} <= set(LAW_NAMES)
    assert {'pkblc', 'lqr', 'sliding_mode', 'pure_pursuit', 'adaptive_pure_pursuit',
            'stanley'} <= set(MODEL_BASED)
    assert not {n for n in LAW_NAMES if n.endswith('_classic')} & set(MODEL_BASED)


def test_unknown_law_is_a_config_error_listing_the_valid_ones():
    with pytest.raises(ConfigError, match="unknown law 'pkbl'; valid laws: pkblc, lqr"):
        make_law('pkbl')


@pytest.mark.parametrize('name', LAW_NAMES)
def test_every_law_documents_every_gain(name):
    cls = law_class(name)
    assert cls.name == name
    assert cls.__module__ and (cls.__doc__ or '') and (
        __import__(cls.__module__, fromlist=['x']).__doc__ or '').strip()
    for f in cls.Params.fields():
        assert f.description, f'{name}.{f.name} has no description'


@pytest.mark.parametrize('name', LAW_NAMES)
def test_unknown_gain_and_bad_value_are_config_errors(name):
    cls = law_class(name)
    with pytest.raises(ConfigError, match=rf'unknown parameter {cls.Params.PREFIX}\.no_such_gain'):
        make_law(name, {'no_such_gain': 1.0})
    numeric = [f for f in cls.Params.fields() if f.kind is float]
    assert numeric, f'{name} has no numeric gain'
    with pytest.raises(ConfigError, match=rf'{cls.Params.PREFIX}\.{numeric[0].name} .* finite'):
        make_law(name, {numeric[0].name: float('nan')})


@pytest.mark.parametrize('name', LAW_NAMES)
def test_a_batch_of_n_equals_n_single_calls_bit_for_bit(name):
    traj = make_trajectory('figure_eight')
    law = make_law(name)
    sc = make_scenario('noise_slip')
    n = 4
    pose0 = initial_pose(traj, LoopParams(), n) + np.array(
        [[0.0, 0.0, 0.0], [0.2, -0.1, 0.3], [-0.3, 0.2, -0.4], [0.1, 0.3, 0.2]])
    steps = 250
    batch = simulate(law, traj, pose0, record='full', steps=steps,
                     disturbances=Disturbances(sc, trajectory='figure_eight', trials=range(n)))
    for i in range(n):
        one = simulate(law, traj, pose0[i:i + 1], record='full', steps=steps,
                       disturbances=Disturbances(sc, trajectory='figure_eight', trials=[i]))
        assert np.array_equal(batch.robot(i).cmd_raw, one.cmd_raw), f'robot {i}'
        assert np.array_equal(batch.robot(i).pose, one.pose), f'robot {i}'


ROW_TIMES = [n for n in LAW_NAMES if law_class(n).row_times]


def test_the_cheap_laws_take_one_time_per_row():
    assert {'pkblc', 'pkblc_i', 'sliding_mode', 'pid', 'pure_pursuit', 'stanley',
            'adaptive_pure_pursuit', 'pure_pursuit_classic'} <= set(ROW_TIMES)


@pytest.mark.parametrize('name', ROW_TIMES)
def test_a_step_with_one_time_per_row_equals_each_row_at_its_time(name):
    """``row_times``: row i of one call at times t (N,) is the call of robot i alone at t_i,
    bit for bit, over several steps (the state carried), the first step included."""
    traj = make_trajectory('figure_eight')
    law = make_law(name)
    times = np.array([0.0, 3.1, 11.7, 26.04, 38.5])
    n = times.size
    rng = np.random.default_rng(7)
    ref0 = traj.sample(times)
    pose = np.column_stack([ref0.x, ref0.y, ref0.theta]) + rng.normal(0.0, 0.1, (n, 3))
    state = law.init_state(n)
    singles = [law.init_state(1) for _ in range(n)]
    for step in range(4):
        t = times + 0.02 * step
        sample = traj.sample(t)
        cmd, state = law.step(t, pose, Reference(t=t, sample=sample, trajectory=traj), state,
                              0.02)
        state = law.commanded(state, cmd)
        for i in range(n):
            one, singles[i] = law.step(float(t[i]), pose[i:i + 1], Reference.of(traj, t[i]),
                                       singles[i], 0.02)
            singles[i] = law.commanded(singles[i], one)
            assert np.array_equal(cmd[i], one[0]), f'{name}, row {i}, step {step}'
        pose = pose + 0.02 * rng.normal(0.0, 0.2, (n, 3))


@pytest.mark.parametrize('name', WITH_FF)
@pytest.mark.parametrize('traj_name', TRAJ)
def test_zero_error_gives_exactly_the_feedforward_command(name, traj_name):
    traj = make_trajectory(traj_name)
    law = make_law(name)
    for t in np.linspace(0.0, traj.t_end * 0.9, 5):
        ref = Reference.of(traj, t)
        s = ref.sample
        cmd, _ = law.step(float(t), np.array([[s.x, s.y, s.theta]]), ref, law.init_state(1),
                          0.02)
        assert cmd[0, 0] == s.v and cmd[0, 1] == s.omega, (t, cmd, s.v, s.omega)


@pytest.mark.parametrize('name', MODEL_BASED)
@pytest.mark.parametrize('traj_name', TRAJ)
def test_model_based_laws_converge_into_the_band_from_a_grid_of_initial_errors(name, traj_name):
    gains, duration = COSTLY.get(name, ({}, None))
    traj = make_trajectory(traj_name, None if duration is None else {'duration': duration})
    grid = [(dx, dy, dth) for dx in (-0.5, 0.0, 0.5) for dy in (-0.5, 0.5)
            for dth in (-0.5, 0.5)]
    offsets = [LoopParams(initial_dx=dx, initial_dy=dy, initial_dtheta=dth)
               for dx, dy, dth in grid]
    pose0 = np.concatenate([initial_pose(traj, off) for off in offsets])
    res = simulate(make_law(name, gains), traj, pose0, record='metrics')
    m = sim_metrics(res, traj)
    settle = m['settling_time']
    bad = [(grid[i], settle[i]) for i in range(len(grid))
           if not np.isfinite(settle[i]) or settle[i] > 0.5 * traj.span]
    assert bad == [], f'{name} on {traj_name}: not inside 0.05 m (and staying) by half time'


def _pose_strategy():
    coord = st.floats(-50.0, 50.0, allow_nan=False)
    return st.tuples(coord, coord, st.floats(-20.0, 20.0, allow_nan=False))


@pytest.mark.parametrize('name', [n for n in LAW_NAMES if n not in COSTLY])
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(poses=st.lists(_pose_strategy(), min_size=1, max_size=3),
       traj_name=st.sampled_from(TRAJ), frac=st.floats(0.0, 1.2), steps=st.integers(1, 3))
def test_outputs_are_finite_for_any_finite_input_and_inputs_are_not_mutated(
        name, poses, traj_name, frac, steps):
    traj = make_trajectory(traj_name)
    law = make_law(name)
    pose = np.array(poses, dtype=float)
    state = law.init_state(len(pose))
    for j in range(steps):
        t = float(frac * traj.t_end + 0.02 * j)
        ref = Reference.of(traj, t)
        pose_before, state_before = pose.copy(), copy.deepcopy(state)
        sample_before = copy.deepcopy(ref.sample)
        cmd, new_state = law.step(t, pose, ref, state, 0.02)
        assert cmd.shape == (len(pose), 2)
        assert np.isfinite(cmd).all(), (t, pose, cmd)
        assert np.array_equal(pose, pose_before)
        assert ref.sample == sample_before
        assert state.keys() == state_before.keys()
        for k in state:
            assert np.array_equal(state[k], state_before[k], equal_nan=True), k
        for k, v in new_state.items():
            assert np.shape(v)[:1] == (len(pose),), f'state {k} is not batch-first'
        state = new_state


@pytest.mark.parametrize('name', sorted(COSTLY))
@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(poses=st.lists(_pose_strategy(), min_size=1, max_size=3),
       traj_name=st.sampled_from(TRAJ), frac=st.floats(0.0, 1.2), steps=st.integers(1, 3))
def test_costly_laws_outputs_are_finite_for_any_finite_input(
        name, poses, traj_name, frac, steps):
    """The same property with fewer examples (each a cold solve or a full sample batch)."""
    test_outputs_are_finite_for_any_finite_input_and_inputs_are_not_mutated.hypothesis.inner_test(
        name, poses, traj_name, frac, steps)


@pytest.mark.parametrize('name', LAW_NAMES)
def test_every_law_tracks_a_timed_path_like_the_analytic_reference(name):
    """The ROS controller builds a TimedPath from reference/path: same behaviour expected."""
    gains, duration = COSTLY.get(name, ({}, None))
    traj = make_trajectory('ellipse', None if duration is None else {'duration': duration})
    path = TimedPath.from_trajectory(traj, 0.02)
    pose0 = initial_pose(traj, LoopParams())
    a = sim_metrics(simulate(make_law(name, gains), traj, pose0), traj)['rmse'][0]
    b = sim_metrics(simulate(make_law(name, gains), path, pose0), traj)['rmse'][0]
    # MPPI's softmax over sampled rollouts amplifies the path's interpolation (1e-4 m) more than
    # a feedback law does: 1 % for it, 0.1 % for the others
    assert b == pytest.approx(a, rel=1e-2 if name == 'mppi' else 1e-3, abs=1e-6)
