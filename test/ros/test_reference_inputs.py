"""The reference node on bad waypoint files (exit 2, one line naming file and line) and on a path
beyond the robot's limits (published, with a warning naming the worst point)."""
from __future__ import annotations

import signal
import subprocess
import sys
from pathlib import Path

from nav_msgs.msg import Path as PathMsg
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from ros_helpers import NodeProcess, wait_for  # noqa: I100 (test-local module)

from pkblc_ros.cli.bringup import ros_args

REFERENCE = 'pkblc_ros.ros.reference_node'
BAD = {
    'text.csv': ('t,x,y\n0,0,0\n1,1,0\nabc,2,0\n', ":4: column t: 'abc' is not a number"),
    'missing.csv': ('t,x\n0,0\n1,1\n', ':1: missing column y (have t, x)'),
    'short.csv': ('0,0,0\n1,1\n', ':2: 2 values, expected 3 (t, x, y)'),
    'empty.csv': ('', ':1: no waypoints (the file is empty)'),
    'repeat.csv': ('t,x,y\n0,0,0\n1,1,0\n1,2,0\n', ':4: column t: 1 is not after 1 (line 3)'),
    'missing_key.yaml': ('waypoints:\n  - {t: 0, x: 0, y: 0}\n  - {t: 1, x: 1}\n',
                         ':3:5: waypoint needs t, x, y (has t, x)'),
}


def test_each_malformed_waypoint_file_exits_2_with_one_line(tmp_path: Path) -> None:
    procs = {}
    for name, (text, _) in BAD.items():
        (tmp_path / name).write_text(text)
        cmd = [sys.executable, '-m', REFERENCE, *ros_args({'file': str(tmp_path / name)})]
        procs[name] = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                       text=True)
    for name, proc in procs.items():
        out, err = proc.communicate(timeout=60)
        assert proc.returncode == 2, (name, out, err)
        lines = [ln for ln in (out + err).splitlines() if ln.strip()]
        expected = f'reference: error: {tmp_path / name}{BAD[name][1]}'
        assert len(lines) == 1 and lines[0].startswith(expected), (name, lines)


def test_a_path_beyond_the_robot_is_published_with_a_warning(tmp_path: Path,
                                                             probe: object) -> None:
    fast = tmp_path / 'fast.csv'
    rows = [(float(t), 0.5 * t if t < 4 else 50.0 + 0.5 * t, 0.0) for t in range(11)]
    fast.write_text('t,x,y\n' + ''.join(f'{t},{x},{y}\n' for t, x, y in rows))
    got: list[PathMsg] = []
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    probe.node.create_subscription(PathMsg, 'reference/path', got.append,  # type: ignore
                                   latched)
    node = NodeProcess(REFERENCE, {'file': str(fast), 'robot.v_max': 2},
                       tmp_path / 'reference.log')
    assert wait_for(lambda: got, 30.0), node.text()
    assert len(got[0].poses) == 11
    assert node.wait_log("timed path beyond the robot's limits: speed "), node.text()
    line = next(ln for ln in node.text().splitlines() if 'beyond the robot' in ln)
    assert '(limit 2 m/s)' in line and 'at t = 3.' in line and 'wheel speed' in line, line
    assert node.stop(signal.SIGINT) == 0
