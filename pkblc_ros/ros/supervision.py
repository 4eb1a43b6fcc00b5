"""The controller's reports while it is configured: ``/diagnostics`` and ``~/local_plan``.

:class:`Supervision` owns the two publishers and their steady-clock timers (created at configure,
destroyed at cleanup; the controller's waiter calls them on its own thread, without an executor
pass). Once a period it reads the controller's counters (cumulative, so the hot
path only increments them; the period's shares are differences) and asks
:func:`pkblc_ros.core.health.assess` for the levels; the local plan is built only while
``~/local_plan`` has a subscriber.
"""
from __future__ import annotations

import math
import time
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Path
from rclpy.clock import Clock, ClockType

from pkblc_ros.core.commanding import ZeroReason
from pkblc_ros.core.health import assess, DiagnosticsParams, HealthRecord
from pkblc_ros.ros import qos
from pkblc_ros.ros.reporting import diagnostic_array, local_plan

DIAGNOSTICS = '/diagnostics'
LOCAL_PLAN = '~/local_plan'


class Supervision:
    """Diagnostics and local plan of one configured controller (see the module docstring)."""

    def __init__(self, node: Any, params: DiagnosticsParams, *, plan_period: float) -> None:
        self.node = node
        self.params = params
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.diag_pub = node.create_publisher(DiagnosticArray, DIAGNOSTICS, qos.COMMAND)
        self.plan_pub = node.create_publisher(Path, LOCAL_PLAN, qos.COMMAND)
        self._seen = (node.commands, node.saturated_count, node.limited_count)
        self.timers = [node.create_timer(params.period, self.publish_diagnostics, clock=steady),
                       node.create_timer(plan_period, self.publish_local_plan, clock=steady)]

    def destroy(self) -> None:
        for timer in self.timers:
            self.node.destroy_timer(timer)
        self.node.destroy_publisher(self.diag_pub)
        self.node.destroy_publisher(self.plan_pub)

    def record(self, now: float) -> HealthRecord:
        """The controller's state over the period since the last call."""
        n = self.node
        commands, saturated, limited = n.commands, n.saturated_count, n.limited_count
        c0, s0, l0 = self._seen
        self._seen = (commands, saturated, limited)
        path = n.path
        tau = ((n.odom_ns - n.path_origin_ns) * 1e-9 if path is not None and n.odom is not None
               else math.nan)
        reason = n.status_reason()
        max_error = n.take_max_error()
        return HealthRecord(
            odom_age=(now - n.odom_received) if n.odom_received is not None else math.inf,
            odom_rate=1.0 / n._odom_interval if n._odom_interval > 0.0 else math.nan,
            odom_timeout=n.cfg.odom_timeout, has_path=path is not None, tau=tau,
            t_start=path.t_start if path is not None else math.nan,
            t_end=path.t_end if path is not None else math.nan,
            reference_stale=n.zero_reason is ZeroReason.PATH_STALE, zero_reason=reason,
            commands=commands - c0, saturated=saturated - s0, rate_limited=limited - l0,
            max_error=max_error, last_error=n.last_error)

    def publish_diagnostics(self) -> None:
        n = self.node
        items = assess(self.record(time.monotonic()), self.params)
        hardware_id = self.params.hardware_id or n.get_namespace().strip('/') or n.get_name()
        self.diag_pub.publish(diagnostic_array(
            items, node_name=n.get_name(), hardware_id=hardware_id,
            stamp_ns=n.get_clock().now().nanoseconds))

    def publish_local_plan(self) -> None:
        n = self.node
        path = n.path
        if path is None or n.odom is None or not self.plan_pub.get_subscription_count():
            return
        tau = (n.odom_ns - n.path_origin_ns) * 1e-9
        self.plan_pub.publish(local_plan(
            path, origin_ns=n.path_origin_ns, tau=tau, frame_id=n.path_frame(),
            stamp_ns=n.get_clock().now().nanoseconds, horizon=n.cfg.local_plan_horizon))
