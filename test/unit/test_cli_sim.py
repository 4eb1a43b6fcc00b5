"""pkblc-sim as a user runs it: a subprocess, JSON out, a PNG, one-line errors with exit 2."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from pkblc_ros.core.metrics import METRIC_NAMES


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, '-m', 'pkblc_ros.cli.sim', *args], capture_output=True,
                          text=True, timeout=120)


def test_json_run_prints_the_protocol_metrics_and_a_plot(tmp_path):
    png = tmp_path / 'run.png'
    out = _run('--law', 'pkblc', '--trajectory', 'circle', '--scenario', 'noise', '--trial', '2',
               '--json', '--plot', str(png), '--set', 'pkblc.k_y=30', '--set', 'loop.dt=0.05')
    assert out.returncode == 0, out.stderr
    rec = json.loads(out.stdout)
    assert set(METRIC_NAMES) <= set(rec)
    assert rec['law'] == 'pkblc' and rec['trial'] == 2 and rec['steps'] == 800
    assert 0.0 < rec['rmse'] < 0.1
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b'\x89PNG'


def test_same_seed_same_numbers_other_trial_other_numbers():
    a = json.loads(_run('--json', '--trajectory', 'line').stdout)
    b = json.loads(_run('--json', '--trajectory', 'line').stdout)
    c = json.loads(_run('--json', '--trajectory', 'line', '--trial', '1').stdout)
    assert a['rmse'] == b['rmse'] and a['rmse'] != c['rmse']


@pytest.mark.parametrize('args, needle', [
    (['--law', 'pkbl'], "unknown law 'pkbl'; valid laws: pkblc, lqr"),
    (['--trajectory', 'spiral'], "unknown trajectory 'spiral'"),
    (['--scenario', 'rain'], "unknown scenario 'rain'"),
    (['--set', 'pkblc.k_y=-1'], 'pkblc.k_y with value -1.0 must be greater than 0.0'),
    (['--set', 'robot.v_max=0'], 'robot.v_max with value 0.0 must be greater than 0.0'),
    (['--set', 'k_yy=3'], "unknown override 'k_yy'"),
    (['--set', 'scenario.sigma_xy=-0.1'], 'scenario.sigma_xy with value -0.1'),
    (['--set', 'novalue'], "--set expects NAME=VALUE, got 'novalue'"),
    (['--seed', '-3'], 'seed with value -3 must be an integer >= 0'),
])
def test_bad_input_is_one_line_and_exit_2(args, needle):
    out = _run(*args)
    assert out.returncode == 2
    assert out.stdout == ''
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and 'Traceback' not in out.stderr


def test_plant_keys_reach_the_core_plant():
    """--set plant.<key> runs protocol v3's plant: the same numbers as core.simulate with it."""
    from pkblc_ros.core.plant import PlantParams
    from pkblc_ros.runconfig import parse_sets, resolve_run
    sets = ['plant.sensing_delay=0.04', 'plant.lag_tau=0.08', 'plant.odometry=encoders',
            'plant.estimator=ekf', 'robot.accel_v=1.0']
    out = _run('--json', '--trajectory', 'circle', *[a for s in sets for a in ('--set', s)])
    assert out.returncode == 0, out.stderr
    rec = json.loads(out.stdout)
    plain = json.loads(_run('--json', '--trajectory', 'circle').stdout)
    assert rec['rmse'] != plain['rmse'] and 'steady_rmse' in rec
    cfg = resolve_run('pkblc', 'circle', 'noise_slip', sets=parse_sets(sets))
    assert cfg.plant == PlantParams(sensing_delay=0.04, lag_tau=0.08, odometry='encoders',
                                    estimator='ekf')
    bad = _run('--set', 'plant.lag=1')
    assert bad.returncode == 2
    assert 'unknown parameter plant.lag; valid: sensing_delay' in bad.stderr
