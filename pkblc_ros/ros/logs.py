"""Warnings throttled per reason, with a period read at each call.

rclpy's ``throttle_duration_sec`` keys its filter on the call site and refuses a different
duration on a later call ("Logging filter parameters cannot be changed between calls"), so a
``warn_period`` changed at run time would crash the node, and two different problems from one call
site would share one throttle. :class:`ReasonThrottle` keeps one time per reason and reads the
period when it is asked; a warning let through after others were held says how many.
"""
from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any


class ReasonThrottle:
    """At most one warning per reason per ``period()`` seconds.

    Parameters
    ----------
    logger : anything with ``warning(text)`` (an rclpy logger).
    period : called at each warning: the current minimum time between two warnings of one
        reason (s), e.g. ``lambda: node.cfg.warn_period``.
    clock : monotonic time (s).
    """

    def __init__(self, logger: Any, period: Callable[[], float], *,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self._logger = logger
        self._period = period
        self._clock = clock
        self._last: dict[str, float] = {}
        self._held: dict[str, int] = {}

    def warn(self, reason: str, text: str) -> bool:
        """Log ``text`` unless ``reason`` was logged less than a period ago; True if logged."""
        now = self._clock()
        last = self._last.get(reason)
        if last is not None and now - last < self._period():
            self._held[reason] = self._held.get(reason, 0) + 1
            return False
        held = self._held.pop(reason, 0)
        self._last[reason] = now
        self._logger.warning(text if not held else f'{text} ({held} more since the last)')
        return True
