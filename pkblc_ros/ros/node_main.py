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

import gc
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
    """Wait on the node's entities directly and run the hot callbacks here: the hot loop.

    ``Executor.spin_once`` rebuilds a wait set over every entity of the node in Python on every
    call (and with a timeout it builds a timer), which costs more than a lock-step round trip of
    the messages themselves. This is the pattern of ``rclpy.wait_for_message``: one persistent
    wait set, holding the hot ``subscriptions`` and ``timers`` (taken and called here, with the
    PkblcNode's no-op wake-up timer) and every other subscription, timer, service and client of
    the node. Only when one of those others is ready (a parameter request, a new reference path,
    a ``/clock`` message under ``use_sim_time``) does the executor run, once (``spin_once(0)``),
    so nothing else costs the hot path, and a service is answered as soon as its request
    arrives. The node's entities are collected again, and the executor run, at least every
    ``service_period`` seconds (entities created later, QoS events). Under ``use_sim_time`` every
    ``/clock`` message costs one executor pass: a lock-step simulator publishes ``/clock`` only
    when something subscribes to it, so leave ``use_sim_time`` off for the lock-step controller.
    """

    def __init__(self, node: PkblcNode | Node, subscriptions: Sequence[Any],
                 executor: SingleThreadedExecutor, *, timers: Sequence[Any] = (),
                 service_period: float = 1.0) -> None:
        from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
        self._rclpy = _rclpy
        self._node = node
        self._subs = list(subscriptions)
        self._timers = list(timers)
        self._executor = executor
        self._service_period = service_period
        self._collect()

    def _collect(self) -> None:
        """The node's other entities and a wait set sized for all of them."""
        node = self._node
        wake = getattr(node, '_wake', None)   # PkblcNode's TICK timer: called here, a no-op
        if wake is not None and all(t is not wake for t in self._timers):
            self._timers.append(wake)
        hot = {id(e) for e in self._subs + self._timers}
        self._other_subs = [e for e in node.subscriptions if id(e) not in hot]
        self._other_timers = [e for e in node.timers if id(e) not in hot]
        self._services = list(node.services)
        self._clients = list(node.clients)
        self._ws = self._rclpy.WaitSet(
            len(self._subs) + len(self._other_subs), 0,
            len(self._timers) + len(self._other_timers), len(self._clients),
            len(self._services), 0, node.context.handle)
        self._serviced = time.monotonic()

    def wait(self, timeout: float) -> int:
        """Wait up to ``timeout`` s; run the due timers' and the messages' callbacks (count)."""
        if time.monotonic() - self._serviced >= self._service_period:
            self._executor.spin_once(timeout_sec=0.0)
            self._collect()
        ws = self._ws
        ws.clear_entities()
        for sub in self._subs:
            ws.add_subscription(sub.handle)
        for sub in self._other_subs:
            ws.add_subscription(sub.handle)
        for tmr in self._timers:
            ws.add_timer(tmr.handle)
        for tmr in self._other_timers:
            ws.add_timer(tmr.handle)
        for cli in self._clients:
            ws.add_client(cli.handle)
        for srv in self._services:
            ws.add_service(srv.handle)
        ws.wait(int(timeout * 1e9))
        n = 0
        due = ws.get_ready_entities('timer') if self._timers or self._other_timers else ()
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
        if self._others_ready(ws, ready, due):
            self._executor.spin_once(timeout_sec=0.0)
            n += 1
        return n

    def _others_ready(self, ws: Any, ready_subs: Sequence[int], due: Sequence[int]) -> bool:
        if ready_subs and any(s.handle.pointer in ready_subs for s in self._other_subs):
            return True
        if due and any(t.handle.pointer in due for t in self._other_timers):
            return True
        if self._services and ws.get_ready_entities('service'):
            return True
        return bool(self._clients and ws.get_ready_entities('client'))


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
                executor.remove_node(node)
                node.destroy_node()
        return node.exit_code
    finally:
        rclpy.try_shutdown()
        for s, h in old.items():
            signal.signal(s, h)
