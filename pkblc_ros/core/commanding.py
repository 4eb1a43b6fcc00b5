"""When a controller sends a zero command instead of the law's: one pure decision, and why.

A node gathers what it knows at a control step into a :class:`Situation` and asks
:func:`zero_reason`; None means "run the law", a :class:`ZeroReason` means "command zero (through
the rate limit), because ...". The checks run in a fixed order, the first that applies wins:

1. the odometry: none yet, or older (by arrival) than ``odom_timeout``;
2. the reference: none, the latest one rejected, or older (by arrival) than
   ``reference_timeout`` (0 = never stale);
3. the reference time ``tau`` of the odometry: before the path's start; after its end once the
   robot is at the goal (``at_goal``) or ``end_timeout`` seconds after the end (in between, the
   law keeps converging onto the final pose).
"""
from __future__ import annotations

import dataclasses
import enum


class ZeroReason(enum.Enum):
    """Why the command is zero (the value is the text logged)."""

    NO_ODOMETRY = 'no odometry yet'
    ODOMETRY_STALE = 'odometry is stale'
    NO_PATH = 'no reference path'
    PATH_REJECTED = 'the latest reference path was rejected'
    PATH_STALE = 'reference path is stale'
    NOT_STARTED = 'reference has not started'
    ENDED = 'reference has ended'
    PAUSED = 'paused by ~/enable'
    """Set by the node itself (its ``~/enable`` service), never by :func:`zero_reason`."""


class PathState(enum.Enum):
    """What the controller holds as its reference."""

    NONE = 'none'
    REJECTED = 'rejected'
    READY = 'ready'


@dataclasses.dataclass(frozen=True)
class Situation:
    """Everything :func:`zero_reason` looks at (times in seconds; ``now`` and the arrivals on one
    monotonic clock, ``tau`` and the span on the path's clock)."""

    now: float
    odom_received: float | None
    """Arrival of the latest odometry, None when none came (or it was reset)."""
    odom_timeout: float
    path: PathState
    path_received: float
    reference_timeout: float
    tau: float
    """Path time of the latest odometry (ignored unless ``path`` is READY)."""
    t_start: float
    t_end: float
    at_goal: bool
    """The robot is within the goal tolerance of the path's last pose."""
    end_timeout: float


def zero_reason(s: Situation) -> ZeroReason | None:
    """The reason to command zero now, or None to run the law (see the module docstring)."""
    if s.odom_received is None:
        return ZeroReason.NO_ODOMETRY
    if s.now - s.odom_received > s.odom_timeout:
        return ZeroReason.ODOMETRY_STALE
    if s.path is PathState.NONE:
        return ZeroReason.NO_PATH
    if s.path is PathState.REJECTED:
        return ZeroReason.PATH_REJECTED
    if s.reference_timeout > 0.0 and s.now - s.path_received > s.reference_timeout:
        return ZeroReason.PATH_STALE
    if s.tau < s.t_start:
        return ZeroReason.NOT_STARTED
    if s.tau > s.t_end and (s.at_goal or s.tau > s.t_end + s.end_timeout):
        return ZeroReason.ENDED
    return None
