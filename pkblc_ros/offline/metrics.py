"""Metrics of a recorded run, through the same :func:`pkblc_ros.core.metrics.tracking_metrics` as
the Monte Carlo study (one definition of every metric).

Alignment (the order of operations of docs/protocol.md, read back from the topics):

* the timed reference is the last ``reference/path`` message, a :class:`TimedPath` whose time is
  relative to the first pose's stamp (integer nanoseconds, as the controller builds it);
* one metric sample per control step: the stamps of the odometry the controller acted on (the
  ``odom_stamp`` of its ``~/tracking`` messages); without a tracking topic, every ``odom`` stamp;
* the pose of a sample is the ground truth at that stamp (``ground_truth/odom``; linear
  interpolation if the stamps differ), or the measured odometry when the bag has no ground truth
  (a real robot), which the result notes;
* the command of a sample is the ``cmd_vel`` message published for it: paired in order with the
  tracking messages (one each per step), by stamp for TwistStamped, else the latest command logged
  before the next odometry;
* ``dt`` is the median spacing of the sample stamps (the control period).
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from pkblc_ros import cdr, topics as default_topics
from pkblc_ros.core.arrays import FloatArray, wrap
from pkblc_ros.core.metrics import MetricParams, run_record, summarize, tracking_metrics
from pkblc_ros.core.trajectories import TimedPath, Trajectory
from pkblc_ros.errors import BagError, ConfigError, PkblcError
from pkblc_ros.offline.reader import Bag, open_bag

ODOMETRY = cdr.ODOMETRY.type
PATH = 'nav_msgs/msg/Path'
TWIST = cdr.TWIST.type
TWIST_STAMPED = cdr.TWIST_STAMPED.type
MULTI_ARRAY = 'std_msgs/msg/Float64MultiArray'
NS = cdr.NS_PER_S


@dataclasses.dataclass(frozen=True)
class BagTopics:
    """Topic names to look for (relative names match '/name' and a unique '/ns/name')."""

    odom: str = default_topics.ODOM
    truth: str = default_topics.GROUND_TRUTH
    reference: str = default_topics.REFERENCE_PATH
    cmd: str = default_topics.CMD_VEL
    tracking: str = default_topics.TRACKING


@dataclasses.dataclass
class BagRun:
    """The arrays of one recorded run, aligned per control step (K samples)."""

    name: str
    t: FloatArray                 # (K,) s, relative to the reference origin
    pose: FloatArray              # (K, 3) true (or measured) pose
    pose_source: str              # 'ground_truth' | 'odometry'
    cmd: FloatArray | None        # (K, 2) commanded [v, omega]
    saturated: FloatArray | None  # (K,) bool as float
    reference: TimedPath
    origin_ns: int
    tracking: dict[str, FloatArray]   # per-sample tracking fields (may be empty)
    run: dict[str, Any]
    notes: list[str]
    messages: int                 # messages read

    @property
    def dt(self) -> float:
        return float(np.median(np.diff(self.t))) if len(self.t) > 1 else float('nan')


class _Streams:
    """Every needed topic's raw messages and log times, read in one pass over the bag."""

    def __init__(self, bag: Bag, topics: Sequence[str | None]) -> None:
        wanted = sorted({t for t in topics if t is not None})
        self.data: dict[str, list[bytes]] = {t: [] for t in wanted}
        self.logs: dict[str, list[int]] = {t: [] for t in wanted}
        self.types = {t: bag.topics[t].msgtype for t in wanted}
        for topic, data, logs in bag.raw_by_topic(wanted):
            self.data[topic] = data
            self.logs[topic] = logs
        self.count = sum(len(v) for v in self.data.values())

    def get(self, topic: str | None) -> tuple[str, list[bytes], list[int]]:
        if topic is None:
            return '', [], []
        return self.types[topic], self.data[topic], self.logs[topic]


def _odometry(bag: Bag, msgtype: str, data: list[bytes], topic: str) -> dict[str, FloatArray]:
    if msgtype != ODOMETRY:
        raise BagError(f'{bag.source}: {topic} is a {msgtype}, expected {ODOMETRY}')
    try:
        return cdr.odometry(data)
    except ValueError:
        msgs = [bag.deserialize(d, msgtype) for d in data]
        sec = np.array([m.header.stamp.sec for m in msgs], dtype=np.int64)
        nsec = np.array([m.header.stamp.nanosec for m in msgs], dtype=np.int64)
        q = np.array([[m.pose.pose.orientation.x, m.pose.pose.orientation.y,
                       m.pose.pose.orientation.z, m.pose.pose.orientation.w] for m in msgs])
        q = q.reshape(-1, 4)
        return {'t': sec + nsec * 1e-9, 'stamp_ns': cdr.stamp_ns(sec, nsec),
                'x': np.array([m.pose.pose.position.x for m in msgs], dtype=np.float64),
                'y': np.array([m.pose.pose.position.y for m in msgs], dtype=np.float64),
                'theta': np.arctan2(2.0 * (q[:, 3] * q[:, 2] + q[:, 0] * q[:, 1]),
                                    1.0 - 2.0 * (q[:, 1] ** 2 + q[:, 2] ** 2))}


