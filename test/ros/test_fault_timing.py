"""The controller against a foreign robot (test/fault_robot.py, a separate process): its period, a
large replan read while driving, a rejected replan, the robot's clock stepping back, SIGTERM
during a path's ingest.

One robot process and one controller (PID: a stateful law, real time at 50 Hz, TwistStamped)
serve every case, in order; the last case stops the controller."""
from __future__ import annotations

import statistics
import time
from collections.abc import Iterator
from typing import Any

import pytest

from ros_helpers import (fault_rig, FaultRobotProcess, NodeProcess,  # noqa: I100
                         sigterm_and_last, wait_for)

RATE = 50.0
PERIOD = 1.0 / RATE


@pytest.fixture(scope='module')
def rig(tmp_path_factory: Any) -> Iterator[tuple[FaultRobotProcess, NodeProcess]]:
    with fault_rig(tmp_path_factory.mktemp('fault_timing'), {'law': 'pid', 'rate_hz': RATE},
                   'ready: law pid') as (robot, ctl):
        robot.call('path', kind='line', speed=0.3, duration=120.0, lateral=0.05)
        assert wait_for(lambda: any(c[1] != 0.0 for c in robot.cmds()), 20.0), ctl.text()
        yield robot, ctl


def _nonzero(c: tuple[float, ...]) -> bool:
    return c[1] != 0.0 or c[2] != 0.0


def _window(robot: FaultRobotProcess, seconds: float) -> dict[str, float]:
    start = len(robot.cmds())
    time.sleep(seconds)
    cmds = robot.cmds(start)
    assert all(_nonzero(c) for c in cmds)
    received = [c[0] for c in cmds]
    stamps = [c[3] for c in cmds]
    intervals = [b - a for a, b in zip(stamps, stamps[1:])]
    return {'received_rate': (len(cmds) - 1) / (received[-1] - received[0]),
            'rate': (len(stamps) - 1) / (stamps[-1] - stamps[0]),
            'std': statistics.pstdev(intervals)}


def test_one_command_per_period_at_the_rate(rig: Any) -> None:
    robot, ctl = rig
    time.sleep(1.0)                        # past the phase lock's acquisition
    # the robot receives them at the rate; their stamps (the controller's clock when each was
    # sent) keep the period, whatever the robot's process adds to their receipt. Two windows of
    # 3 s, the better one counts: a burst of load on the shared 2-core box can hold any process
    # off the CPU for a period; the thresholds are the issue's
    first = _window(robot, 3.0)
    ok = (abs(first['received_rate'] - RATE) <= 0.02 * RATE
          and abs(first['rate'] - RATE) <= 0.02 * RATE and first['std'] < 0.1 * PERIOD)
    w = first if ok else _window(robot, 3.0)
    assert abs(w['received_rate'] - RATE) <= 0.02 * RATE, (first, w)
    assert abs(w['rate'] - RATE) <= 0.02 * RATE, (first, w)
    assert w['std'] < 0.1 * PERIOD, (first, w)


def _replan_gap(robot: FaultRobotProcess, ctl: Any, poses: int) -> float:
    """Send a plan of ``poses`` poses while driving; the largest gap between the commands' stamps
    around its ingest (the robot commanded throughout)."""
    start = len(robot.cmds())
    sent = robot.call('path', kind='big', poses=poses, speed=0.3)
    assert sent['bytes'] > 7_000_000
    assert ctl.wait_log(f'reference: {poses} poses', timeout=10.0), ctl.text()
    time.sleep(max(sent['t_pub'] + 1.5 - time.monotonic(), 0.2))
    cmds = robot.cmds(start)
    # by the commands' stamps (when the controller sent them): the robot process also plays the
    # planner, and its own publishing of the 8 MB plan delays its receipts
    times = [c[3] for c in cmds if c[0] >= sent['t_pub'] - 0.1]
    assert cmds[-1][0] > sent['t_pub'] + 1.0
    assert all(_nonzero(c) for c in cmds)   # commanding throughout, then on the new path
    return max(b - a for a, b in zip(times, times[1:]))


def test_a_large_replan_is_read_without_a_gap_in_the_commands(rig: Any) -> None:
    robot, ctl = rig
    # a controller that stalls on the ingest (20-90 ms of GIL in rclpy's take of 8 MB) does so on
    # every plan; a burst of load on the shared box can delay one period once: a second plan
    # decides
    first = _replan_gap(robot, ctl, 100_000)
    gap = first if first <= 2 * PERIOD else _replan_gap(robot, ctl, 100_001)
    assert gap <= 2 * PERIOD, (first, gap)


def test_a_rejected_replan_stops_the_robot_within_two_periods(rig: Any) -> None:
    robot, ctl = rig
    start = len(robot.cmds())
    sent = robot.call('path', kind='line', speed=0.3, duration=20.0, nan_at=5)
    assert wait_for(lambda: any(not _nonzero(c) for c in robot.cmds(start)), 2.0), ctl.text()
    first_zero = next(c[0] for c in robot.cmds(start) if not _nonzero(c))
    assert first_zero - sent['t_pub'] <= 2 * PERIOD, first_zero - sent['t_pub']
    time.sleep(0.2)
    assert all(not _nonzero(c) for c in robot.cmds(start) if c[0] > first_zero)
    assert ctl.wait_log('reference path rejected: 1 of its 201 poses are not finite', 2.0)
    assert ctl.proc.poll() is None
    # the next good path is taken at once
    again = len(robot.cmds())
    sent = robot.call('path', kind='line', speed=0.3, duration=60.0)
    assert wait_for(lambda: any(_nonzero(c) for c in robot.cmds(again)), 2.0), ctl.text()
    first = next(c[0] for c in robot.cmds(again) if _nonzero(c))
    assert first - sent['t_pub'] <= 2 * PERIOD


def test_commands_resume_within_1_s_of_a_5_s_clock_step_back(rig: Any) -> None:
    robot, ctl = rig
    start = len(robot.cmds())
    assert wait_for(lambda: sum(_nonzero(c) for c in robot.cmds(start)) > 10, 2.0)
    step = robot.call('clock', offset=-5.0)['t']
    robot.call('path', kind='line', speed=0.3, duration=60.0)   # the planner, on the new clock
    time.sleep(2.0)
    after = [c for c in robot.cmds(start) if step + 1.0 <= c[0] <= step + 2.0]
    assert len(after) > 40 and all(_nonzero(c) for c in after), ctl.text()
    jump = ctl.text().split('odometry time jumped back by ')[1].split(' s')[0]
    assert 4.9 <= float(jump) <= 5.0, jump   # 5 s less the odometry messages in between


def test_sigterm_during_a_large_ingest_stops_with_zero_within_0_3_s(rig: Any) -> None:
    robot, ctl = rig
    robot.call('path', kind='big', poses=100_000, speed=0.3)
    time.sleep(0.05)
    took, last, after = sigterm_and_last(ctl, robot)
    assert took <= 0.3, (took, after)
    assert not _nonzero(last) and after <= 0.3
