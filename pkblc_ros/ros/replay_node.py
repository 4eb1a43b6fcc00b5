"""``replay``: publish a bag's messages on their original topics with their original timing.

``replay --ros-args -p bag:=run1 -p rate:=0.5 -p topics:="['/odom', '/reference/path']"``

* Messages are published as the raw CDR bytes stored in the bag (rclpy's ``Publisher.publish``
  takes ``bytes``), in log-time order, at ``start + (log_time - first) / rate``.
* ``topics`` filters (default: every topic), ``remap`` renames (``['/odom:=/robot1/odom']``),
  ``start_offset_s`` skips the beginning of the bag (the latest sample of each transient-local
  topic before it, such as the latched reference path, is published first; an offset past the
  end is an error, exit 1), ``loop`` starts over at the end.
* Each publisher offers the QoS the bag recorded for its topic (reliability, durability: the
  latched ``reference/path`` stays transient-local), keep-last ``queue_depth``.
* ``clock`` publishes ``/clock`` from the playback time (the bag's log time), as
  ``ros2 bag play --clock`` does; a recorded ``/clock`` topic is then not replayed. Without it a
  recorded ``/clock`` is replayed like any topic (sim time as the simulator published it).
* ``wait_for_subscribers`` / ``wait_topic``: hold the start until that topic has that many
  subscribers (so a controller started alongside misses nothing).

So a recorded run, from our simulator or a real robot, can be fed to a controller to see what
another law would command.
"""
from __future__ import annotations

import dataclasses
import sys
import threading
import time
from collections.abc import Sequence
from typing import Any

import yaml
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

from pkblc_ros.core.params import Params, spec
from pkblc_ros.errors import BagError, ConfigError
from pkblc_ros.offline.reader import open_bag
from pkblc_ros.ros.node_main import main_for, PkblcNode, TICK
from pkblc_ros.ros.params import ParamsBinding
from pkblc_ros.ros.recorder_node import message_class

NS = 1_000_000_000


@dataclasses.dataclass(frozen=True)
class ReplayParams(Params):
    """The replay node's parameters (besides the string arrays ``topics`` and ``remap``)."""

    PREFIX = ''

    bag: str = spec('', description='bag directory or .mcap file to play', read_only=True)
    rate: float = spec(1.0, description='playback speed factor', gt=0.0, read_only=True)
    start_offset_s: float = spec(0.0, description='skip this much of the bag (log time)',
                                 unit='s', gt_eq=0.0, read_only=True)
    loop: bool = spec(False, description='start over at the end', read_only=True)
    clock: bool = spec(False, description='publish /clock from the playback time',
                       read_only=True)
    queue_depth: int = spec(1000, description='keep-last depth of every publisher', gt=0,
                            read_only=True)
    wait_for_subscribers: int = spec(0, description='subscribers wait_topic must have before '
                                     'playback starts', gt_eq=0, read_only=True)
    wait_topic: str = spec('odom', description='topic whose subscribers are waited for',
                           read_only=True)
    wait_timeout_s: float = spec(30.0, description='give up waiting after this long', unit='s',
                                 gt=0.0, read_only=True)


def parse_remap(items: Sequence[str]) -> dict[str, str]:
    out = {}
    for item in items:
        if not item:
            continue
        src, sep, dst = item.partition(':=')
        if not sep or not src or not dst:
            raise ConfigError(f'remap entry {item!r} must be from:=to')
        out[src] = dst
    return out


def _qos_from_metadata(text: str, depth: int) -> QoSProfile:
    """Publisher QoS from the recorded offered profiles (reliable / volatile if unknown)."""
    reliability, durability = ReliabilityPolicy.RELIABLE, DurabilityPolicy.VOLATILE
    try:
        profiles = yaml.safe_load(text) if text else []
    except yaml.YAMLError:
        profiles = []
    if isinstance(profiles, list) and profiles and isinstance(profiles[0], dict):
        if all(str(p.get('reliability', '')).lower() == 'best_effort' for p in profiles):
            reliability = ReliabilityPolicy.BEST_EFFORT
        if all(str(p.get('durability', '')).lower() == 'transient_local' for p in profiles):
            durability = DurabilityPolicy.TRANSIENT_LOCAL
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth, reliability=reliability,
                      durability=durability)


