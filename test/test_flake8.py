"""The lint floor of colcon test (ament_flake8, 99 columns), with the settings of setup.cfg."""
from __future__ import annotations

import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_flake8_is_clean():
    out = subprocess.run([sys.executable, '-m', 'flake8', 'pkblc_ros', 'test', 'scripts',
                          'benchmarks', 'launch', 'setup.py'], cwd=ROOT, capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
