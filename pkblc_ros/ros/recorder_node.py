"""``recorder``: record the closed loop's topics as a rosbag2-compatible MCAP bag.

Raw serialized subscriptions (``raw=True``): the CDR bytes the middleware delivers go to the bag
untouched. The default topics and their types are known up front, so the subscriptions exist
before any publisher does (the bring-up waits for the ready file / log line before the simulator
starts) and a lock-step run loses nothing; other topics (``topics`` entries without a known type,
or ``topic_types`` entries ``name:pkg/msg/Type``) are subscribed once the graph shows their type.

A publisher that waits for its subscribers before its first message (the simulator) sees the
recorder's subscription as soon as it has matched it on its side; the recorder's side matches when
it has discovered the publisher, which can be later: what comes in between is lost. With
``matched_file`` the recorder writes that file once its subscriptions of ``match_topics`` have
matched a publisher each (its side of the match); a launcher holds the publisher's first message
until the file exists (``pkblc-bringup`` passes it to the simulator's ``wait_for_file``).

QoS per topic, matched to our publishers: reliable, volatile, keep-last ``queue_depth`` (deep, so a
fast lock-step run never overwrites a sample); ``reference/path`` transient-local so the latched
path published before the recorder started still arrives. When a best-effort publisher appears on
a topic, the subscription is re-created best-effort (a reliable reader never matches it), as
rosbag2 does. The publishers' offered QoS profiles go into the bag's channel metadata.

Counts: ``publication_sequence_number`` from each sample's MessageInfo gives the lost samples per
topic (gaps); they are logged on close and stored as the MCAP metadata record
``pkblc_ros.recording_stats``. SIGINT / SIGTERM close the bag cleanly (summary, metadata.yaml);
after SIGKILL every finished chunk is readable (``pkblc-bag recover``), and ``flush_period_s``
bounds what is lost.
"""
from __future__ import annotations

import dataclasses
import datetime
import importlib
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, cast

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from pkblc_ros import __version__, topics
from pkblc_ros.core.params import Params, spec
from pkblc_ros.errors import ConfigError
from pkblc_ros.offline.stats import ProgressFile, RecordingStats
from pkblc_ros.offline.writer import BagWriter, WriterParams, qos_profile
from pkblc_ros.ros.node_main import main_for, PkblcNode
from pkblc_ros.ros.params import ParamsBinding
from pkblc_ros.ros.waiting import take_message

DEFAULT_TOPICS: dict[str, str] = {
    topics.REFERENCE_PATH: 'nav_msgs/msg/Path',
    topics.TRACKING: 'std_msgs/msg/Float64MultiArray',
    topics.CMD_VEL: 'geometry_msgs/msg/Twist',
    topics.WHEEL_SPEEDS: 'std_msgs/msg/Float64MultiArray',
    topics.ODOM: 'nav_msgs/msg/Odometry',
    topics.GROUND_TRUTH: 'nav_msgs/msg/Odometry',
    topics.CLOCK: 'rosgraph_msgs/msg/Clock',
}
"""Everything the closed loop publishes, with its type (cmd_vel: Twist unless ``stamped``)."""
LATCHED_TOPICS = (topics.REFERENCE_PATH,)
DRAIN_MAX = 256
"""Most samples taken from one subscription per executor callback."""
MATCH_POLL_S = 0.01
"""How often the subscriptions of ``match_topics`` are checked until each has matched (s)."""


