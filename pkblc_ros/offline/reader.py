"""Open a bag for reading: a rosbag2 directory or a bare ``.mcap`` file, checked first.

Every problem becomes one :class:`~pkblc_ros.errors.BagError` with a one-line message: a missing
path, an empty or non-MCAP file, a truncated file (a killed recorder: ``pkblc-bag recover`` it),
a bag rosbags cannot open. Reading goes through rosbags' ``AnyReader``; our MCAP metadata records
(run description, recording stats) through the ``mcap`` reader.
"""
from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from pkblc_ros.errors import BagError
from pkblc_ros.offline.writer import RUN_METADATA, STATS_METADATA

MAGIC = b'\x89MCAP0\r\n'


def _read_errors() -> tuple[type[BaseException], ...]:
    import struct
    from rosbags.highlevel import AnyReaderError
    from rosbags.rosbag2 import ReaderError
    return (AnyReaderError, ReaderError, OSError, ValueError, KeyError, EOFError, struct.error)


_READ_ERRORS = _read_errors()


def mcap_files(path: Path) -> list[Path]:
    """The MCAP files of a bag directory (metadata.yaml's order if present, else sorted)."""
    meta = path / 'metadata.yaml'
    if meta.is_file():
        try:
            info = yaml.safe_load(meta.read_text(encoding='utf-8'))['rosbag2_bagfile_information']
            names = [Path(p).name for p in info['relative_file_paths']]
        except (yaml.YAMLError, KeyError, TypeError) as err:
            raise BagError(f'{meta} is not a rosbag2 metadata file: {err}') from err
        files = [path / n for n in names]
        missing = [str(f) for f in files if not f.exists()]
        if missing:
            raise BagError(f'bag {path} lists missing files: {", ".join(missing)}')
        return files
    return sorted(p for p in path.iterdir() if p.suffix == '.mcap')


def check_mcap(path: Path) -> None:
    """Raise a BagError unless ``path`` is a complete MCAP file (both magics present)."""
    try:
        size = path.stat().st_size
        with path.open('rb') as f:
            head = f.read(8)
            if size >= 16:
                f.seek(-8, os.SEEK_END)
            tail = f.read(8)
    except OSError as err:
        raise BagError(f'cannot read {path}: {err.strerror}') from err
    if size == 0:
        raise BagError(f'{path} is empty')
    if head != MAGIC:
        raise BagError(f'{path} is not an MCAP file')
    if size < 16 or tail != MAGIC:
        raise BagError(f'{path} is truncated (no MCAP footer; was the recorder killed?): '
                       f'run `pkblc-bag recover {path}` first')


def resolve(path: str | os.PathLike[str]) -> tuple[Path, list[Path]]:
    """(bag directory or file, its MCAP files), each checked."""
    p = Path(path)
    if not p.exists():
        raise BagError(f'no such bag: {p}')
    if p.is_dir():
        files = mcap_files(p)
        if not files:
            raise BagError(f'{p} holds no .mcap file')
    else:
        files = [p]
    for f in files:
        check_mcap(f)
    return p, files


def _summary(path: Path) -> Any:
    from mcap.exceptions import McapError
    from mcap.reader import make_reader
    try:
        with path.open('rb') as f:
            summary = make_reader(f).get_summary()
    except (McapError, OSError, ValueError, KeyError) as err:
        raise BagError(f'{path}: cannot read the MCAP summary: {err}') from err
    if summary is None:
        raise BagError(f'{path} has no MCAP summary')
    return summary


def metadata_from_mcap(files: Sequence[Path]) -> dict[str, Any]:
    """rosbag2 metadata of bare MCAP files, built from their summaries (for AnyReader)."""
    from pkblc_ros.offline.writer import FileSummary, bagfile_information
    topics: dict[str, dict[str, Any]] = {}
    summaries = []
    for path in files:
        s = _summary(path)
        st = s.statistics
        counts = dict(st.channel_message_counts) if st else {}
        for cid, ch in s.channels.items():
            schema = s.schemas.get(ch.schema_id)
            if schema is None:
                raise BagError(f'{path}: channel {ch.topic} has no schema')
            qos_text = ch.metadata.get('offered_qos_profiles', '')
            t = topics.setdefault(ch.topic, {
                'name': ch.topic, 'type': schema.name,
                'offered_qos_profiles': yaml.safe_load(qos_text) or [] if qos_text else [],
                'type_description_hash': ch.metadata.get('topic_type_hash', ''),
                'message_count': 0})
            t['message_count'] += int(counts.get(cid, 0))
        n = int(st.message_count) if st else 0
        summaries.append(FileSummary(path.name, int(st.message_start_time) if st else 0,
                                     int(st.message_end_time) if st else 0, n))
    return bagfile_information(files=summaries, topics=list(topics.values()))


@dataclass(frozen=True)
class Connection:
    topic: str
    msgtype: str
    count: int


