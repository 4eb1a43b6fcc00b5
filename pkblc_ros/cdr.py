"""The CDR wire format of the messages on the hot path, read and written without rclpy.

ROS 2 messages travel as plain little-endian CDR (XCDR1, as rmw_fastrtps writes it and rosbag2
stores it): a 4-byte encapsulation header (``00 01`` + options), then the fields in order, each
aligned to its own size relative to the end of that header; a string is a uint32 length
(including the trailing NUL) and its bytes, a sequence a uint32 count and its elements.

One layout table (:data:`ODOMETRY`, :data:`TWIST`, :data:`TWIST_STAMPED`, :data:`CLOCK`) says
where each field the nodes and the bag tools use lives; two views read it:

* scalar, one message with ``struct`` (the nodes' subscriptions: :func:`odometry_from_cdr`,
  :func:`twist_from_cdr`), None when the bytes are not that layout (deserialize the message then);
* vectorised, every message of a topic at once with numpy (the bag metrics: :func:`columns`,
  :func:`odometry`, :func:`twist`, :func:`twist_stamped`), ValueError when a message is not.

Messages whose layout is not a fixed prefix and a block of doubles have their own readers:
:func:`float64_multi_array` (vectorised over messages) and :func:`path` (a nav_msgs/Path,
vectorised over poses). :class:`Template` patches float64 fields and stamps into a serialized
message in place (``pkblc_ros.ros.raw`` builds it from an rclpy message). Tests check every
reader against rosbags' and rclpy's deserialisers.
"""
from __future__ import annotations

import dataclasses
import struct
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.errors import PkblcError

CDR_LE = b'\x00\x01'
"""The encapsulation of plain little-endian CDR (XCDR1)."""
ENCAPSULATION = 4
"""Bytes of the encapsulation header; field offsets are aligned relative to its end."""
NS_PER_S = 1_000_000_000
CDR_TIME = struct.Struct('<iI')
"""builtin_interfaces/Time in CDR: int32 sec, uint32 nanosec."""
_UINT = struct.Struct('<I')
_DOUBLE = struct.Struct('<d')

IntArray = npt.NDArray[np.int64]
ByteArray = npt.NDArray[np.uint8]


@dataclasses.dataclass(frozen=True)
class Layout:
    """A message whose body is a prefix of stamps and strings, then a block of float64.

    ``prefix``: ``'time'`` (builtin_interfaces/Time, 4-aligned) and ``'string'`` items in order
    (a std_msgs/Header is ``('time', 'string')``); ``doubles``: the length of the 8-aligned
    float64 block after it; ``fields``: name -> index in that block.
    """

    type: str
    prefix: tuple[str, ...]
    doubles: int
    fields: Mapping[str, int]


_POSE = {'x': 0, 'y': 1, 'z': 2, 'qx': 3, 'qy': 4, 'qz': 5, 'qw': 6}
_TWIST = {'v': 0, 'omega': 5}   # linear.x, angular.z
ODOMETRY = Layout('nav_msgs/msg/Odometry', ('time', 'string', 'string'), 7 + 36 + 6 + 36,
                  {**_POSE, **{k: 43 + i for k, i in _TWIST.items()}})
"""header, child_frame_id, pose (pose 7, covariance 36), twist (twist 6, covariance 36)."""
TWIST = Layout('geometry_msgs/msg/Twist', (), 6, _TWIST)
TWIST_STAMPED = Layout('geometry_msgs/msg/TwistStamped', ('time', 'string'), 6, _TWIST)
CLOCK = Layout('rosgraph_msgs/msg/Clock', ('time',), 0, {})
LAYOUTS = {lay.type: lay for lay in (ODOMETRY, TWIST, TWIST_STAMPED, CLOCK)}


def _align(off: int, n: int) -> int:
    return (off + n - 1) & -n


# --- scalar view ------------------------------------------------------------------------------

