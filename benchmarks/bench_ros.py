"""ROS benchmark: lock-step closed-loop steps/s and real-time odometry-to-command latency, beside a
bare rclpy ping-pong between two processes measured in the same run (the ceiling).

    python -m benchmarks.bench_ros [--steps 2000] [--repeats 3] [--seconds 8] [--json FILE]
                                   [--docs docs/benchmarks.md]

* ping-pong: std_msgs/Float64 echoed by a second process (SingleThreadedExecutor.spin), the
  pinger waits for each echo with ``spin_once()``: round trips per second; measured before and
  after each lock-step run (the ceiling is the median).
* lock-step: ``pkblc-bringup --mode lockstep`` (sim, reference, controller as processes, P-KBLC on
  the figure-eight under noise and slip): steps per second of the simulator's loop, the median
  of ``--repeats`` runs.
* latency: a ``controller`` process in real time at 50 and 200 Hz driven by this process playing
  the robot (best-effort Odometry at the same rate); latency = arrival of the command here minus
  the publication of the odometry it answers (matched through ``~/tracking``'s odom_stamp).
  Beside it, the same ping-pong paced at the same rate: the floor of any odometry-to-command
  round trip at that cadence (between messages both processes sleep, and on this VM a process
  woken from idle runs its first hundreds of microseconds several times slower than a hot one).

Targets: lock-step >= 1000 steps/s and >= half the ping-pong ceiling; latency median
< 1 ms and p99 < 3 ms at 200 Hz. Figures depend on the machine's load: run it on an idle box.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from benchmarks import docpage

ROOT = Path(__file__).resolve().parents[1]


def _stop(proc: subprocess.Popen, timeout: float) -> None:
    """SIGINT the echo process; kill it if it does not exit within timeout seconds."""
    proc.send_signal(signal.SIGINT)
    try:
        proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()


def _env() -> None:
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    if not os.environ.get('ROS_DOMAIN_ID'):
        from pkblc_ros.dds import claim_domain
        os.environ['ROS_DOMAIN_ID'] = str(claim_domain())


def echo() -> None:
    """The ping-pong's second process."""
    import rclpy
    from rclpy.node import Node
    from std_msgs.msg import Float64
    rclpy.init()
    node = Node('bench_echo')
    pub = node.create_publisher(Float64, 'bench/pong', 10)
    node.create_subscription(Float64, 'bench/ping', pub.publish, 10)
    spin_until_shutdown(node)


def spin_until_shutdown(node: Any) -> None:
    """Spin one node of a benchmark helper process until SIGINT or shutdown, then shut down."""
    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
    ex = SingleThreadedExecutor()
    ex.add_node(node)
    try:
        ex.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()


def _spread_ms(seconds: list[float]) -> dict[str, float]:
    """Median, p99 (nearest rank) and maximum of durations in seconds, in milliseconds."""
    s = sorted(seconds)
    return {'median_ms': 1e3 * statistics.median(s),
            'p99_ms': 1e3 * s[min(len(s) - 1, int(0.99 * len(s)))], 'max_ms': 1e3 * s[-1]}


