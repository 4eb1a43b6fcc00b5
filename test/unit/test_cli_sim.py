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
