"""Benchmarks of the bag tools, each beside the bare library ceiling measured in the same run.

1. recorder: the highest offered rate (msgs/s of nav_msgs/Odometry, raw CDR published by a
   process-local publisher) that the ``recorder`` node writes with zero lost messages (sequence
   gaps, and received == published), next to raw ``mcap.Writer.add_message`` of the same bytes.
2. bag metrics: ``pkblc-bag metrics`` on a long synthetic lock-step run (messages of the topics
   it reads per second, open to result), next to rosbags' raw read (``AnyReader.messages`` of
   the same topics, no decoding).

Targets: record >= 5 000 msgs/s without loss; metrics >= 100 000 msgs/s.

    python -m benchmarks.bench_bags [--rates 2000,5000,10000,20000] [--seconds 2] [--steps 20000]
                                    [--docs docs/benchmarks.md]
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from benchmarks import docpage

QUEUE_DEPTH = 1000


def odometry_bytes(n: int) -> list[bytes]:
    from pkblc_ros.offline.synthetic import Serializer
    ser = Serializer()
    return [ser.odometry(k * 20_000_000, (0.001 * k, 0.002 * k, 0.0001 * k)) for k in range(n)]


def mcap_ceiling(msgs: list[bytes], work: Path) -> float:
    """Raw mcap.Writer: the same messages, same chunking and compression as the recorder."""
    from mcap.writer import CompressionType, Writer
    from pkblc_ros.offline.writer import type_info
    info = type_info('nav_msgs/msg/Odometry')
    with open(work / 'ceiling.mcap', 'wb') as f:
        t0 = time.perf_counter()
        w = Writer(f, chunk_size=256 * 1024, compression=CompressionType.ZSTD)
        w.start(profile='ros2', library='bench')
        sid = w.register_schema(info.name, 'ros2msg', info.definition.encode())
        cid = w.register_channel('/odom', 'cdr', sid)
        for i, m in enumerate(msgs):
            w.add_message(cid, i, m, i, i + 1)
        w.finish()
        return len(msgs) / (time.perf_counter() - t0)


def record_at(rate: float, seconds: float, msgs: list[bytes], work: Path,
              env: dict[str, str]) -> dict[str, float]:
    """One recorder process, ``rate * seconds`` messages offered at ``rate``."""
    from nav_msgs.msg import Odometry
    from rclpy.node import Node
    from rclpy.qos import QoSProfile
    from pkblc_ros.offline.reader import open_bag
    bag = work / f'rec_{int(rate)}'
    ready = work / f'ready_{int(rate)}'
    log = open(work / f'recorder_{int(rate)}.log', 'wb')  # noqa: SIM115
    proc = subprocess.Popen(
        [sys.executable, '-m', 'pkblc_ros.ros.recorder_node', '--ros-args', '-p',
         f'output:={bag}', '-p', f'ready_file:={ready}', '-p', "topics:=['odom']",
         '-p', f'queue_depth:={QUEUE_DEPTH}'],
        env=env, stdout=log, stderr=subprocess.STDOUT)
    while not ready.exists():
        if proc.poll() is not None:
            text = (work / f'recorder_{int(rate)}.log').read_text()
            raise SystemExit(f'recorder exited: {text}')
        time.sleep(0.02)
    node = Node(f'bench_pub_{int(rate)}')
    pub = node.create_publisher(Odometry, 'odom', QoSProfile(depth=10000))
    while pub.get_subscription_count() < 1:
        time.sleep(0.01)
    time.sleep(0.3)
    n = int(rate * seconds)
    t0 = time.perf_counter()
    for i in range(n):
        pub.publish(msgs[i % len(msgs)])
        ahead = t0 + (i + 1) / rate - time.perf_counter()
        if ahead > 0.001:   # pace in ~1 ms steps; leave the other core to the recorder
            time.sleep(ahead)
    offered = n / (time.perf_counter() - t0)
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=30)
    log.close()
    node.destroy_node()
    with open_bag(bag) as b:
        recorded = b.recording_stats
        if recorded is None:
            raise SystemExit(f'{bag}: the recorder wrote no statistics')
        stats = recorded['/odom']
        logs = [t for _, _, t, _ in b.raw(['/odom'])]
    span = (logs[-1] - logs[0]) * 1e-9 if len(logs) > 1 else float('nan')
    return {'target': rate, 'offered': offered, 'received': stats['received'],
            'lost': n - stats['received'], 'gaps': stats['lost'],
            'before_start': stats['missed_before_start'],
            'recorded_rate': (len(logs) - 1) / span if span > 0 else float('nan')}


def metrics_bench(steps: int, work: Path) -> dict[str, float]:
    from rosbags.highlevel import AnyReader
    from pkblc_ros.core.sim import simulate
    from pkblc_ros.offline.metrics import bag_metrics
    from pkblc_ros.offline.synthetic import write_run_bag
    from pkblc_ros.runconfig import resolve_run
    rc = resolve_run('pkblc', 'circle', 'noise_slip', seed=1,
                     sets={'trajectory.duration': steps * 0.02, 'trajectory.period': 40.0})
    res = simulate(rc.make_law(), rc.trajectory, rc.initial_pose(), disturbances=rc.disturbances(),
                   dt=0.02, record='full')
    bag = write_run_bag(work / 'long', res, rc.trajectory, run_description=rc.describe())
    topics = ['/odom', '/ground_truth/odom', '/reference/path', '/cmd_vel',
              '/controller/tracking']
    t0 = time.perf_counter()
    with AnyReader([bag]) as reader:
        conns = [c for c in reader.connections if c.topic in topics]
        n_raw = sum(1 for _ in reader.messages(connections=conns))
    raw_rate = n_raw / (time.perf_counter() - t0)
    t0 = time.perf_counter()
    rec = bag_metrics([bag])[0]
    el = time.perf_counter() - t0
    return {'messages': rec['messages'], 'metrics_s': el, 'metrics_rate': rec['messages'] / el,
            'raw_read_rate': raw_rate, 'raw_messages': n_raw}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--rates', default='2000,5000,10000,20000')
    ap.add_argument('--seconds', type=float, default=2.0)
    ap.add_argument('--steps', type=int, default=20000)
    ap.add_argument('--json', metavar='FILE')
    ap.add_argument('--docs', metavar='PAGE', help='write the section "bags" of this page')
    ap.add_argument('--queue-depth', type=int, default=0,
                    help="the recorder's queue_depth (default: its own default)")
    args = ap.parse_args(argv)
    host = docpage.machine()
    global QUEUE_DEPTH
    if args.queue_depth:
        QUEUE_DEPTH = args.queue_depth
    else:
        from pkblc_ros.ros.recorder_node import RecorderParams
        QUEUE_DEPTH = RecorderParams().queue_depth
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    if not os.environ.get('ROS_DOMAIN_ID'):
        from pkblc_ros.dds import claim_domain
        os.environ['ROS_DOMAIN_ID'] = str(claim_domain())
    env = dict(os.environ)
    import rclpy
    rclpy.init()
    work = Path(tempfile.mkdtemp(prefix='pkblc_bench_bags_'))
    msgs = odometry_bytes(5000)
    ceiling = mcap_ceiling(msgs * 10, work)
    rows = [record_at(float(r), args.seconds, msgs, work, env) for r in args.rates.split(',')]
    rclpy.try_shutdown()
    ok = [r for r in rows if r['lost'] == 0]
    best = max((r['offered'] for r in ok), default=0.0)
    print(f'recorder (nav_msgs/Odometry {len(msgs[0])} B, zstd, ROS_DOMAIN_ID '
          f'{os.environ["ROS_DOMAIN_ID"]}):')
    for r in rows:
        print(f'  offered {r["offered"]:8.0f} msgs/s (target {r["target"]:.0f}): received '
              f'{r["received"]}, lost {r["lost"]} (gaps {r["gaps"]}, before start '
              f'{r["before_start"]}), written at {r["recorded_rate"]:8.0f} msgs/s')
    print(f'  sustained without loss: {best:.0f} msgs/s; raw mcap.Writer ceiling {ceiling:.0f} '
          f'msgs/s; ratio {best / ceiling:.3f}; target 5000 -> '
          f'{"met" if best >= 5000 else "NOT met"}')
    m = metrics_bench(args.steps, work)
    print(f'bag metrics ({m["messages"]} messages read, {args.steps} control steps):')
    print(f'  pkblc-bag metrics {m["metrics_rate"]:.0f} msgs/s ({m["metrics_s"]:.2f} s, open to '
          f'result); rosbags raw read {m["raw_read_rate"]:.0f} msgs/s; ratio '
          f'{m["metrics_rate"] / m["raw_read_rate"]:.3f}; target 100000 -> '
          f'{"met" if m["metrics_rate"] >= 100000 else "NOT met"}')
    if args.json:
        Path(args.json).write_text(json.dumps({'recorder': rows, 'mcap_ceiling': ceiling,
                                               'sustained': best, 'metrics': m}, indent=1))
    print()
    recorded = [docpage.Row(f'recorder, nav_msgs/Odometry {len(msgs[0])} B, zstd: the highest '
                            'offered rate with no message lost', best, ceiling, 'msgs/s',
                            '`mcap.Writer.add_message` of the same bytes')] if best else []
    docpage.publish(args.docs, 'bags', 'Recorder and bag metrics against the bare libraries',
                    'benchmarks.bench_bags', host, recorded + [
                        docpage.Row(f'`pkblc-bag metrics`, {m["messages"]} messages, open to '
                                    'result', m['metrics_rate'], m['raw_read_rate'], 'msgs/s',
                                    "rosbags' raw read of the same topics, no decoding")],
                    f'Offered rates {args.rates} msgs/s for {args.seconds:g} s each (no row when '
                    'every rate lost messages); the metrics '
                    f'on a synthetic lock-step run of {args.steps} control steps. Targets: '
                    'record >= 5 000 msgs/s without loss; metrics >= 100 000 msgs/s.')
    return 0


if __name__ == '__main__':
    sys.exit(main())
