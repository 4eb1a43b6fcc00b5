"""The five analytic trajectories of the protocol (docs/protocol.md), parameterised dataclasses
with analytic first and second derivatives, and their registry."""
from __future__ import annotations

import dataclasses
import math
import zlib
from collections.abc import Mapping
from typing import Any

import numpy as np

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.trajectories.base import Trajectory
from pkblc_ros.errors import ConfigError


def _phase(w: float, t: FloatArray, offset: float = 0.0) -> FloatArray:
    return w * t + offset


@dataclasses.dataclass(frozen=True, eq=False)
class Circle(Params, Trajectory):
    """x = R cos(W t - pi/2), y = R sin(W t - pi/2) + R, W = 2 pi / period (counter-clockwise)."""

    PREFIX = 'circle'
    name = 'circle'
    radius: float = spec(2.0, description='radius R', unit='m', gt=0.0)
    period: float = spec(40.0, description='time for one lap', unit='s', gt=0.0)
    duration: float = spec(40.0, description='length of the timed reference', unit='s', gt=0.0)

    @property
    def t_end(self) -> float:
        return self.duration

    def derivatives(self, t: FloatArray) -> tuple[FloatArray, ...]:
        r, w = self.radius, 2.0 * math.pi / self.period
        c, s = np.cos(_phase(w, t, -0.5 * math.pi)), np.sin(_phase(w, t, -0.5 * math.pi))
        return (r * c, r * s + r, -r * w * s, r * w * c, -r * w * w * c, -r * w * w * s)


@dataclasses.dataclass(frozen=True, eq=False)
class Ellipse(Params, Trajectory):
    """x = a sin(W t), y = b (1 - cos(W t)), W = 2 pi / period."""

    PREFIX = 'ellipse'
    name = 'ellipse'
    a: float = spec(2.5, description='semi-axis along x', unit='m', gt=0.0)
    b: float = spec(1.5, description='semi-axis along y', unit='m', gt=0.0)
    period: float = spec(40.0, description='time for one lap', unit='s', gt=0.0)
    duration: float = spec(40.0, description='length of the timed reference', unit='s', gt=0.0)

    @property
    def t_end(self) -> float:
        return self.duration

    def derivatives(self, t: FloatArray) -> tuple[FloatArray, ...]:
        w = 2.0 * math.pi / self.period
        s, c = np.sin(w * t), np.cos(w * t)
        a, b = self.a, self.b
        return (a * s, b * (1.0 - c), a * w * c, b * w * s, -a * w * w * s, b * w * w * c)


@dataclasses.dataclass(frozen=True, eq=False)
class FigureEight(Params, Trajectory):
    """Gerono lemniscate: x = A sin(W t), y = (A/2) sin(2 W t), W = 2 pi / period."""

    PREFIX = 'figure_eight'
    name = 'figure_eight'
    amplitude: float = spec(2.0, description='half-width A along x', unit='m', gt=0.0)
    period: float = spec(40.0, description='time for one full eight', unit='s', gt=0.0)
    duration: float = spec(40.0, description='length of the timed reference', unit='s', gt=0.0)

    @property
    def t_end(self) -> float:
        return self.duration

    def derivatives(self, t: FloatArray) -> tuple[FloatArray, ...]:
        a, w = self.amplitude, 2.0 * math.pi / self.period
        s1, c1 = np.sin(w * t), np.cos(w * t)
        s2, c2 = np.sin(2.0 * w * t), np.cos(2.0 * w * t)
        return (a * s1, 0.5 * a * s2, a * w * c1, a * w * c2, -a * w * w * s1,
                -2.0 * a * w * w * s2)


@dataclasses.dataclass(frozen=True, eq=False)
class Sine(Params, Trajectory):
    """x = v0 t, y = A sin(2 pi x / lambda)."""

    PREFIX = 'sine'
    name = 'sine'
    speed: float = spec(0.3, description='forward speed v0 along x', unit='m/s', gt=0.0)
    amplitude: float = spec(0.5, description='lateral amplitude A', unit='m', gt_eq=0.0)
    wavelength: float = spec(3.0, description='spatial wavelength lambda', unit='m', gt=0.0)
    duration: float = spec(30.0, description='length of the timed reference', unit='s', gt=0.0)

    @property
    def t_end(self) -> float:
        return self.duration

    def derivatives(self, t: FloatArray) -> tuple[FloatArray, ...]:
        v0, a, k = self.speed, self.amplitude, 2.0 * math.pi / self.wavelength
        x = v0 * t
        s, c = np.sin(k * x), np.cos(k * x)
        zero = np.zeros_like(x)
        return (x, a * s, zero + v0, a * k * v0 * c, zero, -a * k * k * v0 * v0 * s)


@dataclasses.dataclass(frozen=True, eq=False)
class Line(Params, Trajectory):
    """x = v0 t cos(psi), y = v0 t sin(psi)."""

    PREFIX = 'line'
    name = 'line'
    speed: float = spec(0.3, description='speed v0', unit='m/s', gt=0.0)
    heading: float = spec(math.pi / 6.0, description='direction psi', unit='rad')
    duration: float = spec(30.0, description='length of the timed reference', unit='s', gt=0.0)

    @property
    def t_end(self) -> float:
        return self.duration

    def derivatives(self, t: FloatArray) -> tuple[FloatArray, ...]:
        vx, vy = self.speed * math.cos(self.heading), self.speed * math.sin(self.heading)
        zero = np.zeros_like(t)
        return (vx * t, vy * t, zero + vx, zero + vy, zero, zero)


TRAJECTORIES: dict[str, type[Params]] = {
    'circle': Circle, 'ellipse': Ellipse, 'figure_eight': FigureEight, 'sine': Sine, 'line': Line,
}


def make_trajectory(name: str, params: Mapping[str, Any] | None = None) -> Trajectory:
    """An analytic trajectory by name; unknown names raise a ConfigError listing the valid ones."""
    cls = TRAJECTORIES.get(name)
    if cls is None:
        raise ConfigError(
            f'unknown trajectory {name!r}; valid: {", ".join(sorted(TRAJECTORIES))}')
    traj = cls.from_mapping(params or {})
    assert isinstance(traj, Trajectory)
    return traj


def trajectory_key(name: str) -> int:
    """A stable 32-bit key of a trajectory name, for seeding (crc32: same on every machine)."""
    return zlib.crc32(name.encode('utf-8'))
