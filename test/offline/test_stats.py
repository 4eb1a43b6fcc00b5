"""Sequence-gap accounting of the recorder."""
from __future__ import annotations

from pathlib import Path

from pkblc_ros.offline.stats import RecordingStats, TopicStats


def test_gaps_are_lost_and_a_late_start_is_separate() -> None:
    st = TopicStats()
    for seq in (4, 5, 6, 9, 10, 14):
        st.observe(seq)
    assert st.received == 6 and st.lost == 2 + 3 and st.missed_before_start == 3


def test_a_restarted_publisher_is_a_new_stream_not_a_loss() -> None:
    st = TopicStats()
    for seq in (1, 2, 3, 1, 2):
        st.observe(seq)
    assert st.lost == 0 and st.streams == 2 and st.received == 5


def test_unsequenced_samples_are_counted_not_judged() -> None:
    rs = RecordingStats()
    rs.topic('/a').observe(None)
    rs.topic('/a').observe(0)
    rs.topic('/b').observe(1)
    assert rs.received == 3 and rs.lost == 0
    assert rs.as_dict()['/a']['unsequenced'] == 2
    assert '/b: received 1, lost 0' in rs.summary()


def test_progress_file_survives_the_process_and_is_removed_on_close(tmp_path: Path) -> None:
    from pkblc_ros.offline.stats import ProgressFile, read_progress
    p = ProgressFile(tmp_path)
    a, b = p.slot('/a'), p.slot('/b')
    p.set(a, 5)
    p.set(b, 2**40)
    assert read_progress(tmp_path) == {'/a': 5, '/b': 2**40}
    p.remove()
    assert read_progress(tmp_path) is None