@dataclasses.dataclass(frozen=True)
class RecorderParams(Params):
    """The recorder's own parameters (the bag's are :class:`WriterParams`)."""

    PREFIX = ''

    output: str = spec('', description="bag directory to create ('' = rosbag2_<date>-<time> "
                       'in the working directory)', read_only=True)
    metadata_json: str = spec('', description='run description (JSON object: law, gains, '
                              'trajectory, scenario, seed, version), stored in the bag',
                              read_only=True)
    stamped: bool = spec(False, description='cmd_vel is geometry_msgs/TwistStamped',
                         read_only=True)
    queue_depth: int = spec(10000, description='keep-last depth of every subscription (deep: a '
                            'burst or a pause of the writer loses nothing)', gt=0,
                            read_only=True)
    flush_period_s: float = spec(0.5, description='finish the chunk in progress at least this '
                                 'often (bounds the loss after a kill); 0 = by size only',
                                 unit='s', gt_eq=0.0, read_only=True)
    ready_file: str = spec('', description='file written once every known subscription exists '
                           '(for launchers that wait for the recorder)', read_only=True)
    matched_file: str = spec('', description='file written once every subscription of '
                             'match_topics has matched a publisher (its side of the match; for '
                             'launchers that hold the first message until then)', read_only=True)
    discovery_period_s: float = spec(0.25, description='graph polling period for topics of '
                                     'unknown type and best-effort publishers', unit='s', gt=0.0,
                                     read_only=True)


def message_class(msgtype: str) -> Any:
    """The rclpy message class of 'pkg/msg/Name'."""
    pkg, _, name = msgtype.partition('/msg/')
    if not pkg or not name:
        raise ConfigError(f'message type {msgtype!r} must look like package/msg/Name')
    try:
        return getattr(importlib.import_module(f'{pkg}.msg'), name)
    except (ImportError, AttributeError) as err:
        raise ConfigError(f'message type {msgtype!r} is not installed: {err}') from err


_DURATION_INFINITE_NS = 9223372036854775807


