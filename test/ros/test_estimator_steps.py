"""The estimator node counts its steps from the first odometry's stamp (0 in lock-step, the run's
start in real time), a start announced again later restarts it there, a late start learns when
the fixes come, and a lost fix or gyro sample does not hold it up for ever."""
from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
import pytest
import rclpy
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import Imu

from pkblc_ros.ros.conversions import ns_to_time, time_to_ns
from pkblc_ros.ros.estimator_node import Estimator

STEP = 20_000_000      # dt = 0.02 s


@pytest.fixture
def estimator(monkeypatch: pytest.MonkeyPatch) -> Iterator[tuple[Estimator, list[Odometry]]]:
    context = rclpy.Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    node = Estimator(context=context)            # realistic_ekf: d_s = 2, a fix every 50 steps
    sent: list[Odometry] = []
    monkeypatch.setattr(node.pub, 'publish', lambda msg: sent.append(_copy(msg)))
    yield node, sent
    node.destroy_node()
    rclpy.try_shutdown(context=context)


def _copy(msg: Odometry) -> Odometry:
    out = Odometry()
    out.header.stamp.sec, out.header.stamp.nanosec = msg.header.stamp.sec, msg.header.stamp.nanosec
    out.pose.pose.position.x = msg.pose.pose.position.x
    return out


def _posed(msg: Any, stamp: int, x: float) -> Any:
    """An Odometry or a PoseWithCovarianceStamped at (x, 0), heading 0, stamped ``stamp``."""
    ns_to_time(stamp, msg.header.stamp)
    msg.pose.pose.position.x = float(x)
    msg.pose.pose.orientation.w = 1.0
    return msg


def _odom(stamp: int, x: float) -> Odometry:
    out: Odometry = _posed(Odometry(), stamp, x)
    return out


def _imu(stamp: int) -> Imu:
    msg = Imu()
    ns_to_time(stamp, msg.header.stamp)
    return msg


@pytest.mark.parametrize('origin', [0, 1_765_000_000_123_456_789])
def test_steps_count_from_the_first_odometry(estimator: Any, origin: int) -> None:
    node, sent = estimator
    node._on_imu(_imu(origin))              # step 0's gyro sample can come before any odometry
    node._on_odom(_odom(origin, 0.0))
    node._on_odom(_odom(origin + STEP, 0.01))
    assert node.origin == origin and node.next == 2
    assert [time_to_ns(m.header.stamp) for m in sent] == [origin, origin + STEP]
    assert math.isclose(sent[1].pose.pose.position.x, 0.01, abs_tol=1e-3)


def test_a_start_announced_again_restarts_the_filter(estimator: Any) -> None:
    node, sent = estimator
    first = 1_765_000_000_000_000_000
    node._on_odom(_odom(first, 0.0))        # step 0 announced; nobody answered in time
    again = first + 61 * STEP
    node._on_odom(_odom(again, 0.0))        # announced again, later: that is step 0
    node._on_imu(_imu(again))
    node._on_odom(_odom(again + STEP, 0.01))
    assert node.origin == again and node.next == 2
    assert [time_to_ns(m.header.stamp) for m in sent] == [first, again, again + STEP]


def _fix(stamp: int, x: float) -> PoseWithCovarianceStamped:
    out: PoseWithCovarianceStamped = _posed(PoseWithCovarianceStamped(), stamp, x)
    return out


def _drive(node: Estimator, base: int, first: int, last: int, lost_fix: int = -1,
           lost_imu: int = -1) -> None:
    """A simulator's steps first..last (its own count from 0, stamped base + k STEP) as it
    publishes them: the gyro sample of step k - 1, the fix taken at step k - d_s when that is a
    multiple of 50 (realistic_ekf: d_s = 2), the odometry of step k; moving at 0.5 m/s."""
    for k in range(first, last + 1):
        if k - 1 >= first and k - 1 != lost_imu:
            node._on_imu(_imu(base + (k - 1) * STEP))
        i = k - 2
        if i >= 0 and i % 50 == 0 and i != lost_fix:
            node._on_fix(_fix(base + i * STEP, 0.01 * i))
        node._on_odom(_odom(base + k * STEP, 0.01 * k))


def test_a_filter_started_after_step_0_learns_when_the_fixes_come(estimator: Any) -> None:
    # started at the simulator's step 7: its step 43 is the simulator's 50, the first fix; it
    # waits for a fix at its step 0 until that one comes, then answers every step
    node, sent = estimator
    base = 1_765_000_000_000_000_000
    _drive(node, base, 7, 130)
    assert node.fix_phase == 43
    assert [time_to_ns(m.header.stamp) for m in sent] == [base + k * STEP for k in range(7, 131)]
    assert math.isclose(sent[-1].pose.pose.position.x, 1.30, abs_tol=5e-3)


def test_a_lost_fix_or_gyro_sample_does_not_stop_the_filter(estimator: Any) -> None:
    node, sent = estimator
    base = 1_765_000_000_000_000_000
    _drive(node, base, 0, 60, lost_fix=50, lost_imu=70)
    assert len(sent) >= 58     # the step whose fix was lost waited for LOST_AFTER steps only
    _drive(node, base, 61, 150, lost_imu=70)
    assert [time_to_ns(m.header.stamp) for m in sent] == [base + k * STEP for k in range(151)]
    assert math.isclose(sent[-1].pose.pose.position.x, 1.50, abs_tol=5e-3)
    assert not node.gyro and not node.fixes          # nothing held that can no longer be used
