"""replay: a bag's bytes on their topics with their timing; a recorded lock-step run replayed into
a controller with the same law reproduces the recorded commands."""
from __future__ import annotations

import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from nav_msgs.msg import Odometry, Path as PathMsg
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float64MultiArray

from ros_helpers import NodeProcess as Proc, Probe as Spun, wait_for  # noqa: I100
from pkblc_ros.offline.metrics import load_run
from pkblc_ros.offline.reader import open_bag
from pkblc_ros.ros.conversions import tracking_fields

DEEP = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)


@pytest.fixture
def spun() -> Iterator[Spun]:
    s = Spun('replay_test_listener')
    yield s
    s.close()


def test_replay_publishes_the_recorded_bytes_with_timing_filter_and_remap(
        run_bag: tuple[Path, dict, object], spun: Spun, tmp_path: Path) -> None:
    bag = run_bag[0]
    with open_bag(bag) as b:
        want = [(raw, log) for _, _, log, raw in b.raw(['/odom'])][:120]
    span = (want[-1][1] - want[0][1]) * 1e-9
    got: list[tuple[bytes, float]] = []
    clocks: list[int] = []
    spun.node.create_subscription(Odometry, '/replayed/odom',
                                  lambda m: got.append((m, time.monotonic())), DEEP, raw=True)
    spun.node.create_subscription(Clock, '/clock', lambda m: clocks.append(
        m.clock.sec * 1_000_000_000 + m.clock.nanosec), DEEP)
    latched: list[PathMsg] = []
    spun.node.create_subscription(PathMsg, '/reference/path', latched.append, QoSProfile(
        depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
    # 0.1 s of log time per message ... the synthetic run's log spacing is 0.1 ms: slow it down
    rate = span / 1.2   # the 120 messages take 1.2 s
    rep = Proc('pkblc_ros.ros.replay_node',
               {'bag': str(bag), 'topics': ['/odom', '/reference/path'],
                'remap': ['/odom:=/replayed/odom'], 'rate': rate, 'clock': True,
                'wait_for_subscribers': 1, 'wait_topic': '/replayed/odom'},
               tmp_path / 'replay.log')
    assert wait_for(lambda: len(got) >= len(want) or rep.proc.poll() is not None, 60.0), \
        rep.text()
    assert rep.stop() == 0, rep.text()
    assert [g[0] for g in got[:120]] == [w[0] for w in want]   # byte for byte, in order
    elapsed = got[119][1] - got[0][1]
    assert 0.8 < elapsed < 3.0, elapsed   # original timing scaled by rate (1.2 s)
    assert latched and len(latched[0].poses) > 2   # transient-local path replayed latched
    assert want[0][1] in clocks and want[-1][1] in clocks   # /clock from the log time
    assert all(b >= a for a, b in zip(clocks, clocks[1:]))


def test_replayed_lockstep_run_reproduces_the_recorded_commands(
        lockstep_run: tuple[Path, dict], spun: Spun, tmp_path: Path) -> None:
    bag, doc = lockstep_run
    recorded = load_run(bag)
    rows: list[dict[str, float]] = []
    spun.node.create_subscription(Float64MultiArray, '/controller/tracking',
                                  lambda m: rows.append(tracking_fields(m)), DEEP)
    # the controller as the bring-up ran it: the trajectory itself as its reference
    ctl = Proc('pkblc_ros.ros.controller_node',
               {'law': 'pkblc', 'mode': 'lockstep', 'dt': 0.02, 'enable_stamped_cmd_vel': True,
                'trajectory': 'circle', 'circle.duration': 6.0,
                # reliable and deep on this loaded box: the replay must not lose a step
                'qos_overrides./odom.subscription.reliability': 'reliable',
                'qos_overrides./odom.subscription.depth': 1000},
               tmp_path / 'controller.log')
    assert wait_for(lambda: spun.node.count_publishers('/controller/tracking') > 0, 30.0), \
        ctl.text()
    rep = Proc('pkblc_ros.ros.replay_node',
               {'bag': str(bag), 'topics': ['/odom'], 'rate': 0.5, 'wait_for_subscribers': 1},
               tmp_path / 'replay.log')
    assert wait_for(lambda: rep.proc.poll() is not None, 120.0), rep.text()
    assert rep.stop() == 0, rep.text()
    wait_for(lambda: len(rows) >= doc['steps'], 5.0)
    assert ctl.stop() == 0, ctl.text()
    new = {round(r['odom_stamp'] * 1e9): (r['v'], r['omega']) for r in rows}
    old = recorded.tracking
    assert len(new) == doc['steps'] == len(old['odom_stamp'])
    for stamp, v, w in zip(old['odom_stamp'], old['v'], old['omega']):
        nv, nw = new[round(stamp * 1e9)]
        assert nv == pytest.approx(v, abs=1e-12) and nw == pytest.approx(w, abs=1e-12)
    np.testing.assert_allclose(recorded.cmd[:, 0], old['v'], atol=0.0)


def test_replay_start_offset_and_loop(run_bag: tuple[Path, dict, object], spun: Spun,
                                      tmp_path: Path) -> None:
    bag = run_bag[0]
    with open_bag(bag) as b:
        odom = [(raw, log) for _, _, log, raw in b.raw(['/odom'])]
    t0 = odom[0][1]
    offset_ns = odom[200][1] - t0   # skip the first 200 of 300 messages
    got: list[bytes] = []
    spun.node.create_subscription(Odometry, '/odom', got.append, DEEP, raw=True)
    rep = Proc('pkblc_ros.ros.replay_node',
               {'bag': str(bag), 'topics': ['/odom'], 'start_offset_s': offset_ns * 1e-9,
                'loop': True, 'rate': (odom[-1][1] - t0) * 1e-9 / 1.5,
                'wait_for_subscribers': 1},
               tmp_path / 'replay.log')
    assert wait_for(lambda: len(got) >= 250 or rep.proc.poll() is not None, 60.0), rep.text()
    assert rep.stop() == 0, rep.text()
    tail = [raw for raw, _ in odom[200:]]
    assert got[:100] == tail and got[100:200] == tail   # from the offset, then over again


def test_replay_from_an_offset_publishes_the_latched_path_first(
        run_bag: tuple[Path, dict, object], spun: Spun, tmp_path: Path) -> None:
    # the reference path is latched and logged once, at the start: a replay from a later offset
    # still gives the controller its reference (what a late subscriber would have got)
    bag = run_bag[0]
    with open_bag(bag) as b:
        odom = [log for _, _, log, _ in b.raw(['/odom'])]
        paths = [raw for _, _, _, raw in b.raw(['/reference/path'])]
    assert len(paths) == 1
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    got: list[bytes] = []
    spun.node.create_subscription(PathMsg, '/reference/path', got.append, latched, raw=True)
    rep = Proc('pkblc_ros.ros.replay_node',
               {'bag': str(bag), 'topics': ['/odom', '/reference/path'],
                'start_offset_s': (odom[200] - odom[0]) * 1e-9, 'rate': 10.0,
                'wait_for_subscribers': 1, 'wait_topic': '/reference/path'},
               tmp_path / 'replay.log')
    assert wait_for(lambda: got or rep.proc.poll() is not None, 30.0), rep.text()
    rep.stop()
    assert got == paths, rep.text()


def test_replay_from_an_offset_past_the_end_says_so_and_exits_1(
        run_bag: tuple[Path, dict, object], tmp_path: Path) -> None:
    rep = Proc('pkblc_ros.ros.replay_node',
               {'bag': str(run_bag[0]), 'topics': ['/odom'], 'start_offset_s': 1e6,
                'loop': True}, tmp_path / 'replay.log')
    assert wait_for(lambda: rep.proc.poll() is not None, 30.0), rep.text()
    assert rep.proc.returncode == 1, rep.text()
    assert 'is past the end of the bag: nothing to play' in rep.text()
