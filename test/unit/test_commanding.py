"""The zero-command decision: each reason in its place, in order, without DDS."""
from __future__ import annotations

import dataclasses

import pytest

from pkblc_ros.core.commanding import PathState, Situation, zero_reason, ZeroReason

GOOD = Situation(now=100.0, odom_received=99.99, odom_timeout=0.25, path=PathState.READY,
                 path_received=50.0, reference_timeout=0.0, tau=5.0, t_start=0.0, t_end=10.0,
                 at_goal=False, end_timeout=10.0)


def test_a_fresh_odometry_inside_the_path_runs_the_law() -> None:
    assert zero_reason(GOOD) is None


@pytest.mark.parametrize('change, reason', [
    ({'odom_received': None}, ZeroReason.NO_ODOMETRY),
    ({'odom_received': 99.7}, ZeroReason.ODOMETRY_STALE),
    ({'path': PathState.NONE}, ZeroReason.NO_PATH),
    ({'path': PathState.REJECTED}, ZeroReason.PATH_REJECTED),
    ({'reference_timeout': 30.0}, ZeroReason.PATH_STALE),
    ({'tau': -0.1}, ZeroReason.NOT_STARTED),
    ({'tau': 10.1, 'at_goal': True}, ZeroReason.ENDED),
    ({'tau': 20.5}, ZeroReason.ENDED),
])
def test_each_reason(change: dict, reason: ZeroReason) -> None:
    assert zero_reason(dataclasses.replace(GOOD, **change)) is reason


def test_after_the_end_the_law_converges_until_the_goal_or_the_timeout() -> None:
    assert zero_reason(dataclasses.replace(GOOD, tau=10.5)) is None
    assert zero_reason(dataclasses.replace(GOOD, tau=19.9)) is None
    assert zero_reason(dataclasses.replace(GOOD, tau=10.5, end_timeout=0.0)) is ZeroReason.ENDED


def test_the_odometry_comes_first_then_the_path_then_its_time() -> None:
    worst = dataclasses.replace(GOOD, odom_received=None, path=PathState.REJECTED, tau=-1.0)
    assert zero_reason(worst) is ZeroReason.NO_ODOMETRY
    assert zero_reason(dataclasses.replace(worst, odom_received=99.99)) is \
        ZeroReason.PATH_REJECTED
    assert zero_reason(dataclasses.replace(worst, odom_received=99.99,
                                           path=PathState.READY)) is ZeroReason.NOT_STARTED
    # a stale path is only stale with a timeout
    assert zero_reason(dataclasses.replace(GOOD, reference_timeout=60.0)) is None
