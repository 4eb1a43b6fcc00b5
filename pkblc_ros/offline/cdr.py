"""Vectorised decoding of the few fields the bag metrics need, straight from CDR bytes.

Deserialising each nav_msgs/Odometry into an object costs ~13 us in rosbags; the metrics need
only the stamp and the planar pose, which sit at offsets fixed by the two frame-id strings. These
functions gather those fields for all messages of a topic at once with numpy (XCDR1, little
endian, alignment relative to the 4-byte encapsulation header). Anything else (big endian, a
malformed message) raises ValueError so the caller can fall back to the full deserialiser; a
test checks every field against rosbags' deserialiser.
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from pkblc_ros.core.arrays import FloatArray

_CDR_LE = (0x00, 0x01)


def _pack(msgs: Sequence[bytes]) -> tuple[npt.NDArray[np.uint8], npt.NDArray[np.int64],
                                          npt.NDArray[np.int64]]:
    sizes = np.fromiter((len(m) for m in msgs), dtype=np.int64, count=len(msgs))
    starts = np.zeros(len(msgs), dtype=np.int64)
    np.cumsum(sizes[:-1], out=starts[1:])
    buf = np.frombuffer(b''.join(msgs) + bytes(8), dtype=np.uint8)
    if len(msgs) and (np.any(buf[starts] != _CDR_LE[0]) or np.any(buf[starts + 1] != _CDR_LE[1])):
        raise ValueError('not little-endian CDR')
    return buf, starts, sizes


def _gather(buf: npt.NDArray[np.uint8], offsets: npt.NDArray[np.int64], dtype: str,
            width: int) -> npt.NDArray[np.generic]:
    idx = offsets[:, None] + np.arange(width, dtype=np.int64)[None, :]
    return np.ascontiguousarray(buf[idx]).view(dtype)[:, 0]


def _align(off: npt.NDArray[np.int64], n: int) -> npt.NDArray[np.int64]:
    return (off + (n - 1)) // n * n


def _check(ends: npt.NDArray[np.int64], sizes: npt.NDArray[np.int64]) -> None:
    if np.any(ends > sizes):
        raise ValueError('message shorter than its layout')


def _header(buf: npt.NDArray[np.uint8], base: npt.NDArray[np.int64]
            ) -> tuple[dict[str, Any], npt.NDArray[np.int64]]:
    """std_msgs/Header at ``base``: ``{'t', 'stamp_ns'}`` and the offset just past frame_id."""
    sec = _gather(buf, base, '<i4', 4).astype(np.int64)
    nsec = _gather(buf, base + 4, '<u4', 4).astype(np.int64)
    frame_len = _gather(buf, base + 8, '<u4', 4).astype(np.int64)
    stamp = {'t': sec.astype(np.float64) + nsec.astype(np.float64) * 1e-9,
             'stamp_ns': stamp_ns(sec, nsec)}
    return stamp, 12 + frame_len


def stamp_ns(sec: npt.ArrayLike, nanosec: npt.ArrayLike) -> npt.NDArray[np.int64]:
    return np.asarray(sec, dtype=np.int64) * 1_000_000_000 + np.asarray(nanosec, dtype=np.int64)


def odometry(msgs: Sequence[bytes]) -> dict[str, FloatArray]:
    """nav_msgs/Odometry: ``t`` (stamp, s), ``stamp_ns``, ``x, y, qz, qw``, ``theta`` (yaw),
    ``v``, ``omega`` (twist.linear.x, twist.angular.z)."""
    buf, starts, sizes = _pack(msgs)
    base = starts + 4
    stamp, frame_end = _header(buf, base)
    child = _align(frame_end, 4)
    child_len = _gather(buf, base + child, '<u4', 4).astype(np.int64)
    pose = _align(child + 4 + child_len, 8)
    _check(4 + pose + 344 + 48 + 288, sizes)
    p = base + pose
    qx = _gather(buf, p + 24, '<f8', 8)
    qy = _gather(buf, p + 32, '<f8', 8)
    qz = _gather(buf, p + 40, '<f8', 8)
    qw = _gather(buf, p + 48, '<f8', 8)
    tw = p + 344
    return {
        **stamp,
        'x': _gather(buf, p, '<f8', 8), 'y': _gather(buf, p + 8, '<f8', 8),
        'qz': qz, 'qw': qw,
        'theta': np.arctan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz)),
        'v': _gather(buf, tw, '<f8', 8), 'omega': _gather(buf, tw + 40, '<f8', 8),
    }


def twist(msgs: Sequence[bytes]) -> dict[str, FloatArray]:
    """geometry_msgs/Twist: ``v`` (linear.x), ``omega`` (angular.z)."""
    buf, starts, sizes = _pack(msgs)
    _check(np.full_like(sizes, 52), sizes)
    base = starts + 4
    return {'v': _gather(buf, base, '<f8', 8), 'omega': _gather(buf, base + 40, '<f8', 8)}


def twist_stamped(msgs: Sequence[bytes]) -> dict[str, FloatArray]:
    """geometry_msgs/TwistStamped: ``t``, ``stamp_ns``, ``v``, ``omega``."""
    buf, starts, sizes = _pack(msgs)
    base = starts + 4
    stamp, frame_end = _header(buf, base)
    tw = _align(frame_end, 8)
    _check(4 + tw + 48, sizes)
    return {**stamp,
            'v': _gather(buf, base + tw, '<f8', 8),
            'omega': _gather(buf, base + tw + 40, '<f8', 8)}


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
    rel = first - (starts + 4)
    if np.any(rel % 8 != 0) or np.any(rel < 8):
        raise ValueError('unexpected Float64MultiArray layout')
    len_a = _gather(buf, first - 4, '<u4', 4)
    len_b = _gather(buf, first - 8, '<u4', 4)
    if not np.all((len_a == n) | (len_b == n)):
        raise ValueError('Float64MultiArray data length differs')
    idx = first[:, None] + np.arange(8 * n, dtype=np.int64)[None, :]
    return np.ascontiguousarray(buf[idx]).view('<f8').reshape(len(msgs), n)


def path(msg: bytes) -> dict[str, npt.NDArray[np.generic]]:
    """nav_msgs/Path: per pose ``stamp_ns`` (int64), ``x``, ``y`` (one message, any length)."""
    import struct
    if len(msg) < 4 or (msg[0], msg[1]) != _CDR_LE:
        raise ValueError('not little-endian CDR')
    body = memoryview(msg)[4:]
    u32 = struct.Struct('<I').unpack_from
    stamp = struct.Struct('<iI').unpack_from
    xy = struct.Struct('<dd').unpack_from
    try:
        off = 8
        off += 4 + u32(body, off)[0]              # header.frame_id
        off = (off + 3) & ~3
        n = u32(body, off)[0]
        off += 4
        if n > len(body) // 64 + 1:
            raise ValueError('pose count exceeds the message')
        ns = np.empty(n, dtype=np.int64)
        x = np.empty(n)
        y = np.empty(n)
        for i in range(n):
            off = (off + 3) & ~3
            sec, nsec = stamp(body, off)
            ns[i] = sec * 1_000_000_000 + nsec
            off += 8
            off += 4 + u32(body, off)[0]          # pose header.frame_id
            off = (off + 7) & ~7
            x[i], y[i] = xy(body, off)
            off += 56                             # position (3) + orientation (4) doubles
    except struct.error as err:
        raise ValueError(f'Path message shorter than its layout: {err}') from err
    if off > len(body):
        raise ValueError('Path message shorter than its layout')
    return {'stamp_ns': ns, 'x': x, 'y': y}
