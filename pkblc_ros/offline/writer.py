"""rosbag2-compatible MCAP bag directories, written incrementally and crash-safe.

The layout is the one ``ros2 bag record -s mcap`` (rosbag2 Jazzy, metadata version 9) writes::

    <bag>/metadata.yaml          rosbag2_bagfile_information (topics, QoS, counts, files)
    <bag>/<bag>_0.mcap           profile 'ros2'; schemas 'ros2msg' (full concatenated .msg text);
    <bag>/<bag>_1.mcap ...       messages 'cdr'; channel metadata 'offered_qos_profiles' (YAML)
                                 and 'topic_type_hash' (RIHS01); a 'rosbag2' metadata record

Every file is a chunked MCAP written through an unbuffered file: a finished chunk is on disk the
moment it is finished, so a killed writer (SIGKILL) loses only the chunk in progress, and
:mod:`pkblc_ros.offline.recover` rebuilds the summary from the finished chunks. Messages are stored
as the raw CDR bytes the middleware delivered (no deserialise / serialise round trip).

Beyond rosbag2, each file carries our run description as the MCAP metadata record
:data:`RUN_METADATA`, and the last file the recorder's per-topic counts as :data:`STATS_METADATA`.
"""
from __future__ import annotations

import dataclasses
import functools
import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, cast, IO

import yaml
from mcap.writer import CompressionType, Writer

from pkblc_ros import __version__
from pkblc_ros.core.params import Params, spec
from pkblc_ros.errors import BagError, ConfigError

PROFILE = 'ros2'
SCHEMA_ENCODING = 'ros2msg'
MESSAGE_ENCODING = 'cdr'
ROSBAG2_VERSION = 9
STORAGE_ID = 'mcap'
ROS_DISTRO = 'jazzy'
LIBRARY = f'pkblc_ros-{__version__}'
RUN_METADATA = 'pkblc_ros.run'
"""MCAP metadata record with the run description (law, gains, trajectory, scenario, seed, ...)."""
STATS_METADATA = 'pkblc_ros.recording_stats'
"""MCAP metadata record with the recorder's per-topic received / lost counts (JSON per topic)."""
ROSBAG2_METADATA = 'rosbag2'
INFINITE_DURATION = {'sec': 9223372036, 'nsec': 854775807}
"""RMW_DURATION_INFINITE as rosbag2 serialises it."""

_COMPRESSION = {'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4,
                'none': CompressionType.NONE}


@dataclasses.dataclass(frozen=True)
class WriterParams(Params):
    """How a bag is written (the recorder's ROS parameters of the same names)."""

    PREFIX = 'bag'

    compression: str = spec('zstd', description='chunk compression',
                            one_of=('zstd', 'lz4', 'none'))
    chunk_size: int = spec(256 * 1024, description='uncompressed bytes per MCAP chunk; a killed '
                           'recorder loses at most the chunk in progress', unit='B', gt=0)
    split_size_mb: float = spec(0.0, description='start a new file when the current one reaches '
                                'this size (0 = never)', unit='MB', gt_eq=0.0)
    split_duration_s: float = spec(0.0, description='start a new file when the current one spans '
                                   'this much log time (0 = never)', unit='s', gt_eq=0.0)


@dataclasses.dataclass(frozen=True)
class TypeInfo:
    """A message type as rosbag2 stores it."""

    name: str          # 'nav_msgs/msg/Odometry'
    definition: str    # full concatenated .msg text (ros2msg)
    rihs01: str        # 'RIHS01_...' type description hash


@functools.lru_cache(maxsize=None)
def _typestore() -> Any:
    from rosbags.typesys import Stores, get_typestore
    return get_typestore(Stores.ROS2_JAZZY)


@functools.lru_cache(maxsize=None)
def type_info(msgtype: str) -> TypeInfo:
    """Definition text and RIHS01 hash of a Jazzy message type (rosbags' typesys)."""
    store = _typestore()
    if msgtype not in store.fielddefs:
        raise ConfigError(f'unknown message type {msgtype!r} (not a ROS 2 Jazzy type known to '
                          'rosbags); give it as package/msg/Name')
    text, _ = store.generate_msgdef(msgtype, ros_version=2)
    return TypeInfo(msgtype, text, store.hash_rihs01(msgtype))


