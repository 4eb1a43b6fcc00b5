"""Controller benchmark: CPU per control step for every law, command-interval jitter at 50 and
500 Hz beside a bare rclpy timer node, and the time to make a 100 000-pose path ready.

    python -m benchmarks.bench_controller [--laws pkblc,lqr] [--window 10] [--short]
                                          [--json FILE] [--docs docs/benchmarks.md]

* CPU per step: a ``controller`` process (real time, TwistStamped) driven by this process playing
  the robot (pre-serialized best-effort Odometry at the control rate, on a timed line); after a
  warm-up, the CPU time of all the controller's threads over a window (``/proc/PID/task/*/
  schedstat``, nanoseconds on the CPU) divided by the commands sent in it: the whole step (take
  the odometry, the law, saturation, rate limit, publish) and the middleware's own threads, at
  50 Hz; beside it the main thread's alone (the control loop).
* Jitter: the standard deviation of the interval between the commands' stamps (the controller's
  clock when each was sent) and the share of missed periods (an interval of more than 1.5
  periods counts round(interval / period) - 1), at 50 and 500 Hz; beside them the same figures of
  a bare rclpy node in its own process publishing a TwistStamped from a timer at the same rate,
  in the same run (the ceiling); its CPU per tick over the same window is the CPU's ceiling.
* Path: a serialized 100 000-pose nav_msgs/Path decoded, checked, timed and splined
  (:func:`pkblc_ros.ros.path_ingest.prepare_path`, what the controller's worker does), the median
  of five; the same with the LQR gain schedule.

Targets: every law but ``mpc_grid`` under 0.3 ms CPU per step (``mpc_grid`` under 1 ms); at
500 Hz fewer than 1 % missed periods for every law but ``mpc_grid``; a 100 000-pose path ready in
under 0.3 s. Figures depend on the machine's load: run it on an idle box.
"""
from __future__ import annotations

import argparse
import glob
import json
import math
import os
import signal
import statistics
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks import docpage
from benchmarks.bench_ros import spin_until_shutdown

PATH_POSES = 100_000


def _env() -> None:
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
    if not os.environ.get('ROS_DOMAIN_ID'):
        from pkblc_ros.dds import claim_domain
        os.environ['ROS_DOMAIN_ID'] = str(claim_domain())


def cpu_ns(pid: int, main_only: bool = False) -> int:
    """CPU time of every thread of process ``pid`` so far (ns), or of its main thread."""
    total = 0
    pattern = (f'/proc/{pid}/task/{pid}/schedstat' if main_only
               else f'/proc/{pid}/task/*/schedstat')
    for f in glob.glob(pattern):
        try:
            total += int(Path(f).read_text().split()[0])
        except (OSError, ValueError, IndexError):
            pass   # a thread that ended meanwhile
    return total


def bare(rate: float) -> None:
    """The ceiling's process: a bare rclpy node publishing a stamped Twist from a timer."""
    import rclpy
    from geometry_msgs.msg import TwistStamped
    from rclpy.node import Node
    rclpy.init()
    node = Node('bench_bare_timer')
    pub = node.create_publisher(TwistStamped, 'bare/cmd_vel', 10)
    msg = TwistStamped()

    def tick() -> None:
        ns = node.get_clock().now().nanoseconds
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 1_000_000_000)
        pub.publish(msg)
    node.create_timer(1.0 / rate, tick)
    spin_until_shutdown(node)


def _intervals(stamps: list[float], period: float) -> dict[str, float]:
    gaps = np.diff(np.asarray(stamps))
    missed = int(sum(int(round(g / period)) - 1 for g in gaps if g > 1.5 * period))
    rate = (len(stamps) - 1) / (stamps[-1] - stamps[0])
    return {'commands': len(stamps), 'rate_hz': float(rate),
            'std_ms': float(np.std(gaps) * 1e3), 'max_ms': float(gaps.max() * 1e3),
            'missed': missed, 'missed_share': missed / max(len(gaps) + missed, 1)}