def scan(layout: Layout, raw: bytes) -> tuple[int | None, bytes | None, int] | None:
    """Walk ``layout``'s prefix in one serialized message: (stamp ns of its first Time or None,
    bytes of its first string without the NUL or None, offset of the float64 block in ``raw``).

    None when ``raw`` is not little-endian CDR of this layout (too short, a negative stamp).
    """
    end = len(raw) - ENCAPSULATION
    if end < 0 or raw[:2] != CDR_LE:
        return None
    pos = 0
    stamp: int | None = None
    text: bytes | None = None
    for kind in layout.prefix:
        pos = _align(pos, 4)
        if kind == 'time':
            if pos + 8 > end:
                return None
            sec, nsec = CDR_TIME.unpack_from(raw, ENCAPSULATION + pos)
            if sec < 0:
                return None
            if stamp is None:
                stamp = sec * NS_PER_S + nsec
            pos += 8
        else:
            if pos + 4 > end:
                return None
            n = _UINT.unpack_from(raw, ENCAPSULATION + pos)[0]
            pos += 4
            if pos + n > end:
                return None
            if text is None:
                text = raw[ENCAPSULATION + pos:ENCAPSULATION + pos + max(n - 1, 0)]
            pos += n
    if layout.doubles:
        pos = _align(pos, 8)
        if pos + 8 * layout.doubles > end:
            return None
    return stamp, text, ENCAPSULATION + pos


_POSE7 = struct.Struct('<7d')
_TWIST6 = struct.Struct('<6d')


def odometry_from_cdr(raw: bytes) -> tuple[int, str, tuple[float, ...]] | None:
    """Stamp (ns), frame_id and pose ``(x, y, z, qx, qy, qz, qw)`` of a serialized Odometry.

    Reads only what the controller needs, which saves rclpy's conversion of the whole message
    (two covariance arrays, a dozen nested objects). None for another encoding or a buffer too
    short; deserialize the message then.
    """
    head = scan(ODOMETRY, raw)
    if head is None:
        return None
    stamp, frame, at = head
    assert stamp is not None and frame is not None
    try:
        frame_id = frame.decode('utf-8')
    except UnicodeDecodeError:
        return None
    return stamp, frame_id, _POSE7.unpack_from(raw, at)


def twist_from_cdr(raw: bytes, stamped: bool) -> tuple[float, float, int | None] | None:
    """``(linear.x, angular.z, stamp ns or None)`` of a serialized Twist or TwistStamped
    (``stamped``). None for another encoding or a buffer too short; deserialize it then."""
    head = scan(TWIST_STAMPED if stamped else TWIST, raw)
    if head is None:
        return None
    t = _TWIST6.unpack_from(raw, head[2])
    return t[0], t[5], head[0]


# --- vectorised view --------------------------------------------------------------------------

def _pack(msgs: Sequence[bytes]) -> tuple[ByteArray, IntArray, IntArray]:
    sizes = np.fromiter((len(m) for m in msgs), dtype=np.int64, count=len(msgs))
    starts = np.zeros(len(msgs), dtype=np.int64)
    np.cumsum(sizes[:-1], out=starts[1:])
    buf = np.frombuffer(b''.join(msgs) + bytes(8), dtype=np.uint8)
    if len(msgs) and (np.any(buf[starts] != CDR_LE[0]) or np.any(buf[starts + 1] != CDR_LE[1])):
        raise ValueError('not little-endian CDR')
    return buf, starts, sizes


def _gather(buf: ByteArray, offsets: IntArray, dtype: str, width: int) -> npt.NDArray[Any]:
    idx = offsets[:, None] + np.arange(width, dtype=np.int64)[None, :]
    return np.ascontiguousarray(buf[idx]).view(dtype)[:, 0]


def _align_all(off: IntArray, n: int) -> IntArray:
    return (off + (n - 1)) // n * n


def _check(ends: IntArray, sizes: IntArray) -> None:
    if np.any(ends > sizes):
        raise ValueError('message shorter than its layout')


def stamp_ns(sec: npt.ArrayLike, nanosec: npt.ArrayLike) -> IntArray:
    """Integer nanoseconds of builtin_interfaces/Time fields."""
    return np.asarray(sec, dtype=np.int64) * NS_PER_S + np.asarray(nanosec, dtype=np.int64)


