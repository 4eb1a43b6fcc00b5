"""Every use of rclpy's private API, in one module, each with a fallback to the public one.

The hot loops of the nodes (controller, simulator) wait on their entities directly through the
C extension's wait set and take messages and call timers themselves
(``rclpy.impl.implementation_singleton``, ``handle.take_message``, ``handle.call_timer``: what
``Executor.spin_once`` does inside, without its per-call wait-set rebuild). Those names are not a
public API: :func:`make_waiter` checks once that they exist and otherwise returns a
:class:`SpinWaiter` (``executor.spin_once``, callbacks through the executor), slower but the same
behaviour; :func:`take_message` returns None without them.
"""
from __future__ import annotations

import functools
import time
from collections.abc import Sequence
from typing import Any, Protocol

from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node


@functools.cache
def _private() -> Any | None:
    """rclpy's C extension module, when it has every private call used here (else None)."""
    try:
        from rclpy.impl.implementation_singleton import rclpy_implementation as impl
    except ImportError:
        return None
    needed = ((impl, 'WaitSet'), (getattr(impl, 'Subscription', None), 'take_message'),
              (getattr(impl, 'Timer', None), 'call_timer'),
              (getattr(impl, 'Timer', None), 'is_timer_ready'))
    return impl if all(hasattr(obj, name) for obj, name in needed) else None


def private_api_available() -> bool:
    """True when the private wait-set calls are there (the fast paths are used)."""
    return _private() is not None


def take_message(sub: Any) -> tuple[Any, Any] | None:
    """Take one waiting sample of subscription ``sub`` without the executor: ``(message or raw
    bytes, message info)``, or None when nothing waits or the private call is missing (the
    executor then delivers the sample to the subscription's callback)."""
    if _private() is None:
        return None
    with sub.handle:
        got = sub.handle.take_message(sub.msg_type, sub.raw)
    return None if got is None else (got[0], got[1])


class Waiter(Protocol):
    """What a hot loop calls: wait up to ``timeout`` s and run whatever became ready."""

    def wait(self, timeout: float) -> int: ...


class SpinWaiter:
    """The public fallback: ``executor.spin_once(timeout)`` (every callback through the
    executor, the hot ones included)."""

    def __init__(self, executor: SingleThreadedExecutor) -> None:
        self._executor = executor

    def wait(self, timeout: float) -> int:
        self._executor.spin_once(timeout_sec=max(timeout, 0.0))
        return 1


def make_waiter(node: Node, subscriptions: Sequence[Any], executor: SingleThreadedExecutor, *,
                timers: Sequence[Any] = (), service_period: float = 1.0) -> Waiter:
    """A :class:`SubscriptionWaiter` when rclpy's private calls are there, else a
    :class:`SpinWaiter`."""
    if _private() is None:
        return SpinWaiter(executor)
    return SubscriptionWaiter(node, subscriptions, executor, timers=timers,
                              service_period=service_period)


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

    def __init__(self, node: Node, subscriptions: Sequence[Any],
                 executor: SingleThreadedExecutor, *, timers: Sequence[Any] = (),
                 service_period: float = 1.0) -> None:
        _rclpy = _private()
        if _rclpy is None:
            raise RuntimeError('rclpy has no usable private wait-set API here; use make_waiter')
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
                tmr.handle.call_timer()   # private: marks the period as served
                tmr.callback()
                n += 1
        ready = ws.get_ready_entities('subscription')
        if ready:
            for sub in self._subs:
                if sub.handle.pointer in ready:
                    info = sub.handle.take_message(sub.msg_type, sub.raw)   # private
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
