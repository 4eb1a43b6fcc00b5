"""Diagnostics levels from a controller's record, the zero-command log lines and the per-reason
warning throttle."""
from __future__ import annotations

import dataclasses
import math

import pytest

from pkblc_ros.core.commanding import ZeroReason
from pkblc_ros.core.health import (assess, DiagnosticsParams, ERROR, HealthRecord, INACTIVE, OK,
                                   reason_level, WARN, ZeroCommandLog)
from pkblc_ros.errors import ConfigError
from pkblc_ros.ros.logs import ReasonThrottle

P = DiagnosticsParams()
TRACKING = HealthRecord(odom_age=0.01, odom_rate=50.0, odom_timeout=0.25,
                        has_path=True, tau=3.0, t_start=0.0, t_end=60.0, reference_stale=False,
                        zero_reason='', commands=50, saturated=0, rate_limited=0, max_error=0.02,
                        last_error=0.01)


def levels(rec: HealthRecord, params: DiagnosticsParams = P) -> dict[str, int]:
    return {item.name: item.level for item in assess(rec, params)}


def test_a_robot_tracking_well_is_ok_everywhere() -> None:
    items = assess(TRACKING, P)
    assert [i.name for i in items] == ['odometry', 'reference', 'command', 'limits', 'tracking']
    assert all(i.level == OK for i in items), items
    ref = dict(items[1].values)
    assert ref['state'] == 'tracking' and float(ref['time left [s]']) == pytest.approx(57.0)
    assert dict(items[0].values)['rate [Hz]'] == '50'


@pytest.mark.parametrize('change, item, level', [
    ({'odom_age': math.inf, 'odom_rate': math.nan}, 'odometry', ERROR),
    ({'odom_age': 0.3}, 'odometry', ERROR),                      # beyond odom_timeout 0.25
    ({'odom_age': 0.15}, 'odometry', WARN),                      # beyond odom_age_warn 0.1
    ({'odom_rate': 5.0}, 'odometry', WARN),                      # 5 Hz < 10 Hz
    ({'odom_rate': math.nan}, 'odometry', WARN),                 # a rate unknown
    ({'reference_stale': True, 'zero_reason': 'reference path is stale'}, 'reference', ERROR),
    ({'zero_reason': 'reference path is stale'}, 'command', ERROR),
    ({'zero_reason': 'odometry is stale'}, 'command', ERROR),
    ({'zero_reason': 'no odometry yet'}, 'command', ERROR),
    ({'zero_reason': 'something new'}, 'command', WARN),
    ({'zero_reason': ZeroReason.PAUSED.value}, 'command', OK),
    ({'zero_reason': INACTIVE}, 'command', OK),
    ({'zero_reason': 'reference has ended', 'tau': 61.0}, 'command', OK),
    ({'saturated': 25}, 'limits', WARN),                          # 50 % >= saturation_warn
    ({'saturated': 24}, 'limits', OK),
    ({'rate_limited': 40}, 'limits', WARN),
    ({'max_error': 0.3}, 'tracking', WARN),                       # > error_warn 0.25 m
    ({'max_error': 1.5}, 'tracking', ERROR),                      # > error_error 1.0 m
    ({'max_error': math.nan, 'commands': 0}, 'tracking', OK),
])
def test_each_item_changes_level_at_its_threshold(change: dict[str, object], item: str,
                                                  level: int) -> None:
    got = levels(dataclasses.replace(TRACKING, **change))   # type: ignore[arg-type]
    assert got[item] == level
    assert all(v == OK for k, v in got.items() if k not in (item, 'command', 'reference'))


def test_reference_states() -> None:
    def state(**change: object) -> str:
        item = assess(dataclasses.replace(TRACKING, **change), P)[1]   # type: ignore[arg-type]
        return dict(item.values)['state']
    assert state(has_path=False, tau=math.nan, t_start=math.nan, t_end=math.nan) == 'none'
    assert state(tau=-2.0) == 'waiting' and state(tau=61.0) == 'ended'
    assert state(tau=math.nan) == 'held'
    ended = assess(dataclasses.replace(TRACKING, tau=61.0), P)[1]
    assert dict(ended.values)['time left [s]'] == '0'


def test_thresholds_are_parameters() -> None:
    loose = DiagnosticsParams(error_warn=0.5, error_error=2.0, odom_rate_warn=0.0)
    rec = dataclasses.replace(TRACKING, max_error=1.5, odom_rate=1.0)
    assert levels(rec, loose)['tracking'] == WARN and levels(rec, loose)['odometry'] == OK
    with pytest.raises(ConfigError, match='error_error with value 0.1 must be greater than or '
                                          'equal to diagnostics.error_warn'):
        DiagnosticsParams(error_error=0.1)


def test_reason_levels() -> None:
    assert reason_level('') == OK and reason_level('no reference path') == OK
    assert reason_level('odometry rejected') == ERROR
    assert reason_level('the latest reference path was rejected') == ERROR
    levels = {r: reason_level(r.value) for r in ZeroReason}
    assert levels == {ZeroReason.NO_ODOMETRY: ERROR, ZeroReason.ODOMETRY_STALE: ERROR,
                      ZeroReason.NO_PATH: OK, ZeroReason.PATH_REJECTED: ERROR,
                      ZeroReason.PATH_STALE: ERROR, ZeroReason.NOT_STARTED: OK,
                      ZeroReason.ENDED: OK, ZeroReason.PAUSED: OK}


def test_zero_command_log_says_once_what_stopped_and_what_cleared() -> None:
    log = ZeroCommandLog()
    assert log.tracking(0.0) is None
    assert log.zero('odometry is stale', 1.0) == 'zero command: odometry is stale'
    assert log.zero('odometry is stale', 1.5) is None
    assert log.zero('reference has ended', 2.0) == 'zero command: reference has ended'
    assert log.tracking(3.25) == 'tracking again after 2.2 s: reference has ended cleared'
    assert log.tracking(3.5) is None
    assert log.zero('no odometry yet', 4.0) is not None
    assert log.tracking(4.5) == 'tracking again after 0.5 s: no odometry yet cleared'


class _Logger:
    def __init__(self) -> None:
        self.lines: list[str] = []

    def warning(self, text: str) -> None:
        self.lines.append(text)


def test_throttle_is_per_reason_and_reads_the_period_at_each_call() -> None:
    now = [0.0]
    period = [2.0]
    log = _Logger()
    t = ReasonThrottle(log, lambda: period[0], clock=lambda: now[0])
    assert t.warn('nan', 'odometry rejected')
    assert t.warn('frame', 'odometry in frame map')   # another reason: not held by the first
    now[0] = 1.0
    assert not t.warn('nan', 'odometry rejected')
    assert not t.warn('nan', 'odometry rejected')
    period[0] = 0.5    # warn_period changed at run time: the next call uses it
    assert t.warn('nan', 'odometry rejected again')
    assert log.lines == ['odometry rejected', 'odometry in frame map',
                         'odometry rejected again (2 more since the last)']
    now[0] = 1.2
    assert not t.warn('nan', 'x')           # 0.2 s after its last, period 0.5 s
    assert t.warn('frame', 'y')             # 1.2 s after its last
