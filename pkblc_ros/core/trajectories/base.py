"""The trajectory interface and the reference it gives (paper section III).

Every trajectory gives the position and its first two time derivatives; the reference heading,
speed and turn rate follow from them::

    theta_d = atan2(yd', xd'),  v_d = sqrt(xd'^2 + yd'^2),
    omega_d = (xd' yd'' - yd' xd'') / (xd'^2 + yd'^2 + eps),  eps = 1e-9
"""
from __future__ import annotations

import dataclasses
import functools
import math
from typing import Any, ClassVar

import numpy as np
import numpy.typing as npt

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.trajectories.geometry import PathGeometry

OMEGA_EPS = 1e-9
"""epsilon of the omega_d denominator (paper section III, protocol step 1)."""


@dataclasses.dataclass(frozen=True)
class RefSample:
    """The reference at time(s) t: floats, or arrays of t's shape (broadcast over robots)."""

    t: Any
    x: Any
    y: Any
    theta: Any
    v: Any
    omega: Any
    dx: Any
    dy: Any
    ddx: Any
    ddy: Any

    def row(self, k: int) -> RefSample:
        """Row k of a table sampled at many times, as plain floats."""
        return RefSample(*(float(np.asarray(getattr(self, f.name))[k])
                           for f in dataclasses.fields(self)))

    def rows(self) -> list[RefSample]:
        """Every row of a table, as plain floats (fast path for the simulator)."""
        cols = [np.asarray(getattr(self, f.name), dtype=np.float64).tolist()
                for f in dataclasses.fields(self)]
        return [RefSample(*vals) for vals in zip(*cols)]


def sample_from_derivatives(t: FloatArray, x: FloatArray, y: FloatArray, dx: FloatArray,
                            dy: FloatArray, ddx: FloatArray, ddy: FloatArray) -> RefSample:
    """Section III: theta_d, v_d, omega_d from the first and second derivatives."""
    speed2 = dx * dx + dy * dy
    return RefSample(t=t, x=x, y=y, theta=np.arctan2(dy, dx), v=np.sqrt(speed2),
                     omega=(dx * ddy - dy * ddx) / (speed2 + OMEGA_EPS),
                     dx=dx, dy=dy, ddx=ddx, ddy=ddy)


def sample_from_derivatives_scalar(t: float, x: float, y: float, dx: float, dy: float,
                                   ddx: float, ddy: float) -> RefSample:
    """:func:`sample_from_derivatives` of one time with plain floats (the same expressions)."""
    speed2 = dx * dx + dy * dy
    return RefSample(t=t, x=x, y=y, theta=math.atan2(dy, dx), v=math.sqrt(speed2),
                     omega=(dx * ddy - dy * ddx) / (speed2 + OMEGA_EPS),
                     dx=dx, dy=dy, ddx=ddx, ddy=ddy)


class Trajectory:
    """Interface: ``derivatives(t)`` and a time span; everything else is derived from them."""

    name: ClassVar[str] = ''

    @property
    def t_start(self) -> float:
        return 0.0

    @property
    def t_end(self) -> float:
        raise NotImplementedError

    @property
    def span(self) -> float:
        return self.t_end - self.t_start

    def derivatives(self, t: FloatArray) -> tuple[FloatArray, ...]:
        """(x, y, dx, dy, ddx, ddy) at times t (any shape)."""
        raise NotImplementedError

    def sample(self, t: npt.ArrayLike) -> RefSample:
        """The reference (pose, v_d, omega_d and derivatives) at time(s) t."""
        tt = np.asarray(t, dtype=np.float64)
        return sample_from_derivatives(tt, *self.derivatives(tt))

    def speed_and_turn_rate(self, t: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(v_d, omega_d) at time(s) t: the ``v`` and ``omega`` of :meth:`sample`, bit for bit,
        without the rest of the sample (the geometric laws' reference speed at the closest
        point)."""
        _, _, dx, dy, ddx, ddy = self.derivatives(np.asarray(t, dtype=np.float64))
        speed2 = dx * dx + dy * dy
        return np.sqrt(speed2), (dx * ddy - dy * ddx) / (speed2 + OMEGA_EPS)

    def pose_at(self, t: npt.ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(x_d, y_d, theta_d) at time(s) t: those fields of :meth:`sample`, bit for bit."""
        x, y, dx, dy = self.derivatives(np.asarray(t, dtype=np.float64))[:4]
        return x, y, np.arctan2(dy, dx)

    def positions(self, t: npt.ArrayLike) -> FloatArray:
        tt = np.asarray(t, dtype=np.float64)
        x, y = self.derivatives(tt)[:2]
        return np.stack((x, y), axis=-1)

    @functools.cached_property
    def geometry(self) -> PathGeometry:
        """Dense arc-length parameterisation of [t_start, t_end] (cached)."""
        return PathGeometry.from_trajectory(self)


class TrajectorySampler:
    """Scalar evaluation of any :class:`Trajectory` at one time (a controller's hot path).

    Inside ``[t_start, t_end]`` this is the trajectory's own :meth:`Trajectory.sample` at that
    time, as plain floats: the reference the core simulator's table holds at that time. Outside,
    what a timed path gives: the end point held, zero speed and turn rate, the boundary heading
    (the reference has not started / has ended).
    """

    def __init__(self, trajectory: Trajectory) -> None:
        self.trajectory = trajectory
        self._t0, self._t1 = trajectory.t_start, trajectory.t_end
        self._held: dict[bool, RefSample] = {}

    def _boundary(self, after: bool) -> RefSample:
        held = self._held.get(after)
        if held is None:
            t = self._t1 if after else self._t0
            end = self.trajectory.sample(np.array([t])).row(0)
            held = sample_from_derivatives_scalar(t, end.x, end.y, 0.0, 0.0, 0.0, 0.0)
            held = dataclasses.replace(held, theta=end.theta)
            self._held[after] = held
        return held

    def sample(self, t: float) -> RefSample:
        """The reference at time ``t`` with plain-float fields."""
        if not self._t0 <= t <= self._t1:
            return dataclasses.replace(self._boundary(t > self._t1), t=t)
        return self.trajectory.sample(np.array([t])).row(0)