def _duration(d: Any) -> dict[str, int]:
    ns = int(d.nanoseconds)
    if ns <= 0 or ns >= _DURATION_INFINITE_NS:
        return {'sec': 9223372036, 'nsec': 854775807}
    return {'sec': ns // 1_000_000_000, 'nsec': ns % 1_000_000_000}


def offered_qos(profile: QoSProfile) -> dict[str, Any]:
    """An rclpy QoSProfile as rosbag2 stores an offered profile."""
    def name(policy: Any) -> str:
        return str(policy.name).lower()
    return qos_profile(
        reliability=name(profile.reliability), durability=name(profile.durability),
        history=name(profile.history), depth=int(profile.depth),
        deadline=_duration(profile.deadline), lifespan=_duration(profile.lifespan),
        liveliness=name(profile.liveliness),
        liveliness_lease_duration=_duration(profile.liveliness_lease_duration),
        avoid_ros_namespace_conventions=bool(profile.avoid_ros_namespace_conventions))


class Recorder(PkblcNode):
    """Subscribe raw to each topic and write every sample to a :class:`BagWriter`."""

    def __init__(self) -> None:
        super().__init__('recorder')
        self.cfg = ParamsBinding(self, RecorderParams, prefix='').value
        self.bag_params = ParamsBinding(self, WriterParams, prefix='',
                                        read_only=tuple(f.name for f in
                                                        WriterParams.fields())).value
        names = self.declare_parameter('topics', list(DEFAULT_TOPICS)).value
        extra = self.declare_parameter('topic_types', ['']).value
        match = [t for t in self.declare_parameter('match_topics', ['']).value if t]
        if not names:
            raise ConfigError('topics must name at least one topic')
        known = dict(DEFAULT_TOPICS)
        if self.cfg.stamped:
            known[topics.CMD_VEL] = 'geometry_msgs/msg/TwistStamped'
        for item in extra:
            if not item:
                continue
            topic, sep, msgtype = item.rpartition(':')
            if not sep or not topic or not msgtype:
                raise ConfigError(f'topic_types entry {item!r} must be name:package/msg/Type')
            known[topic] = msgtype
            if topic not in names:
                names = [*names, topic]
        description: dict[str, Any] = {}
        if self.cfg.metadata_json:
            try:
                description = json.loads(self.cfg.metadata_json)
            except ValueError as err:
                raise ConfigError(f'metadata_json is not valid JSON: {err}') from err
            if not isinstance(description, dict):
                raise ConfigError('metadata_json must be a JSON object')
        description.setdefault('package_version', __version__)
        self._match = [self.resolve_topic_name(t) for t in match]
        resolved_of = {name: self.resolve_topic_name(name) for name in names}
        recorded = set(resolved_of.values())
        missing = [t for t in self._match if t not in recorded]
        if missing:
            raise ConfigError(f'match_topics {", ".join(missing)} are not recorded (topics)')
        if bool(self._match) != bool(self.cfg.matched_file):
            raise ConfigError('matched_file and match_topics go together')
        type_of = {name: known.get(name, known.get(resolved_of[name], '')) for name in names}
        for msgtype in type_of.values():   # each resolves before a bag is made (one line, no bag)
            if msgtype:
                message_class(msgtype)
        output = self.cfg.output or datetime.datetime.now().strftime(
            'rosbag2_%Y_%m_%d-%H_%M_%S')
        self.stats = RecordingStats()
        self._resolved: dict[str, str] = {}
        self._subs: dict[str, Any] = {}
        self._best_effort: set[str] = set()
        self._handles: dict[str, int] = {}
        self._types: dict[str, str] = {}
        self._pending: list[str] = []
        self._unwritable: set[str] = set()
        self.bag = BagWriter(output, self.bag_params, run_description=description)
        self.progress = ProgressFile(self.bag.path)
        self._slots: dict[str, int] = {}
        for name in names:
            resolved = self._resolved[name] = resolved_of[name]
            if type_of[name]:
                self._subscribe(resolved, type_of[name])
            else:
                self._pending.append(resolved)
        self._dirty = False
        self._match_timer = (self.create_timer(MATCH_POLL_S, self._check_matched)
                             if self._match else None)
        if self.cfg.flush_period_s > 0.0:
            self.create_timer(self.cfg.flush_period_s, self._flush)
        self.create_timer(self.cfg.discovery_period_s, self._discover)
        self.get_logger().info(
            f'recorder ready: {len(self._subs)} topics -> {self.bag.path} '
            f'({self.bag_params.compression}; waiting for {len(self._pending)} of unknown type)')
        if self.cfg.ready_file:
            Path(self.cfg.ready_file).write_text(str(self.bag.path) + '\n', encoding='utf-8')

    # -- subscriptions ------------------------------------------------------------------------
    def _check_matched(self) -> None:
        """``matched_file`` once each subscription of ``match_topics`` has a matched publisher."""
        subs = [self._subs.get(t) for t in self._match]
        if not all(sub is not None and sub.get_publisher_count() > 0 for sub in subs):
            return
        if self._match_timer is not None:
            self.destroy_timer(self._match_timer)
            self._match_timer = None
        Path(self.cfg.matched_file).write_text(' '.join(self._match) + '\n', encoding='utf-8')
        self.get_logger().info(f'matched publishers of {", ".join(self._match)}')

    def _qos(self, topic: str, best_effort: bool) -> QoSProfile:
        latched = any(topic == self.resolve_topic_name(t) for t in LATCHED_TOPICS)
        return QoSProfile(
            history=HistoryPolicy.KEEP_LAST, depth=self.cfg.queue_depth,
            reliability=ReliabilityPolicy.BEST_EFFORT if best_effort
            else ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)

    def _subscribe(self, topic: str, msgtype: str, best_effort: bool = False) -> None:
        cls = message_class(msgtype)
        self._types[topic] = msgtype
        old = self._subs.pop(topic, None)
        if old is not None:
            self.destroy_subscription(old)

        def callback(data: bytes, info: dict[str, Any], topic: str = topic) -> None:
            self._on_message(topic, data, info)
            self._drain(topic)
        # raw=True: rclpy calls back with the bytes and the message info (its hint says a message)
        self._subs[topic] = self.create_subscription(cls, topic, cast(Any, callback),
                                                     self._qos(topic, best_effort), raw=True)
        if best_effort:
            self._best_effort.add(topic)

    def _discover(self) -> None:
        graph = dict(self.get_topic_names_and_types())
        for topic in list(self._pending):
            types = graph.get(topic)
            if types:
                self._pending.remove(topic)
                self.get_logger().info(f'recording {topic} ({types[0]})')
                self._subscribe(topic, types[0])
        for topic in list(self._subs):
            infos = self.get_publishers_info_by_topic(topic)
            types = [i.topic_type for i in infos]
            if types and self._types[topic] not in types and topic not in self._handles:
                # the publishers' type differs from the expected one (e.g. TwistStamped
                # cmd_vel): follow the graph, as long as nothing has been recorded yet
                self.get_logger().warning(
                    f'{topic} is published as {types[0]}, not {self._types[topic]}: '
                    'subscribing to that')
                self._subscribe(topic, types[0], best_effort=topic in self._best_effort)
            if topic in self._best_effort:
                continue
            if any(i.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT for i in infos):
                self.get_logger().warning(
                    f'{topic} has a best-effort publisher: subscribing best-effort')
                self._subscribe(topic, self._types[topic], best_effort=True)

    def _on_message(self, topic: str, data: bytes, info: dict[str, Any]) -> None:
        handle = self._handles.get(topic)
        if handle is None:
            if topic in self._unwritable:
                return
            offered = [offered_qos(i.qos_profile)
                       for i in self.get_publishers_info_by_topic(topic)]
            try:
                handle = self.bag.add_topic(topic, self._types[topic], offered)
            except ConfigError as err:
                self._unwritable.add(topic)
                self.get_logger().error(f'not recording {topic}: {err}')
                return
            self._handles[topic] = handle
        seq = info.get('publication_sequence_number') or 0
        st = self.stats.topic(topic)
        st.observe(seq)
        slot = self._slots.get(topic)
        if slot is None:
            slot = self._slots[topic] = self.progress.slot(topic)
        self.progress.set(slot, st.received)
        recv = info.get('received_timestamp') or self.get_clock().now().nanoseconds
        sent = info.get('source_timestamp') or recv
        self.bag.write(handle, int(recv), data, publish_time=int(sent), sequence=int(seq))
        self._dirty = True

    def _drain(self, topic: str) -> None:
        """Take the samples already waiting on this subscription without a trip through the
        executor (its wait-set rebuild per sample caps a Python recorder near 2 000 msgs/s).

        This is the executor's own take (:func:`pkblc_ros.ros.waiting.take_message`), bounded by
        :data:`DRAIN_MAX` so timers (flush, discovery) and other topics still get their turn.
        """
        sub = self._subs.get(topic)
        if sub is None:
            return
        for _ in range(DRAIN_MAX):
            taken = take_message(sub)
            if taken is None:
                return
            self._on_message(topic, taken[0], taken[1])

    def _flush(self) -> None:
        if self._dirty:
            self.bag.flush()
            self._dirty = False

    def on_stop(self) -> None:
        """SIGINT / SIGTERM: what DDS has delivered already is taken and written, then the bag
        is closed."""
        for topic, sub in list(self._subs.items()):
            taken = take_message(sub)
            while taken is not None:
                self._on_message(topic, taken[0], taken[1])
                taken = take_message(sub)
        stats = self.stats.as_dict()
        self.bag.close(stats)
        self.progress.remove()
        self.get_logger().info(
            f'bag closed: {self.bag.path} ({self.stats.received} messages, '
            f'{self.stats.lost} lost)\n{self.stats.summary()}')


def main(args: Sequence[str] | None = None) -> int:
    return main_for(Recorder, args, prog='recorder')


if __name__ == '__main__':
    sys.exit(main())
