"""A foreign robot for the controller's fault-injection tests: not our simulator.

A unicycle integrated at 50 Hz on an absolute schedule, best-effort Odometry, Twist or
TwistStamped commands (``--stamped``), in a namespace (``--ns``), with a clock of its own (stamps
= system time + an offset the test can step), and a planner publishing ``reference/path``
(reliable, transient-local). The test drives it through JSON lines on stdin; each gets one JSON
line on stdout.

Ops: ``pose`` (pose, speed, clock), ``set_pose`` (teleport), ``clock`` (``offset`` s: step the
robot's clock), ``path`` (publish a plan: ``kind`` 'line' (timed: ``speed``, ``duration``,
``heading``, ``lateral`` offset, ``delay``, ``spacing`` s), 'nav2' (a bump to the side starting
tangent to the robot's heading, every stamp zero: ``length``, ``amplitude``, ``spacing`` m),
'big' (``poses`` timed poses along the heading, encoded
with numpy); ``frame``, ``nan_at``, ``time_offset``), ``cmds`` (the commands received since index
``since``: receipt time (monotonic), v, omega, the command's stamp in s, NaN for a Twist),
``poses`` (the poses integrated since index ``since``: time, x, y, theta), ``quit``.
"""
from __future__ import annotations

import argparse
import json
import math
import struct
import sys
import threading
import time
from typing import Any

from geometry_msgs.msg import PoseStamped, Twist, TwistStamped
from nav_msgs.msg import Odometry, Path
import numpy as np
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from rclpy.signals import SignalHandlerOptions

RATE = 50.0


def _stamp(msg: Any, ns: int) -> None:
    msg.sec, msg.nanosec = divmod(int(ns), 1_000_000_000)


