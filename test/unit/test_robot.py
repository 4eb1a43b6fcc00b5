from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.integrate import solve_ivp

from pkblc_ros.core import robot_kernel
from pkblc_ros.core.robot import (arc_integrator, integrate_arc, rate_limit, RobotParams,
                                  saturate, saturator, twist_to_wheels, wheels_to_twist,
                                  within_limits)
from pkblc_ros.errors import ConfigError

ROBOT = RobotParams()
finite = st.floats(-50.0, 50.0, allow_nan=False, allow_infinity=False)


@given(arrays(np.float64, (7, 2), elements=finite))
def test_wheel_round_trip_is_exact_to_rounding(cmd):
    back = wheels_to_twist(twist_to_wheels(cmd, ROBOT), ROBOT)
    np.testing.assert_allclose(back, cmd, rtol=1e-13, atol=1e-13)


def test_wheel_speeds_follow_the_paper():
    v, w = 0.4, 1.2
    left, right = twist_to_wheels(np.array([[v, w]]), ROBOT)[0]
    assert right == pytest.approx((2 * v + 0.30 * w) / (2 * 0.05))
    assert left == pytest.approx((2 * v - 0.30 * w) / (2 * 0.05))


@settings(max_examples=200)
@given(arrays(np.float64, (9, 2), elements=st.floats(-100, 100, allow_nan=False)))
def test_saturation_respects_every_limit(cmd):
    out, sat = saturate(cmd, ROBOT)
    wheels = twist_to_wheels(out, ROBOT)
    assert np.all(np.abs(out[:, 0]) <= ROBOT.v_max + 1e-12)
    assert np.all(np.abs(out[:, 1]) <= ROBOT.omega_max + 1e-12)
    assert np.all(np.abs(wheels) <= ROBOT.wheel_speed_max + 1e-9)
    untouched = ~sat
    assert np.array_equal(out[untouched], cmd[untouched])


def _saturate_by_definition(cmd, robot):
    """Protocol step 6 as written: clip v and omega, evaluate both wheel speeds, clip them."""
    finite = np.isfinite(cmd).all(axis=1)
    raw = np.where(finite[:, None], cmd, 0.0)
    v = np.clip(raw[:, 0], -robot.v_max, robot.v_max)
    w = np.clip(raw[:, 1], -robot.omega_max, robot.omega_max)
    lw = robot.wheel_separation * w
    two_r = 2.0 * robot.wheel_radius
    wmax = robot.wheel_speed_max
    w_right = (2.0 * v + lw) / two_r
    w_left = (2.0 * v - lw) / two_r
    hit = (np.abs(w_right) > wmax) | (np.abs(w_left) > wmax)
    out = np.stack((v, w), axis=1)
    w_right, w_left = np.clip(w_right, -wmax, wmax), np.clip(w_left, -wmax, wmax)
    out[hit, 0] = (robot.wheel_radius * (w_right + w_left) * 0.5)[hit]
    out[hit, 1] = (robot.wheel_radius * (w_right - w_left) / robot.wheel_separation)[hit]
    return out, (v != raw[:, 0]) | (w != raw[:, 1]) | hit | ~finite


@settings(max_examples=300)
@given(arrays(np.float64, (16, 2), elements=st.floats(-3.0, 3.0, allow_nan=False)))
def test_saturation_equals_its_definition_bit_for_bit(cmd):
    """The fast wheel test (|2v| + |L w|) / 2r > limit is the two wheel tests, exactly."""
    robot = RobotParams(wheel_speed_max=12.0)     # a low limit: many commands hit it
    out, sat = saturate(cmd, robot)
    ref_out, ref_sat = _saturate_by_definition(cmd, robot)
    assert np.array_equal(out, ref_out) and np.array_equal(sat, ref_sat)
    out, sat = saturate(cmd, ROBOT)
    ref_out, ref_sat = _saturate_by_definition(cmd, ROBOT)
    assert np.array_equal(out, ref_out) and np.array_equal(sat, ref_sat)


