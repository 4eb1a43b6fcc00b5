"""The velocity profile of an untimed path: within every limit, strictly increasing times, at rest
on the last pose; vectorised passes equal the sequential definition."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pkblc_ros.core.profile import (MAX_STEP, menger_curvature, profile_for, turn_curvature,
                                    velocity_profile)
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.errors import ConfigError

REL = 1e-9


def _polyline(seed: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    heading = np.cumsum(rng.normal(0.0, 0.3, n))
    step = rng.uniform(0.0, 0.1, n)
    step[rng.random(n) < 0.1] = 0.0      # duplicates, as planners publish them
    return np.cumsum(step * np.cos(heading)), np.cumsum(step * np.sin(heading))


def _sequential(cap: np.ndarray, ds: np.ndarray, accel: float, v0: float) -> np.ndarray:
    u = cap * cap
    u[0] = min(u[0], v0 * v0)
    u[-1] = 0.0
    for i in range(len(ds)):
        u[i + 1] = min(u[i + 1], u[i] + 2 * accel * ds[i])
    for i in range(len(ds) - 1, -1, -1):
        u[i] = min(u[i], u[i + 1] + 2 * accel * ds[i])
    return np.sqrt(u)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(2, 300), speed=st.floats(0.05, 3.0),
       accel=st.floats(0.05, 3.0), v0=st.floats(0.0, 2.0),
       omega_max=st.floats(0.2, 5.0), accel_v=st.sampled_from([0.0, 0.7]))
def test_profile_keeps_every_limit_and_ends_at_rest(seed: int, n: int, speed: float,
                                                    accel: float, v0: float, omega_max: float,
                                                    accel_v: float) -> None:
    x, y = _polyline(seed, n)
    robot = RobotParams(omega_max=omega_max, accel_v=accel_v)
    try:
        prof = profile_for(x, y, robot, path_speed=speed, default_accel=accel, v0=v0)
    except ConfigError as err:
        assert 'fewer than 2 distinct poses' in str(err)
        return
    a = accel_v if accel_v > 0 else accel
    xk, yk = prof.x, prof.y
    ds = np.hypot(np.diff(xk), np.diff(yk))
    assert (ds > 0).all() and (ds <= MAX_STEP * (1 + 1e-8)).all()
    assert xk[0] == x[prof.keep][0] and xk[-1] == x[prof.keep][-1]
    assert (np.diff(prof.t) > 0).all() and prof.t[0] == 0.0
    v = prof.v
    assert v[-1] == 0.0
    assert (v <= min(speed, robot.v_max) * (1 + REL)).all()
    assert (np.abs(prof.kappa) * v <= robot.omega_max * (1 + REL) + 1e-12).all()
    wheel = (2 * v + robot.wheel_separation * np.abs(prof.kappa) * v) / (2 * robot.wheel_radius)
    assert (wheel <= robot.wheel_speed_max * (1 + REL)).all()
    assert v[0] <= v0
    # constant acceleration on each segment: |v_i+1^2 - v_i^2| / (2 ds_i) <= accel, to the
    # rounding of the passes' cumulative sums (relative to their largest value)
    tol = 1e-12 * (2 * a * float(np.sum(ds)) + min(speed, robot.v_max) ** 2)
    assert (np.abs(np.diff(v * v)) <= 2 * a * ds + tol).all()
    # the times are those of constant acceleration between the poses
    dt = np.diff(prof.t)
    pair = v[:-1] + v[1:]
    moving = pair > 0
    np.testing.assert_allclose(dt[moving], 2 * ds[moving] / pair[moving], rtol=1e-9, atol=1e-12)
    assert (np.abs(np.diff(v)) * pair <= 2 * a * ds + tol).all()
    # the cumulative-minimum passes are the sequential forward and backward passes
    cap = np.minimum(np.full(len(xk), min(speed, robot.v_max)),
                     np.where(prof.kappa > 0, robot.omega_max / np.maximum(prof.kappa, 1e-300),
                              np.inf))
    cap = np.minimum(cap, 2 * robot.wheel_radius * robot.wheel_speed_max
                     / (2 + robot.wheel_separation * prof.kappa))
    np.testing.assert_allclose(v * v, _sequential(cap, ds, a, v0) ** 2, rtol=1e-9, atol=tol)


def test_a_straight_path_cruises_and_stops_on_the_last_pose() -> None:
    x = np.linspace(0.0, 4.0, 81)
    prof = velocity_profile(x, np.zeros_like(x), RobotParams(), path_speed=0.5, accel=0.5)
    assert prof.v.max() == pytest.approx(0.5)
    assert prof.v[0] == 0.0 and prof.v[-1] == 0.0
    # 1 s up and 1 s down (0.25 m each), 3.5 m at 0.5 m/s
    assert prof.t[-1] == pytest.approx(2.0 + 3.5 / 0.5, rel=1e-9)


def test_curvature_of_a_circle_and_the_turn_rate_cap() -> None:
    th = np.linspace(0.0, math.pi, 181)
    k = menger_curvature(2.0 * np.cos(th), 2.0 * np.sin(th))
    np.testing.assert_allclose(k[1:-1], 0.5, rtol=1e-4)
    robot = RobotParams(omega_max=0.2)
    prof = velocity_profile(2.0 * np.cos(th), 2.0 * np.sin(th), robot, path_speed=1.0,
                            accel=10.0, v0=1.0)
    assert prof.v[1:-1].max() == pytest.approx(0.4, rel=1e-3)   # omega_max / kappa


def test_untimeable_paths_are_config_errors() -> None:
    with pytest.raises(ConfigError, match='fewer than 2 distinct poses'):
        velocity_profile([1.0, 1.0, 1.0], [2.0, 2.0, 2.0], RobotParams(), path_speed=0.5,
                         accel=0.5)
    with pytest.raises(ConfigError, match='finite'):
        velocity_profile([0.0, float('nan')], [0.0, 1.0], RobotParams(), path_speed=0.5,
                         accel=0.5)


def test_a_sparse_path_is_timed_on_its_length() -> None:
    # two poses 10 m apart: 1 s up to 0.5 m/s, 18 s at it, 1 s down (not 2 sqrt(10 / 0.5) = 8.9 s
    # at 1.1 m/s, faster than path_speed and v_max); four poses with 10 m between the middle two
    prof = velocity_profile([0.0, 10.0], [0.0, 0.0], RobotParams(), path_speed=0.5, accel=0.5)
    assert prof.v.max() == pytest.approx(0.5) and prof.t[-1] == pytest.approx(21.0, rel=1e-9)
    prof = velocity_profile([0.0, 0.01, 10.0, 10.01], [0.0] * 4, RobotParams(), path_speed=0.5,
                            accel=0.5)
    assert prof.t[-1] == pytest.approx(1.0 + 9.51 / 0.5 + 1.0, rel=1e-3)


def test_a_cusp_is_slowed_for() -> None:
    # out 2 m and back along the same line: no Menger curvature at the turn, but a turn of pi
    x = np.concatenate((np.linspace(0.0, 2.0, 41), np.linspace(1.95, 0.0, 40)))
    k = turn_curvature(x, np.zeros_like(x))
    assert k[40] == pytest.approx(math.pi / 0.05) and np.abs(menger_curvature(
        x, np.zeros_like(x))).max() == 0.0
    robot = RobotParams()
    prof = velocity_profile(x, np.zeros_like(x), robot, path_speed=0.5, accel=0.5)
    turn = int(np.argmax(prof.x))
    assert prof.x[turn] == 2.0 and prof.v[turn] <= robot.omega_max * 0.05 / math.pi * (1 + REL)