def _reference(bag: Bag, streams: _Streams, topic: str) -> tuple[TimedPath, int]:
    msgtype, data, _ = streams.get(topic)
    if not data:
        raise BagError(f'{bag.source}: no message on the reference topic {topic}')
    if msgtype != PATH:
        raise BagError(f'{bag.source}: {topic} is a {msgtype}, expected {PATH}')
    try:
        fields = cdr.path(data[-1])
        ns, x, y = fields.pose_stamp_ns, fields.x, fields.y
    except ValueError:
        msg = bag.deserialize(data[-1], msgtype)
        ns = np.array([int(p.header.stamp.sec) * NS + int(p.header.stamp.nanosec)
                       for p in msg.poses], dtype=np.int64)
        x = np.array([p.pose.position.x for p in msg.poses], dtype=np.float64)
        y = np.array([p.pose.position.y for p in msg.poses], dtype=np.float64)
    if len(ns) < 2:
        raise BagError(f'{bag.source}: the reference path has {len(ns)} poses (needs 2)')
    origin = int(ns[0])
    t = (ns - origin).astype(np.float64) * 1e-9
    try:
        return TimedPath(t, x, y), origin
    except PkblcError as err:
        raise BagError(f'{bag.source}: the reference path is not a timed path: {err}') from err


def _tracking(bag: Bag, streams: _Streams,
              topic: str | None) -> tuple[dict[str, FloatArray], list[int]]:
    msgtype, data, logs = streams.get(topic)
    if not data:
        return {}, []
    if msgtype != MULTI_ARRAY:
        raise BagError(f'{bag.source}: {topic} is a {msgtype}, expected {MULTI_ARRAY}')
    first = bag.deserialize(data[0], msgtype)
    if not first.layout.dim:
        raise BagError(f'{bag.source}: tracking messages on {topic} carry no layout labels')
    names = first.layout.dim[0].label.split(',')
    n = len(names)
    try:
        values = cdr.float64_multi_array(data, n)
    except ValueError:
        rows = [bag.deserialize(d, msgtype).data for d in data]
        if any(len(r) != n for r in rows):
            raise BagError(f'{bag.source}: tracking messages of different lengths') from None
        values = np.array(rows, dtype=np.float64).reshape(len(rows), n)
    return {name: values[:, i] for i, name in enumerate(names)}, logs


def _commands(bag: Bag, streams: _Streams,
              topic: str | None) -> tuple[str, dict[str, FloatArray], list[int]]:
    msgtype, data, logs = streams.get(topic)
    if not data:
        return msgtype, {}, []
    try:
        if msgtype == TWIST:
            return msgtype, cdr.twist(data), logs
        if msgtype == TWIST_STAMPED:
            return msgtype, cdr.twist_stamped(data), logs
    except ValueError:
        pass
    if msgtype not in (TWIST, TWIST_STAMPED):
        raise BagError(f'{bag.source}: {topic} is a {msgtype}, expected {TWIST} or '
                       f'{TWIST_STAMPED}')
    msgs = [bag.deserialize(d, msgtype) for d in data]
    tw = [m.twist if msgtype == TWIST_STAMPED else m for m in msgs]
    out = {'v': np.array([m.linear.x for m in tw]), 'omega': np.array([m.angular.z for m in tw])}
    if msgtype == TWIST_STAMPED:
        sec = np.array([m.header.stamp.sec for m in msgs], dtype=np.int64)
        nsec = np.array([m.header.stamp.nanosec for m in msgs], dtype=np.int64)
        out['stamp_ns'] = cdr.stamp_ns(sec, nsec)
    return msgtype, out, logs


