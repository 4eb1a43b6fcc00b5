"""Publish a message as pre-serialized bytes, patching only the fields that change (the hot path).

rclpy's ``Publisher.publish(msg)`` converts the whole Python message to its C struct and Fast DDS
serializes it again on every call: for a nav_msgs/Odometry (two 36-double covariances, a dozen
nested objects) that is ~30 us per message here, more than the rest of a simulator step.
``Publisher.publish(bytes)`` sends an already serialized (CDR) message as it is. A
:class:`RawTemplate` serializes the message once, finds where each changing field lives in the
bytes, and per publish writes only those fields (``struct.pack_into``) into its buffer.

Where the fields live is not hard-coded from the CDR rules: the template is serialized once more
with a distinct sentinel in every changing field, and each sentinel is looked up in the bytes (it
must occur exactly once, else the template refuses). The layout cannot move between publishes,
because only fixed-size fields (float64, builtin_interfaces/Time) change; strings and sequence
lengths are those of the template. Tests check that the patched bytes deserialize to exactly the
message rclpy itself would have serialized.

A template that cannot be built (an encoding other than little-endian CDR, a sentinel found
twice) raises :class:`RawTemplateError`; the nodes then publish messages the ordinary way.
"""
from __future__ import annotations

import copy
import re
import struct
from collections.abc import Sequence
from typing import Any

from rclpy.serialization import serialize_message

from pkblc_ros.errors import PkblcError
from pkblc_ros.ros.conversions import CDR_LE, CDR_TIME, NS_PER_S

_DOUBLE = struct.Struct('<d')
_PART = re.compile(r'^([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+)\])?$')


class RawTemplateError(PkblcError):
    """The message cannot be published through a template (see the module docstring)."""


def _resolve(msg: Any, path: str) -> tuple[Any, str, int | None]:
    """(object, attribute, index or None) of a dotted path such as ``pose.pose.position.x``
    or ``data[3]``."""
    parts = path.split('.')
    obj = msg
    for part in parts[:-1]:
        obj = getattr(obj, part)
    m = _PART.match(parts[-1])
    if m is None:
        raise RawTemplateError(f'field path {path!r} is not name[.name][index]')
    return obj, m.group(1), int(m.group(2)) if m.group(2) is not None else None


def _set(msg: Any, path: str, value: Any) -> None:
    obj, name, index = _resolve(msg, path)
    if index is None:
        setattr(obj, name, value)
        return
    seq = getattr(obj, name)
    if index >= len(seq):
        raise RawTemplateError(f'field path {path!r}: the template holds {len(seq)} values')
    seq[index] = value
    setattr(obj, name, seq)


def _find_once(raw: bytes, pattern: bytes, what: str) -> int:
    at = raw.find(pattern)
    if at < 0 or raw.find(pattern, at + 1) >= 0:
        raise RawTemplateError(f'{what}: not found exactly once in the serialized template')
    return at


class RawTemplate:
    """A serialized message whose float64 fields and stamps are rewritten in place.

    ``doubles``: dotted paths of float64 fields (``twist.linear.x``, ``data[4]``), written by
    :meth:`bytes` in this order; ``stamps``: dotted paths of builtin_interfaces/Time fields
    (``header.stamp``), given as integer nanoseconds.
    """

    def __init__(self, msg: Any, doubles: Sequence[str], stamps: Sequence[str] = ()) -> None:
        base = serialize_message(msg)
        if base[:2] != CDR_LE:
            raise RawTemplateError(f'encoding {base[:2]!r} is not little-endian CDR')
        probe = copy.deepcopy(msg)
        # sentinels: finite doubles with distinctive bit patterns, times no real message carries
        sentinels = [float.fromhex(f'0x1.5a5a5a5a5{i:04x}p+1000') for i in range(len(doubles))]
        marks = [(0x5A5A0000 + i, 0x3A5A0000 + i) for i in range(len(stamps))]
        for path, value in zip(doubles, sentinels):
            _set(probe, path, value)
        for path, (sec, nsec) in zip(stamps, marks):
            obj, name, _ = _resolve(probe, path)
            stamp = getattr(obj, name)
            stamp.sec, stamp.nanosec = sec, nsec
        raw = serialize_message(probe)
        if len(raw) != len(base):
            raise RawTemplateError('the probe changed the message size')
        self._double_at = [_find_once(raw, _DOUBLE.pack(s), p)
                           for p, s in zip(doubles, sentinels)]
        self._stamp_at = [_find_once(raw, CDR_TIME.pack(*m), p) for p, m in zip(stamps, marks)]
        # consecutive doubles (a float64[] or a geometry_msgs/Vector3) are written by one call
        runs: list[tuple[int, int, int]] = []   # (offset, first value index, count)
        for i, at in enumerate(self._double_at):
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


def try_template(msg: Any, doubles: Sequence[str], stamps: Sequence[str] = (), *,
                 logger: Any = None) -> RawTemplate | None:
    """A :class:`RawTemplate`, or None when this message cannot have one (publish normally;
    said once on ``logger``, an rclpy logger, if given)."""
    try:
        return RawTemplate(msg, doubles, stamps)
    except RawTemplateError as err:
        if logger is not None:
            logger.info(f'{type(msg).__name__} published the ordinary way (no template: {err})')
        return None
