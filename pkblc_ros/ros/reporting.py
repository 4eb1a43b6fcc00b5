"""What the controller reports about itself: ``/diagnostics`` and ``~/local_plan`` messages.

The decisions are in the core (:func:`pkblc_ros.core.health.assess`,
:func:`pkblc_ros.core.plans.plan_window`); this module only builds the messages.

``/diagnostics`` follows diagnostic_updater's convention, so diagnostic_aggregator and
rqt_robot_monitor group it like any driver's: one DiagnosticStatus per item, named
``<node>: <item>`` (``controller: odometry``), with the node's ``hardware_id`` and the item's
key/values.
"""
from __future__ import annotations

from collections.abc import Sequence

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from nav_msgs.msg import Path

from pkblc_ros.core.health import HealthItem
from pkblc_ros.core.plans import plan_window
from pkblc_ros.core.trajectories import Trajectory
from pkblc_ros.ros.conversions import ns_to_time, waypoints_to_path

_LEVELS = (DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR,
           DiagnosticStatus.STALE)


def diagnostic_array(items: Sequence[HealthItem], *, node_name: str, hardware_id: str,
                     stamp_ns: int) -> DiagnosticArray:
    """A DiagnosticArray of one status per item (see the module docstring)."""
    msg = DiagnosticArray()
    ns_to_time(max(stamp_ns, 0), msg.header.stamp)
    statuses = []
    for item in items:
        status = DiagnosticStatus()
        status.level = _LEVELS[item.level]
        status.name = f'{node_name}: {item.name}'
        status.message = item.message
        status.hardware_id = hardware_id
        status.values = [KeyValue(key=k, value=v) for k, v in item.values]
        statuses.append(status)
    msg.status = statuses
    return msg


def local_plan(traj: Trajectory, *, origin_ns: int, tau: float, frame_id: str, stamp_ns: int,
               horizon: float = 2.0, spacing: float = 0.1) -> Path:
    """The next ``horizon`` seconds of the reference from reference time ``tau``, each pose
    stamped with the time the robot should be there (``origin_ns + t``); the header carries
    ``stamp_ns`` (now). Empty after the end of the path."""
    t, x, y, theta = plan_window(traj, tau, horizon=horizon, spacing=spacing)
    msg = waypoints_to_path(t, x, y, theta, start_ns=origin_ns, frame_id=frame_id)
    ns_to_time(max(stamp_ns, 0), msg.header.stamp)
    return msg