def _interp_pose(src: dict[str, FloatArray], stamps: np.ndarray) -> tuple[FloatArray, np.ndarray]:
    """Pose at integer-ns stamps: exact matches, else linear interpolation inside the span."""
    order = np.argsort(src['stamp_ns'], kind='stable')
    s_ns = src['stamp_ns'][order]
    x, y, th = src['x'][order], src['y'][order], np.unwrap(src['theta'][order])
    idx = np.searchsorted(s_ns, stamps)
    exact = (idx < len(s_ns)) & (s_ns[np.minimum(idx, len(s_ns) - 1)] == stamps)
    inside = (stamps >= s_ns[0]) & (stamps <= s_ns[-1])
    out = np.empty((len(stamps), 3))
    ts = (s_ns - s_ns[0]).astype(np.float64)
    tq = (stamps - s_ns[0]).astype(np.float64)
    out[:, 0] = np.interp(tq, ts, x)
    out[:, 1] = np.interp(tq, ts, y)
    out[:, 2] = np.interp(tq, ts, th)
    j = np.minimum(idx, len(s_ns) - 1)[exact]
    out[exact, 0], out[exact, 1], out[exact, 2] = x[j], y[j], th[j]
    return out, inside | exact


def load_run(path: str | Path, topics: BagTopics | None = None) -> BagRun:
    """Read and align one bag (see the module docstring)."""
    tp = topics or BagTopics()
    with open_bag(path) as bag:
        odom_t = bag.find_topic(tp.odom)
        truth_t = bag.find_topic(tp.truth)
        ref_t = bag.find_topic(tp.reference)
        if ref_t is None:
            raise BagError(f'{bag.source}: no reference topic {tp.reference!r} in the bag '
                           f'(topics: {", ".join(sorted(bag.topics)) or "none"})')
        if odom_t is None and truth_t is None:
            raise BagError(f'{bag.source}: neither {tp.odom!r} nor {tp.truth!r} is in the bag '
                           f'(topics: {", ".join(sorted(bag.topics)) or "none"})')
        notes: list[str] = []
        track_t, cmd_t = bag.find_topic(tp.tracking), bag.find_topic(tp.cmd)
        streams = _Streams(bag, [odom_t, truth_t, ref_t, track_t, cmd_t])
        reference, origin = _reference(bag, streams, ref_t)
        odom_type, odom_raw, odom_logs = streams.get(odom_t)
        odom = _odometry(bag, odom_type, odom_raw, str(odom_t)) if odom_raw else None
        truth_type, truth_raw, _ = streams.get(truth_t)
        truth = _odometry(bag, truth_type, truth_raw, str(truth_t)) if truth_raw else None
        tracking, track_logs = _tracking(bag, streams, track_t)
        _, cmds, cmd_logs = _commands(bag, streams, cmd_t)
        run_desc = bag.run
        n_read = streams.count
        name = bag.name

    if truth is None and odom is None:
        raise BagError(f'{path}: no odometry messages in the bag')
    # samples: the odometry the controller acted on
    if tracking and 'odom_stamp' in tracking:
        has_odom = np.isfinite(tracking['odom_stamp'])   # zero commands without odometry: NaN
        stamps = np.round(np.where(has_odom, tracking['odom_stamp'], 0.0) * 1e9).astype(np.int64)
        if odom is not None:   # snap to the exact integer stamps of the odometry messages
            o = np.sort(odom['stamp_ns'])
            j = np.clip(np.searchsorted(o, stamps), 1, len(o) - 1) if len(o) > 1 else \
                np.zeros(len(stamps), dtype=np.int64)
            if len(o) > 1:
                j = np.where(np.abs(o[j - 1] - stamps) <= np.abs(o[j] - stamps), j - 1, j)
            near = np.abs(o[j] - stamps) <= 1000
            stamps = np.where(near, o[j], stamps)
    else:
        src = odom if odom is not None else truth
        assert src is not None
        stamps = np.asarray(src['stamp_ns'], dtype=np.int64)
        has_odom = np.ones(len(stamps), dtype=bool)
        notes.append('no tracking topic: one sample per odometry message')
    if truth is not None:
        pose, ok = _interp_pose(truth, stamps)
        source = 'ground_truth'
    else:
        assert odom is not None
        pose, ok = _interp_pose(odom, stamps)
        source = 'odometry'
        notes.append('no ground truth in the bag: metrics use the measured odometry')
    if not ok[has_odom].all():
        notes.append(f'{int((~ok & has_odom).sum())} samples outside the pose stream were '
                     'dropped')
    if not has_odom.all():
        notes.append(f'{int((~has_odom).sum())} zero commands sent before any odometry were '
                     'skipped')
    t_all = (stamps - origin).astype(np.float64) * 1e-9
    inside = (t_all >= reference.t_start - 1e-9) & (t_all <= reference.t_end + 1e-9)
    if not inside[has_odom].all():
        notes.append(f'{int((~inside & has_odom).sum())} samples outside the reference\'s time '
                     'span were left out')
    keep = ok & has_odom & inside
    rows = np.flatnonzero(keep)
    _, first = np.unique(stamps[rows], return_index=True)
    if len(first) < len(rows):   # real time: timer steps repeat the latest odometry
        notes.append(f'{len(rows) - len(first)} control steps on an odometry already used were '
                     'merged (one sample per odometry; its first command)')
        keep = np.zeros_like(keep)
        keep[rows[np.sort(first)]] = True
    # commands
    cmd = None
    if cmds:
        v, w = cmds['v'], cmds['omega']
        n_track = len(next(iter(tracking.values()))) if tracking else 0
        by_stamp = None
        if 'stamp_ns' in cmds and np.any(cmds['stamp_ns']):
            # TwistStamped: the controller stamps each command with its odometry's stamp
            first_of: dict[int, int] = {}   # a stamp's first command, as the merge keeps
            for i, s_ in enumerate(cmds['stamp_ns']):
                first_of.setdefault(int(s_), i)
            idx = np.array([first_of.get(int(s_), -1) for s_ in stamps], dtype=np.int64)
            if np.all(idx >= 0):
                by_stamp = idx
        if by_stamp is not None:
            cmd = np.stack((v, w), axis=1)[by_stamp]
            if len(v) != len(stamps):
                notes.append(f'{len(v)} commands for {len(stamps)} control steps: matched by '
                             'their stamps')
        elif tracking and len(v) == n_track:
            cmd = np.stack((v, w), axis=1)
        elif tracking:
            # the controller publishes a step's command, then its tracking message: the command
            # of a step is the last one logged before its tracking message
            c_logs = np.asarray(cmd_logs, dtype=np.int64)
            t_logs = np.asarray(track_logs, dtype=np.int64)
            k = np.maximum(np.searchsorted(c_logs, t_logs, side='right') - 1, 0)
            cmd = np.stack((v, w), axis=1)[k]
            notes.append(f'{len(v)} commands for {n_track} control steps: matched by log time')
        elif 'stamp_ns' in cmds and np.any(cmds['stamp_ns']):
            k = np.searchsorted(cmds['stamp_ns'], stamps, side='right') - 1
            valid = k >= 0
            cmd = np.zeros((len(stamps), 2))
            cmd[valid] = np.stack((v, w), axis=1)[k[valid]]
            notes.append('commands matched by TwistStamped stamp')
        elif odom is not None:
            # the command computed from odometry i is the last one logged before odometry i+1
            o_logs = np.asarray(odom_logs, dtype=np.int64)
            nxt = np.append(o_logs[1:], np.iinfo(np.int64).max)
            odom_index = {int(s): i for i, s in enumerate(odom['stamp_ns'])}
            ii = np.array([odom_index.get(int(s), -1) for s in stamps])
            k = np.searchsorted(np.asarray(cmd_logs, dtype=np.int64),
                                nxt[np.maximum(ii, 0)], side='left') - 1
            cmd = np.zeros((len(stamps), 2))
            valid = (k >= 0) & (ii >= 0)
            cmd[valid] = np.stack((v, w), axis=1)[k[valid]]
            notes.append('commands matched to odometry by log time')
    elif tracking and 'v' in tracking and 'omega' in tracking:
        cmd = np.stack((tracking['v'], tracking['omega']), axis=1)
        notes.append('no cmd_vel messages: commands taken from the tracking topic')
    else:
        notes.append('no commands in the bag: energy and omega_tv are not available')
    saturated = tracking['saturated'] if tracking and 'saturated' in tracking else None
    t = t_all
    trk = {k2: v2[keep] for k2, v2 in tracking.items()} if tracking else {}
    if len(trk) and len(next(iter(trk.values()))) != int(keep.sum()):
        trk = {}
    return BagRun(name=name, t=t[keep], pose=pose[keep], pose_source=source,
                  cmd=cmd[keep] if cmd is not None else None,
                  saturated=saturated[keep] if saturated is not None else None,
                  reference=reference, origin_ns=origin, tracking=trk, run=run_desc,
                  notes=notes, messages=n_read)


