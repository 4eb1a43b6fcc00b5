"""``colcon build`` of the repository, and the installed ``controller`` run as ``ros2 run`` would.

ros2 run resolves ``<prefix>/lib/<package>/<executable>`` through the ament index
(AMENT_PREFIX_PATH); the test does the same with ament_index_python (or the index files).
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXECUTABLES = ('kinematic_sim', 'reference', 'controller', 'recorder', 'replay')


def _package_prefix(install: Path, package: str) -> Path:
    """The install prefix of ``package`` from the ament index under AMENT_PREFIX_PATH."""
    try:
        from ament_index_python.packages import get_package_prefix
    except ImportError:
        for prefix in os.environ['AMENT_PREFIX_PATH'].split(os.pathsep):
            if (Path(prefix) / 'share/ament_index/resource_index/packages' / package).is_file():
                return Path(prefix)
        raise LookupError(package) from None
    return Path(get_package_prefix(package))


@pytest.fixture(scope='module')
def install(tmp_path_factory: pytest.TempPathFactory) -> Path:
    base = tmp_path_factory.mktemp('colcon')
    colcon = Path(sys.executable).parent / 'colcon'
    cmd = [str(colcon), '--log-base', str(base / 'log'), 'build', '--merge-install',
           '--base-paths', str(ROOT), '--build-base', str(base / 'build'),
           '--install-base', str(base / 'install')]
    res = subprocess.run(cmd, cwd=base, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    return base / 'install'


def test_colcon_build_installs_executables_and_the_ament_index_marker(install: Path) -> None:
    for name in EXECUTABLES:
        exe = install / 'lib' / 'pkblc_ros' / name
        assert exe.is_file() and os.access(exe, os.X_OK), name
    assert (install / 'share/ament_index/resource_index/packages/pkblc_ros').is_file()
    assert (install / 'share/pkblc_ros/package.xml').is_file()
    for name in ('controller.yaml', 'sim.yaml', 'reference.yaml'):
        assert (install / 'share/pkblc_ros/config' / name).is_file(), name
    assert (install / 'share/pkblc_ros/launch/sim.launch.py').is_file()


def test_installed_controller_runs_like_ros2_run(install: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(install))
    prefix = _package_prefix(install, 'pkblc_ros')
    assert prefix == install
    exe = prefix / 'lib' / 'pkblc_ros' / 'controller'
    site = next((install / 'lib').glob('python3*/site-packages'))
    env = dict(os.environ, AMENT_PREFIX_PATH=str(install),
               PYTHONPATH=os.pathsep.join([str(site), os.environ.get('PYTHONPATH', '')]))
    proc = subprocess.Popen([str(exe), '--ros-args', '-p', 'law:=pkblc'], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines: list[str] = []
    try:
        assert proc.stdout is not None
        end = time.monotonic() + 60.0
        while time.monotonic() < end:
            line = proc.stdout.readline()
            if not line:
                break
            lines.append(line)
            if 'ready: law pkblc' in line:
                break
        assert any('ready: law pkblc' in ln for ln in lines), ''.join(lines)
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 0, ''.join(lines) + out
    assert 'stopped with a zero command' in out
