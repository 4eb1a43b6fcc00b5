"""The controller against a foreign robot (test/fault_robot.py, a separate process, namespace
/robot1, TwistStamped) with rate limits: a Nav2-style plan, a replan to the side, a plan faster
than the robot, a plan in another frame, a planner on another clock, SIGTERM while commanding.

One robot process and one controller (P-KBLC at 50 Hz, accel_v 1 m/s^2, accel_omega 3 rad/s^2)
serve every case, in order; the last case stops the controller."""
from __future__ import annotations

import math
import time
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from ros_helpers import (fault_rig, FaultRobotProcess, NodeProcess,  # noqa: I100
                         sigterm_and_last, wait_for)

RATE = 50.0
PERIOD = 1.0 / RATE
ACCEL_V, ACCEL_OMEGA = 1.0, 3.0
NS = '/robot1'


@pytest.fixture(scope='module')
def rig(tmp_path_factory: Any) -> Iterator[tuple[FaultRobotProcess, NodeProcess]]:
    params = {'law': 'pkblc', 'rate_hz': RATE, 'robot.accel_v': ACCEL_V,
              'robot.accel_omega': ACCEL_OMEGA, 'path_speed': 0.5}
    with fault_rig(tmp_path_factory.mktemp('fault_paths'), params,
                   'rate limits 1.0 m/s^2, 3.0 rad/s^2', ns=NS) as rig:
        yield rig


def _zero(c: tuple[float, ...]) -> bool:
    return c[1] == 0.0 and c[2] == 0.0


def _assert_rate_limited(cmds: list[tuple[float, ...]]) -> None:
    v = np.array([c[1] for c in cmds])
    w = np.array([c[2] for c in cmds])
    assert len(v) > 10
    assert np.abs(np.diff(v)).max() <= ACCEL_V * PERIOD * (1 + 1e-9), np.abs(np.diff(v)).max()
    assert np.abs(np.diff(w)).max() <= ACCEL_OMEGA * PERIOD * (1 + 1e-9)


def _cross_track(points: np.ndarray, line: np.ndarray) -> np.ndarray:
    """Distance of each point to the polyline ``line``."""
    a, b = line[:-1], line[1:]
    ab = b - a
    t = np.clip(((points[:, None, :] - a[None]) * ab[None]).sum(-1)
                / np.maximum((ab * ab).sum(-1), 1e-24)[None], 0.0, 1.0)
    closest = a[None] + t[..., None] * ab[None]
    return np.linalg.norm(points[:, None, :] - closest, axis=-1).min(axis=1)


def _wait_stopped(robot: FaultRobotProcess, since: int, timeout: float) -> bool:
    def stopped() -> bool:
        cmds = robot.cmds(since)
        return len(cmds) > 25 and all(_zero(c) for c in cmds[-10:]) \
            and any(not _zero(c) for c in cmds)
    return wait_for(stopped, timeout, 0.1)


def test_a_nav2_plan_is_profiled_followed_and_ended_at_rest(rig: Any) -> None:
    robot, ctl = rig
    start_cmd = len(robot.cmds())
    start_pose = len(robot.call('poses')['poses'])
    plan = robot.call('path', kind='nav2', length=3.0, amplitude=0.3, spacing=0.05)
    assert ctl.wait_log('61 poses over', 5.0) and 'profile timing' in ctl.text(), ctl.text()
    assert _wait_stopped(robot, start_cmd, 20.0), ctl.text()
    cmds = robot.cmds(start_cmd)
    first = next(c[0] for c in cmds if not _zero(c))
    poses = np.array([p[1:3] for p in robot.call('poses', since=start_pose)['poses']
                      if p[0] >= first])
    line = np.column_stack((plan['x'], plan['y']))
    rms = float(np.sqrt(np.mean(_cross_track(poses, line) ** 2)))
    assert rms < 0.05, rms
    end = robot.call('pose')
    assert math.dist(end['pose'][:2], line[-1]) < 0.1, (end['pose'], line[-1])
    assert end['cmd'] == [0.0, 0.0]
    _assert_rate_limited(cmds)   # the end of the path included: no step to zero
    assert 'reference has ended' in ctl.text()


def test_a_replan_to_the_side_turns_within_the_rate_limits(rig: Any) -> None:
    robot, ctl = rig
    robot.call('path', kind='line', speed=0.3, duration=30.0)
    start = len(robot.cmds())
    assert wait_for(lambda: sum(not _zero(c) for c in robot.cmds(start)) > 50, 5.0)
    robot.call('path', kind='line', speed=0.3, duration=30.0, lateral=0.3)
    time.sleep(1.5)
    cmds = robot.cmds(start)
    _assert_rate_limited(cmds)
    assert max(abs(c[2]) for c in cmds) > 0.5   # it did turn toward the new line


def test_a_plan_faster_than_the_robot_is_warned_about_and_its_end_reached(rig: Any) -> None:
    robot, ctl = rig
    start = len(robot.cmds())
    plan = robot.call('path', kind='line', speed=1.5, duration=2.0, spacing=0.1)
    assert ctl.wait_log("timed path beyond the robot's limits: speed 1.5 m/s", 5.0), ctl.text()
    assert _wait_stopped(robot, start, 15.0), ctl.text()
    _assert_rate_limited(robot.cmds(start))
    end = robot.call('pose')['pose']
    assert math.dist(end[:2], (plan['x'][-1], plan['y'][-1])) < 0.1


def test_a_plan_in_another_frame_is_rejected_with_the_fix(rig: Any) -> None:
    robot, ctl = rig
    robot.call('path', kind='line', speed=0.3, duration=30.0)
    start = len(robot.cmds())
    assert wait_for(lambda: sum(not _zero(c) for c in robot.cmds(start)) > 25, 5.0)
    robot.call('path', kind='line', speed=0.3, duration=30.0, frame='map')
    assert ctl.wait_log("in frame 'map' but the odometry is in 'odom'", 5.0), ctl.text()
    assert 'frame_policy:=ignore' in ctl.text()
    assert _wait_stopped(robot, start, 3.0)
    _assert_rate_limited(robot.cmds(start))   # the stop ramps down


def test_a_planner_on_another_clock_is_named(rig: Any) -> None:
    robot, ctl = rig
    robot.call('path', kind='line', speed=0.3, duration=10.0, time_offset=-100.0)
    assert ctl.wait_log("s after the path's end: do robot and planner share a clock?", 5.0), \
        ctl.text()
    line = next(ln for ln in ctl.text().splitlines() if 'share a clock' in ln)
    offset = float(line.split('odometry is ')[1].split(' s after')[0])
    assert 89.5 < offset < 91.0, line


def test_sigterm_while_commanding_exits_within_0_3_s_with_a_last_zero(rig: Any) -> None:
    robot, ctl = rig
    robot.call('path', kind='line', speed=0.3, duration=30.0)
    start = len(robot.cmds())
    assert wait_for(lambda: sum(not _zero(c) for c in robot.cmds(start)) > 25, 5.0)
    took, last, after = sigterm_and_last(ctl, robot)
    assert took <= 0.3, (took, after)
    assert _zero(last) and after <= 0.3   # the final zero is not rate limited
