"""Type checks (setup.cfg [mypy]): mypy --strict's flags on pkblc_ros/core, defaults elsewhere."""
from __future__ import annotations

import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_mypy_is_clean():
    out = subprocess.run([sys.executable, '-m', 'mypy'], cwd=ROOT, capture_output=True,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
