"""The recorder over real DDS: complete bags on SIGINT / SIGTERM, recoverable chunks after
SIGKILL, the latched path, per-topic counts; the lock-step acceptance run through the bring-up."""
from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from mcap.reader import make_reader
from nav_msgs.msg import Odometry, Path as PathMsg
from geometry_msgs.msg import PoseStamped
from rclpy.duration import Duration
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from ros_helpers import NodeProcess as Proc, Probe as Spun, wait_for  # noqa: I100
from pkblc_ros.cli.bringup import ros_args
from pkblc_ros.errors import BagError
from pkblc_ros.offline.reader import check_mcap, open_bag
from pkblc_ros.offline.stats import read_progress

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


@pytest.fixture
def spun() -> Iterator[Spun]:
    s = Spun('bag_test_publisher')
    yield s
    s.close()


def _start_recorder(tmp_path: Path, **params: object) -> tuple[Proc, Path]:
    bag = tmp_path / 'bag'
    ready = tmp_path / 'ready'
    proc = Proc('pkblc_ros.ros.recorder_node',
                {'output': str(bag), 'ready_file': str(ready),
                 'metadata_json': json.dumps({'law': 'pkblc', 'seed': 11}), **params},
                tmp_path / 'recorder.log')
    assert wait_for(lambda: ready.exists() or proc.proc.poll() is not None, 30.0), proc.text()
    assert proc.proc.poll() is None, proc.text()
    return proc, bag


def _publish(spun: Spun, pub: object, n: int, start: int = 0, rate: float = 2000.0) -> None:
    msg = Odometry()
    msg.header.frame_id = 'odom'
    t0 = time.monotonic()
    for i in range(start, start + n):
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(i * 20_000_000, 1_000_000_000)
        msg.pose.pose.position.x = float(i)
        pub.publish(msg)
        time.sleep(max(0.0, t0 + (i - start + 1) / rate - time.monotonic()))


def _latched_path(spun: Spun) -> object:
    pub = spun.node.create_publisher(PathMsg, 'reference/path', LATCHED)
    msg = PathMsg()
    msg.header.frame_id = 'odom'
    for i in range(3):
        ps = PoseStamped()
        ps.header.stamp.sec = i
        ps.pose.position.x = float(i)
        msg.poses.append(ps)
    pub.publish(msg)
    return pub


def test_matched_file_waits_for_the_publisher_then_nothing_of_a_burst_is_lost(
        tmp_path: Path, spun: Spun) -> None:
    """A publisher that starts at once when both sides have matched (as the simulator does)
    loses none of its first messages; a stop right after the burst loses none of its last."""
    matched = tmp_path / 'matched'
    rec, bag = _start_recorder(tmp_path, topics=['odom'], matched_file=str(matched),
                               match_topics=['odom'])
    time.sleep(0.3)
    assert not matched.exists()   # no publisher yet
    # deeper than the burst: a keep-last writer overwrites nothing the reader has not taken
    pub = spun.node.create_publisher(Odometry, 'odom', QoSProfile(depth=1000))
    assert wait_for(lambda: pub.get_subscription_count() >= 1 and matched.exists(), 20.0), \
        rec.text()
    _publish(spun, pub, 300, rate=5000.0)   # at once, fast
    assert pub.wait_for_all_acked(Duration(seconds=10.0))
    # stopped at once: what DDS delivered and the recorder had not taken yet is taken at the stop
    assert rec.stop() == 0, rec.text()
    assert matched.read_text().split() == ['/odom']
    with open_bag(bag) as b:
        assert b.topics['/odom'].count == 300
        assert b.recording_stats['/odom']['missed_before_start'] == 0
        xs = [b.deserialize(raw, 'nav_msgs/msg/Odometry').pose.pose.position.x
              for _, _, _, raw in b.raw(['/odom'])]
    assert xs == [float(i) for i in range(300)]


def test_match_topics_not_recorded_is_one_line_and_exit_2(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, '-m', 'pkblc_ros.ros.recorder_node', *ros_args(
            {'output': str(tmp_path / 'bag'), 'topics': ['odom'], 'match_topics': ['imu'],
             'matched_file': str(tmp_path / 'matched')})],
        capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    lines = [ln for ln in (proc.stdout + proc.stderr).splitlines() if ln.strip()]
    assert lines == ['recorder: error: match_topics /imu are not recorded (topics)'], lines
    assert not (tmp_path / 'bag').exists()


