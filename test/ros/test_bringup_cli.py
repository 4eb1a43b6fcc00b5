"""pkblc-bringup argument errors and the reference node's waypoint files (no DDS needed)."""
from __future__ import annotations

from pathlib import Path

import pytest

from pkblc_ros.cli.bringup import main
from pkblc_ros.errors import ConfigError
from pkblc_ros.ros.reference_node import load_waypoints


@pytest.mark.parametrize('argv, needle', [
    (['--law', 'nope'], "unknown law 'nope'"),
    (['--mode', 'fast'], "--mode 'fast' must be lockstep or realtime"),
    (['--set', 'pkblc.k_y=-3'], 'pkblc.k_y with value -3'),
    (['--set', 'junk'], 'NAME=VALUE'),
    (['--rate', 'abc'], "invalid float value: 'abc'"),
    (['--rate', '0'], 'must be a positive number'),
    (['--trajectory', 'spiral'], "unknown trajectory 'spiral'"),
    (['--discovery-range', 'MOON'], 'must be one of LOCALHOST'),
    (['--reference', 'map'], "--reference 'map' must be trajectory or path"),
    (['--mode', 'realtime', '--reference', 'trajectory'], 'runs in lockstep mode only'),
])
def test_bad_arguments_exit_2_with_one_line(argv: list[str], needle: str,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 2
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith('pkblc-bringup: error: ') and needle in lines[0]


def test_waypoint_files_csv_and_yaml(tmp_path: Path) -> None:
    csv = tmp_path / 'path.csv'
    csv.write_text('# a square-ish timed path\nt,x,y,yaw\n0,0,0,0\n1,1,0,0\n2,1,1,0\n3,0,1,0\n')
    p = load_waypoints(str(csv))
    assert p.t_start == 0.0 and p.t_end == 3.0
    assert p.waypoints[2].tolist() == [2.0, 1.0, 1.0]
    yml = tmp_path / 'path.yaml'
    yml.write_text('waypoints:\n  - {t: 0.0, x: 0.0, y: 0.0}\n  - [1.0, 0.5, 0.1]\n'
                   '  - {t: 2.5, x: 1.0, y: 0.4}\n')
    q = load_waypoints(str(yml))
    assert q.waypoints[:, 0].tolist() == [0.0, 1.0, 2.5]
    bad = tmp_path / 'bad.csv'
    bad.write_text('t,x,y\n0,0,0\n0,1,1\n')
    with pytest.raises(ConfigError, match='bad.csv:3: column t: 0 is not after 0'):
        load_waypoints(str(bad))
    with pytest.raises(ConfigError, match='no such waypoint file'):
        load_waypoints(str(tmp_path / 'missing.yaml'))
    broken = tmp_path / 'broken.yaml'
    broken.write_text('waypoints:\n  - {t: 0.0, x: 0.0}\n')
    with pytest.raises(ConfigError, match='broken.yaml:2:5: waypoint needs t, x, y'):
        load_waypoints(str(broken))
