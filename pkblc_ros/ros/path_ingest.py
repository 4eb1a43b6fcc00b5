"""Reference paths for the controller: decoded from their CDR bytes, timed off the control thread.

A ``reference/path`` (nav_msgs/Path) arrives as raw bytes (a raw subscription: rclpy never builds
the message's objects, which for a large plan takes seconds). :class:`PathWorker` takes the latest
bytes on its own thread and turns them with :func:`prepare_path` into a :class:`PreparedPath` (a
core :class:`TimedPath`, its scalar sampler, the law's per-path precomputation) or a
:class:`RejectedPath` naming the reason; the control thread picks the result up between two
control steps (:meth:`PathWorker.take`), so it keeps commanding on the current path meanwhile and
switches atomically. The work is numpy on whole arrays, which releases the interpreter lock in its
large operations. When paths come faster than they are prepared, the ones in between are skipped:
the latest one wins.

Timing (``path_timing``): ``stamps`` uses the poses' stamps (strictly increasing, else rejected);
``profile`` ignores them and times the geometry with :func:`pkblc_ros.core.profile.profile_for`
(cruise ``path_speed``, from the robot's speed at reception, ending at rest on the last pose);
``auto`` uses the stamps when they strictly increase, else a profile (Nav2's planners stamp every
pose alike). A profile's time 0 is anchored on the odometry clock when the controller installs it.
"""
from __future__ import annotations

import collections
import dataclasses
import struct
import threading
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from pkblc_ros import cdr
from pkblc_ros.core.laws.base import Law
from pkblc_ros.core.plans import CHECK_SPACING, describe_excesses, limit_excesses
from pkblc_ros.core.profile import profile_for
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.trajectories import TimedPath
from pkblc_ros.errors import ConfigError

TIMINGS = ('auto', 'stamps', 'profile')
NOTE_SAMPLES = 10_000
FRAME_POLICIES = ('reject', 'ignore')


@dataclasses.dataclass(frozen=True)
class DecodedPath:
    """The fields of a nav_msgs/Path the controller uses."""

    frame_id: str
    stamp_ns: np.ndarray
    """Stamp of every pose (int64 ns)."""
    x: np.ndarray
    y: np.ndarray


_U32 = struct.Struct('<I')
_STAMP = struct.Struct('<iI')
_XY = struct.Struct('<dd')


def _decode_strided(raw: bytes | bytearray) -> DecodedPath | None:
    """The common case without a copy of the message: every pose's frame id of one length, so
    the poses after the first are equally spaced records, read through a strided view of the
    bytes (a few small strided copies, no index arrays). None when the
    message is anything else (:func:`pkblc_ros.cdr.path` decodes it then)."""
    if len(raw) < 20 or raw[:2] != cdr.CDR_LE:
        return None
    body = memoryview(raw)[4:]
    size = len(body)
    try:
        flen = _U32.unpack_from(body, 8)[0]
        off = (12 + flen + 3) & ~3
        n = _U32.unpack_from(body, off)[0]
        first = off + 4

        def record(e: int) -> tuple[int, int]:   # (offset of the position, next record)
            length = _U32.unpack_from(body, e + 8)[0]
            p = (e + 12 + length + 7) & ~7
            return p, p + 56

        if n < 3:
            return None
        p0, e1 = record(first)
        p1, e2 = record(e1)
        stride = e2 - e1
        if e1 + stride * (n - 1) > size or p0 + 16 > size:
            return None
        frame = bytes(body[12:12 + max(flen - 1, 0)]).decode('utf-8')
        sec0, nsec0 = _STAMP.unpack_from(body, first)
        x0, y0 = _XY.unpack_from(body, p0)
    except (struct.error, UnicodeDecodeError):
        return None
    rows = np.frombuffer(raw, dtype=np.uint8, count=stride * (n - 1),
                         offset=4 + e1).reshape(n - 1, stride)
    lengths = np.ascontiguousarray(rows[:, 8:12]).view('<u4')[:, 0]
    if not (lengths == lengths[0]).all():
        return None
    sec = np.ascontiguousarray(rows[:, 0:4]).view('<i4')[:, 0].astype(np.int64)
    nsec = np.ascontiguousarray(rows[:, 4:8]).view('<u4')[:, 0].astype(np.int64)
    at = p1 - e1
    xy = np.ascontiguousarray(rows[:, at:at + 16]).view('<f8')
    stamps = np.empty(n, dtype=np.int64)
    stamps[0] = sec0 * cdr.NS_PER_S + nsec0
    stamps[1:] = sec * cdr.NS_PER_S + nsec
    x = np.empty(n)
    y = np.empty(n)
    x[0], y[0] = x0, y0
    x[1:], y[1:] = xy[:, 0], xy[:, 1]
    return DecodedPath(frame_id=frame, stamp_ns=stamps, x=x, y=y)


