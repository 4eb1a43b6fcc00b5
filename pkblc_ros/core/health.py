"""A controller's health: cheap counters on the hot path, then OK / WARN / ERROR per item.

The controller counts as it runs (integer counters and the period's largest position error: no
allocation on the hot path), and once a period (1 s) it fills a :class:`HealthRecord` and calls
:func:`assess`, which decides the level of each item from :class:`DiagnosticsParams`:

- ``odometry``: ERROR when none came yet or the latest is older than ``odom_timeout`` (the
  command is zero); WARN when it is older than ``odom_age_warn`` or its rate is below
  ``odom_rate_warn``.
- ``reference``: ERROR when the path is stale (``reference_timeout``); otherwise OK, with its state
  (none, waiting, tracking, ended) and the time left.
- ``command``: the current zero-command reason; ERROR for a fault (odometry missing or stale, a
  stale or rejected reference), OK for a benign reason, WARN for any other.
- ``limits``: WARN when at least ``saturation_warn`` of the period's commands were saturated, or
  ``rate_limit_warn`` of them rate-limited.
- ``tracking``: WARN when the period's largest position error is above ``error_warn``, ERROR above
  ``error_error``.

Benign zero-command reasons (:data:`BENIGN_REASONS`: no path yet, not started, ended, paused by
``~/enable``, inactive) are OK: the robot stands still on purpose. On the ROS side,
:mod:`pkblc_ros.ros.supervision` runs the period and
:func:`pkblc_ros.ros.reporting.diagnostic_array` turns the items into a
diagnostic_msgs/DiagnosticArray.

:class:`ZeroCommandLog` decides the log lines when commanding stops and resumes
(``zero command: odometry is stale`` ... ``tracking again after 1.3 s: odometry is stale
cleared``).
"""
from __future__ import annotations

import dataclasses
import math

from pkblc_ros.core.commanding import ZeroReason
from pkblc_ros.core.params import Params, spec

OK, WARN, ERROR = 0, 1, 2
"""The levels of diagnostic_msgs/DiagnosticStatus."""

LEVEL_NAMES = {OK: 'OK', WARN: 'WARN', ERROR: 'ERROR'}

INACTIVE = 'inactive'
"""The reason shown while the node is not active (it then sends nothing)."""
BENIGN_REASONS = frozenset({ZeroReason.NO_PATH.value, ZeroReason.NOT_STARTED.value,
                            ZeroReason.ENDED.value, ZeroReason.PAUSED.value, INACTIVE})
"""Zero-command reasons that are not faults: the command is zero on purpose."""

FAULT_WORDS = ('odometry', 'stale', 'rejected')
"""A zero-command reason naming one of these (no odometry yet, odometry is stale, reference path
is stale, the latest reference path was rejected) is a fault: ERROR."""


@dataclasses.dataclass(frozen=True)
class DiagnosticsParams(Params):
    """Thresholds of the controller's ``/diagnostics`` (see the module docstring)."""

    PREFIX = 'diagnostics'

    period: float = spec(1.0, description='time between /diagnostics messages', unit='s',
                         gt=0.0, read_only=True)
    hardware_id: str = spec('', description='hardware_id of every status; empty = the '
                            "node's namespace, else its name", read_only=True)
    odom_rate_warn: float = spec(10.0, description='WARN when odometry arrives slower than '
                                 'this; 0 = never', unit='Hz', gt_eq=0.0)
    odom_age_warn: float = spec(0.1, description='WARN when the latest odometry is older than '
                                'this (ERROR beyond odom_timeout, where the command is zero)',
                                unit='s', gt=0.0)
    saturation_warn: float = spec(0.5, description='WARN when at least this share of a '
                                  "period's commands were saturated", gt=0.0, lt_eq=1.0)
    rate_limit_warn: float = spec(0.5, description='WARN when at least this share of a '
                                  "period's commands were rate-limited", gt=0.0, lt_eq=1.0)
    error_warn: float = spec(0.25, description="WARN when a period's largest position error "
                             'exceeds this', unit='m', gt=0.0)
    error_error: float = spec(1.0, description="ERROR when a period's largest position error "
                              'exceeds this', unit='m', gt=0.0)

    def _check(self) -> list[str]:
        if self.error_error < self.error_warn:
            return [f'diagnostics.error_error with value {self.error_error!r} must be greater '
                    f'than or equal to diagnostics.error_warn ({self.error_warn!r})']
        return []


@dataclasses.dataclass(frozen=True)
class HealthRecord:
    """The controller's state over one diagnostics period.

    Attributes
    ----------
    odom_age : time since the latest odometry arrived (s); ``inf`` when none came yet.
    odom_rate : the odometry's arrival rate (Hz; NaN when unknown).
    odom_timeout : the controller's odometry timeout (s).
    has_path : a reference path is held.
    tau : the current reference time (s, the path's clock; NaN when unknown).
    t_start, t_end : the path's span (s; NaN without a path).
    reference_stale : the path is older than ``reference_timeout``.
    zero_reason : why the command is zero now; ``''`` while tracking.
    commands, saturated, rate_limited : tracking commands of the period, and how many of them
        saturation / the rate limit changed.
    max_error : the period's largest position error (m; NaN when no tracking command).
    last_error : the latest position error (m; NaN before the first tracking command).
    """

    odom_age: float
    odom_rate: float
    odom_timeout: float
    has_path: bool
    tau: float
    t_start: float
    t_end: float
    reference_stale: bool
    zero_reason: str
    commands: int
    saturated: int
    rate_limited: int
    max_error: float
    last_error: float