def test_an_unknown_message_type_is_one_line_exit_2_and_leaves_no_bag(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, '-m', 'pkblc_ros.ros.recorder_node', *ros_args(
            {'output': str(tmp_path / 'bag'), 'topics': ['odom'],
             'topic_types': ['/foo:foo_msgs/msg/Bar']})],
        capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    lines = [ln for ln in (proc.stdout + proc.stderr).splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith(
        "recorder: error: message type 'foo_msgs/msg/Bar' is not installed"), lines
    assert not (tmp_path / 'bag').exists()   # the fixed command can record to the same path


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_signal_leaves_a_complete_bag_with_every_message(tmp_path: Path, spun: Spun,
                                                         sig: int) -> None:
    path_pub = _latched_path(spun)   # published before the recorder exists: latched
    matched = tmp_path / 'matched'
    rec, bag = _start_recorder(tmp_path, matched_file=str(matched), match_topics=['odom'])
    pub = spun.node.create_publisher(Odometry, 'odom', QoSProfile(depth=100))
    # both sides of the match: the publisher's (its subscription count), the recorder's (the file)
    assert wait_for(lambda: pub.get_subscription_count() >= 1 and matched.exists(), 20.0), \
        rec.text()
    _publish(spun, pub, 400)
    assert wait_for(lambda: path_pub.get_subscription_count() >= 1, 10.0)
    time.sleep(0.5)
    assert rec.stop(sig) == 0, rec.text()
    files = sorted(bag.glob('*.mcap'))
    assert len(files) == 1
    check_mcap(files[0])   # summary and footer present
    with open_bag(bag) as b:
        topics = b.topics
        stats = b.recording_stats
        assert topics['/odom'].count == 400, stats
        assert topics['/reference/path'].count == 1
        xs = [b.deserialize(raw, 'nav_msgs/msg/Odometry').pose.pose.position.x
              for _, _, _, raw in b.raw(['/odom'])]
        assert xs == [float(i) for i in range(400)]
        assert b.run == {'law': 'pkblc', 'seed': 11, 'package_version': '0.1.0'}
    assert stats['/odom'] == {'received': 400, 'lost': 0, 'missed_before_start': 0,
                              'streams': 1, 'unsequenced': 0}
    assert 'bag closed' in rec.text() and '/odom: received 400, lost 0' in rec.text()
    assert not (bag / 'recording_progress').exists()   # a clean close leaves no progress file


def test_sigkill_leaves_finished_chunks_that_recover_restores(tmp_path: Path,
                                                              spun: Spun) -> None:
    rec, bag = _start_recorder(tmp_path, chunk_size=8192, flush_period_s=0.2)
    pub = spun.node.create_publisher(Odometry, 'odom', QoSProfile(depth=100))
    assert wait_for(lambda: pub.get_subscription_count() >= 1, 20.0)
    time.sleep(0.5)
    _publish(spun, pub, 600)
    time.sleep(1.0)   # several flush periods: all 600 are in finished chunks
    _publish(spun, pub, 30, start=600, rate=20000.0)
    rec.proc.kill()   # SIGKILL: no chance to write a summary
    rec.stop()
    f = next(bag.glob('*.mcap'))
    with pytest.raises(BagError, match='truncated'):
        check_mcap(f)
    received = read_progress(bag)
    assert received is not None
    proc = subprocess.run([sys.executable, '-m', 'pkblc_ros.cli.bag', 'recover', str(bag)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.startswith('WARNING:') and 'recovered' in proc.stderr
    lost = int(re.search(r'lost (\d+) messages received by the recorder', proc.stderr).group(1))
    check_mcap(f)
    with f.open('rb') as fh:
        seqs = [m.sequence for _, ch, m in make_reader(fh).iter_messages(topics=['/odom'])]
    assert len(seqs) >= 600 and seqs == list(range(1, len(seqs) + 1))   # a gap-free prefix
    # every message the recorder had received is recovered or counted lost; messages still in
    # flight at the kill (published, never received) are neither
    assert len(seqs) + lost == received['/odom'] and 600 <= received['/odom'] <= 630
    with open_bag(bag) as b:
        assert b.topics['/odom'].count == len(seqs)


def test_lockstep_run_records_one_odometry_per_step_and_bag_metrics_equal_core(
        lockstep_run: tuple[Path, dict]) -> None:
    bag, doc = lockstep_run
    steps = doc['steps']
    assert steps == 300
    assert abs(doc['bag']['rmse'] - doc['core']['rmse']) < 1e-6, doc   # the bag's notes in doc
    assert abs(doc['bag']['mae'] - doc['core']['mae']) < 1e-6, doc
    with open_bag(bag) as b:
        stamps = [b.deserialize(raw, 'nav_msgs/msg/Odometry').header.stamp
                  for _, _, _, raw in b.raw(['/odom'])]
        stats = b.recording_stats
        run = b.run
    keys = [(s.sec, s.nanosec) for s in stamps]
    assert len(set(keys)) == steps   # every control step's odometry ...
    assert stats['/odom']['lost'] == 0 and stats['/controller/tracking']['lost'] == 0
    # nothing of the start missed: the simulator held step 0 until the recorder had matched it
    assert stats['/odom']['missed_before_start'] == 0
    assert stats['/ground_truth/odom']['missed_before_start'] == 0
    assert stats['/ground_truth/odom']['lost'] == 0
    assert stats['/controller/tracking']['received'] == steps
    resent = doc['resent']
    assert len(keys) == steps + resent   # ... exactly once, unless the simulator resent it
    assert run['law'] == 'pkblc' and run['seed'] == 4 and run['mode'] == 'lockstep'


def test_recorder_follows_the_graph_types_and_best_effort_publishers(tmp_path: Path,
                                                                     spun: Spun) -> None:
    from geometry_msgs.msg import TwistStamped
    from std_msgs.msg import String
    rec, bag = _start_recorder(tmp_path, topics=['odom', 'cmd_vel', '/extra'])
    odom = spun.node.create_publisher(Odometry, 'odom', QoSProfile(
        depth=100, reliability=ReliabilityPolicy.BEST_EFFORT))
    cmd = spun.node.create_publisher(TwistStamped, 'cmd_vel', QoSProfile(depth=100))
    extra = spun.node.create_publisher(String, '/extra', QoSProfile(depth=100))
    assert wait_for(lambda: odom.get_subscription_count() >= 1
                    and cmd.get_subscription_count() >= 1
                    and extra.get_subscription_count() >= 1, 20.0), rec.text()
    time.sleep(0.5)
    for i in range(50):
        odom.publish(Odometry())
        c = TwistStamped()
        c.twist.linear.x = float(i)
        cmd.publish(c)
        extra.publish(String(data=f'm{i}'))
        time.sleep(0.002)
    time.sleep(0.5)
    assert rec.stop() == 0, rec.text()
    text = rec.text()
    assert 'best-effort publisher' in text
    assert 'published as geometry_msgs/msg/TwistStamped' in text
    with open_bag(bag) as b:
        topics = b.topics
        assert topics['/cmd_vel'].msgtype == 'geometry_msgs/msg/TwistStamped'
        assert topics['/extra'].msgtype == 'std_msgs/msg/String'
        assert topics['/cmd_vel'].count == 50 and topics['/extra'].count == 50
        assert topics['/odom'].count == 50
        with b.files[0].open('rb') as f:
            ch = {c.topic: c for c in make_reader(f).get_summary().channels.values()}
    import yaml
    assert yaml.safe_load(ch['/odom'].metadata['offered_qos_profiles'])[0]['reliability'] == \
        'best_effort'


def test_realtime_run_bag_has_one_sample_per_step_and_the_runs_position_metrics(
        tmp_path: Path) -> None:
    """Real time: timer steps repeat odometry and zero commands precede it; the bag still gives
    one sample per simulator step, with the position metrics of the bring-up's own (simulator
    report) computation."""
    # a run in which the controller answered every step: a loaded machine can hold it off the
    # CPU for a period, and a missed period has no sample (it is not made up), so up to 3 runs
    missed = []
    for i in range(3):
        bag, out = tmp_path / f'rt{i}', tmp_path / f'rt{i}.json'
        cmd = [sys.executable, '-m', 'pkblc_ros.cli.bringup', '--mode', 'realtime',
               '--trajectory', 'line', '--scenario', 'noise', '--seed', '2', '--set',
               'line.duration=4', '--record', str(bag), '--json', str(out), '--log-dir',
               str(tmp_path / f'logs{i}'), '--quiet']
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=240)
        assert res.returncode == 0, res.stdout + res.stderr
        doc = json.loads(out.read_text())
        if doc['missed_periods'] == 0:
            break
        missed.append(doc['missed_periods'])
    else:
        pytest.fail(f'the controller missed periods in every run: {missed}')
    from pkblc_ros.offline.metrics import bag_metrics
    rec = bag_metrics([bag])[0]
    assert rec['samples'] == doc['steps'] == 200
    for name in ('rmse', 'mae', 'max_error', 'in_tolerance_pct', 'heading_rmse'):
        assert rec['metrics'][name] == pytest.approx(doc['ros'][name], rel=1e-6, abs=1e-9), name
