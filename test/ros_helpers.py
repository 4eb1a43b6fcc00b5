"""Helpers of the ROS and bag tests: a probe node spinning in the test process, node processes.

Every NodeProcess is registered; test/conftest.py stops any left running after a test (a failed
assertion must not leave a node alive on the machine).
"""
from __future__ import annotations

import contextlib
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from pkblc_ros.cli.bringup import ros_args


def wait_for(cond: Callable[[], Any], timeout: float, step: float = 0.01) -> bool:
    """Poll ``cond`` until it is truthy or ``timeout`` seconds pass."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if cond():
            return True
        time.sleep(step)
    return bool(cond())


class Probe:
    """A node in the test process, spun by a background thread."""

    def __init__(self, name: str) -> None:
        self.context = rclpy.Context()
        rclpy.init(context=self.context, signal_handler_options=SignalHandlerOptions.NO)
        self.node = Node(name, context=self.context)
        self.node.create_timer(0.05, lambda: None, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        while not self._stop.is_set() and self.context.ok():
            self.executor.spin_once()

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


RUNNING: list[NodeProcess] = []


class NodeProcess:
    """A node started as ``python -m <module> --ros-args ...`` with its output in a log file."""

    def __init__(self, module: str, params: dict[str, Any], log: Path,
                 extra: tuple[str, ...] = ()) -> None:
        self.log = log
        self._fh = open(log, 'wb')  # noqa: SIM115 (closed in stop)
        cmd = [sys.executable, '-m', module, *ros_args(params), *extra]
        self.proc = subprocess.Popen(cmd, stdout=self._fh, stderr=subprocess.STDOUT,
                                     start_new_session=True)
        RUNNING.append(self)

    def text(self) -> str:
        if not self._fh.closed:
            self._fh.flush()
        return self.log.read_text(errors='replace')

    def wait_log(self, needle: str, timeout: float = 30.0) -> bool:
        return wait_for(lambda: needle in self.text() or self.proc.poll() is not None, timeout,
                        0.05) and needle in self.text()

    def stop(self, sig: int = signal.SIGINT, timeout: float = 15.0) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        try:
            code = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            code = self.proc.wait()
        self._fh.close()
        return code


def run_bringup(args: list[str], json_path: Path, timeout: float = 180.0) -> dict[str, Any]:
    """Run ``pkblc-bringup`` as a process; return its JSON (asserting a clean exit)."""
    import json
    cmd = [sys.executable, '-m', 'pkblc_ros.cli.bringup', *args, '--json', str(json_path),
           '--log-dir', str(json_path.parent / (json_path.stem + '_logs'))]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    assert res.returncode == 0, res.stdout + res.stderr
    return json.loads(json_path.read_text())


class FaultRobotProcess:
    """``test/fault_robot.py`` as a process (a foreign robot and its planner), driven by JSON
    lines (see that module for the ops)."""

    def __init__(self, log: Path, *, ns: str = '', stamped: bool = False) -> None:
        import json
        self._json = json
        script = Path(__file__).resolve().parent / 'fault_robot.py'
        cmd = [sys.executable, str(script), *(['--ns', ns] if ns else []),
               *(['--stamped'] if stamped else [])]
        self._err = open(log, 'wb')  # noqa: SIM115 (closed in close)
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=self._err, text=True, bufsize=1,
                                     start_new_session=True)
        first = self.proc.stdout.readline() if self.proc.stdout else ''
        assert first and json.loads(first).get('ready'), log.read_text(errors='replace')

    def call(self, op: str, **args: Any) -> dict[str, Any]:
        assert self.proc.stdin is not None and self.proc.stdout is not None
        self.proc.stdin.write(self._json.dumps({'op': op, **args}) + '\n')
        self.proc.stdin.flush()
        out = self._json.loads(self.proc.stdout.readline())
        assert 'error' not in out, out['error']
        return out

    def cmds(self, since: int = 0) -> list[tuple[float, ...]]:
        return [tuple(c) for c in self.call('cmds', since=since)['cmds']]

    def close(self) -> None:
        if self.proc.poll() is None:
            try:
                assert self.proc.stdin is not None
                self.proc.stdin.write('{"op": "quit"}\n')
                self.proc.stdin.flush()
                self.proc.wait(timeout=5.0)
            except (OSError, subprocess.TimeoutExpired):
                self.proc.kill()
                self.proc.wait()
        self._err.close()


@contextlib.contextmanager
def fault_rig(logs: Path, params: dict[str, Any], ready: str, *, ns: str = ''
              ) -> Iterator[tuple[FaultRobotProcess, NodeProcess]]:
    """A foreign robot (``test/fault_robot.py``, TwistStamped, namespace ``ns``) and a real-time
    controller with ``params`` driving it, for a module's tests in order: started once, the
    controller's log showing ``ready``; stopped at the end, not after each test."""
    robot = FaultRobotProcess(logs / 'robot.log', ns=ns, stamped=True)
    try:
        ctl = NodeProcess('pkblc_ros.ros.controller_node',
                          {**params, 'enable_stamped_cmd_vel': True}, logs / 'controller.log',
                          ('-r', f'__ns:={ns}') if ns else ())
        RUNNING.remove(ctl)   # not stopped by test/conftest.py after each test
        try:
            assert ctl.wait_log(ready), ctl.text()
            yield robot, ctl
        finally:
            ctl.stop(timeout=5.0)
    finally:
        robot.close()


def sigterm_and_last(ctl: Any, robot: Any) -> tuple[float, Any, float]:
    """SIGTERM the controller process and wait for its exit (asserting exit code 0): the seconds
    it took, the robot's last command 0.1 s later, and that command's receipt after the signal."""
    t0 = time.monotonic()
    ctl.proc.send_signal(signal.SIGTERM)
    code = ctl.proc.wait(timeout=5.0)
    took = time.monotonic() - t0
    assert code == 0, ctl.text()
    time.sleep(0.1)
    last = robot.cmds()[-1]
    return took, last, last[0] - t0