def qos_profile(*, reliability: str = 'reliable', durability: str = 'volatile',
                history: str = 'keep_last', depth: int = 10,
                deadline: Mapping[str, int] | None = None,
                lifespan: Mapping[str, int] | None = None, liveliness: str = 'automatic',
                liveliness_lease_duration: Mapping[str, int] | None = None,
                avoid_ros_namespace_conventions: bool = False) -> dict[str, Any]:
    """One offered QoS profile in rosbag2's version-9 form (lower-case enum names)."""
    return {
        'history': history, 'depth': int(depth), 'reliability': reliability,
        'durability': durability, 'deadline': dict(deadline or INFINITE_DURATION),
        'lifespan': dict(lifespan or INFINITE_DURATION), 'liveliness': liveliness,
        'liveliness_lease_duration': dict(liveliness_lease_duration or INFINITE_DURATION),
        'avoid_ros_namespace_conventions': bool(avoid_ros_namespace_conventions),
    }


def dump_qos(profiles: Sequence[Mapping[str, Any]]) -> str:
    """The channel-metadata string of a list of profiles (YAML, as rosbag2 writes it)."""
    if not profiles:
        return ''
    return yaml.safe_dump([dict(p) for p in profiles], default_flow_style=False,
                          sort_keys=False).strip()


class _DirectFile:
    """An unbuffered binary file for mcap's Writer: every write reaches the kernel at once.

    (mcap wraps a ``RawIOBase`` in a ``BufferedWriter``, which would keep finished chunks in user
    space; this class is deliberately not one.)
    """

    def __init__(self, path: Path) -> None:
        self._fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        self._pos = 0

    def write(self, data: bytes | bytearray | memoryview) -> int:
        view = memoryview(data)
        while view:
            n = os.write(self._fd, view)
            view = view[n:]
            self._pos += n
        return len(data)

    def tell(self) -> int:
        return self._pos

    def flush(self) -> None:
        pass

    def close(self, *, sync: bool = False) -> None:
        if self._fd >= 0:
            if sync:
                os.fsync(self._fd)
            os.close(self._fd)
            self._fd = -1


@dataclasses.dataclass
class _Topic:
    name: str
    info: TypeInfo
    qos: tuple[dict[str, Any], ...]
    count: int = 0


@dataclasses.dataclass
class _File:
    path: Path
    stream: _DirectFile
    mcap: Writer
    channels: dict[int, int]          # topic handle -> channel id
    schemas: dict[str, int]           # msgtype -> schema id
    start: int = 2 ** 63 - 1
    end: int = 0
    count: int = 0
    counts: dict[int, int] = dataclasses.field(default_factory=dict)


@dataclasses.dataclass(frozen=True)
class FileSummary:
    path: str
    start: int
    end: int
    count: int


def bagfile_information(*, files: Sequence[FileSummary], topics: Sequence[Mapping[str, Any]],
                        custom_data: Mapping[str, str] | None = None) -> dict[str, Any]:
    """rosbag2's ``rosbag2_bagfile_information`` (version 9) for files and per-topic counts.

    ``topics`` items: ``name, type, offered_qos_profiles (list), type_description_hash,
    message_count``.
    """
    counted = [f for f in files if f.count]
    start = min((f.start for f in counted), default=0)
    end = max((f.end for f in counted), default=0)
    total = sum(f.count for f in files)
    return {
        'version': ROSBAG2_VERSION,
        'storage_identifier': STORAGE_ID,
        'duration': {'nanoseconds': max(0, end - start)},
        'starting_time': {'nanoseconds_since_epoch': start},
        'message_count': total,
        'topics_with_message_count': [
            {'topic_metadata': {'name': t['name'], 'type': t['type'],
                                'serialization_format': MESSAGE_ENCODING,
                                'offered_qos_profiles': list(t['offered_qos_profiles']),
                                'type_description_hash': t['type_description_hash']},
             'message_count': int(t['message_count'])}
            for t in topics],
        'compression_format': '',
        'compression_mode': '',
        'relative_file_paths': [f.path for f in files],
        'files': [{'path': f.path,
                   'starting_time': {'nanoseconds_since_epoch': f.start if f.count else 0},
                   'duration': {'nanoseconds': max(0, f.end - f.start) if f.count else 0},
                   'message_count': f.count} for f in files],
        'custom_data': dict(custom_data) if custom_data else {},
        'ros_distro': ROS_DISTRO,
    }


