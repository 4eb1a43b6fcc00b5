"""Shared fixtures of the bag tests: short core runs written as bags by the synthetic writer."""
from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from pkblc_ros.core.metrics import run_record, sim_metrics
from pkblc_ros.core.sim import simulate
from pkblc_ros.offline.synthetic import write_run_bag
from pkblc_ros.offline.writer import WriterParams
from pkblc_ros.runconfig import resolve_run


def core_run(law: str = 'pkblc', trajectory: str = 'circle', scenario: str = 'noise_slip', *,
             seed: int = 7, trial: int = 0, duration: float = 6.0) -> tuple[Any, Any, dict]:
    rc = resolve_run(law, trajectory, scenario, seed=seed, trial=trial,
                     sets={'trajectory.duration': duration})
    res = simulate(rc.make_law(), rc.trajectory, rc.initial_pose(), disturbances=rc.disturbances(),
                   robot=rc.robot, dt=rc.loop.dt, record='full')
    return rc, res, run_record(sim_metrics(res, rc.trajectory, rc.metrics), 0)


@pytest.fixture(scope='session')
def make_core_run() -> Any:
    """core_run(law, trajectory, scenario, seed=, trial=, duration=) -> (config, result,
    metrics)."""
    return core_run


@pytest.fixture(scope='session')
def run_bag(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict, Any]:
    """A bag of a 6 s P-KBLC circle run under noise and slip, with its core metrics."""
    rc, res, metrics = core_run()
    path = write_run_bag(tmp_path_factory.mktemp('bags') / 'run', res, rc.trajectory,
                         params=WriterParams(chunk_size=16 * 1024),
                         run_description=rc.describe())
    return path, metrics, res


@pytest.fixture(scope='session')
def lockstep_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    """One lock-step closed loop over ROS recorded by ``pkblc-bringup --record`` (6 s circle,
    noise and slip, seed 4): (bag directory, the bring-up's JSON with ros, core and bag metrics).
    """
    import json
    import subprocess
    import sys
    work = tmp_path_factory.mktemp('lockstep')
    bag, out = work / 'run', work / 'bringup.json'
    cmd = [sys.executable, '-m', 'pkblc_ros.cli.bringup', '--law', 'pkblc', '--trajectory',
           'circle', '--scenario', 'noise_slip', '--seed', '4', '--set', 'circle.duration=6',
           '--record', str(bag), '--json', str(out), '--log-dir', str(work / 'logs'), '--quiet']
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=240)
    assert res.returncode == 0, res.stdout + res.stderr
    return bag, json.loads(out.read_text())
