"""Lock-step closed loop over ROS (three processes) reproduces the core simulation of the seed."""
from __future__ import annotations

from pathlib import Path

import pytest

from ros_helpers import run_bringup  # noqa: I100 (test-local module)

from pkblc_ros.core.laws import law_class
from pkblc_ros.errors import ConfigError


def _available(name: str) -> bool:
    try:
        law_class(name)
    except (ConfigError, ImportError):
        return False
    return True


LAWS = [name for name in ('pkblc', 'lqr') if _available(name)]


@pytest.mark.parametrize('law', LAWS)
def test_lockstep_ros_run_reproduces_core_simulation(law: str, tmp_path: Path) -> None:
    out = run_bringup(['--law', law, '--trajectory', 'figure_eight', '--scenario', 'noise_slip',
                       '--mode', 'lockstep', '--seed', '7', '--trial', '2', '--quiet'],
                      tmp_path / f'{law}.json')
    ros, core = out['ros'], out['core']
    assert out['steps'] == 2000
    assert out['exit_codes'] == {'reference': 0, 'controller': 0, 'kinematic_sim': 0}
    assert abs(ros['rmse'] - core['rmse']) < 1e-6
    for name in ('mae', 'max_error', 'final_error', 'cross_track_rmse', 'heading_rmse'):
        assert abs(ros[name] - core[name]) < 1e-6, name
    assert abs(ros['energy'] - core['energy']) < 1e-6 * core['energy']
    assert ros['in_tolerance_pct'] == core['in_tolerance_pct']
    assert ros['accepted'] == core['accepted']
    assert ros['saturated_pct'] == core['saturated_pct']
    # one tracking row per step: a re-sent odometry is answered without stepping the law again
    assert out['tracking_rows'] == 2000


def test_lockstep_determinism_covers_two_laws() -> None:
    assert len(LAWS) >= 2, f'only {LAWS} registered and importable'