def sampled_metrics(t: FloatArray, dt: float, pose: FloatArray, cmd: FloatArray | None,
                    saturated: npt.NDArray[np.bool_] | None, reference: Trajectory,
                    params: MetricParams | None = None) -> dict[str, FloatArray]:
    """Every metric (core definitions) of one run recorded outside the core simulator: the true
    poses ``(K, 3)`` sampled at reference times ``t (K,)`` (the stamps relative to the
    reference's origin), the commands ``(K, 2)`` and saturation flags of those steps (None:
    unknown). The one alignment of the bag tools and the bring-up."""
    ref = reference.sample(t)
    err = np.hypot(np.asarray(ref.x) - pose[:, 0], np.asarray(ref.y) - pose[:, 1])
    heading = wrap(np.asarray(ref.theta) - pose[:, 2])
    cmd = cmd if cmd is not None else np.full((len(t), 2), np.nan)
    return tracking_metrics(
        t=t, dt=dt, error=err[None, :], heading_error=heading[None, :], cmd=cmd[None],
        saturated=None if saturated is None else saturated[None, :],
        cross_track=reference.geometry.distance(pose[None, :, :2]), params=params)


def run_metrics(run: BagRun, params: MetricParams | None = None) -> dict[str, Any]:
    """Every metric of :data:`METRIC_NAMES` for one bag (JSON-ready), via core.metrics."""
    if len(run.t) < 2:
        raise BagError(f'{run.name}: fewer than 2 samples to compute metrics from')
    if not run.dt > 0.0:
        raise BagError(f'{run.name}: the odometry stamps do not advance (dt = {run.dt:g} s)')
    saturated = None if run.saturated is None else run.saturated > 0.5
    return run_record(sampled_metrics(run.t, run.dt, run.pose, run.cmd, saturated,
                                      run.reference, params), 0)


