"""pkblc-bag on bad input: one line on stderr, exit status 2, never a traceback; view outputs."""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from mcap.reader import make_reader

from pkblc_ros.cli.bag import main
from pkblc_ros.offline.synthetic import Serializer
from pkblc_ros.offline.writer import BagWriter


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, '-m', 'pkblc_ros.cli.bag', *args],
                          capture_output=True, text=True, timeout=120)


def _one_line_error(proc: subprocess.CompletedProcess[str], needle: str) -> None:
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert 'Traceback' not in proc.stderr and needle in lines[0], lines[0]


def _topics_only_bag(path: Path, *, reference: bool, odom: bool = True,
                     empty_reference: bool = False) -> Path:
    ser = Serializer()
    bag = BagWriter(path)
    if odom:
        h = bag.add_topic('/odom', 'nav_msgs/msg/Odometry')
        for k in range(5):
            bag.write(h, 1 + k, ser.odometry(k * 20_000_000, (0.0, 0.0, 0.0)))
    else:
        h = bag.add_topic('/wheel_speeds', 'std_msgs/msg/Float64MultiArray')
        bag.write(h, 1, ser.multi_array([1.0, 2.0]))
    if reference or empty_reference:
        bag.add_topic('/reference/path', 'nav_msgs/msg/Path')
    bag.close()
    return path


def test_missing_file(tmp_path: Path) -> None:
    _one_line_error(_run('metrics', str(tmp_path / 'nope')), 'no such bag')


def test_empty_file(tmp_path: Path) -> None:
    (tmp_path / 'e.mcap').write_bytes(b'')
    _one_line_error(_run('metrics', str(tmp_path / 'e.mcap')), 'is empty')


def test_not_an_mcap_file(tmp_path: Path) -> None:
    (tmp_path / 'x.mcap').write_text('hello, not a bag\n')
    _one_line_error(_run('metrics', str(tmp_path / 'x.mcap')), 'not an MCAP file')


def test_truncated_file_points_to_recover(run_bag: tuple[Path, dict, object],
                                          tmp_path: Path) -> None:
    src = next(run_bag[0].glob('*.mcap'))
    cut = tmp_path / 'cut.mcap'
    cut.write_bytes(src.read_bytes()[: src.stat().st_size // 2])
    _one_line_error(_run('metrics', str(cut)), 'pkblc-bag recover')
    _one_line_error(_run('view', str(cut), '--png', str(tmp_path / 'x.png')), 'truncated')


def test_bag_without_the_needed_topics(tmp_path: Path) -> None:
    bag = _topics_only_bag(tmp_path / 'b', reference=True, odom=False)
    _one_line_error(_run('metrics', str(bag)), "neither 'odom' nor 'ground_truth/odom'")


def test_bag_without_reference(tmp_path: Path) -> None:
    bag = _topics_only_bag(tmp_path / 'b', reference=False)
    _one_line_error(_run('metrics', str(bag)), "no reference topic 'reference/path'")
    bag2 = _topics_only_bag(tmp_path / 'c', reference=False, empty_reference=True)
    _one_line_error(_run('metrics', str(bag2)), 'no message on the reference topic')


def test_usage_errors_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(['metrics'])
    assert exc.value.code == 2
    assert main(['view', str(tmp_path)]) == 2
    assert 'view needs --save' in capsys.readouterr().err
    assert main(['metrics', str(tmp_path), '--tolerance', '-1']) == 2
    assert 'metrics.tolerance' in capsys.readouterr().err


def test_view_writes_rrd_with_blueprint_and_png(run_bag: tuple[Path, dict, object],
                                                tmp_path: Path) -> None:
    rrd, png = tmp_path / 'v.rrd', tmp_path / 'v.png'
    assert main(['view', str(run_bag[0]), '--save', str(rrd), '--png', str(png)]) == 0
    assert png.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' and png.stat().st_size > 20_000
    rerun = Path(sys.executable).parent / 'rerun'
    if rerun.exists():   # the viewer's own loader accepts it, and the blueprint's entities are in
        env = {'HOME': str(tmp_path), 'XDG_CONFIG_HOME': str(tmp_path / 'cfg'),
               'PATH': '/usr/bin:/bin'}
        ver = subprocess.run([str(rerun), 'rrd', 'verify', str(rrd)], capture_output=True,
                             text=True, env=env, timeout=60)
        assert ver.returncode == 0, ver.stderr
        dump = subprocess.run([str(rerun), 'rrd', 'print', str(rrd)], capture_output=True,
                              text=True, env=env, timeout=60).stdout
        for entity in ('/world/reference', '/world/driven', '/error/position',
                       '/error/tolerance', '/cmd/v', '/cmd/omega', '/lyapunov/V'):
            assert entity in dump, entity
    assert rrd.stat().st_size > 10_000


def test_recover_of_a_file_without_a_header_is_one_line_and_leaves_it_as_it_was(
        tmp_path: Path) -> None:
    f = tmp_path / 'cut.mcap'
    f.write_bytes(b'\x89MCAP0\r\n' + b'\x01' * 6)   # the magic, then 6 bytes of a record
    before = f.read_bytes()
    _one_line_error(_run('recover', str(f)), 'nothing to recover')
    assert f.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ['cut.mcap']   # no copy left behind


def test_recover_command_on_a_cut_bag_directory(run_bag: tuple[Path, dict, object],
                                                tmp_path: Path) -> None:
    bag = tmp_path / 'run'
    shutil.copytree(run_bag[0], bag)
    f = next(bag.glob('*.mcap'))
    with f.open('rb') as fh:
        summary = make_reader(fh).get_summary()
    full = sum(summary.statistics.channel_message_counts.values())
    data = f.read_bytes()
    f.write_bytes(data[: int(len(data) * 0.6)])
    proc = _run('recover', str(bag))
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.startswith('WARNING: ') and 'finished chunks' in proc.stderr
    assert (bag / (f.name + '.truncated')).exists()
    ok = _run('metrics', str(bag), '--json')
    assert ok.returncode == 0, ok.stderr
    with f.open('rb') as fh:
        rec = make_reader(fh).get_summary()
    kept = sum(rec.statistics.channel_message_counts.values())
    assert 0 < kept < full