EDGES = st.sampled_from([0.0, -0.0, 1.0, -1.0, 2.5, -2.5, 0.6, -0.6, 1.25, np.nan, np.inf,
                         -np.inf, 1e300, 5e-324])


@pytest.mark.skipif(robot_kernel.numba is None, reason='numba is not installed')
@settings(max_examples=200)
@given(arrays(np.float64, (12, 2), elements=st.floats(-4.0, 4.0) | EDGES))
def test_compiled_saturator_equals_saturate_bit_for_bit(cmd):
    """Commands inside and outside the box, on its edges, at and over the wheel limit (a low
    one too), zeros of either sign and non-finite: the same command, sign of zero included, and
    the same flags."""
    for robot in (ROBOT, RobotParams(wheel_speed_max=12.0)):
        want, want_sat = saturate(cmd, robot)
        got, sat = saturator(robot, compiled=True)(cmd)
        assert np.array_equal(got, want) and np.array_equal(np.signbit(got), np.signbit(want))
        assert np.array_equal(sat, want_sat)


@pytest.mark.skipif(robot_kernel.numba is None, reason='numba is not installed')
@settings(max_examples=100)
@given(arrays(np.float64, (10, 3), elements=st.floats(-40.0, 40.0) | EDGES),
       arrays(np.float64, (10, 2), elements=st.floats(-4.0, 4.0) | EDGES))
def test_compiled_arc_integrator_equals_integrate_arc_bit_for_bit(pose, cmd):
    """Straight and turning arcs, zero turn rates of either sign, on-the-spot turns, large and
    non-finite values, contiguous and strided arrays: the same pose, sign of zero included (NaN
    where numpy gives NaN)."""
    for dt in (0.02, 0.1):
        with np.errstate(invalid='ignore', over='ignore'):
            want = integrate_arc(pose, cmd, dt)
            got = arc_integrator(dt, compiled=True)(pose, cmd)
            strided = arc_integrator(dt, compiled=True)(
                np.repeat(pose, 2, axis=1)[:, ::2], np.repeat(cmd, 2, axis=1)[:, ::2])
        number = ~np.isnan(want)        # a NaN's sign is no bit of the result
        for out in (got, strided):
            assert np.array_equal(out, want, equal_nan=True)
            assert np.array_equal(np.signbit(out[number]), np.signbit(want[number]))


def test_saturation_flags_each_limit_and_non_finite_input():
    cmd = np.array([[0.5, 0.1], [2.0, 0.0], [0.0, 3.0], [1.0, 2.4], [np.nan, 0.0], [0.0, np.inf]])
    out, sat = saturate(cmd, ROBOT)
    assert sat.tolist() == [False, True, True, True, True, True]
    assert np.isfinite(out).all()
    assert np.array_equal(out[4:], np.zeros((2, 2)))
    # the wheel limit bites for v = 1, omega = 2.4: right wheel (2 + 0.72) / 0.1 = 27.2 > 25
    assert np.max(np.abs(twist_to_wheels(out[3:4], ROBOT))) == pytest.approx(25.0)


def test_saturation_does_not_mutate_input():
    cmd = np.array([[3.0, 9.0]])
    keep = cmd.copy()
    saturate(cmd, ROBOT)
    assert np.array_equal(cmd, keep)