def write_metadata_yaml(directory: Path, info: Mapping[str, Any]) -> None:
    """Write ``metadata.yaml`` atomically (temporary file, then rename)."""
    text = yaml.safe_dump({'rosbag2_bagfile_information': dict(info)}, default_flow_style=False,
                          sort_keys=False)
    tmp = directory / 'metadata.yaml.tmp'
    tmp.write_text(text, encoding='utf-8')
    tmp.replace(directory / 'metadata.yaml')


def run_metadata_record(description: Mapping[str, Any]) -> dict[str, str]:
    """The run description as MCAP metadata (string -> string): each top-level key as JSON
    (strings verbatim), plus the whole description under ``json``."""
    out = {str(k): v if isinstance(v, str) else json.dumps(v, sort_keys=True)
           for k, v in description.items()}
    out['json'] = json.dumps(dict(description), sort_keys=True)
    return out


class BagWriter:
    """Write a rosbag2 MCAP bag directory from raw CDR messages.

    Parameters
    ----------
    path : the bag directory to create (must not exist).
    params : compression, chunk size and split rules.
    run_description : the run's description, stored in every file as :data:`RUN_METADATA` and in
        ``metadata.yaml``'s ``custom_data``.
    """

    def __init__(self, path: str | os.PathLike[str], params: WriterParams | None = None, *,
                 run_description: Mapping[str, Any] | None = None) -> None:
        self.path = Path(path)
        self.params = params or WriterParams()
        if self.path.exists():
            raise BagError(f'{self.path} exists already; a recording never overwrites a bag')
        try:
            self.path.mkdir(parents=True)
        except OSError as err:
            raise BagError(f'cannot create bag directory {self.path}: {err.strerror}') from err
        self.run_description = dict(run_description or {})
        self._topics: list[_Topic] = []
        self._by_name: dict[str, int] = {}
        self._done: list[FileSummary] = []
        self._file: _File | None = None
        self._split_bytes = int(self.params.split_size_mb * 1_000_000)
        self._split_ns = int(self.params.split_duration_s * 1e9)
        self._closed = False
        self._open_file()

    # -- files -------------------------------------------------------------------------------
    def _open_file(self) -> None:
        name = f'{self.path.name}_{len(self._done)}.mcap'
        stream = _DirectFile(self.path / name)
        writer = Writer(cast(IO[Any], stream), chunk_size=self.params.chunk_size,
                        compression=_COMPRESSION[self.params.compression])
        writer.start(profile=PROFILE, library=LIBRARY)
        if self.run_description:
            writer.add_metadata(RUN_METADATA, run_metadata_record(self.run_description))
        self._file = _File(path=self.path / name, stream=stream, mcap=writer, channels={},
                           schemas={})
        for handle in range(len(self._topics)):
            self._register(handle)
        self._write_metadata_yaml()

    def _register(self, handle: int) -> None:
        f = self._file
        assert f is not None
        topic = self._topics[handle]
        sid = f.schemas.get(topic.info.name)
        if sid is None:
            sid = f.mcap.register_schema(topic.info.name, SCHEMA_ENCODING,
                                         topic.info.definition.encode('utf-8'))
            f.schemas[topic.info.name] = sid
        f.channels[handle] = f.mcap.register_channel(
            topic.name, MESSAGE_ENCODING, sid,
            {'offered_qos_profiles': dump_qos(topic.qos), 'topic_type_hash': topic.info.rihs01})
        f.counts[handle] = 0

    def _finish_file(self, stats: Mapping[str, Any] | None = None, *, last: bool = False) -> None:
        f = self._file
        assert f is not None
        if stats is not None:
            f.mcap.add_metadata(STATS_METADATA, {k: json.dumps(v, sort_keys=True)
                                                 for k, v in stats.items()})
        summary = FileSummary(f.path.name, f.start, f.end, f.count)
        info = self._information(self._done + [summary])
        f.mcap.add_metadata(ROSBAG2_METADATA, {'serialized_metadata': yaml.safe_dump(
            info, default_flow_style=False, sort_keys=False)})
        f.mcap.finish()
        f.stream.close(sync=last)   # a split must not stall the recorder on a slow disk
        self._done.append(summary)
        self._file = None

    def _information(self, files: Sequence[FileSummary]) -> dict[str, Any]:
        topics = [{'name': t.name, 'type': t.info.name, 'offered_qos_profiles': list(t.qos),
                   'type_description_hash': t.info.rihs01, 'message_count': t.count}
                  for t in self._topics]
        custom = ({RUN_METADATA: json.dumps(self.run_description, sort_keys=True)}
                  if self.run_description else None)
        return bagfile_information(files=files, topics=topics, custom_data=custom)

    def _write_metadata_yaml(self) -> None:
        files = list(self._done)
        if self._file is not None:
            f = self._file
            files.append(FileSummary(f.path.name, f.start, f.end, f.count))
        write_metadata_yaml(self.path, self._information(files))

    # -- API ---------------------------------------------------------------------------------
    @property
    def files(self) -> list[Path]:
        out = [self.path / s.path for s in self._done]
        if self._file is not None:
            out.append(self._file.path)
        return out

    @property
    def counts(self) -> dict[str, int]:
        """Messages written per topic so far."""
        return {t.name: t.count for t in self._topics}

    def add_topic(self, topic: str, msgtype: str,
                  qos: Sequence[Mapping[str, Any]] = ()) -> int:
        """Declare a topic (before or between writes); returns the handle for :meth:`write`."""
        self._check_open()
        if topic in self._by_name:
            raise ConfigError(f'topic {topic!r} is already in the bag')
        self._topics.append(_Topic(topic, type_info(msgtype), tuple(dict(q) for q in qos)))
        handle = len(self._topics) - 1
        self._by_name[topic] = handle
        self._register(handle)
        return handle

    def write(self, handle: int, log_time: int, data: bytes, *, publish_time: int | None = None,
              sequence: int = 0) -> None:
        """Append one raw CDR message (times in integer nanoseconds)."""
        f = self._file
        if f is None:
            raise BagError(f'bag {self.path} is closed')
        if f.count and ((self._split_bytes and f.stream.tell() >= self._split_bytes)
                        or (self._split_ns and log_time - f.start >= self._split_ns)):
            self._finish_file()
            self._open_file()
            f = self._file
            assert f is not None
        f.mcap.add_message(f.channels[handle], log_time, data,
                           log_time if publish_time is None else publish_time,
                           sequence & 0xFFFFFFFF)
        f.count += 1
        f.counts[handle] += 1
        if log_time < f.start:
            f.start = log_time
        if log_time > f.end:
            f.end = log_time
        self._topics[handle].count += 1

    def flush(self) -> None:
        """Finish the chunk in progress now (bounds what a kill can lose to the flush period)."""
        if self._file is not None:
            self._file.mcap.flush()

    def close(self, stats: Mapping[str, Any] | None = None) -> None:
        """Write the summary of the last file, the stats record and ``metadata.yaml``."""
        if self._closed:
            return
        self._closed = True
        self._finish_file(stats, last=True)
        self._write_metadata_yaml()

    def _check_open(self) -> None:
        if self._closed:
            raise BagError(f'bag {self.path} is closed')

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