def big_path_cdr(t_ns: np.ndarray, x: np.ndarray, y: np.ndarray, yaw: np.ndarray) -> bytes:
    """A nav_msgs/Path in frame 'odom' as little-endian CDR, built with numpy (every pose an
    80-byte record, 8-aligned: stamp, frame_id 'odom', pad, position, orientation)."""
    n = len(x)
    frame = b'odom\x00'
    head = b'\x00\x01\x00\x00' + struct.pack('<iI', int(t_ns[0] // 10**9), int(t_ns[0] % 10**9))
    head += struct.pack('<I', len(frame)) + frame
    head += b'\x00' * ((-(len(head) - 4)) % 4) + struct.pack('<I', n)
    assert (len(head) - 4) % 8 == 0
    rec = np.zeros(n, dtype=np.dtype([('sec', '<i4'), ('nsec', '<u4'), ('flen', '<u4'),
                                      ('frame', 'S5'), ('pad', 'S7'), ('pos', '<f8', 3),
                                      ('quat', '<f8', 4)]))
    rec['sec'], rec['nsec'] = t_ns // 10**9, t_ns % 10**9
    rec['flen'] = len(frame)
    rec['frame'] = b'odom'
    rec['pos'][:, 0], rec['pos'][:, 1] = x, y
    rec['quat'][:, 2], rec['quat'][:, 3] = np.sin(0.5 * yaw), np.cos(0.5 * yaw)
    assert rec.dtype.itemsize == 80
    return head + rec.tobytes()


class FaultRobot:
    def __init__(self, node: Node, stamped: bool) -> None:
        self.node = node
        self.lock = threading.Lock()
        self.pose = [0.0, 0.0, 0.0]
        self.cmd = (0.0, 0.0)
        self.offset_ns = 0
        self.cmds: list[tuple[float, float, float, float]] = []
        self.poses: list[tuple[float, float, float, float]] = []
        self.odom_pub = node.create_publisher(
            Odometry, 'odom', QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT))
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.path_pub = node.create_publisher(Path, 'reference/path', latched)
        if stamped:
            node.create_subscription(TwistStamped, 'cmd_vel', self._on_stamped, 50)
        else:
            node.create_subscription(Twist, 'cmd_vel', self._on_cmd, 50)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()

    def clock_ns(self) -> int:
        return time.time_ns() + self.offset_ns

    def _on_stamped(self, msg: TwistStamped) -> None:
        st = msg.header.stamp
        self._on_cmd(msg.twist, st.sec + st.nanosec * 1e-9)

    def _on_cmd(self, twist: Any, stamp: float = float('nan')) -> None:
        v, w = float(twist.linear.x), float(twist.angular.z)
        with self.lock:
            self.cmd = (v, w)
            self.cmds.append((time.monotonic(), v, w, stamp))

    def _loop(self) -> None:
        msg = Odometry()
        msg.header.frame_id = 'odom'
        msg.child_frame_id = 'base_link'
        dt = 1.0 / RATE
        k = 0
        start = time.monotonic()
        while not self._stop.is_set():
            k += 1
            wait = start + k * dt - time.monotonic()
            if wait > 0:
                time.sleep(wait)
            with self.lock:
                v, w = self.cmd
                x, y, th = self.pose
                h = 0.5 * w * dt
                c = v * dt * (math.sin(h) / h if abs(h) > 1e-12 else 1.0)
                self.pose = [x + c * math.cos(th + h), y + c * math.sin(th + h), th + w * dt]
                x, y, th = self.pose
                self.poses.append((time.monotonic(), x, y, th))
                _stamp(msg.header.stamp, self.clock_ns())
            msg.pose.pose.position.x = float(x)
            msg.pose.pose.position.y = float(y)
            msg.pose.pose.orientation.z = float(math.sin(0.5 * th))
            msg.pose.pose.orientation.w = float(math.cos(0.5 * th))
            msg.twist.twist.linear.x = float(v)
            msg.twist.twist.angular.z = float(w)
            self.odom_pub.publish(msg)

    # ---- plans ------------------------------------------------------------------------------
    def path(self, req: dict[str, Any]) -> dict[str, Any]:
        kind = req.get('kind', 'line')
        x0, y0, th0 = self.pose if req.get('from_robot', True) else req['start']
        heading = th0 + req.get('heading', 0.0)
        lat = req.get('lateral', 0.0)
        x0, y0 = x0 - lat * math.sin(heading), y0 + lat * math.cos(heading)
        frame = req.get('frame', 'odom')
        now = self.clock_ns() + int(req.get('time_offset', 0.0) * 1e9)
        if kind == 'big':
            n = int(req['poses'])
            spacing = req.get('spacing', 0.02)
            speed = req.get('speed', 0.3)
            t = np.arange(n) * spacing
            t_ns = now + (t * 1e9).astype(np.int64)
            x = x0 + speed * t * math.cos(heading)
            y = y0 + speed * t * math.sin(heading)
            raw = big_path_cdr(t_ns, x, y, np.full(n, heading))
            t_pub = time.monotonic()
            self.path_pub.publish(raw)
            return {'t_pub': t_pub, 'bytes': len(raw), 'end': [float(x[-1]), float(y[-1])]}
        if kind == 'nav2':
            length, amp = req.get('length', 3.0), req.get('amplitude', 0.3)
            ds = req.get('spacing', 0.05)
            s = np.arange(0.0, length + 1e-9, ds)
            lat_s = 0.5 * amp * (1.0 - np.cos(2 * math.pi * s / length))   # starts tangent
            x = x0 + s * math.cos(heading) - lat_s * math.sin(heading)
            y = y0 + s * math.sin(heading) + lat_s * math.cos(heading)
            t_ns = np.zeros(len(s), dtype=np.int64) + (now if req.get('stamp_now') else 0)
        else:
            speed, duration = req.get('speed', 0.3), req.get('duration', 10.0)
            spacing = req.get('spacing', 0.1)
            t = np.arange(0.0, duration + 1e-9, spacing)
            t_ns = now + int(req.get('delay', 0.0) * 1e9) + (t * 1e9).astype(np.int64)
            x = x0 + speed * t * math.cos(heading)
            y = y0 + speed * t * math.sin(heading)
        msg = Path()
        msg.header.frame_id = frame
        _stamp(msg.header.stamp, max(now, 0))
        yaw = np.arctan2(np.gradient(y), np.gradient(x))
        poses = []
        for i in range(len(x)):
            ps = PoseStamped()
            ps.header.frame_id = frame
            _stamp(ps.header.stamp, int(t_ns[i]))
            ps.pose.position.x = float(x[i])
            ps.pose.position.y = float(y[i])
            ps.pose.orientation.z = float(math.sin(0.5 * yaw[i]))
            ps.pose.orientation.w = float(math.cos(0.5 * yaw[i]))
            poses.append(ps)
        if 'nan_at' in req:
            poses[int(req['nan_at'])].pose.position.x = float('nan')
        msg.poses = poses
        raw = serialize_message(msg)
        t_pub = time.monotonic()
        self.path_pub.publish(raw)
        return {'t_pub': t_pub, 'x': x.tolist(), 'y': y.tolist(),
                't': ((t_ns - t_ns[0]) * 1e-9).tolist()}

    def handle(self, req: dict[str, Any]) -> dict[str, Any]:
        op = req['op']
        if op == 'pose':
            with self.lock:
                return {'pose': list(self.pose), 'cmd': list(self.cmd), 'n': len(self.cmds),
                        'clock_ns': self.clock_ns(), 't': time.monotonic()}
        if op == 'set_pose':
            with self.lock:
                self.pose = [float(v) for v in req['pose']]
            return {}
        if op == 'clock':
            self.offset_ns += int(req['offset'] * 1e9)
            return {'t': time.monotonic()}
        if op == 'path':
            return self.path(req)
        if op == 'cmds':
            with self.lock:
                return {'cmds': self.cmds[int(req.get('since', 0)):]}
        if op == 'poses':
            with self.lock:
                return {'poses': self.poses[int(req.get('since', 0)):]}
        raise ValueError(f'unknown op {op!r}')

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=1.0)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument('--ns', default='')
    ap.add_argument('--stamped', action='store_true')
    args = ap.parse_args()
    rclpy.init(args=['--ros-args', '-r', f'__ns:={args.ns}'] if args.ns else None,
               signal_handler_options=SignalHandlerOptions.NO)
    node = Node('fault_robot')
    robot = FaultRobot(node, args.stamped)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    spin = threading.Thread(target=lambda: executor.spin(), daemon=True)
    spin.start()
    print(json.dumps({'ready': True}), flush=True)
    try:
        for line in sys.stdin:
            req = json.loads(line)
            if req['op'] == 'quit':
                break
            try:
                out = robot.handle(req)
            except Exception as err:  # noqa: BLE001 (reported to the test)
                out = {'error': f'{type(err).__name__}: {err}'}
            print(json.dumps(out), flush=True)
    finally:
        robot.close()
        executor.shutdown(timeout_sec=0.5)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
