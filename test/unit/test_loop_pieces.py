"""Pieces of the controller's loop that live in core: PID anti-windup on the command sent, the
scalar path sampler (inside and outside the span), the limit check; and the path preparation
(no DDS): every rejection named, the timing chosen."""
from __future__ import annotations

import math

import numpy as np
import pytest
from rclpy.serialization import serialize_message

from pkblc_ros.core.laws import make_law
from pkblc_ros.core.laws.base import Reference
from pkblc_ros.core.robot import rate_limit, RobotParams, saturate, within_limits
from pkblc_ros.core.sim import reference_table
from pkblc_ros.core.trajectories import make_trajectory, TimedPath, TrajectorySampler
from pkblc_ros.ros.conversions import trajectory_to_path, waypoints_to_path
from pkblc_ros.ros.path_ingest import PathRules, prepare_path, PreparedPath, RejectedPath


def test_pid_is_told_the_rate_limited_command_and_unwinds() -> None:
    robot = RobotParams(accel_v=0.5)
    law = make_law('pid', None, robot)
    traj = make_trajectory('line')
    ref = Reference.of(traj, 1.0)
    pose = np.array([[float(ref.sample.x) - 0.05, float(ref.sample.y), float(ref.sample.theta)]])
    state = law.init_state(1)
    cmd, state = law.step(1.0, pose, ref, state, 0.02)
    sat, _ = saturate(cmd, robot)
    # nothing limited: the same state object (the study's runs keep their bits)
    assert law.commanded(state, sat) is state
    limited, hit = rate_limit(sat, np.zeros((1, 2)), robot, 0.02)
    assert hit[0] and limited[0, 0] < sat[0, 0]
    told = law.commanded(state, limited)
    # the x integrator takes back this step's update (the error would wind it further)
    assert told['integral'][0, 0] == state['integral_before'][0, 0] == 0.0
    assert state['integral'][0, 0] > 0.0
    assert told['integral'][0, 1] == state['integral'][0, 1]   # omega was not limited


def test_within_limits_is_the_saturation_envelope() -> None:
    robot = RobotParams()
    rng = np.random.default_rng(3)
    cmds = rng.uniform(-4.0, 4.0, (500, 2))
    sat, _ = saturate(cmds, robot)
    assert all(within_limits(float(v), float(w), robot) for v, w in sat)
    assert not within_limits(robot.v_max * 1.01, 0.0, robot)
    assert not within_limits(0.0, float('nan'), robot)
    assert not within_limits(0.9, 2.4, robot)   # each limit alone holds, a wheel does not


def test_path_sampler_is_the_spline_inside_and_the_held_end_outside() -> None:
    t = np.linspace(0.0, 10.0, 51)
    path = TimedPath(t, np.sin(t), 0.3 * t)
    sampler = path.sampler
    for tau in (-2.0, 0.0, 0.13, 5.5, 9.99, 10.0, 12.0):
        s = sampler.sample(tau)
        ref = path.sample(np.array([tau])).row(0)
        for field in ('x', 'y', 'theta', 'v', 'omega'):
            assert getattr(s, field) == pytest.approx(getattr(ref, field), abs=1e-12), field
    assert sampler.sample(12.0).v == 0.0 and sampler.sample(12.0).t == 12.0


def test_trajectory_sampler_is_the_simulators_reference_inside_and_the_held_end_outside() -> None:
    traj = make_trajectory('figure_eight', {'duration': 10.0})
    sampler = TrajectorySampler(traj)
    table = reference_table(traj, 0.02, 500).rows()   # what the core simulator's law sees
    for k in (0, 1, 137, 499):
        assert sampler.sample(k * 0.02) == table[k]   # every field, bit for bit
    # outside the span, as a timed path: the end point (the path's end waypoint) held with the
    # trajectory's heading there, zero speed and turn rate
    path = TimedPath.from_trajectory(traj, 0.02)
    for tau, end in ((-1.0, 0.0), (10.5, 10.0)):
        s, ref = sampler.sample(tau), path.sampler.sample(tau)
        assert s.t == tau and s.v == s.omega == s.dx == s.dy == s.ddx == s.ddy == 0.0
        assert ref.v == ref.omega == 0.0
        assert (s.x, s.y) == pytest.approx((ref.x, ref.y), abs=1e-12)
        assert s.theta == traj.sample(np.array([end])).row(0).theta
    assert sampler.sample(10.0) == traj.sample(np.array([10.0])).row(0)


RULES = PathRules()
ROBOT = RobotParams()


def _prepare(raw: bytes, rules: PathRules = RULES, frame: str = 'odom') -> object:
    return prepare_path(raw, rules, robot=ROBOT, odom_frame=frame, v0=0.0, law=None, dt=0.02,
                        received=0.0)


def _timed(frame: str = 'odom') -> bytes:
    return serialize_message(trajectory_to_path(make_trajectory('line'), start_ns=10**9,
                                                spacing=0.1, frame_id=frame))


def test_a_stamped_path_is_timed_by_its_stamps() -> None:
    res = _prepare(_timed())
    assert isinstance(res, PreparedPath) and res.timing == 'stamps'
    assert res.origin_ns == 10**9 and res.path.span == pytest.approx(30.0)


