"""Per-topic received / lost counts from the publishers' sequence numbers.

rclpy (Jazzy, rmw_fastrtps) hands a raw subscription callback the ``MessageInfo`` of each sample,
whose ``publication_sequence_number`` counts the publisher's writes from 1. A gap between two
consecutive numbers is a lost sample. MessageInfo does not name the publisher, so a number that
does not increase starts a new stream (a second publisher, or a restarted one) and is never
counted as a loss; a stream whose first number is above 1 started before the recorder
subscribed, which is reported as ``missed_before_start``, apart from ``lost``.
"""
from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import struct
from pathlib import Path
from typing import Any


@dataclasses.dataclass
class TopicStats:
    """Counts of one topic."""

    received: int = 0
    lost: int = 0
    missed_before_start: int = 0
    streams: int = 0
    unsequenced: int = 0
    last_seq: int = 0

    def observe(self, seq: int | None) -> None:
        """Account for one received sample with publication sequence number ``seq``."""
        self.received += 1
        if not seq:
            self.unsequenced += 1
            return
        if self.streams == 0 or seq <= self.last_seq:
            self.streams += 1
            self.missed_before_start += seq - 1
        elif seq > self.last_seq + 1:
            self.lost += seq - self.last_seq - 1
        self.last_seq = seq

    def as_dict(self) -> dict[str, Any]:
        return {'received': self.received, 'lost': self.lost,
                'missed_before_start': self.missed_before_start, 'streams': self.streams,
                'unsequenced': self.unsequenced}


class RecordingStats:
    """Counts of every recorded topic."""

    def __init__(self) -> None:
        self.topics: dict[str, TopicStats] = {}

    def topic(self, name: str) -> TopicStats:
        st = self.topics.get(name)
        if st is None:
            st = self.topics[name] = TopicStats()
        return st

    @property
    def received(self) -> int:
        return sum(t.received for t in self.topics.values())

    @property
    def lost(self) -> int:
        return sum(t.lost for t in self.topics.values())

    def as_dict(self) -> dict[str, dict[str, Any]]:
        return {name: st.as_dict() for name, st in sorted(self.topics.items())}

    def summary(self) -> str:
        """One line per topic, for the recorder's log on close."""
        lines = []
        for name, st in sorted(self.topics.items()):
            extra = (f', {st.missed_before_start} published before the recorder subscribed'
                     if st.missed_before_start else '')
            lines.append(f'{name}: received {st.received}, lost {st.lost}{extra}')
        return '\n'.join(lines) if lines else 'no messages received'


PROGRESS_FILE = 'recording_progress'
"""Per-topic received counters of a running recorder (8-byte little-endian slots)."""
PROGRESS_TOPICS = 'recording_progress.json'
"""The topic of each slot, in slot order."""
_U64 = struct.Struct('<Q')


class ProgressFile:
    """What a running recorder has received, kept on disk message by message.

    One ``pwrite`` of 8 bytes per message (a counter slot per topic) reaches the kernel at once,
    so after a SIGKILL ``pkblc-bag recover`` knows exactly how many messages the recorder had
    received and can report how many of them were lost with the unfinished chunk. A clean close
    removes both files (the bag's ``pkblc_ros.recording_stats`` record supersedes them).
    """

    def __init__(self, directory: Path) -> None:
        self.directory = directory
        self._fd = os.open(directory / PROGRESS_FILE, os.O_RDWR | os.O_CREAT | os.O_TRUNC, 0o644)
        self._topics: list[str] = []

    def slot(self, topic: str) -> int:
        """A new counter for ``topic`` (starting at 0)."""
        self._topics.append(topic)
        tmp = self.directory / (PROGRESS_TOPICS + '.tmp')
        tmp.write_text(json.dumps(self._topics), encoding='utf-8')
        tmp.replace(self.directory / PROGRESS_TOPICS)
        index = len(self._topics) - 1
        self.set(index, 0)
        return index

    def set(self, slot: int, count: int) -> None:
        os.pwrite(self._fd, _U64.pack(count), 8 * slot)

    def remove(self) -> None:
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1
        for name in (PROGRESS_FILE, PROGRESS_TOPICS):
            with contextlib.suppress(FileNotFoundError):
                (self.directory / name).unlink()


def read_progress(directory: Path) -> dict[str, int] | None:
    """The received counts a killed recorder left in ``directory``, None if there are none."""
    try:
        topics = json.loads((directory / PROGRESS_TOPICS).read_text(encoding='utf-8'))
        data = (directory / PROGRESS_FILE).read_bytes()
    except (OSError, ValueError):
        return None
    if not isinstance(topics, list):
        return None
    out = {}
    for i, name in enumerate(topics):
        if 8 * i + 8 <= len(data):
            out[str(name)] = _U64.unpack_from(data, 8 * i)[0]
    return out
