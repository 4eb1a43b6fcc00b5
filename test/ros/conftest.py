"""Fixtures of the ROS tests (helpers in ros_helpers.py).

The environment (loopback-only discovery, a domain id of this run, ROS_PYTHON_CHECK_FIELDS=1) comes
from test/conftest.py and is inherited by every process started here.
"""
from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from ros_helpers import NodeProcess, Probe  # noqa: I100 (test-local module)


@pytest.fixture
def probe() -> Iterator[Probe]:
    p = Probe(f'test_probe_{os.getpid()}')
    yield p
    p.close()


@pytest.fixture
def start_node(tmp_path: Path) -> Iterator[Callable[..., NodeProcess]]:
    started: list[NodeProcess] = []

    def start(module: str, params: dict[str, Any], *, extra: tuple[str, ...] = (),
              name: str = '') -> NodeProcess:
        tag = name or module.rsplit('.', 1)[-1]
        proc = NodeProcess(module, params, tmp_path / f'{tag}_{len(started)}.log', extra)
        started.append(proc)
        return proc

    yield start
    for p in started:
        p.stop(timeout=5.0)
