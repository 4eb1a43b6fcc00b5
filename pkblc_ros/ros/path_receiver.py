"""The controller's path receiver: a helper process taking ``reference/path``, its bytes piped on.

rclpy's take of a serialized message holds the interpreter lock for as long as the middleware
needs to hand it over, which for a large plan in the controller's own process would stall its
control loop. This process subscribes to the path
(raw, the controller's QoS) and writes every message to its stdout as a little-endian uint64
length and the CDR bytes; the controller's worker thread reads them from the pipe (the reads
release the lock) and prepares the path (:mod:`pkblc_ros.ros.path_ingest`). It exits when its
stdin closes (the controller is gone) or on a signal.

    python -m pkblc_ros.ros.path_receiver TOPIC NODE_NAME [DURABILITY]
"""
from __future__ import annotations

import os
import signal
import struct
import sys
import threading
from collections.abc import Callable, Sequence
from typing import Any, IO

LENGTH = struct.Struct('<Q')


def read_messages(stream: IO[bytes], deliver: Callable[[bytearray], Any]) -> None:
    """Read length-prefixed messages from ``stream`` until it ends; ``deliver`` each."""
    while True:
        head = stream.read(LENGTH.size)
        if len(head) < LENGTH.size:
            return
        n = LENGTH.unpack(head)[0]
        buf = bytearray(n)
        view = memoryview(buf)
        got = 0
        while got < n:
            k = stream.readinto(view[got:])   # type: ignore[attr-defined]
            if not k:
                return
            got += k
        deliver(buf)


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if len(args) not in (2, 3):
        print('usage: python -m pkblc_ros.ros.path_receiver TOPIC NODE_NAME [DURABILITY]',
              file=sys.stderr)
        return 2
    topic, name = args[:2]
    durability = args[2] if len(args) == 3 else 'transient_local'
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, signal.SIG_DFL)   # end at once, whatever rclpy is doing

    def watch_stdin() -> None:
        while sys.stdin.buffer.read(4096):
            pass
        os._exit(0)
    threading.Thread(target=watch_stdin, daemon=True).start()

    import rclpy
    from nav_msgs.msg import Path
    from rclpy.node import Node
    from rclpy.signals import SignalHandlerOptions

    from pkblc_ros.ros import qos
    rclpy.init(args=[], signal_handler_options=SignalHandlerOptions.NO)
    node = Node(name)
    out = sys.stdout.buffer

    def forward(raw: bytes) -> None:
        try:
            out.write(LENGTH.pack(len(raw)))
            out.write(raw)
            out.flush()
        except (BrokenPipeError, OSError):
            os._exit(0)
    node.create_subscription(Path, topic, forward, qos.path_qos(durability), raw=True)
    while True:
        rclpy.spin_once(node, timeout_sec=1.0)


if __name__ == '__main__':
    raise SystemExit(main())
