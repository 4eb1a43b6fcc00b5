"""The shared ``main()`` of every node: own signal handling, one-line start-up errors, clean stop.

rclpy's default signal handler shuts the context down before a node can publish its last message
(the controller's zero command), so rclpy is initialised with ``SignalHandlerOptions.NO`` and
SIGINT / SIGTERM only set a flag; the spin loop sees it within one ``TICK`` (0.05 s: every node has
a wake-up timer, so ``spin_once()`` runs without a timeout, which in rclpy builds a timer per
call and costs several times the wait itself), the node's
:meth:`PkblcNode.on_stop` runs while the context is still alive, and the process exits 0.
A :class:`~pkblc_ros.errors.ConfigError` at start-up is printed as one line and exits 2.

Once :meth:`PkblcNode.on_stop` has run, the rest (destroying the node, shutting rclpy down and,
for a program, the interpreter's exit) gets ``TEARDOWN_GRACE`` seconds: a middleware teardown
that hangs past it is logged in one line and the process exits with the node's code, as a
launcher would otherwise have to kill it.
"""
from __future__ import annotations

import gc
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Sequence
from typing import Any

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from pkblc_ros.errors import PkblcError
from pkblc_ros.ros.waiting import SubscriptionWaiter  # noqa: F401 (re-exported)

TICK = 0.05
"""Longest time the spin loop blocks before it looks at the stop flag (s)."""

TEARDOWN_GRACE = 5.0
"""Seconds the teardown after a node's last words may take before the process exits anyway."""


def _nothing() -> None:
    """The wake-up timer's callback: returning from the wait is the point."""


class PkblcNode(Node):
    """A node with a stop protocol: ``run`` until done or stopped, then ``on_stop``."""

    def __init__(self, name: str, **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.done = False
        """Set by the node when its work is over (the process then exits)."""
        self.exit_code = 0
        # steady: a sim-time timer would not fire while /clock stands still
        self._wake = self.create_timer(TICK, _nothing,
                                       clock=Clock(clock_type=ClockType.STEADY_TIME))

    def run(self, executor: SingleThreadedExecutor, stop: threading.Event) -> None:
        """Spin until stopped or done. Nodes with their own loop (lock-step sim) override it."""
        spin = executor.spin_once
        while not stop.is_set() and not self.done:
            spin()

    def on_stop(self) -> None:
        """Last words before the node is destroyed (context still valid)."""

    def wait_acknowledged(self, publishers: Sequence[Any], limit: float) -> bool:
        """Until every reliable subscriber of ``publishers`` (None entries skipped) has
        acknowledged what they published, at most ``limit`` s in all: a recorder that lags a
        lock-step run gets its tail before this node exits (a writer's unacknowledged samples go
        with it). False, with a warning, when one has not."""
        end = time.monotonic() + limit
        for pub in publishers:
            if pub is not None and not pub.wait_for_all_acked(
                    Duration(seconds=max(end - time.monotonic(), 0.0))):
                self.get_logger().warning(f'{pub.topic_name}: not every subscriber acknowledged '
                                          f'the run within {limit} s')
                return False
        return True


def exit_now(code: int) -> None:
    """End the process with ``code`` at once, once the node is stopped and rclpy shut down:
    stdout and stderr are flushed, and the interpreter's finalization (a few hundred ms with
    numpy, scipy and rclpy loaded) is skipped, so a node exits promptly after its last words."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os._exit(code)


def _exit_if_stuck(prog: str, code: Callable[[], int], seconds: float) -> threading.Event:
    """A daemon thread that ends the process with ``code()`` if it still runs after ``seconds``
    (the teardown hangs), unless the returned event is set first; a process that finishes first
    takes the thread with it."""
    finished = threading.Event()

    def watch() -> None:
        if finished.wait(seconds):
            return
        print(f'{prog}: teardown did not finish within {seconds:g} s; exiting', file=sys.stderr)
        exit_now(code())

    threading.Thread(target=watch, name='teardown-watchdog', daemon=True).start()
    return finished


def main_for(factory: Callable[[], PkblcNode], args: Sequence[str] | None = None, *,
             prog: str) -> int:
    """Run one node: init, build, spin, stop; return the process exit code."""
    stop = threading.Event()
    received: list[int] = []
    watchdog: threading.Event | None = None

    def handler(signum: int, frame: object) -> None:
        received.append(signum)
        stop.set()

    old = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        try:
            rclpy.init(args=list(args) if args is not None else sys.argv,
                       signal_handler_options=SignalHandlerOptions.NO)
        except Exception as err:  # noqa: BLE001 (bad --ros-args: one line, no traceback)
            print(f'{prog}: error: {err}'.splitlines()[0], file=sys.stderr)
            return 2
        node: PkblcNode | None = None
        try:
            node = factory()
        except PkblcError as err:
            print(f'{prog}: error: {err}', file=sys.stderr)
            return 2
        except Exception as err:  # noqa: BLE001
            print(f'{prog}: error: {type(err).__name__}: {err}'.splitlines()[0], file=sys.stderr)
            return 1
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        # everything built so far lives as long as the node: out of the collector's sight, so a
        # full collection in the loop scans only what the loop itself allocates
        gc.collect()
        gc.freeze()
        try:
            node.run(executor, stop)
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
        except PkblcError as err:
            node.get_logger().error(str(err))
            node.exit_code = 1
        finally:
            try:
                node.on_stop()
            finally:
                stopped = node
                watchdog = _exit_if_stuck(prog, lambda: stopped.exit_code, TEARDOWN_GRACE)
                executor.remove_node(node)
                node.destroy_node()
        return node.exit_code
    finally:
        rclpy.try_shutdown()
        for s, h in old.items():
            signal.signal(s, h)
        if watchdog is not None and args is not None:
            watchdog.set()        # called in-process: the caller lives on; as a program
            #                       (args None) the watch covers the interpreter's exit too