def test_a_nav2_path_gets_a_profile_and_stamps_only_refuses_it() -> None:
    x = np.linspace(0.0, 3.0, 61)
    msg = waypoints_to_path(np.zeros_like(x), x, 0.2 * np.sin(x), np.zeros_like(x),
                            start_ns=0, frame_id='odom')
    res = _prepare(serialize_message(msg))
    assert isinstance(res, PreparedPath) and res.timing == 'profile' and res.origin_ns is None
    assert res.path.span > 3.0 / RULES.path_speed
    end = res.path.sample(np.array([res.path.t_end])).row(0)
    assert (end.x, end.y) == pytest.approx((3.0, 0.2 * math.sin(3.0)))
    res = _prepare(serialize_message(msg), PathRules(timing='stamps'))
    assert isinstance(res, RejectedPath) and 'not strictly increasing' in res.reason


@pytest.mark.parametrize('case, words', [
    ('nan', '1 of its 301 poses are not finite'),
    ('short', 'at least 2 poses, got 1'),
    ('big', 'more than max_poses (100)'),
    ('frame', "frame 'map' but the odometry is in 'odom'"),
    ('still', 'cannot be timed'),
    ('garbage', 'not little-endian CDR'),
])
def test_every_rejection_names_its_reason(case: str, words: str) -> None:
    rules = RULES
    if case == 'nan':
        msg = trajectory_to_path(make_trajectory('line'), start_ns=0, spacing=0.1,
                                 frame_id='odom')
        msg.poses[7].pose.position.y = float('inf')
        raw = serialize_message(msg)
    elif case == 'short':
        msg = trajectory_to_path(make_trajectory('line'), start_ns=0, spacing=0.1,
                                 frame_id='odom')
        msg.poses = msg.poses[:1]
        raw = serialize_message(msg)
    elif case == 'big':
        raw, rules = _timed(), PathRules(max_poses=100)
    elif case == 'frame':
        raw = _timed('map')
        assert 'frame_policy:=ignore' in _prepare(raw).reason   # type: ignore[attr-defined]
        assert isinstance(_prepare(raw, PathRules(frame_policy='ignore')), PreparedPath)
    elif case == 'still':
        z = np.zeros(5)
        raw = serialize_message(waypoints_to_path(z, z + 1.0, z, z, start_ns=0,
                                                  frame_id='odom'))
    else:
        raw = b'\x00\x00\x00\x00garbage'
    res = _prepare(raw, rules)
    assert isinstance(res, RejectedPath), res
    assert words in res.reason, res.reason


@pytest.mark.parametrize('frame', ['odom', 'map', '', 'a_much_longer_frame_name'])
@pytest.mark.parametrize('n', [1, 2, 3, 57])
def test_the_strided_path_decoder_equals_the_general_one(frame: str, n: int) -> None:
    from pkblc_ros import cdr
    from pkblc_ros.ros.path_ingest import decode_path
    rng = np.random.default_rng(n)
    msg = waypoints_to_path(np.sort(rng.uniform(0, 9, n)), rng.normal(size=n),
                            rng.normal(size=n), rng.normal(size=n), start_ns=123_456_789_012,
                            frame_id=frame)
    raw = serialize_message(msg)
    got, ref = decode_path(raw), cdr.path(raw)
    assert got.frame_id == ref.frame_id == frame
    assert np.array_equal(got.stamp_ns, ref.pose_stamp_ns)
    assert np.array_equal(got.x, ref.x) and np.array_equal(got.y, ref.y)


def test_lqr_prepared_for_a_path_steps_without_a_riccati_solve(monkeypatch: pytest.MonkeyPatch
                                                               ) -> None:
    from pkblc_ros.core.laws import lqr
    law = make_law('lqr', None, RobotParams())
    fresh = make_law('lqr', None, RobotParams())
    t = np.linspace(0.0, 20.0, 201)
    path = TimedPath(t, np.cos(0.2 * t) * 3.0, np.sin(0.3 * t) * 2.0)
    law.prepare(path, 0.02)
    exact = [fresh.step(tau, np.array([[0.1, -0.2, 0.3]]), Reference.of(path, tau), {}, 0.02)[0]
             for tau in (0.0, 0.02 * 317, 20.0)]

    def no_solve(*args: object, **kwargs: object) -> None:
        raise AssertionError('a Riccati solve in the control step')
    monkeypatch.setattr(lqr, 'solve_dare', no_solve)
    rng = np.random.default_rng(5)
    for tau in rng.uniform(0.0, 20.0, 200):
        ref = Reference(t=float(tau), sample=path.sampler.sample(float(tau)), trajectory=path)
        cmd, _ = law.step(float(tau), np.array([[0.1, -0.2, 0.3]]), ref, {}, 0.02)
        assert np.isfinite(cmd).all()
    # on the schedule's points the gains are the exact designs'
    for tau, want in zip((0.0, 0.02 * 317, 20.0), exact):
        got, _ = law.step(tau, np.array([[0.1, -0.2, 0.3]]), Reference.of(path, tau), {}, 0.02)
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-12)


def test_closed_form_discretisation_is_the_matrix_exponential() -> None:
    from pkblc_ros.core.laws.lqr import discretize, discretize_batch, error_model
    rng = np.random.default_rng(2)
    v = rng.uniform(0.0, 2.0, 40)
    w = np.concatenate((rng.uniform(-3.0, 3.0, 30), rng.uniform(-1e-3, 1e-3, 9), [0.0]))
    a_d, b_d = discretize_batch(v, w, 0.02)
    for i in range(len(v)):
        a, b = discretize(*error_model(float(v[i]), float(w[i])), 0.02)
        np.testing.assert_allclose(a_d[i], a, atol=1e-14)
        np.testing.assert_allclose(b_d[i], b, atol=1e-14)
