"""Per-topic received / lost counts from the publishers' sequence numbers.

rclpy (Jazzy, rmw_fastrtps) hands a raw subscription callback the ``MessageInfo`` of each sample,
whose ``publication_sequence_number`` counts the publisher's writes from 1. A gap between two
consecutive numbers is a lost sample. MessageInfo does not name the publisher, so a number that
does not increase starts a new stream (a second publisher, or a restarted one) and is never
counted as a loss; a stream whose first number is above 1 started before the recorder
subscribed, which is reported as ``missed_before_start``, apart from ``lost``.
"""
from __future__ import annotations

import dataclasses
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
