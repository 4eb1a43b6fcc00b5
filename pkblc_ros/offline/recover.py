"""Rebuild a truncated MCAP file (a killed recorder) from its finished chunks.

A chunked MCAP written incrementally holds, up to the point of the kill, a sequence of complete
records (header, metadata, chunks with their message indexes) followed by at most one partial
record. :func:`recover_file` reads the complete records in order, stops at the first partial or
damaged one, and writes a new, complete MCAP with the same schemas, channels, messages (same log
and publish times and sequence numbers) and metadata records, plus a ``pkblc_ros.recovery``
record saying what was done.

What was lost: the chunk the writer still held in memory and any partial record. Their number
is not in the MCAP file; our recorder keeps a per-topic count of what it received in the bag
directory (:class:`~pkblc_ros.offline.stats.ProgressFile`, updated per message), so for its bags
the exact number lost per topic is reported. Also reported: the log time of the last recovered
message, the bytes discarded, and gaps in the publishers' sequence numbers (the recorder stores
them in each message's ``sequence`` field) inside the recovered span.
"""
from __future__ import annotations

import dataclasses
import os
import shutil
import struct
from pathlib import Path
from typing import Any

from mcap.exceptions import McapError
from mcap.records import Channel, Chunk, Header, Message, Metadata, Schema
from mcap.stream_reader import breakup_chunk, StreamReader
from mcap.writer import CompressionType, Writer

from pkblc_ros.errors import BagError
from pkblc_ros.offline.reader import check_mcap, MAGIC, mcap_files, metadata_from_mcap
from pkblc_ros.offline.stats import read_progress
from pkblc_ros.offline.writer import RUN_METADATA, write_metadata_yaml

RECOVERY_METADATA = 'pkblc_ros.recovery'


@dataclasses.dataclass
class Recovery:
    """What :func:`recover_file` found and wrote."""

    source: Path
    output: Path
    messages: int
    chunks: int
    discarded_bytes: int
    last_log_time: int
    sequence_gaps: dict[str, int]
    truncated: bool
    reason: str
    lost: dict[str, int] | None = None
    """Per topic: received by the recorder (its progress file) but not recovered; None when
    the bag has no progress file (not written by our recorder, or closed cleanly)."""

    def report(self) -> str:
        gaps = sum(self.sequence_gaps.values())
        gap_text = (f'; {gaps} messages missing inside the recovered span (sequence gaps: '
                    + ', '.join(f'{t} {n}' for t, n in sorted(self.sequence_gaps.items()) if n)
                    + ')') if gaps else ''
        if not self.truncated:
            return f'{self.source}: complete (has its summary and footer), nothing to recover'
        head = (f'WARNING: {self.source} was truncated ({self.reason}); recovered '
                f'{self.messages} messages from {self.chunks} finished chunks into '
                f'{self.output}; ')
        if self.lost is not None:
            total = sum(self.lost.values())
            per = ', '.join(f'{t} {n}' for t, n in sorted(self.lost.items()) if n)
            return (head + f'lost {total} messages received by the recorder after '
                    f't={self.last_log_time * 1e-9:.3f} s (the unfinished chunk'
                    + (f': {per}' if per else '') + f'){gap_text}')
        return (head + f'lost: the unfinished chunk ({self.discarded_bytes} bytes on disk, '
                f'messages logged after t={self.last_log_time * 1e-9:.3f} s): their number was '
                f'never written{gap_text}')


