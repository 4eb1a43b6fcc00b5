"""Test-wide environment: loopback-only DDS on a domain of this run's own, checked fields."""
from __future__ import annotations

import fcntl
import os

# before numpy loads: one BLAS thread (small solves are far slower with threads on 2 busy cores)
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
os.environ.setdefault('OMP_NUM_THREADS', '1')

import pytest  # noqa: E402 (after the BLAS environment)

_DOMAIN_LOCK = None


def _claim_domain() -> int:
    """Claim a ROS domain id (1..100) no other test run on this machine holds (flock)."""
    global _DOMAIN_LOCK
    start = os.getpid() % 100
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
    raise RuntimeError('no free ROS domain id in 1..100')


os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ['ROS_PYTHON_CHECK_FIELDS'] = '1'
os.environ['ROS_DOMAIN_ID'] = str(_claim_domain())
os.environ.setdefault('MPLBACKEND', 'Agg')


@pytest.fixture(scope='session')
def ros_domain_id() -> int:
    return int(os.environ['ROS_DOMAIN_ID'])