def ping_pong(n: int, pace_hz: float = 0.0) -> dict:
    """Round trips through the echo process: back to back (``pace_hz`` = 0: rate) or one every
    1 / pace_hz s (the real-time cadence: median and p99 of the round trip, the floor of the
    odometry-to-command latency at that rate)."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from std_msgs.msg import Float64
    proc = subprocess.Popen([sys.executable, '-m', 'benchmarks.bench_ros', '--echo'], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = Node('bench_ping', context=ctx)
        got = [0]
        pub = node.create_publisher(Float64, 'bench/ping', 10)
        node.create_subscription(Float64, 'bench/pong', lambda m: got.__setitem__(0, got[0] + 1),
                                 10)
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        end = time.monotonic() + 30.0
        while (pub.get_subscription_count() < 1 or node.count_publishers('bench/pong') < 1) \
                and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        msg = Float64()
        for _ in range(50):   # warm up (the echo's subscription may match after its publisher)
            want = got[0] + 1
            pub.publish(msg)
            t = time.monotonic()
            while got[0] < want and time.monotonic() - t < 0.5:
                ex.spin_once(timeout_sec=0.05)
        rtt: list[float] = []
        t0 = time.perf_counter()
        nxt = t0
        for i in range(n):
            if pace_hz > 0.0:
                nxt += 1.0 / pace_hz
                while time.perf_counter() < nxt:
                    time.sleep(max(0.0, nxt - time.perf_counter()))
            want = got[0] + 1
            msg.data = float(i)
            t_send = time.perf_counter()
            pub.publish(msg)
            while got[0] < want:
                ex.spin_once()
            rtt.append(time.perf_counter() - t_send)
        rate = n / (time.perf_counter() - t0)
        ex.shutdown()
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)
        _stop(proc, 5.0)
    return {'rate': rate, **_spread_ms(rtt)}


def lockstep(steps: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / 'run.json'
        cmd = [sys.executable, '-m', 'pkblc_ros.cli.bringup', '--mode', 'lockstep', '--law',
               'pkblc', '--trajectory', 'figure_eight', '--scenario', 'noise_slip', '--steps',
               str(steps), '--json', str(out), '--quiet']
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        if res.returncode != 0:
            raise RuntimeError(res.stderr.strip().splitlines()[-1] if res.stderr else 'failed')
        return json.loads(out.read_text())


def latency(rate: float, seconds: float) -> dict:
    """Odometry-to-command latency of a real-time controller process at ``rate``."""
    import rclpy
    from geometry_msgs.msg import TwistStamped
    from nav_msgs.msg import Odometry, Path as PathMsg
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from std_msgs.msg import Float64MultiArray

    from pkblc_ros.core.trajectories import make_trajectory
    from pkblc_ros.ros.conversions import trajectory_to_path
    from pkblc_ros.ros.raw import RawTemplate
    from pkblc_ros.topics import TRACKING_FIELDS

    log = tempfile.NamedTemporaryFile(prefix='bench_controller_', suffix='.log', delete=False)
    proc = subprocess.Popen(
        [sys.executable, '-m', 'pkblc_ros.ros.controller_node', '--ros-args', '-p', 'law:=pkblc',
         '-p', f'rate_hz:={float(rate)!r}', '-p', 'enable_stamped_cmd_vel:=true'],
        stdout=log, stderr=subprocess.STDOUT)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    i_stamp = TRACKING_FIELDS.index('odom_stamp')
    try:
        node = Node('bench_robot', context=ctx)
        traj = make_trajectory('line', {'duration': seconds + 30.0})
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        path_pub = node.create_publisher(PathMsg, 'reference/path', latched)
        odom_pub = node.create_publisher(
            Odometry, 'odom', QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
        sent: dict[int, float] = {}
        last_cmd = [0.0]
        lat: list[float] = []
        cmd_sub = node.create_subscription(
            TwistStamped, 'cmd_vel', lambda m: last_cmd.__setitem__(0, time.perf_counter()), 10)

        def on_tracking(m: Float64MultiArray) -> None:
            # the stamp travels as float seconds (~240 ns resolution at today's epoch): match
            # the odometry sent within 10 us of it
            stamp = m.data[i_stamp] * 1e9
            for ns in list(sent):
                if abs(ns - stamp) < 10_000:
                    lat.append(last_cmd[0] - sent.pop(ns))
                elif ns < stamp:
                    sent.pop(ns)   # answered by nothing (superseded)
        track_sub = node.create_subscription(Float64MultiArray, 'controller/tracking',
                                             on_tracking, 100)
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        end = time.monotonic() + 30.0
        while (odom_pub.get_subscription_count() < 1
               or node.count_publishers('controller/tracking') < 1) and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        start_ns = node.get_clock().now().nanoseconds
        path_pub.publish(trajectory_to_path(traj, start_ns=start_ns, spacing=0.02,
                                            frame_id='odom'))
        # one thread, a lean wait (no executor overhead, no GIL hand-over between threads)
        from pkblc_ros.ros.node_main import SubscriptionWaiter
        waiter = SubscriptionWaiter(node, [cmd_sub, track_sub], ex)
        msg = Odometry()
        msg.header.frame_id = 'odom'
        # the robot's side publishes pre-serialized odometry (as a C++ driver would, cheaply)
        odom = RawTemplate(msg, ('pose.pose.position.x', 'pose.pose.position.y',
                                 'pose.pose.orientation.z', 'pose.pose.orientation.w'),
                           ('header.stamp',))
        period = 1.0 / rate
        clock = time.perf_counter
        t_measure = clock() + 1.0
        t_end = t_measure + seconds
        nxt = clock()
        while clock() < t_end:
            if clock() >= nxt:
                now_ns = node.get_clock().now().nanoseconds
                s = traj.sample(min((now_ns - start_ns) * 1e-9, traj.t_end))
                h = 0.5 * float(s.theta)
                raw = odom.bytes((float(s.x), float(s.y) + 0.02, math.sin(h), math.cos(h)),
                                 (now_ns,))
                sent[now_ns] = clock()
                odom_pub.publish(raw)
                nxt += period
                if clock() < t_measure:
                    lat.clear()
            waiter.wait(max(0.0, nxt - clock()))
        n_sent = int(seconds * rate)
        ex.shutdown()
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)
        _stop(proc, 10.0)
        log.close()
    if not lat:
        raise RuntimeError(f'no command received; see {log.name}')
    return {'rate_hz': rate, 'samples': len(lat), 'expected': n_sent, **_spread_ms(lat)}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    p.add_argument('--steps', type=int, default=2000, help='lock-step steps (default 2000)')
    p.add_argument('--round-trips', type=int, default=3000, help='ping-pong round trips')
    p.add_argument('--repeats', type=int, default=3,
                   help='lock-step runs, each followed by a ping-pong (default 3; medians)')
    p.add_argument('--seconds', type=float, default=8.0, help='latency run length per rate')
    p.add_argument('--json', metavar='FILE', help='write the figures as JSON')
    p.add_argument('--docs', metavar='PAGE', help='write the section "ros" of this page')
    p.add_argument('--echo', action='store_true', help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    _env()
    if args.echo:
        echo()
        return 0
    load = os.getloadavg()[0]
    host = docpage.machine()
    # interleaved, so that a burst of load on the shared box hits both sides: the median of each
    pps = [ping_pong(args.round_trips)['rate']]
    runs = []
    for _ in range(args.repeats):
        runs.append(lockstep(args.steps))
        pps.append(ping_pong(args.round_trips)['rate'])
    lat = [latency(50.0, args.seconds), latency(200.0, args.seconds)]
    paced = {r['rate_hz']: ping_pong(int(r['rate_hz'] * args.seconds), r['rate_hz'])
             for r in lat}
    ceiling = statistics.median(pps)
    each = [r['steps_per_s'] for r in runs]
    sps = statistics.median_low(each)   # a run's own figure, whatever the number of runs
    ls = runs[each.index(sps)]
    print(f'machine: {os.cpu_count()} cores, load average {load:.2f} at the start')
    print(f'ping-pong ceiling       {ceiling:8.0f} round trips/s (median of '
          f'{", ".join(f"{v:.0f}" for v in pps)})')
    print(f'lock-step closed loop   {sps:8.0f} steps/s  (median of '
          f'{", ".join(f"{v:.0f}" for v in each)}; {ls["steps"]} steps in {ls["loop_s"]:.2f} s; '
          f'{sps / ceiling:.2f} x ping-pong; target >= 1000 and >= 0.50 x)')
    for r in lat:
        f = paced[r['rate_hz']]
        print(f'real time {r["rate_hz"]:5.0f} Hz        latency median {r["median_ms"]:.3f} ms, '
              f'p99 {r["p99_ms"]:.3f} ms, max {r["max_ms"]:.3f} ms over {r["samples"]} commands '
              f'({r["samples"] / r["expected"]:.2f} of the odometry answered); bare ping-pong '
              f'at the same cadence: median {f["median_ms"]:.3f} ms, p99 {f["p99_ms"]:.3f} ms')
    print('targets at 200 Hz: median < 1 ms, p99 < 3 ms')
    if args.json:
        Path(args.json).write_text(json.dumps(
            {'load_average': load, 'ping_pong': pps, 'lockstep': runs,
             'latency': lat, 'paced_ping_pong': paced}, indent=1))
    rows = [docpage.Row(f'lock-step closed loop, 3 processes ({ls["steps"]} steps, median of '
                        f'{len(each)} runs)', sps, ceiling, 'steps/s',
                        'bare rclpy ping-pong between two processes (round trips/s)')]
    for r in lat:
        f = paced[r['rate_hz']]
        for key, what in (('median_ms', 'median'), ('p99_ms', 'p99')):
            rows.append(docpage.Row(
                f'odometry-to-command latency at {r["rate_hz"]:.0f} Hz, {what} '
                f'({r["samples"]} commands)', r[key], f[key], 'ms',
                'the ping-pong paced at the same rate', higher=False, digits=3))
    print()
    docpage.publish(args.docs, 'ros', 'ROS 2 nodes against a bare rclpy ping-pong',
                    'benchmarks.bench_ros', host, rows,
                    'Lock-step: `pkblc-bringup --mode lockstep` (P-KBLC, figure-eight, noise and '
                    'slip). Latency: a real-time `controller` process driven by a robot in this '
                    'process (best-effort Odometry at the control rate), from the odometry\'s '
                    'publication to the command\'s arrival. Targets: lock-step >= 1000 steps/s '
                    'and >= 0.5 x the ping-pong; at 200 Hz median < 1 ms, p99 < 3 ms.')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