def bag_metrics(paths: Sequence[str | Path], topics: BagTopics | None = None,
                params: MetricParams | None = None) -> list[dict[str, Any]]:
    """One record per bag: name, path, samples, dt, pose source, notes, run description,
    metrics."""
    out = []
    for p in paths:
        run = load_run(p, topics)
        rec = run_metrics(run, params)
        out.append({'bag': run.name, 'path': str(p), 'samples': int(len(run.t)),
                    'dt': run.dt, 'pose_source': run.pose_source, 'notes': run.notes,
                    'law': run.run.get('law', ''), 'trajectory': run.run.get('trajectory', ''),
                    'scenario': run.run.get('scenario', ''), 'seed': run.run.get('seed'),
                    'trial': run.run.get('trial'), 'metrics': rec, 'messages': run.messages})
    return out


TABLE_COLUMNS = ('Controller', 'RMSE mean', 'RMSE std', 'MAE mean', 'In tol. mean (%)',
                 'Acceptance rate (%)', 'runs')


def table_rows(records: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Table-1 rows (one per law, bag order) from :func:`bag_metrics` records."""
    groups: dict[str, list[Mapping[str, Any]]] = {}
    for r in records:
        groups.setdefault(r['law'] or '(unknown law)', []).append(r['metrics'])
    return [{'law': law, **summarize(runs)} for law, runs in groups.items()]


def format_table(records: Sequence[Mapping[str, Any]]) -> str:
    """The paper's Table-1 layout as Markdown."""
    lines = ['| ' + ' | '.join(TABLE_COLUMNS) + ' |',
             '| ' + ' | '.join('---' for _ in TABLE_COLUMNS) + ' |']
    for row in table_rows(records):
        lines.append(f"| {row['law']} | {row['rmse_mean']:.4f} | {row['rmse_std']:.4f} | "
                     f"{row['mae_mean']:.4f} | {row['in_tolerance_mean']:.2f} | "
                     f"{row['acceptance_pct']:.2f} | {row['runs']} |")
    return '\n'.join(lines)


def format_runs(records: Sequence[Mapping[str, Any]]) -> str:
    """Per-bag lines: the metrics that matter most, and the notes."""
    out = []
    for r in records:
        m = r['metrics']

        def f(key: str, fmt: str) -> str:
            v = m[key]
            return 'n/a' if v is None or (isinstance(v, float) and math.isnan(v)) else fmt % v
        out.append(f"{r['bag']}: {r['samples']} samples, dt {r['dt']:.4g} s, "
                   f"pose from {r['pose_source']}; RMSE {f('rmse', '%.6f')} m, "
                   f"MAE {f('mae', '%.6f')} m, max {f('max_error', '%.4f')} m, "
                   f"in tol. {f('in_tolerance_pct', '%.2f')} %, E_u {f('energy', '%.4f')}, "
                   f"accepted {m['accepted']}")
        out.extend(f'  note: {n}' for n in r['notes'])
    return '\n'.join(out)


def check_topics(topics: BagTopics) -> None:
    for f in dataclasses.fields(topics):
        if not getattr(topics, f.name):
            raise ConfigError(f'--{f.name}-topic must not be empty')