class Replay(PkblcNode):
    """Publishes a bag (see the module docstring)."""

    def __init__(self) -> None:
        super().__init__('replay')
        self.cfg = ParamsBinding(self, ReplayParams, prefix='').value
        if not self.cfg.bag:
            raise ConfigError('parameter bag is required (a bag directory or .mcap file)')
        self.topic_filter = [t for t in self.declare_parameter('topics', ['']).value if t]
        self.remap = parse_remap(self.declare_parameter('remap', ['']).value)
        self._stack = open_bag(self.cfg.bag)
        self.bag = self._stack.__enter__()
        bag_topics = self.bag.topics
        wanted = []
        for t in self.topic_filter:
            found = self.bag.find_topic(t)
            if found is None:
                raise BagError(f'topic {t!r} is not in the bag (topics: '
                               f'{", ".join(sorted(bag_topics))})')
            wanted.append(found)
        self.topics = wanted or sorted(bag_topics)
        if self.cfg.clock and '/clock' in self.topics:
            self.topics.remove('/clock')
            self.get_logger().info('clock:=true: the recorded /clock is not replayed')
        qos_text = self._recorded_qos()
        self.pubs: dict[str, Any] = {}
        for t in self.topics:
            cls = message_class(bag_topics[t].msgtype)
            self.pubs[t] = self.create_publisher(
                cls, self.remap.get(t, t), _qos_from_metadata(qos_text.get(t, ''),
                                                              self.cfg.queue_depth))
        self.clock_pub = (self.create_publisher(Clock, '/clock', QoSProfile(
            depth=self.cfg.queue_depth)) if self.cfg.clock else None)
        self.published = 0
        self.get_logger().info(
            f'replay: {len(self.topics)} topics from {self.bag.source} at rate {self.cfg.rate:g}')

    def _recorded_qos(self) -> dict[str, str]:
        from mcap.reader import make_reader
        out: dict[str, str] = {}
        for path in self.bag.files:
            with path.open('rb') as f:
                summary = make_reader(f).get_summary()
            if summary is None:
                continue
            for ch in summary.channels.values():
                out.setdefault(ch.topic, ch.metadata.get('offered_qos_profiles', ''))
        return out

    def _wait_start(self, executor: SingleThreadedExecutor, stop: threading.Event) -> bool:
        want = self.cfg.wait_for_subscribers
        if want <= 0:
            return True
        name = self.remap.get(self.cfg.wait_topic, self.cfg.wait_topic)
        target = self.resolve_topic_name(name)
        pub = next((p for p in self.pubs.values() if p.topic_name == target), None)
        deadline = time.monotonic() + self.cfg.wait_timeout_s
        while not stop.is_set():
            count = (pub.get_subscription_count() if pub is not None
                     else self.count_subscribers(target))
            if count >= want:
                return True
            if time.monotonic() > deadline:
                self.get_logger().error(f'{target} has {count} of {want} subscribers after '
                                        f'{self.cfg.wait_timeout_s:g} s: not playing')
                self.exit_code = 1
                return False
            executor.spin_once(timeout_sec=TICK)
        return False

    def run(self, executor: SingleThreadedExecutor, stop: threading.Event) -> None:
        if not self._wait_start(executor, stop):
            return
        offset = int(self.cfg.start_offset_s * NS)
        clock = Clock()
        latched = {t for t, pub in self.pubs.items()
                   if pub.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL}
        while not stop.is_set():
            first: int | None = None
            played = 0
            held: dict[str, bytes] = {}      # the latest latched sample before the offset
            start = time.monotonic()
            for topic, _, log_time, data in self.bag.raw(self.topics):
                if first is None:
                    first = log_time + offset
                if log_time < first:
                    if topic in latched:
                        held[topic] = data
                    continue
                if not played:               # what a late subscriber would have got: the path
                    for t, sample in held.items():
                        self.pubs[t].publish(sample)
                        self.published += 1
                played += 1
                due = start + (log_time - first) / NS / self.cfg.rate
                while not stop.is_set():
                    wait = due - time.monotonic()
                    if wait <= 0.0:
                        break
                    time.sleep(min(wait, TICK))
                if stop.is_set():
                    return
                if self.clock_pub is not None:
                    clock.clock.sec, clock.clock.nanosec = divmod(int(log_time), NS)
                    self.clock_pub.publish(clock)
                self.pubs[topic].publish(data)
                self.published += 1
            if not played:
                self.get_logger().error(f'start_offset_s {self.cfg.start_offset_s:g} is past the '
                                        'end of the bag: nothing to play')
                self.exit_code = 1
                break
            if not self.cfg.loop:
                break
        # let reliable / latched samples reach late subscribers before exiting
        end = time.monotonic() + 0.5
        while not stop.is_set() and time.monotonic() < end:
            executor.spin_once(timeout_sec=TICK)
        self.done = True

    def on_stop(self) -> None:
        self.get_logger().info(f'replay: published {self.published} messages')
        self._stack.__exit__(None, None, None)


def main(args: Sequence[str] | None = None) -> int:
    return main_for(Replay, args, prog='replay')


if __name__ == '__main__':
    sys.exit(main())
