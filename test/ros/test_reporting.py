"""The /diagnostics and ~/local_plan messages (built without DDS)."""
from __future__ import annotations

import dataclasses

from diagnostic_msgs.msg import DiagnosticStatus
import numpy as np

from pkblc_ros.core.health import assess, DiagnosticsParams, HealthRecord
from pkblc_ros.core.trajectories import make_trajectory
from pkblc_ros.ros.conversions import (path_to_timed_path, quaternion_to_yaw, time_to_ns,
                                       trajectory_to_path)
from pkblc_ros.ros.reporting import diagnostic_array, local_plan

REC = HealthRecord(odom_age=0.01, odom_rate=50.0, odom_timeout=0.25, has_path=True,
                   tau=3.0, t_start=0.0, t_end=60.0, reference_stale=False, zero_reason='',
                   commands=50, saturated=0, rate_limited=0, max_error=0.5, last_error=0.4)


def test_diagnostic_array_has_one_status_per_item_with_its_level() -> None:
    items = assess(dataclasses.replace(REC, odom_age=1.0), DiagnosticsParams())
    msg = diagnostic_array(items, node_name='controller', hardware_id='robot1',
                           stamp_ns=1_700_000_000_250_000_000)
    assert time_to_ns(msg.header.stamp) == 1_700_000_000_250_000_000
    by_name = {s.name: s for s in msg.status}
    assert list(by_name) == [f'controller: {i.name}' for i in items]
    assert by_name['controller: odometry'].level == DiagnosticStatus.ERROR
    assert by_name['controller: tracking'].level == DiagnosticStatus.WARN
    assert by_name['controller: reference'].level == DiagnosticStatus.OK
    assert all(s.hardware_id == 'robot1' for s in msg.status)
    values = {kv.key: kv.value for kv in by_name['controller: tracking'].values}
    assert values == {'max position error [m]': '0.5', 'position error [m]': '0.4'}
    assert by_name['controller: odometry'].message.startswith('stale: 1.00 s old')


def test_local_plan_is_the_next_two_seconds_stamped_when_to_be_there() -> None:
    traj = make_trajectory('figure_eight')
    origin = 1_700_000_000_000_000_000
    path, got_origin = path_to_timed_path(trajectory_to_path(traj, start_ns=origin, spacing=0.02,
                                                             frame_id='odom'))
    msg = local_plan(path, origin_ns=got_origin, tau=10.0, frame_id='odom',
                     stamp_ns=origin + 10_000_000_000)
    assert msg.header.frame_id == 'odom' and len(msg.poses) == 21
    stamps = np.array([time_to_ns(p.header.stamp) - origin for p in msg.poses]) * 1e-9
    assert np.allclose(stamps, np.linspace(10.0, 12.0, 21), atol=1e-9)
    ref = traj.sample(stamps)
    xy = np.array([[p.pose.position.x, p.pose.position.y] for p in msg.poses])
    assert np.abs(xy - np.stack((ref.x, ref.y), axis=1)).max() < 1e-6
    yaw = np.array([quaternion_to_yaw(p.pose.orientation.x, p.pose.orientation.y,
                                      p.pose.orientation.z, p.pose.orientation.w)
                    for p in msg.poses])
    assert np.abs(np.angle(np.exp(1j * (yaw - ref.theta)))).max() < 1e-6
    done = local_plan(path, origin_ns=got_origin, tau=path.t_end + 1.0, frame_id='odom',
                      stamp_ns=origin)
    assert len(done.poses) == 0 and done.header.frame_id == 'odom'
