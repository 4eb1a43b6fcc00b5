"""Limit checks of a reference against the robot, and the local-plan window."""
from __future__ import annotations

import math

import numpy as np
import pytest

from pkblc_ros.core.plans import describe_excesses, limit_excesses, plan_window
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.trajectories import make_trajectory, TimedPath, TRAJECTORIES


@pytest.mark.parametrize('name', sorted(TRAJECTORIES))
def test_the_study_trajectories_are_within_the_default_robot(name: str) -> None:
    assert limit_excesses(make_trajectory(name), RobotParams()) == []


def test_a_fast_path_reports_its_worst_speed_point() -> None:
    # 0.5 m/s for 4 s, then 50 m in one second, then 0.5 m/s again
    t = np.arange(11.0)
    x = np.concatenate([0.5 * t[:5], 2.0 + 50.0 + 0.5 * (t[5:] - 5.0)])
    path = TimedPath(t, x, np.zeros(11))
    robot = RobotParams()
    out = limit_excesses(path, robot)
    speed = [e for e in out if e.quantity == 'speed']
    assert len(speed) == 1
    dense = np.linspace(0.0, 10.0, 100001)
    v, _ = path.speed_and_turn_rate(dense)
    k = int(np.argmax(np.abs(v)))
    assert speed[0].value == pytest.approx(float(abs(v[k])), rel=1e-4) and speed[0].value > 40.0
    assert abs(speed[0].t - dense[k]) < 0.01 and 4.0 < speed[0].t < 5.0
    assert speed[0].limit == robot.v_max and speed[0].unit == 'm/s'
    # the wheels then exceed theirs too (v / r = 50 / 0.05 >> 25 rad/s), reported after speed
    assert [e.quantity for e in out] == ['speed', 'wheel speed']
    text = describe_excesses(out)
    assert text.startswith("timed path beyond the robot's limits: speed ")
    assert f'at t = {speed[0].t:.3f} s' in text and '(limit 1 m/s)' in text


def test_a_tight_turn_reports_the_turn_rate() -> None:
    # a circle of radius 0.1 m at 0.5 m/s: omega = 5 rad/s > 2.5 rad/s, v within its limit
    traj = make_trajectory('circle', {'radius': 0.1, 'period': 2.0 * math.pi / 5.0})
    out = limit_excesses(traj, RobotParams())
    quantities = [e.quantity for e in out]
    assert 'speed' not in quantities and 'turn rate' in quantities
    turn = out[quantities.index('turn rate')]
    assert turn.value == pytest.approx(5.0, rel=1e-6) and turn.unit == 'rad/s'


def test_limits_exactly_at_the_value_are_not_excesses() -> None:
    traj = make_trajectory('line', {'speed': 0.5})
    v = float(np.max(traj.speed_and_turn_rate(np.linspace(0, traj.t_end, 101))[0]))
    assert limit_excesses(traj, RobotParams(v_max=v)) == []
    assert [e.quantity for e in limit_excesses(traj, RobotParams(v_max=0.9 * v))] == ['speed']


def test_a_long_path_is_checked_in_bounded_samples() -> None:
    # 2 000 s of timed waypoints at 0.02 s with one fast stretch: found with the sample bound
    # (every knot and segment middle is checked)
    t = np.arange(100_001) * 0.02
    x = 0.5 * t
    x[50_000:] += 5.0          # a 5 m jump within 0.02 s: 250 m/s there
    path = TimedPath(t, x, np.zeros_like(t))
    out = limit_excesses(path, RobotParams(), max_samples=1_000)
    assert [e.quantity for e in out][:1] == ['speed'] and out[0].value > 10.0
    assert abs(out[0].t - 1000.0) < 1.0


def test_plan_window_is_the_next_horizon_of_the_reference() -> None:
    traj = make_trajectory('figure_eight')
    t, x, y, th = plan_window(traj, 3.0, horizon=2.0, spacing=0.1)
    assert t[0] == 3.0 and t[-1] == 5.0 and len(t) == 21
    s = traj.sample(t)
    assert np.array_equal(x, s.x) and np.array_equal(y, s.y) and np.array_equal(th, s.theta)


def test_plan_window_is_clipped_to_the_span_and_empty_after_the_end() -> None:
    path = TimedPath([10.0, 11.0, 12.0], [0.0, 1.0, 2.0], [0.0, 0.0, 0.0])
    t, *_ = plan_window(path, 11.5, horizon=2.0, spacing=0.1)
    assert t[0] == 11.5 and t[-1] == 12.0 and np.all(np.diff(t) > 0)
    t, *_ = plan_window(path, 9.0, horizon=2.0, spacing=0.25)   # not started: from the start
    assert t[0] == 10.0 and t[-1] == 11.0 and len(t) == 5
    t, x, y, th = plan_window(path, 12.5)
    assert len(t) == len(x) == len(y) == len(th) == 0
    t, *_ = plan_window(path, 7.0)   # the window ends before the path starts
    assert len(t) == 0
    assert math.isclose(plan_window(path, 12.0)[0][0], 12.0)