@dataclasses.dataclass(frozen=True)
class HealthItem:
    """One diagnostic item: its name, level, one-line message and key/values (strings)."""

    name: str
    level: int
    message: str
    values: tuple[tuple[str, str], ...]


def _fmt(value: float, digits: int = 3) -> str:
    return 'nan' if math.isnan(value) else ('inf' if math.isinf(value) else
                                            f'{value:.{digits}g}')


def reason_level(reason: str) -> int:
    """The level of a zero-command reason: OK while tracking or for a benign reason, ERROR for
    a fault (:data:`FAULT_WORDS`), WARN otherwise."""
    if not reason or reason in BENIGN_REASONS:
        return OK
    if any(word in reason for word in FAULT_WORDS):
        return ERROR
    return WARN


def assess(rec: HealthRecord, params: DiagnosticsParams) -> list[HealthItem]:
    """OK / WARN / ERROR of each item (``odometry``, ``reference``, ``command``, ``limits``,
    ``tracking``) from one period's record; the rules are in the module docstring."""
    items = []
    # odometry
    rate = rec.odom_rate
    if math.isinf(rec.odom_age):
        level, msg = ERROR, 'no odometry yet'
    elif rec.odom_age > rec.odom_timeout:
        level, msg = ERROR, f'stale: {rec.odom_age:.2f} s old (timeout {rec.odom_timeout:g} s)'
    elif rec.odom_age > params.odom_age_warn:
        level, msg = WARN, f'late: {rec.odom_age:.3f} s old (warn {params.odom_age_warn:g} s)'
    elif params.odom_rate_warn > 0.0 and not rate >= params.odom_rate_warn:
        level, msg = WARN, f'slow: {rate:.1f} Hz (warn below {params.odom_rate_warn:g} Hz)'
    else:
        level, msg = OK, f'{rate:.1f} Hz'
    items.append(HealthItem('odometry', level, msg, (
        ('rate [Hz]', _fmt(rate)), ('age [s]', _fmt(rec.odom_age)),
        ('timeout [s]', _fmt(rec.odom_timeout)))))
    # reference
    left = rec.t_end - rec.tau if rec.has_path else math.nan
    if not rec.has_path:
        state, level = 'none', OK
        msg = 'no reference path'
    elif rec.reference_stale:
        state, level = 'stale', ERROR
        msg = 'reference path is stale'
    elif math.isnan(rec.tau):
        state, level = 'held', OK
        msg = 'held, no odometry to evaluate it at'
    elif rec.tau < rec.t_start:
        state, level = 'waiting', OK
        msg = f'starts in {rec.t_start - rec.tau:.2f} s'
    elif rec.tau > rec.t_end:
        state, level = 'ended', OK
        msg = 'ended'
    else:
        state, level = 'tracking', OK
        msg = f'{left:.2f} s left'
    shown_left = left if math.isnan(left) else max(left, 0.0)
    items.append(HealthItem('reference', level, msg, (
        ('state', state), ('time left [s]', _fmt(shown_left)))))
    # command
    level = reason_level(rec.zero_reason)
    msg = f'zero command: {rec.zero_reason}' if rec.zero_reason else 'tracking'
    items.append(HealthItem('command', level, msg, (
        ('zero command reason', rec.zero_reason or 'none'), ('commands', str(rec.commands)))))
    # limits
    sat = rec.saturated / rec.commands if rec.commands else 0.0
    lim = rec.rate_limited / rec.commands if rec.commands else 0.0
    level, parts = OK, []
    if rec.commands and sat >= params.saturation_warn:
        level = WARN
        parts.append(f'saturated {sat:.0%} of commands')
    if rec.commands and lim >= params.rate_limit_warn:
        level = WARN
        parts.append(f'rate-limited {lim:.0%} of commands')
    items.append(HealthItem('limits', level, '; '.join(parts) or 'within limits', (
        ('saturated share', _fmt(sat)), ('rate-limited share', _fmt(lim)))))
    # tracking error
    err = rec.max_error
    if math.isnan(err):
        level, msg = OK, 'no tracking command this period'
    elif err > params.error_error:
        level, msg = ERROR, f'position error {err:.3f} m (error above {params.error_error:g} m)'
    elif err > params.error_warn:
        level, msg = WARN, f'position error {err:.3f} m (warn above {params.error_warn:g} m)'
    else:
        level, msg = OK, f'position error {err:.3f} m'
    items.append(HealthItem('tracking', level, msg, (
        ('max position error [m]', _fmt(err)), ('position error [m]', _fmt(rec.last_error)))))
    return items


class ZeroCommandLog:
    """The log lines when commanding stops and resumes, one per change.

    :meth:`zero` gives ``'zero command: <reason>'`` when the reason changes (None otherwise);
    :meth:`tracking` gives ``'tracking again after N s: <reason> cleared'`` on the first tracking
    command after zero commands (N counted from the first zero command, <reason> the last one).
    """

    __slots__ = ('reason', 'since')

    def __init__(self) -> None:
        self.reason = ''
        self.since = math.nan

    def zero(self, reason: str, now: float) -> str | None:
        if reason == self.reason:
            return None
        if not self.reason:
            self.since = now
        self.reason = reason
        return f'zero command: {reason}'

    def tracking(self, now: float) -> str | None:
        if not self.reason:
            return None
        text = f'tracking again after {now - self.since:.1f} s: {self.reason} cleared'
        self.reason = ''
        return text
