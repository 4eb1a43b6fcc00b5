"""DDS on this machine: a ROS domain id of the run's own (no rclpy import here).

Used by the test suite's conftest, ``pkblc-bringup`` and the benchmark scripts, so parallel runs
on one machine never share a domain: each claims a free id in 1..100 with a lock file held for the
life of the process.
"""
from __future__ import annotations

import fcntl
import os
import time
from typing import IO

from pkblc_ros.errors import ConfigError

_DOMAIN_LOCK: IO[str] | None = None


def claim_domain() -> int:
    """A ROS domain id (1..100) that no other run on this machine holds (lock file)."""
    global _DOMAIN_LOCK
    start = (os.getpid() + time.time_ns() // 1000) % 100
    for i in range(100):
        dom = (start + i) % 100 + 1
        f = open(f'/tmp/pkblc_ros_domain_{dom}.lock', 'w')  # noqa: SIM115 (held for the run)
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            f.close()
            continue
        _DOMAIN_LOCK = f
        return dom
    raise ConfigError('no free ROS domain id in 1..100; set ROS_DOMAIN_ID')