class Bag:
    """An open bag: topics, raw and decoded messages, our metadata records."""

    def __init__(self, source: Path, files: list[Path], reader: Any) -> None:
        self.source = source
        self.files = files
        self._reader = reader
        self._conns: dict[str, list[Any]] = {}
        for c in reader.connections:
            self._conns.setdefault(c.topic, []).append(c)

    @property
    def name(self) -> str:
        return self.source.name

    @property
    def topics(self) -> dict[str, Connection]:
        return {t: Connection(t, cs[0].msgtype, sum(c.msgcount for c in cs))
                for t, cs in self._conns.items()}

    def find_topic(self, name: str) -> str | None:
        """The bag topic for a (possibly relative) name: exact, '/'-prefixed, or the unique
        namespaced topic ending in '/name'."""
        if name in self._conns:
            return name
        if '/' + name.lstrip('/') in self._conns:
            return '/' + name.lstrip('/')
        tail = '/' + name.lstrip('/')
        hits = [t for t in self._conns if t.endswith(tail)]
        return hits[0] if len(hits) == 1 else None

    def raw(self, topics: Iterable[str]) -> Iterator[tuple[str, str, int, bytes]]:
        """(topic, msgtype, log_time ns, CDR bytes) in log-time order."""
        conns = [c for t in topics for c in self._conns.get(t, [])]
        if not conns:
            return
        try:
            for conn, log_time, data in self._reader.messages(connections=conns):
                yield conn.topic, conn.msgtype, log_time, data
        except _READ_ERRORS as err:
            raise BagError(f'{self.source}: cannot read messages: {err}') from err

    def raw_by_topic(self, topics: Iterable[str]) -> list[tuple[str, list[bytes], list[int]]]:
        """Every message of each topic in one pass: (topic, CDR bytes, log times)."""
        wanted = list(dict.fromkeys(topics))
        conns = [c for t in wanted for c in self._conns.get(t, [])]
        data: dict[str, list[bytes]] = {t: [] for t in wanted}
        logs: dict[str, list[int]] = {t: [] for t in wanted}
        if conns:
            sinks = {id(c): (data[c.topic].append, logs[c.topic].append) for c in conns}
            try:
                for conn, log_time, raw in self._reader.messages(connections=conns):
                    put_data, put_log = sinks[id(conn)]
                    put_data(raw)
                    put_log(log_time)
            except _READ_ERRORS as err:
                raise BagError(f'{self.source}: cannot read messages: {err}') from err
        return [(t, data[t], logs[t]) for t in wanted]

    def deserialize(self, data: bytes, msgtype: str) -> Any:
        try:
            return self._reader.deserialize(data, msgtype)
        except _READ_ERRORS as err:
            raise BagError(f'{self.source}: cannot decode a {msgtype} message: {err}') from err

    def _records(self, name: str) -> list[dict[str, str]]:
        from mcap.reader import make_reader
        out = []
        for path in self.files:
            with path.open('rb') as f:
                for rec in make_reader(f).iter_metadata():
                    if rec.name == name:
                        out.append(dict(rec.metadata))
        return out

    @property
    def run(self) -> dict[str, Any]:
        """The run description (the recorder's ``metadata_json``), {} if none."""
        recs = self._records(RUN_METADATA)
        if not recs:
            return {}
        try:
            return dict(json.loads(recs[0]['json']))
        except (KeyError, ValueError) as err:
            raise BagError(f'{self.source}: malformed {RUN_METADATA} record: {err}') from err

    @property
    def recording_stats(self) -> dict[str, dict[str, Any]] | None:
        """The recorder's per-topic received / lost counts, None if the bag has none."""
        recs = self._records(STATS_METADATA)
        if not recs:
            return None
        return {k: json.loads(v) for k, v in recs[-1].items()}


@contextlib.contextmanager
def open_bag(path: str | os.PathLike[str]) -> Iterator[Bag]:
    """Open a bag directory or a bare MCAP file with rosbags' AnyReader."""
    from rosbags.highlevel import AnyReader
    source, files = resolve(path)
    with contextlib.ExitStack() as stack:
        directory = source
        if not source.is_dir() or not (source / 'metadata.yaml').is_file():
            # AnyReader reads rosbag2 directories: give bare files one of their own
            tmp = Path(stack.enter_context(tempfile.TemporaryDirectory(prefix='pkblc_bag_')))
            for f in files:
                (tmp / f.name).symlink_to(f.resolve())
            from pkblc_ros.offline.writer import write_metadata_yaml
            write_metadata_yaml(tmp, metadata_from_mcap(files))
            directory = tmp
        try:
            reader = AnyReader([directory])
            reader.open()
        except _READ_ERRORS as err:   # AnyReaderError, ReaderError, OSError ...
            msg = str(err).splitlines()[0] if str(err) else type(err).__name__
            raise BagError(f'{source}: cannot open bag: {msg}') from err
        stack.callback(reader.close)
        yield Bag(source, files, reader)