def decode_path(raw: bytes | bytearray) -> DecodedPath:
    """A serialized nav_msgs/Path (little-endian CDR) -> :class:`DecodedPath`, vectorised over
    the poses (a strided view of the bytes, else :func:`pkblc_ros.cdr.path`).

    Raises :class:`ConfigError` for another encoding or a malformed message.
    """
    fast = _decode_strided(raw)
    if fast is not None:
        return fast
    try:
        arrays = cdr.path(bytes(raw))
    except ValueError as err:
        raise ConfigError(f'the path message cannot be decoded: {err}') from err
    return DecodedPath(frame_id=arrays.frame_id, stamp_ns=arrays.pose_stamp_ns,
                       x=np.ascontiguousarray(arrays.x), y=np.ascontiguousarray(arrays.y))


@dataclasses.dataclass(frozen=True)
class PathRules:
    """What :func:`prepare_path` checks and how it times (the controller's parameters)."""

    timing: str = 'auto'
    path_speed: float = 0.5
    default_accel: float = 0.5
    max_poses: int = 200_000
    frame_policy: str = 'reject'


@dataclasses.dataclass(frozen=True)
class PreparedPath:
    """A path ready to take over."""

    path: TimedPath
    origin_ns: int | None
    """Stamp of path time 0 (ns); None for a profile (anchored when installed)."""
    timing: str
    """'stamps' or 'profile'."""
    poses: int
    frame_id: str
    received: float
    """Arrival (monotonic s)."""
    law: Law | None
    """The law that was prepared for it (None: none was)."""
    notes: tuple[str, ...] = ()
    """Warnings about the path (beyond the robot's limits)."""

    @property
    def summary(self) -> str:
        return (f'{self.poses} poses over {self.path.span:.3f} s ({self.timing} timing'
                + (f', from {self.origin_ns * 1e-9:.9f} s' if self.origin_ns is not None else
                   ', from the next odometry') + ')')


@dataclasses.dataclass(frozen=True)
class RejectedPath:
    """A path that cannot be followed, and why."""

    reason: str
    received: float


def _limits_notes(path: TimedPath, robot: RobotParams) -> tuple[str, ...]:
    """A warning when the path needs more than the robot's limits (:func:`limit_excesses`, at
    most about NOTE_SAMPLES samples besides the waypoints)."""
    excesses = limit_excesses(path, robot, spacing=max(CHECK_SPACING, path.span / NOTE_SAMPLES))
    if not excesses:
        return ()
    return (describe_excesses(excesses) + ': the robot will fall behind it and converge onto '
            'its end afterwards',)


