"""Test-wide environment: loopback-only DDS on a domain of this run's own, checked fields."""
from __future__ import annotations

import os

# before numpy loads: one BLAS thread (small solves are far slower with threads on 2 busy cores)
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
os.environ.setdefault('OMP_NUM_THREADS', '1')

import pytest  # noqa: E402 (after the BLAS environment)
from hypothesis import settings  # noqa: E402


from pkblc_ros.dds import claim_domain  # noqa: E402

os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ['ROS_PYTHON_CHECK_FIELDS'] = '1'
os.environ['ROS_DOMAIN_ID'] = str(claim_domain())
os.environ.setdefault('MPLBACKEND', 'Agg')

# Hypothesis checks properties, not speed: its per-example deadline is a timing assertion that a
# busy shared machine fails at random, so it is off for the whole suite.
settings.register_profile('pkblc', deadline=None)
settings.load_profile('pkblc')


@pytest.fixture(scope='session')
def ros_domain_id() -> int:
    return int(os.environ['ROS_DOMAIN_ID'])


@pytest.fixture(autouse=True)
def _no_node_outlives_its_test():
    """Stop node processes a test started but did not stop (e.g. after a failed assertion)."""
    yield
    import sys
    helpers = sys.modules.get('ros_helpers')
    if helpers is None:
        return
    while helpers.RUNNING:
        proc = helpers.RUNNING.pop()
        if proc.proc.poll() is None:
            proc.stop(timeout=5.0)
