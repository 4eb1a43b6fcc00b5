"""Publish a message as pre-serialized bytes, patching only the fields that change (the hot path).

rclpy's ``Publisher.publish(msg)`` converts the whole Python message to its C struct and Fast DDS
serializes it again on every call: for a nav_msgs/Odometry (two 36-double covariances, a dozen
nested objects) that costs more than the rest of a simulator step. ``Publisher.publish(bytes)``
sends an already serialized (CDR) message as it is. A :class:`RawTemplate` serializes the message
once, finds where each changing field lives in the bytes, and per publish writes only those fields
(``struct.pack_into``) into its buffer (:class:`pkblc_ros.cdr.Template`).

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
from collections.abc import Sequence
from typing import Any

from rclpy.serialization import serialize_message

from pkblc_ros.cdr import RawTemplateError, sentinels, Template

__all__ = ['RawTemplate', 'RawTemplateError', 'try_template']

_PART = re.compile(r'^([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+)\])?$')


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


class RawTemplate(Template):
    """A serialized rclpy message whose float64 fields and stamps are rewritten in place.

    ``doubles``: dotted paths of float64 fields (``twist.linear.x``, ``data[4]``), written by
    :meth:`bytes` in this order; ``stamps``: dotted paths of builtin_interfaces/Time fields
    (``header.stamp``), given as integer nanoseconds.
    """

    def __init__(self, msg: Any, doubles: Sequence[str], stamps: Sequence[str] = ()) -> None:
        base = serialize_message(msg)
        probe = copy.deepcopy(msg)
        values, marks = sentinels(len(doubles), len(stamps))
        for path, value in zip(doubles, values):
            _set(probe, path, value)
        for path, (sec, nsec) in zip(stamps, marks):
            obj, name, _ = _resolve(probe, path)
            stamp = getattr(obj, name)
            stamp.sec, stamp.nanosec = sec, nsec
        super().__init__(base, serialize_message(probe), doubles, stamps)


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