def prepare_path(raw: bytes | bytearray, rules: PathRules, *, robot: RobotParams, odom_frame: str,
                 v0: float, law: Law | None, dt: float, received: float
                 ) -> PreparedPath | RejectedPath:
    """Decode, check, time and spline one path message (any thread; no rclpy).

    Rejected: a message that cannot be decoded, fewer than 2 poses, more than ``max_poses``, a
    non-finite position, a frame that is not ``odom_frame`` (``frame_policy`` 'reject'; an empty
    frame is taken as the odometry's), stamps that do not increase with ``timing`` 'stamps', a
    path without length with a profile. ``law.prepare(path, dt)`` runs here when a law is given.
    """
    try:
        msg = decode_path(raw)
    except ConfigError as err:
        return RejectedPath(str(err), received)
    n = int(msg.x.size)
    if n > rules.max_poses:
        return RejectedPath(f'{n} poses is more than max_poses ({rules.max_poses})', received)
    if n < 2:
        return RejectedPath(f'a path needs at least 2 poses, got {n}', received)
    if not (np.isfinite(msg.x).all() and np.isfinite(msg.y).all()):
        bad = int(np.count_nonzero(~(np.isfinite(msg.x) & np.isfinite(msg.y))))
        return RejectedPath(f'{bad} of its {n} poses are not finite', received)
    if (rules.frame_policy == 'reject' and msg.frame_id and odom_frame
            and msg.frame_id != odom_frame):
        return RejectedPath(
            f'it is in frame {msg.frame_id!r} but the odometry is in {odom_frame!r} (no '
            'transform is applied): publish the plan in the odometry frame, or set '
            'frame_policy:=ignore to take it as is', received)
    increasing = bool((np.diff(msg.stamp_ns) > 0).all())
    timing = rules.timing
    if timing == 'auto':
        timing = 'stamps' if increasing else 'profile'
    try:
        if timing == 'stamps':
            if not increasing:
                return RejectedPath('its pose stamps are not strictly increasing (path_timing '
                                    'stamps; auto or profile would time it by its geometry)',
                                    received)
            origin: int | None = int(msg.stamp_ns[0])
            t = (msg.stamp_ns - msg.stamp_ns[0]).astype(np.float64) * 1e-9
            path = TimedPath(t, msg.x, msg.y)
        else:
            prof = profile_for(msg.x, msg.y, robot, path_speed=rules.path_speed,
                               default_accel=rules.default_accel, v0=abs(v0))
            origin = None
            path = TimedPath(prof.t, prof.x, prof.y)
    except ConfigError as err:
        return RejectedPath(f'it cannot be timed: {err}', received)
    notes = _limits_notes(path, robot)   # a profile: its spline between the poses may too
    path.sampler   # built here, not on the control thread
    if law is not None:
        law.prepare(path, dt)
    return PreparedPath(path=path, origin_ns=origin, timing=timing, poses=n,
                        frame_id=msg.frame_id, received=received, law=law, notes=notes)


class PathWorker:
    """The thread that prepares paths: :meth:`submit` the bytes, :meth:`take` the result."""

    def __init__(self, prepare: Callable[[bytes | bytearray, float],
                                         PreparedPath | RejectedPath],
                 on_error: Callable[[str], Any] | None = None) -> None:
        self._prepare = prepare
        self._on_error = on_error
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._pending: tuple[bytes | bytearray, float] | None = None
        self._done: collections.deque[PreparedPath | RejectedPath] = collections.deque(maxlen=1)
        self.busy = False
        self.skipped = 0
        self._stop = False
        self._thread = threading.Thread(target=self._run, name='path_worker', daemon=True)
        self._thread.start()

    def submit(self, raw: bytes | bytearray) -> None:
        """Queue a path message (replacing one not yet started)."""
        with self._lock:
            if self._pending is not None:
                self.skipped += 1
            self._pending = (raw, time.monotonic())
        self._wake.set()

    def take(self) -> PreparedPath | RejectedPath | None:
        """The latest finished result, once (None when there is none)."""
        try:
            return self._done.popleft()
        except IndexError:
            return None

    @property
    def has_result(self) -> bool:
        return bool(self._done)

    def _run(self) -> None:
        while not self._stop:
            self._wake.wait()
            with self._lock:
                job, self._pending = self._pending, None
                self._wake.clear()
                self.busy = job is not None
            if job is None:
                continue
            try:
                result = self._prepare(*job)
            except Exception as err:  # noqa: BLE001 (a path must never kill the controller)
                result = RejectedPath(f'it could not be prepared: {type(err).__name__}: {err}',
                                      job[1])
            self._done.append(result)
            self.busy = False

    def close(self) -> None:
        """Stop the thread after its current path (not waited for: it is a daemon)."""
        self._stop = True
        self._wake.set()
