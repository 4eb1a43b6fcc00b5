"""Real-time closed loop at 50 Hz for 20 s: no missed periods beyond 1 %, RMSE near lock-step."""
from __future__ import annotations

from pathlib import Path

from ros_helpers import run_bringup  # noqa: I100 (test-local module)

STEPS = 1000   # 20 s at 50 Hz
ARGS = ['--law', 'pkblc', '--trajectory', 'figure_eight', '--scenario', 'noise_slip',
        '--seed', '1', '--rate', '50', '--steps', str(STEPS), '--quiet']


def test_realtime_50hz_keeps_its_periods_and_tracks_like_lockstep(tmp_path: Path) -> None:
    rt = run_bringup([*ARGS, '--mode', 'realtime'], tmp_path / 'realtime.json')
    ls = run_bringup([*ARGS, '--mode', 'lockstep'], tmp_path / 'lockstep.json')
    assert rt['steps'] == STEPS and ls['steps'] == STEPS
    assert 19.5 < rt['loop_s'] < 21.0          # it did run in real time
    # periods in which the controller answered no odometry, and periods in which no command
    # reached the simulator
    assert rt['missed_periods'] <= 0.01 * STEPS
    assert rt['sim_missed'] <= 0.01 * STEPS
    assert abs(rt['ros']['rmse'] - ls['ros']['rmse']) <= 0.10 * ls['ros']['rmse']
    assert abs(ls['ros']['rmse'] - ls['core']['rmse']) < 1e-6