def run_law(law: str, rate: float, warmup: float, window: float) -> dict[str, Any]:
    """One controller process at ``rate`` with ``law``, and a bare timer node beside it."""
    import rclpy
    from geometry_msgs.msg import TwistStamped
    from nav_msgs.msg import Odometry, Path as PathMsg
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node

    from pkblc_ros.core.trajectories import make_trajectory
    from pkblc_ros.ros import qos
    from pkblc_ros.ros.conversions import trajectory_to_path
    from pkblc_ros.ros.raw import RawTemplate
    from pkblc_ros.ros.waiting import make_waiter

    log = tempfile.NamedTemporaryFile(prefix=f'bench_controller_{law}_', suffix='.log',
                                      delete=False)
    proc = subprocess.Popen(
        [sys.executable, '-m', 'pkblc_ros.ros.controller_node', '--ros-args', '-p',
         f'law:={law}', '-p', f'rate_hz:={float(rate)!r}', '-p', 'enable_stamped_cmd_vel:=true'],
        stdout=log, stderr=subprocess.STDOUT)
    ceiling = subprocess.Popen([sys.executable, '-m', 'benchmarks.bench_controller', '--bare',
                                str(rate)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = Node('bench_robot', context=ctx)
        traj = make_trajectory('line', {'duration': warmup + window + 60.0, 'speed': 0.3})
        path_pub = node.create_publisher(PathMsg, 'reference/path', qos.LATCHED)
        odom_pub = node.create_publisher(Odometry, 'odom', qos.SENSOR)
        got: dict[str, list[float]] = {'ctl': [], 'bare': []}

        def keeper(key: str) -> Any:
            def on_cmd(m: TwistStamped) -> None:
                got[key].append(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9)
            return on_cmd
        subs = [node.create_subscription(TwistStamped, 'cmd_vel', keeper('ctl'), 100),
                node.create_subscription(TwistStamped, 'bare/cmd_vel', keeper('bare'), 100)]
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        end = time.monotonic() + 60.0
        while (odom_pub.get_subscription_count() < 1 or not got['bare']) \
                and time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        start_ns = node.get_clock().now().nanoseconds
        path_pub.publish(trajectory_to_path(traj, start_ns=start_ns, spacing=0.1,
                                            frame_id='odom'))
        waiter = make_waiter(node, subs, ex)
        msg = Odometry()
        msg.header.frame_id = 'odom'
        odom = RawTemplate(msg, ('pose.pose.position.x', 'pose.pose.position.y',
                                 'pose.pose.orientation.z', 'pose.pose.orientation.w'),
                           ('header.stamp',))
        period = 1.0 / rate
        clock = time.monotonic
        t0 = clock()
        t_measure, t_end = t0 + warmup, t0 + warmup + window
        nxt, k = t0, 0
        cpu0 = None
        while clock() < t_end:
            if clock() >= nxt:
                now_ns = node.get_clock().now().nanoseconds
                s = traj.sample(min((now_ns - start_ns) * 1e-9, traj.t_end))
                h = 0.5 * float(s.theta)
                odom_pub.publish(odom.bytes((float(s.x), float(s.y) + 0.02, math.sin(h),
                                             math.cos(h)), (now_ns,)))
                k += 1
                nxt = t0 + k * period
            if cpu0 is None and clock() >= t_measure:
                cpu0, n0 = cpu_ns(proc.pid), len(got['ctl'])
                main0 = cpu_ns(proc.pid, main_only=True)
                bare0, bare_main0 = cpu_ns(ceiling.pid), cpu_ns(ceiling.pid, main_only=True)
                got['bare'].clear()
                first_ctl = n0
            waiter.wait(max(0.0, min(nxt, t_end) - clock()))
        cpu1, n1 = cpu_ns(proc.pid), len(got['ctl'])
        main1 = cpu_ns(proc.pid, main_only=True)
        bare1, bare_main1 = cpu_ns(ceiling.pid), cpu_ns(ceiling.pid, main_only=True)
        ticks = max(len(got['bare']), 1)
        ex.shutdown()
        node.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)
        for p in (proc, ceiling):
            p.send_signal(signal.SIGINT)
            try:
                p.wait(timeout=10.0)
            except subprocess.TimeoutExpired:
                p.kill()
        log.close()
    if cpu0 is None or n1 - n0 < 10:
        raise RuntimeError(f'{law} at {rate} Hz: too few commands; see {log.name}')
    return {'law': law, 'rate': rate, 'cpu_ms_per_step': (cpu1 - cpu0) / (n1 - n0) / 1e6,
            'main_cpu_ms_per_step': (main1 - main0) / (n1 - n0) / 1e6,
            'bare_cpu_ms_per_tick': (bare1 - bare0) / ticks / 1e6,
            'bare_main_cpu_ms_per_tick': (bare_main1 - bare_main0) / ticks / 1e6,
            'controller': _intervals(got['ctl'][first_ctl:], period),
            'bare': _intervals(got['bare'], period)}


def big_path() -> bytes:
    """A serialized nav_msgs/Path of PATH_POSES poses (frame 'odom', 80-byte records)."""
    n = PATH_POSES
    t_ns = 1_700_000_000_000_000_000 + np.arange(n, dtype=np.int64) * 20_000_000
    tt = np.arange(n) * 0.02
    frame = b'odom\x00'
    head = b'\x00\x01\x00\x00' + struct.pack('<iI', *divmod(int(t_ns[0]), 1_000_000_000))
    head += struct.pack('<I', len(frame)) + frame
    head += b'\x00' * ((-(len(head) - 4)) % 4) + struct.pack('<I', n)
    rec = np.zeros(n, dtype=np.dtype([('sec', '<i4'), ('nsec', '<u4'), ('flen', '<u4'),
                                      ('frame', 'S5'), ('pad', 'S7'), ('pos', '<f8', 3),
                                      ('quat', '<f8', 4)]))
    rec['sec'], rec['nsec'] = t_ns // 1_000_000_000, t_ns % 1_000_000_000
    rec['flen'], rec['frame'] = len(frame), b'odom'
    rec['pos'][:, 0], rec['pos'][:, 1] = 0.3 * tt, np.sin(0.05 * tt)
    rec['quat'][:, 3] = 1.0
    return head + rec.tobytes()


def path_ready(repeats: int = 5) -> dict[str, float]:
    """Median seconds to decode, check, time and spline the big path (and with LQR's schedule)."""
    from pkblc_ros.core.laws import make_law
    from pkblc_ros.core.robot import RobotParams
    from pkblc_ros.ros.path_ingest import PathRules, prepare_path, PreparedPath
    raw = big_path()
    out: dict[str, float] = {}
    for name, law in (('path', None), ('path_lqr', 'lqr')):
        times = []
        for _ in range(repeats):
            law_obj = make_law(law, None, RobotParams()) if law else None
            t0 = time.perf_counter()
            res = prepare_path(raw, PathRules(), robot=RobotParams(), odom_frame='odom', v0=0.0,
                               law=law_obj, dt=0.02, received=0.0)
            times.append(time.perf_counter() - t0)
            assert isinstance(res, PreparedPath), res
        out[name] = statistics.median(times)
    out['bytes'] = float(len(raw))
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    p.add_argument('--laws', default='', help='comma-separated laws (default: every law)')
    p.add_argument('--window', type=float, default=10.0, help='measured seconds per run')
    p.add_argument('--warmup', type=float, default=2.0, help='seconds before the window')
    p.add_argument('--short', action='store_true',
                   help='a quick check: pkblc and lqr, 2 s windows')
    p.add_argument('--json', metavar='FILE', help='write the figures as JSON')
    p.add_argument('--docs', metavar='PAGE', help='write the section "controller" of this page')
    p.add_argument('--bare', type=float, help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    _env()
    if args.bare:
        bare(args.bare)
        return 0
    from pkblc_ros.core.laws import LAW_NAMES
    laws = [s for s in args.laws.split(',') if s] or list(LAW_NAMES)
    window, warmup = args.window, args.warmup
    if args.short:
        laws, window, warmup = [law for law in ('pkblc', 'lqr') if law in laws] or laws[:2], \
            2.0, 1.0
    host = docpage.machine()
    paths = path_ready()
    runs = [run_law(law, rate, warmup, window) for law in laws for rate in (50.0, 500.0)]
    rows = []
    print(f'100 000-pose path ({paths["bytes"] / 1e6:.1f} MB) ready in {paths["path"]:.3f} s '
          f'(with the LQR schedule {paths["path_lqr"]:.3f} s); target < 0.3 s')
    for r in runs:
        c, b = r['controller'], r['bare']
        print(f'{r["law"]:<22} {r["rate"]:5.0f} Hz  CPU {r["cpu_ms_per_step"]:.3f} ms/step '
              f'(main thread {r["main_cpu_ms_per_step"]:.3f}; bare timer node '
              f'{r["bare_cpu_ms_per_tick"]:.3f}, main {r["bare_main_cpu_ms_per_tick"]:.3f})  '
              f'interval std {c["std_ms"]:.3f} ms (bare {b["std_ms"]:.3f})  missed '
              f'{100 * c["missed_share"]:.2f} % (bare {100 * b["missed_share"]:.2f} %)  '
              f'rate {c["rate_hz"]:.2f} Hz')
        if r['rate'] == 50.0:
            rows.append(docpage.Row(f'{r["law"]}: CPU per control step at 50 Hz (all threads)',
                                    r['cpu_ms_per_step'], 0.3, 'ms', 'the target',
                                    higher=False, digits=3))
            rows.append(docpage.Row(f'{r["law"]}: CPU per control step at 50 Hz (main thread)',
                                    r['main_cpu_ms_per_step'], 0.3, 'ms', 'the target',
                                    higher=False, digits=3))
            rows.append(docpage.Row(f'{r["law"]}: main-thread CPU per step at 50 Hz, beside '
                                    'the bare node', r['main_cpu_ms_per_step'],
                                    r['bare_main_cpu_ms_per_tick'],
                                    'ms', 'a bare rclpy timer node\'s per tick, same run',
                                    higher=False, digits=3))
        rows.append(docpage.Row(f'{r["law"]}: command interval std at {r["rate"]:.0f} Hz',
                                c['std_ms'], b['std_ms'], 'ms',
                                'a bare rclpy timer node in the same run', higher=False,
                                digits=3))
        if r['rate'] == 500.0:
            rows.append(docpage.Row(f'{r["law"]}: periods with a command at 500 Hz',
                                    100 * (1 - c['missed_share']),
                                    100 * (1 - b['missed_share']), '%',
                                    'the bare timer node', digits=2))
    rows.append(docpage.Row('100 000-pose path decoded, checked, timed and splined',
                            paths['path'], 0.3, 's', 'the target', higher=False, digits=3))
    print('targets: CPU < 0.3 ms per step (mpc_grid < 1 ms); < 1 % missed at 500 Hz (but '
          'mpc_grid); a 100 000-pose path ready in < 0.3 s')
    if args.json:
        Path(args.json).write_text(json.dumps({'paths': paths, 'runs': runs}, indent=1))
    print()
    docpage.publish(args.docs, 'controller', 'Controller: CPU per step, jitter, path ingest',
                    'benchmarks.bench_controller', host, rows,
                    'A `controller` process per law and rate, driven by a robot in this process '
                    '(pre-serialized best-effort Odometry at the control rate); CPU from '
                    '/proc/PID/task/*/schedstat over the window, per command sent. The bare '
                    'timer node publishes a TwistStamped from an rclpy timer in its own process '
                    'at the same rate, in the same run. Targets: CPU < 0.3 ms per step '
                    '(mpc_grid < 1 ms); < 1 % missed periods at 500 Hz (but mpc_grid); a '
                    '100 000-pose path ready in < 0.3 s.')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