def columns(layout: Layout, msgs: Sequence[bytes],
            names: Sequence[str] | None = None) -> dict[str, npt.NDArray[Any]]:
    """The fields ``names`` (default: all of ``layout.fields``) of every message, and ``t``
    (stamp, s) and ``stamp_ns`` of the first Time of the prefix if it has one.

    Raises
    ------
    ValueError
        A message that is not little-endian CDR or is shorter than the layout.
    """
    buf, starts, sizes = _pack(msgs)
    base = starts + ENCAPSULATION
    pos = np.zeros_like(starts)
    out: dict[str, npt.NDArray[Any]] = {}
    for kind in layout.prefix:
        pos = _align_all(pos, 4)
        if kind == 'time':
            _check(ENCAPSULATION + pos + 8, sizes)
            if 't' not in out:
                sec = _gather(buf, base + pos, '<i4', 4).astype(np.int64)
                nsec = _gather(buf, base + pos + 4, '<u4', 4).astype(np.int64)
                out['t'] = sec.astype(np.float64) + nsec.astype(np.float64) * 1e-9
                out['stamp_ns'] = stamp_ns(sec, nsec)
            pos = pos + 8
        else:
            _check(ENCAPSULATION + pos + 4, sizes)
            pos = pos + 4 + _gather(buf, base + pos, '<u4', 4).astype(np.int64)
    if layout.doubles:
        pos = _align_all(pos, 8)
    _check(ENCAPSULATION + pos + 8 * layout.doubles, sizes)
    for name in layout.fields if names is None else names:
        out[name] = _gather(buf, base + pos + 8 * layout.fields[name], '<f8', 8)
    return out


def odometry(msgs: Sequence[bytes]) -> dict[str, FloatArray]:
    """nav_msgs/Odometry: ``t`` (stamp, s), ``stamp_ns``, ``x, y, qz, qw``, ``theta`` (yaw),
    ``v``, ``omega`` (twist.linear.x, twist.angular.z)."""
    c = columns(ODOMETRY, msgs, ('x', 'y', 'qx', 'qy', 'qz', 'qw', 'v', 'omega'))
    qx, qy, qz, qw = c.pop('qx'), c.pop('qy'), c['qz'], c['qw']
    c['theta'] = np.arctan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
    return c


def twist(msgs: Sequence[bytes]) -> dict[str, FloatArray]:
    """geometry_msgs/Twist: ``v`` (linear.x), ``omega`` (angular.z)."""
    return columns(TWIST, msgs)


def twist_stamped(msgs: Sequence[bytes]) -> dict[str, FloatArray]:
    """geometry_msgs/TwistStamped: ``t``, ``stamp_ns``, ``v``, ``omega``."""
    return columns(TWIST_STAMPED, msgs)


def float64_multi_array(msgs: Sequence[bytes], n: int) -> FloatArray:
    """std_msgs/Float64MultiArray whose ``data`` has ``n`` values in every message: (K, n).

    ``data`` is the last field, so its values are the last 8 n bytes of each message; the
    sequence length just before them (after alignment) must read ``n``.
    """
    buf, starts, sizes = _pack(msgs)
    if n == 0:
        return np.empty((len(msgs), 0))
    ends = starts + sizes
    first = ends - 8 * n
    # the uint32 length sits 4..8 bytes before the (8-aligned) data, or 8..12 with padding
    rel = first - (starts + ENCAPSULATION)
    if np.any(rel % 8 != 0) or np.any(rel < 8):
        raise ValueError('unexpected Float64MultiArray layout')
    len_a = _gather(buf, first - 4, '<u4', 4)
    len_b = _gather(buf, first - 8, '<u4', 4)
    if not np.all((len_a == n) | (len_b == n)):
        raise ValueError('Float64MultiArray data length differs')
    idx = first[:, None] + np.arange(8 * n, dtype=np.int64)[None, :]
    return np.ascontiguousarray(buf[idx]).view('<f8').reshape(len(msgs), n)


