"""The shared ``main()`` of every node: own signal handling, one-line start-up errors, clean stop.

rclpy's default signal handler shuts the context down before a node can publish its last message
(the controller's zero command), so rclpy is initialised with ``SignalHandlerOptions.NO`` and
SIGINT / SIGTERM only set a flag; the spin loop sees it within one ``TICK`` (0.05 s: every node has
a wake-up timer, so ``spin_once()`` runs without a timeout, which in rclpy builds a timer per
call and costs several times the wait itself), the node's
:meth:`PkblcNode.on_stop` runs while the context is still alive, and the process exits 0.
A :class:`~pkblc_ros.errors.ConfigError` at start-up is printed as one line and exits 2.
"""
from __future__ import annotations

import signal
import sys
import threading
import time
from collections.abc import Callable, Sequence
from typing import Any

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from pkblc_ros.errors import PkblcError

TICK = 0.05
"""Longest time the spin loop blocks before it looks at the stop flag (s)."""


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


class SubscriptionWaiter:
    """Wait on a few subscriptions (and timers) directly and run their callbacks: the hot loop.

    ``Executor.spin_once`` rebuilds a wait set over every entity of the node (parameter services,
    timers, ...) in Python on every call, which costs more than a lock-step round trip itself.
    This is the pattern of ``rclpy.wait_for_message``: one persistent wait set over the given
    subscriptions. Everything else of the node is serviced by ``executor.spin_once(0)`` between
    waits (at least every ``service_period`` seconds).
    """

    def __init__(self, node: Node, subscriptions: Sequence[Any], executor: SingleThreadedExecutor,
                 *, timers: Sequence[Any] = (), service_period: float = 0.02) -> None:
        from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
        self._subs = list(subscriptions)
        self._timers = list(timers)
        self._ws = _rclpy.WaitSet(len(self._subs), 0, len(self._timers), 0, 0, 0,
                                  node.context.handle)
        self._executor = executor
        self._service_period = service_period
        self._serviced = time.monotonic()

    def wait(self, timeout: float) -> int:
        """Wait up to ``timeout`` s; run the due timers' and the messages' callbacks (count)."""
        now = time.monotonic()
        if now - self._serviced >= self._service_period:
            self._serviced = now
            self._executor.spin_once(timeout_sec=0.0)
        ws = self._ws
        ws.clear_entities()
        for sub in self._subs:
            ws.add_subscription(sub.handle)
        for tmr in self._timers:
            ws.add_timer(tmr.handle)
        ws.wait(int(timeout * 1e9))
        n = 0
        if self._timers:
            due = ws.get_ready_entities('timer')
            for tmr in self._timers:
                if tmr.handle.pointer in due and tmr.handle.is_timer_ready():
                    tmr.handle.call_timer()
                    tmr.callback()
                    n += 1
        ready = ws.get_ready_entities('subscription')
        if ready:
            for sub in self._subs:
                if sub.handle.pointer in ready:
                    info = sub.handle.take_message(sub.msg_type, sub.raw)
                    if info is not None:
                        sub.callback(info[0])
                        n += 1
        return n


def main_for(factory: Callable[[], PkblcNode], args: Sequence[str] | None = None, *,
             prog: str) -> int:
    """Run one node: init, build, spin, stop; return the process exit code."""
    stop = threading.Event()
    received: list[int] = []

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
                executor.remove_node(node)
                node.destroy_node()
        return node.exit_code
    finally:
        rclpy.try_shutdown()
        for s, h in old.items():
            signal.signal(s, h)
