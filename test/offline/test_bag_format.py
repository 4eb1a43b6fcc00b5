"""The bag layout is rosbag2's, and independent readers open it (rosbags, mcap, rerun)."""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader

from pkblc_ros.errors import BagError
from pkblc_ros.offline.reader import open_bag
from pkblc_ros.offline.synthetic import Serializer
from pkblc_ros.offline.writer import (BagWriter, qos_profile, RUN_METADATA, STATS_METADATA,
                                      type_info, WriterParams)

RERUN = Path(os.environ.get('VIRTUAL_ENV', '') or Path(__file__).parents[2] / '.venv-3.11') \
    / 'bin' / 'rerun'


def _odom_bag(path: Path, n: int, params: WriterParams | None = None, *,
              step_ns: int = 1_000_000, stats: dict | None = None) -> BagWriter:
    ser = Serializer()
    bag = BagWriter(path, params, run_description={'law': 'pkblc', 'seed': 5})
    h = bag.add_topic('/odom', 'nav_msgs/msg/Odometry', [qos_profile(depth=10)])
    p = bag.add_topic('/reference/path', 'nav_msgs/msg/Path',
                      [qos_profile(depth=1, durability='transient_local')])
    from pkblc_ros.core.trajectories import make_trajectory
    bag.write(p, 10, ser.path(make_trajectory('line', {'duration': 1.0}), 0, 0.1), sequence=1)
    for k in range(n):
        bag.write(h, 1000 + k * step_ns, ser.odometry(k * 20_000_000, (0.01 * k, 0.0, 0.0)),
                  sequence=k + 1)
    bag.close(stats)
    return bag


def test_bag_directory_has_rosbag2_v9_metadata(tmp_path: Path) -> None:
    bag = _odom_bag(tmp_path / 'b', 50, stats={'/odom': {'received': 50, 'lost': 0}})
    assert [f.name for f in bag.files] == ['b_0.mcap']
    info = yaml.safe_load((tmp_path / 'b' / 'metadata.yaml').read_text())[
        'rosbag2_bagfile_information']
    assert info['version'] == 9 and info['storage_identifier'] == 'mcap'
    assert info['relative_file_paths'] == ['b_0.mcap'] and info['message_count'] == 51
    topics = {t['topic_metadata']['name']: t for t in info['topics_with_message_count']}
    odom = topics['/odom']
    assert odom['message_count'] == 50
    assert odom['topic_metadata']['serialization_format'] == 'cdr'
    assert odom['topic_metadata']['type_description_hash'] == type_info(
        'nav_msgs/msg/Odometry').rihs01
    qos = topics['/reference/path']['topic_metadata']['offered_qos_profiles'][0]
    assert qos['durability'] == 'transient_local' and qos['reliability'] == 'reliable'
    assert json.loads(info['custom_data'][RUN_METADATA]) == {'law': 'pkblc', 'seed': 5}