@dataclasses.dataclass(frozen=True)
class PathArrays:
    """A nav_msgs/Path as arrays: the header, then per pose its stamp, position, orientation.

    ``pose_frame_ids``: the distinct frame ids of the poses, in order of first appearance.
    """

    stamp_ns: int
    frame_id: str
    pose_stamp_ns: IntArray
    pose_frame_ids: tuple[str, ...]
    position: FloatArray
    """(N, 3): x, y, z."""
    orientation: FloatArray
    """(N, 4): qx, qy, qz, qw."""

    @property
    def x(self) -> FloatArray:
        return self.position[:, 0]

    @property
    def y(self) -> FloatArray:
        return self.position[:, 1]

    @property
    def yaw(self) -> FloatArray:
        """Rotation about z of each pose's quaternion, in [-pi, pi], whatever its scale."""
        qx, qy, qz, qw = self.orientation.T
        return np.arctan2(2.0 * (qw * qz + qx * qy), qw * qw + qx * qx - qy * qy - qz * qz)


_POSE_BYTES = 56   # geometry_msgs/Pose: 7 float64


def _pose_offsets(body: ByteArray, first: int, n: int) -> IntArray:
    """Offsets of the n PoseStamped elements of a Path body (first at ``first``, 4-aligned).

    From the second element on, every element starts 8-aligned, so when all their frame ids
    have the same length they are equally spaced: predicted at once and checked; otherwise
    walked one by one.
    """
    if n == 0:
        return np.empty(0, dtype=np.int64)
    size = len(body) - 8   # without the padding _path_body adds

    def nxt(e: int) -> int:
        if e + 12 > size:
            raise ValueError('Path message shorter than its layout')
        length = int(body[e + 8:e + 12].view('<u4')[0])
        return _align(e + 12 + length, 8) + _POSE_BYTES

    e1 = nxt(first)
    if n == 1:
        return np.array([first], dtype=np.int64)
    stride = nxt(e1) - e1
    starts = e1 + stride * np.arange(n - 1, dtype=np.int64)
    if starts[-1] + stride <= size:
        lengths = _gather(body, starts + 8, '<u4', 4)
        if np.all(lengths == lengths[0]):
            return np.concatenate(([first], starts))
    out = [first, e1]
    for _ in range(n - 2):
        out.append(nxt(out[-1]))
    return np.array(out, dtype=np.int64)


def _distinct_strings(body: ByteArray, at: IntArray, lengths: IntArray) -> tuple[str, ...]:
    """The distinct strings (CDR lengths ``lengths``, NUL included) at ``at``, in order of first
    appearance; equal-length strings compared as one byte matrix."""
    if len(at) == 0:
        return ()
    if np.all(lengths == lengths[0]):
        width = max(int(lengths[0]) - 1, 0)
        rows = body[at[:, None] + np.arange(width, dtype=np.int64)[None, :]]
        firsts = sorted(np.unique(rows, axis=0, return_index=True)[1].tolist()) if width else [0]
    else:
        seen: dict[bytes, int] = {}
        for i, (a, n) in enumerate(zip(at.tolist(), lengths.tolist())):
            seen.setdefault(bytes(body[a:a + max(n - 1, 0)]), i)
        firsts = list(seen.values())
    return tuple(bytes(body[at[i]:at[i] + max(int(lengths[i]) - 1, 0)]).decode('utf-8')
                 for i in firsts)


def path(msg: bytes) -> PathArrays:
    """A serialized nav_msgs/Path as arrays (vectorised over its poses).

    Raises
    ------
    ValueError
        Not little-endian CDR, shorter than its layout, or a frame id not UTF-8.
    """
    if len(msg) < ENCAPSULATION + 12 or msg[:2] != CDR_LE:
        raise ValueError('not little-endian CDR')
    body = np.frombuffer(msg[ENCAPSULATION:] + bytes(8), dtype=np.uint8)
    size = len(body) - 8
    sec, nsec = CDR_TIME.unpack_from(msg, ENCAPSULATION)
    flen = _UINT.unpack_from(msg, ENCAPSULATION + 8)[0]
    off = _align(12 + flen, 4)
    if off + 4 > size:
        raise ValueError('Path message shorter than its layout')
    frame_id = bytes(body[12:12 + max(flen - 1, 0)]).decode('utf-8')
    n = _UINT.unpack_from(msg, ENCAPSULATION + off)[0]
    if n > size // 68 + 1:
        raise ValueError('pose count exceeds the message')
    e = _pose_offsets(body, off + 4, n)
    lengths = _gather(body, e + 8, '<u4', 4).astype(np.int64) if n else e
    p = _align_all(e + 12 + lengths, 8)
    if n and p[-1] + _POSE_BYTES > size:
        raise ValueError('Path message shorter than its layout')
    sec_i = _gather(body, e, '<i4', 4)
    nsec_i = _gather(body, e + 4, '<u4', 4)
    idx = p[:, None] + np.arange(_POSE_BYTES, dtype=np.int64)[None, :]
    pose = np.ascontiguousarray(body[idx]).view('<f8').reshape(n, 7)
    return PathArrays(stamp_ns=sec * NS_PER_S + nsec, frame_id=frame_id,
                      pose_stamp_ns=stamp_ns(sec_i, nsec_i),
                      pose_frame_ids=_distinct_strings(body, e + 12, lengths),
                      position=pose[:, :3].copy(), orientation=pose[:, 3:].copy())