def _compression(name: str) -> CompressionType:
    codecs = {'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4}
    return codecs.get(name, CompressionType.NONE)


def recover_file(source: Path, output: Path) -> Recovery:
    """Write the recoverable content of ``source`` to ``output`` (a new file)."""
    size = source.stat().st_size
    if size == 0:
        raise BagError(f'{source} is empty: nothing to recover')
    with source.open('rb') as f:
        if f.read(8) != MAGIC:
            raise BagError(f'{source} is not an MCAP file')
    header: Header | None = None
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    items: list[Any] = []   # Messages and Metadata in file order
    chunks = 0
    good_end = 8
    reason = 'no footer'
    compression = 'zstd'
    complete = False

    def keep(r: Any) -> None:
        """Schemas and channels by id; messages and metadata in file order."""
        if isinstance(r, Schema):
            schemas[r.id] = r
        elif isinstance(r, Channel):
            channels[r.id] = r
        elif isinstance(r, (Message, Metadata)):
            items.append(r)

    with source.open('rb') as f:
        reader = StreamReader(f, emit_chunks=True, record_size_limit=size)
        it = iter(reader.records)
        while True:
            try:
                rec = next(it)
            except StopIteration:
                complete = True
                break
            except (McapError, EOFError, ValueError, OSError, struct.error) as err:
                reason = f'stopped at byte {good_end}: {type(err).__name__}'
                break
            if isinstance(rec, Chunk):
                try:
                    inner = breakup_chunk(rec, validate_crc=True)
                except (McapError, ValueError, EOFError, struct.error) as err:
                    reason = f'damaged chunk at byte {good_end}: {err}'
                    break
                chunks += 1
                compression = rec.compression or 'none'
                for r in inner:
                    keep(r)
            elif isinstance(rec, Header):
                header = rec
            else:
                keep(rec)
            good_end = f.tell()
    if header is None:
        raise BagError(f'{source} has no complete MCAP header: nothing to recover')
    truncated = not complete
    discarded = max(0, size - good_end) if truncated else 0
    tmp = output.with_name(output.name + '.tmp')
    stream = tmp.open('wb')
    try:
        writer = Writer(stream, compression=_compression(compression))
        writer.start(profile=header.profile, library=header.library)
        sid: dict[int, int] = {}
        cid: dict[int, int] = {}
        last: dict[int, int] = {}
        gaps: dict[str, int] = {}
        last_log = 0
        count = 0
        for rec in items:
            if isinstance(rec, Metadata):
                if rec.name not in ('rosbag2', RECOVERY_METADATA):
                    writer.add_metadata(rec.name, dict(rec.metadata))
                continue
            ch = channels.get(rec.channel_id)
            if ch is None:
                continue
            if rec.channel_id not in cid:
                if ch.schema_id and ch.schema_id not in sid and ch.schema_id in schemas:
                    s = schemas[ch.schema_id]
                    sid[ch.schema_id] = writer.register_schema(s.name, s.encoding, s.data)
                cid[rec.channel_id] = writer.register_channel(
                    ch.topic, ch.message_encoding, sid.get(ch.schema_id, 0), dict(ch.metadata))
            seq = rec.sequence
            prev = last.get(rec.channel_id)
            if seq and prev is not None and seq > prev + 1:
                gaps[ch.topic] = gaps.get(ch.topic, 0) + seq - prev - 1
            if seq:
                last[rec.channel_id] = seq
            writer.add_message(cid[rec.channel_id], rec.log_time, rec.data, rec.publish_time,
                               rec.sequence)
            last_log = max(last_log, rec.log_time)
            count += 1
        if truncated:
            writer.add_metadata(RECOVERY_METADATA, {
                'source_bytes': str(size), 'discarded_bytes': str(discarded),
                'chunks': str(chunks), 'messages': str(count), 'reason': reason})
        writer.finish()
    finally:
        stream.close()
    os.replace(tmp, output)
    return Recovery(source=source, output=output, messages=count, chunks=chunks,
                    discarded_bytes=discarded, last_log_time=last_log, sequence_gaps=gaps,
                    truncated=truncated, reason=reason)


def _is_truncated(path: Path) -> bool:
    try:
        check_mcap(path)
    except BagError as err:
        if 'truncated' in str(err):
            return True
        raise
    return False


def recover(path: str | os.PathLike[str], *, keep_original: bool = True) -> list[Recovery]:
    """Recover a bag directory (every truncated file, then metadata.yaml) or one MCAP file, in
    place; the truncated originals are kept as ``<file>.truncated`` unless ``keep_original`` is
    False."""
    p = Path(path)
    if not p.exists():
        raise BagError(f'no such bag: {p}')
    directory = p if p.is_dir() else None
    if directory is not None:
        files = mcap_files(directory) if (directory / 'metadata.yaml').is_file() else sorted(
            x for x in directory.iterdir() if x.suffix == '.mcap')
        if not files:
            raise BagError(f'{p} holds no .mcap file')
    else:
        files = [p]
    results = []
    for f in files:
        if not _is_truncated(f):
            results.append(Recovery(f, f, 0, 0, 0, 0, {}, False, ''))
            continue
        backup = f.with_name(f.name + '.truncated')
        shutil.copy2(f, backup)
        try:
            rec = recover_file(backup, f)   # writes a temporary file, then replaces f
        except BagError:
            backup.unlink()                 # f is as it was: the copy would only be a duplicate
            raise
        rec.source = f
        if not keep_original:
            backup.unlink()
        results.append(rec)
    if directory is not None and any(r.truncated for r in results):
        info = metadata_from_mcap(files)
        received = read_progress(directory)
        if received is not None:
            kept = {t['topic_metadata']['name']: int(t['message_count'])
                    for t in info['topics_with_message_count']}
            lost = {t: max(0, n - kept.get(t, 0)) for t, n in received.items()}
            for r in results:
                if r.truncated:
                    r.lost = lost
        old = directory / 'metadata.yaml'
        if old.is_file():
            import yaml
            try:
                prev = yaml.safe_load(old.read_text(encoding='utf-8'))
                custom = prev['rosbag2_bagfile_information'].get('custom_data') or {}
            except (yaml.YAMLError, KeyError, TypeError):
                custom = {}
            if custom:
                info['custom_data'] = custom
        info['custom_data'] = {**info.get('custom_data', {}), 'pkblc_ros.recovered': 'true'}
        write_metadata_yaml(directory, info)
    return results


__all__ = ['RECOVERY_METADATA', 'RUN_METADATA', 'Recovery', 'recover', 'recover_file']