def test_mcap_reader_sees_ros2_profile_schemas_and_our_records(tmp_path: Path) -> None:
    _odom_bag(tmp_path / 'b', 20, stats={'/odom': {'received': 20, 'lost': 0}})
    with (tmp_path / 'b' / 'b_0.mcap').open('rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
        assert summary is not None
        schemas = {s.name: s for s in summary.schemas.values()}
        odom = schemas['nav_msgs/msg/Odometry']
        assert odom.encoding == 'ros2msg'
        assert odom.data.decode().startswith('std_msgs/Header header\n')
        assert '\nMSG: geometry_msgs/PoseWithCovariance\n' in odom.data.decode()
        for ch in summary.channels.values():
            assert ch.message_encoding == 'cdr'
            assert yaml.safe_load(ch.metadata['offered_qos_profiles'])[0]['history'] == 'keep_last'
            assert ch.metadata['topic_type_hash'].startswith('RIHS01_')
        xs = [m.pose.pose.position.x for _, ch, _, m in reader.iter_decoded_messages(
            topics=['/odom'])]
        assert xs == pytest.approx([0.01 * k for k in range(20)])
        records = {m.name: m.metadata for m in reader.iter_metadata()}
    assert json.loads(records[RUN_METADATA]['json']) == {'law': 'pkblc', 'seed': 5}
    assert json.loads(records[STATS_METADATA]['/odom']) == {'received': 20, 'lost': 0}
    assert 'serialized_metadata' in records['rosbag2']


def test_rosbags_anyreader_decodes_every_message(tmp_path: Path) -> None:
    _odom_bag(tmp_path / 'b', 30)
    with AnyReader([tmp_path / 'b']) as reader:
        conns = [c for c in reader.connections if c.topic == '/odom']
        assert conns[0].msgcount == 30 and conns[0].msgtype == 'nav_msgs/msg/Odometry'
        assert conns[0].ext.offered_qos_profiles[0].depth == 10
        stamps = [reader.deserialize(raw, c.msgtype).header.stamp.nanosec
                  for c, _, raw in reader.messages(connections=conns)]
    assert stamps == [(k * 20_000_000) % 1_000_000_000 for k in range(30)]


@pytest.mark.skipif(not RERUN.exists(), reason='rerun CLI not installed')
def test_rerun_cli_reads_and_converts_the_bag(tmp_path: Path) -> None:
    """rerun's MCAP importer (Rust, independent of both Python readers)."""
    _odom_bag(tmp_path / 'b', 40)
    env = {**os.environ, 'HOME': str(tmp_path), 'XDG_CONFIG_HOME': str(tmp_path / 'cfg'),
           'XDG_DATA_HOME': str(tmp_path / 'data'), 'RERUN_ANALYTICS': 'false'}
    f = str(tmp_path / 'b' / 'b_0.mcap')
    info = subprocess.run([str(RERUN), 'mcap', 'info', f], capture_output=True, text=True,
                          env=env, timeout=60, check=True).stdout
    assert re.search(r'Profile\s+ros2\n', info)
    assert re.search(r'/odom\s+40\s.*nav_msgs/msg/Odometry\s+ros2msg / cdr', info)
    assert re.search(r'/reference/path\s+1\s.*nav_msgs/msg/Path\s+ros2msg / cdr', info)
    check = subprocess.run([str(RERUN), 'mcap', 'check', f], capture_output=True, text=True,
                           env=env, timeout=60)
    assert check.returncode == 0, check.stderr
    out = tmp_path / 'b.rrd'
    conv = subprocess.run([str(RERUN), 'mcap', 'convert', '-d', 'ros2msg', f, '-o', str(out)],
                          capture_output=True, text=True, env=env, timeout=60)
    assert conv.returncode == 0, conv.stderr
    assert out.stat().st_size > 0


@pytest.mark.parametrize(('compression', 'split_mb'), [('zstd', 0.004), ('lz4', 0.004),
                                                       ('none', 0.1)])
def test_compression_and_size_split_keep_every_message(tmp_path: Path, compression: str,
                                                       split_mb: float) -> None:
    params = WriterParams(compression=compression, chunk_size=2048, split_size_mb=split_mb)
    bag = _odom_bag(tmp_path / 'b', 400, params)
    assert len(bag.files) >= 2
    assert [f.name for f in bag.files] == [f'b_{i}.mcap' for i in range(len(bag.files))]
    codecs = set()
    for f in bag.files:
        with f.open('rb') as fh:
            summary = make_reader(fh).get_summary()
            codecs |= {c.compression for c in summary.chunk_indexes}
    assert codecs == {'' if compression == 'none' else compression}
    with open_bag(tmp_path / 'b') as b:
        assert b.topics['/odom'].count == 400
        assert b.run == {'law': 'pkblc', 'seed': 5}


def test_duration_split(tmp_path: Path) -> None:
    bag = _odom_bag(tmp_path / 'b', 100, WriterParams(split_duration_s=0.025),
                    step_ns=1_000_000)
    assert len(bag.files) == 4   # 100 ms of log time, a new file every 25 ms
    with open_bag(tmp_path / 'b') as b:
        assert b.topics['/odom'].count == 100


def test_writer_refuses_to_overwrite_and_unknown_types(tmp_path: Path) -> None:
    (tmp_path / 'b').mkdir()
    with pytest.raises(BagError, match='exists already'):
        BagWriter(tmp_path / 'b')
    bag = BagWriter(tmp_path / 'c')
    with pytest.raises(Exception, match='unknown message type'):
        bag.add_topic('/x', 'nope_msgs/msg/Nothing')
    bag.close()


def test_bare_mcap_file_opens_without_metadata_yaml(tmp_path: Path) -> None:
    _odom_bag(tmp_path / 'b', 10)
    shutil.copy(tmp_path / 'b' / 'b_0.mcap', tmp_path / 'alone.mcap')
    with open_bag(tmp_path / 'alone.mcap') as b:
        assert b.topics['/odom'].count == 10
        assert b.run['law'] == 'pkblc'