# --- writing: patchable templates -------------------------------------------------------------

class RawTemplateError(PkblcError):
    """A message that cannot be published through a template (see :class:`Template`)."""


def sentinels(n_doubles: int, n_stamps: int) -> tuple[list[float], list[tuple[int, int]]]:
    """Distinct marker values for ``n_doubles`` float64 fields and ``n_stamps`` stamps (sec,
    nanosec): finite doubles with distinctive bit patterns, times no real message carries."""
    return ([float.fromhex(f'0x1.5a5a5a5a5{i:04x}p+1000') for i in range(n_doubles)],
            [(0x5A5A0000 + i, 0x3A5A0000 + i) for i in range(n_stamps)])


def _find_once(raw: bytes, pattern: bytes, what: str) -> int:
    at = raw.find(pattern)
    if at < 0 or raw.find(pattern, at + 1) >= 0:
        raise RawTemplateError(f'{what}: not found exactly once in the serialized template')
    return at


class Template:
    """A serialized message whose float64 fields and stamps are rewritten in place.

    ``base``: the message serialized; ``probe``: the same message with the :func:`sentinels`
    written into the fields ``doubles`` and ``stamps`` (names, in this order), serialized. Each
    sentinel must occur exactly once in ``probe``; that is where the field lives. The layout
    cannot move between writes, since only fixed-size fields change.
    """

    def __init__(self, base: bytes, probe: bytes, doubles: Sequence[str],
                 stamps: Sequence[str] = ()) -> None:
        if base[:2] != CDR_LE:
            raise RawTemplateError(f'encoding {base[:2]!r} is not little-endian CDR')
        if len(probe) != len(base):
            raise RawTemplateError('the probe changed the message size')
        values, marks = sentinels(len(doubles), len(stamps))
        at_double = [_find_once(probe, _DOUBLE.pack(s), p) for p, s in zip(doubles, values)]
        self._stamp_at = [_find_once(probe, CDR_TIME.pack(*m), p) for p, m in zip(stamps, marks)]
        # consecutive doubles (a float64[] or a geometry_msgs/Vector3) are written by one call
        runs: list[tuple[int, int, int]] = []   # (offset, first value index, count)
        for i, at in enumerate(at_double):
            if runs and runs[-1][0] + 8 * runs[-1][2] == at:
                runs[-1] = (runs[-1][0], runs[-1][1], runs[-1][2] + 1)
            else:
                runs.append((at, i, 1))
        self._runs = [(struct.Struct(f'<{n}d').pack_into, at, first, first + n)
                      for at, first, n in runs]
        self._buf = bytearray(base)
        self.fields = tuple(doubles)
        self.stamps = tuple(stamps)

    def bytes(self, values: Sequence[float], stamps_ns: Sequence[int] = ()) -> bytes:
        """The message with ``values`` (one per double field) and ``stamps_ns``, serialized."""
        buf = self._buf
        for pack_into, at, lo, hi in self._runs:
            pack_into(buf, at, *values[lo:hi])
        for at, ns in zip(self._stamp_at, stamps_ns):
            if ns < 0:
                raise RawTemplateError(f'a ROS time cannot be negative, got {ns} ns')
            sec, nsec = divmod(int(ns), NS_PER_S)
            CDR_TIME.pack_into(buf, at, sec, nsec)
        return bytes(buf)