@pytest.mark.parametrize('v, w', [(0.5, 0.0), (0.5, 1.3), (-0.3, -2.0), (0.0, 1.0), (1.0, 1e-9)])
def test_exact_arc_integration_matches_the_unicycle_ode(v, w):
    pose = np.array([[0.3, -0.2, 0.7]])
    dt = 0.37
    out = integrate_arc(pose, np.array([[v, w]]), dt)[0]
    sol = solve_ivp(lambda t, q: [v * math.cos(q[2]), v * math.sin(q[2]), w], (0, dt), pose[0],
                    rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(out, sol.y[:, -1], atol=1e-10)


def test_integration_keeps_heading_unwrapped():
    pose = np.array([[0.0, 0.0, 3.1]])
    out = integrate_arc(pose, np.array([[0.0, 2.0]]), 0.1)
    assert out[0, 2] == pytest.approx(3.3)


@pytest.mark.parametrize('field, value', [('wheel_radius', -0.05), ('v_max', 0.0),
                                          ('omega_max', float('nan')), ('wheel_speed_max', -1)])
def test_bad_robot_params_name_field_value_and_rule(field, value):
    with pytest.raises(ConfigError, match=rf'robot\.{field} with value .* must be'):
        RobotParams(**{field: value})


def _inside_wheels(cmd: np.ndarray, robot: RobotParams) -> bool:
    return all(within_limits(float(v), float(w), robot) for v, w in cmd)


@settings(max_examples=60)
@given(arrays(np.float64, (40, 2), elements=finite), st.floats(0.1, 5.0), st.floats(0.1, 20.0))
def test_rate_limit_never_exceeds_its_bound_and_follows_its_definition(seq, a_v, a_w):
    # the commands a loop rate-limits are saturated; from (0, 0) every command stays inside the
    # rate limit and the wheel limit, equals the per-component definition whenever that is
    # inside the wheel limit, and otherwise still moves each component towards its target
    robot = RobotParams(accel_v=a_v, accel_omega=a_w)
    dt = 0.02
    step = np.array([a_v * dt, a_w * dt])
    prev = np.zeros((1, 2))
    for k in range(seq.shape[0]):
        target = saturate(seq[k:k + 1], robot)[0]
        cmd, hit = rate_limit(target, prev, robot, dt)
        want = prev + np.clip(target - prev, -step, step)
        assert np.all(np.abs(cmd - prev) <= step * (1 + 1e-12))
        assert _inside_wheels(cmd, robot)
        assert bool(hit[0]) == bool(np.any(np.abs(target[0] - prev[0]) > step))
        if _inside_wheels(want, robot):
            np.testing.assert_allclose(cmd, want, rtol=0, atol=1e-12)
        else:
            gap, left = np.abs(target - prev), np.abs(target - cmd)
            assert np.all(left <= gap * (1 + 1e-12)) and np.all(left[gap > 0] < gap[gap > 0])
        prev = cmd


def test_rate_limit_keeps_the_wheels_inside_their_limit_and_reaches_the_target():
    # per component, (0.95, 2.0) -> (0.97, 1.8) would give (0.97, 1.92): 25.16 rad/s on a
    # 25 rad/s wheel; the command stays on the wheel limit instead, and reaches the target
    robot = RobotParams(accel_v=1.0, accel_omega=4.0)
    prev, target = np.array([[0.95, 2.0]]), np.array([[0.97, 1.8]])
    assert _inside_wheels(prev, robot) and _inside_wheels(target, robot)
    cmd, hit = rate_limit(target, prev, robot, 0.02)
    assert hit[0] and _inside_wheels(cmd, robot)
    assert np.all(np.abs(cmd - prev) <= np.array([0.02, 0.08]) * (1 + 1e-12))
    np.testing.assert_allclose(np.abs(twist_to_wheels(cmd, robot)).max(), 25.0, rtol=1e-12)
    for _ in range(10):
        prev, _ = rate_limit(target, prev, robot, 0.02)
        assert _inside_wheels(prev, robot)
    np.testing.assert_array_equal(prev, target)


def test_rate_limit_off_passes_the_command_through_and_one_axis_alone():
    cmd = np.array([[0.7, -2.0], [0.1, 0.2]])
    out, hit = rate_limit(cmd, np.zeros((2, 2)), ROBOT, 0.02)
    assert out is cmd and not hit.any()
    out, hit = rate_limit(cmd, np.zeros((2, 2)), RobotParams(accel_v=1.0), 0.02)
    np.testing.assert_array_equal(out, [[0.02, -2.0], [0.02, 0.2]])
    assert hit.all()
