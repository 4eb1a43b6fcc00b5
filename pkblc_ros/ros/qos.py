"""The QoS profiles of the controller's topics (used by the controller, its path receiver and the
bring-up's own node). The other nodes (kinematic_sim, reference, estimator, recorder, replay) build
their own profiles; docs/ros.md's topic tables give every topic's QoS.

* :data:`COMMAND`: reliable, volatile, depth 10 (``cmd_vel``, ``wheel_speeds``), like
  ros2_control's controllers expect;
* :data:`SENSOR`: best-effort, volatile, depth 10 (odometry: a best-effort reader matches reliable
  and best-effort writers, so any robot's odometry is received);
* :data:`LATCHED`: reliable, transient-local, depth 1 (``reference/path``: a late subscriber gets
  the latest plan, as Nav2's ``plan`` topic does);
* :data:`TRACKING`: reliable, volatile, depth 100 (the controller's ``~/tracking`` rows, so a
  recorder misses none).
"""
from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy


def _profile(depth: int, reliability: ReliabilityPolicy,
             durability: DurabilityPolicy = DurabilityPolicy.VOLATILE) -> QoSProfile:
    return QoSProfile(depth=depth, reliability=reliability, durability=durability,
                      history=HistoryPolicy.KEEP_LAST)


COMMAND = _profile(10, ReliabilityPolicy.RELIABLE)
SENSOR = _profile(10, ReliabilityPolicy.BEST_EFFORT)
LATCHED = _profile(1, ReliabilityPolicy.RELIABLE, DurabilityPolicy.TRANSIENT_LOCAL)
TRACKING = _profile(100, ReliabilityPolicy.RELIABLE)

DURABILITIES = ('transient_local', 'volatile')


def path_qos(durability: str) -> QoSProfile:
    """The reference path's profile with the given durability: :data:`LATCHED`, or the same
    volatile (a planner's plan topic, which a transient-local reader does not match)."""
    if durability == 'transient_local':
        return _profile(1, ReliabilityPolicy.RELIABLE, DurabilityPolicy.TRANSIENT_LOCAL)
    if durability == 'volatile':
        return _profile(1, ReliabilityPolicy.RELIABLE, DurabilityPolicy.VOLATILE)
    raise ValueError(f'durability {durability!r} must be one of {", ".join(DURABILITIES)}')
