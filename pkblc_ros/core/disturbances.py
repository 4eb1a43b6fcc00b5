"""Measurement noise and wheel slip (docs/protocol.md 'Scenarios'), from seeded per-trial streams.

Every realisation is keyed by ``(base_seed, trajectory, trial)`` and is identical for every law
(common random numbers), whatever the batch it is run in: robot i of a batch draws from its own
generators, in fixed-size chunks, so a batch of N equals N single runs and the ROS simulator
(N = 1) reproduces the study run of the same seed.

The pipeline has two hooks, so further models (delay, actuator lag, acceleration limits, odometry
drift, coloured noise) slot in without touching any law:

* measurement models ``measure(k, true_pose) -> measured_pose`` (noise),
* actuation models ``actuate(k, cmd) -> executed_cmd`` (slip).
"""
from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from typing import Any, Protocol

import numpy as np

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.trajectories import trajectory_key
from pkblc_ros.errors import ConfigError

CHUNK = 1024
"""Most steps drawn per generator call. Not part of the streams' definition: numpy Generators draw
sequentially, so any chunk size gives the same numbers (a test checks it)."""
CHUNK_ELEMENTS = 8_000_000
"""Memory bound of one stream's chunk (64 MB of float64): large batches use shorter chunks."""

_NOISE_STREAM, _SLIP_STREAM = 0, 1


@dataclasses.dataclass(frozen=True)
class ScenarioParams(Params):
    """One disturbance scenario. The protocol's three are in :data:`SCENARIOS`."""

    PREFIX = 'scenario'

    noise: bool = spec(False, description='add Gaussian noise to the measured pose')
    sigma_xy: float = spec(0.02, description='std of the position noise (x and y)', unit='m',
                           gt_eq=0.0)
    sigma_theta: float = spec(0.02, description='std of the heading noise', unit='rad', gt_eq=0.0)
    slip: bool = spec(False, description='multiplicative losses on the executed v and omega')
    slip_low: float = spec(0.05, description='lower bound of the per-trial mean slip S ~ U',
                           gt_eq=0.0, lt=1.0)
    slip_high: float = spec(0.25, description='upper bound of the per-trial mean slip S ~ U',
                            gt_eq=0.0, lt=1.0)
    slip_jitter: float = spec(0.05, description='std of the per-step slip jitter', gt_eq=0.0)
    slip_max: float = spec(0.9, description='per-step slip is clipped to [0, slip_max]',
                           gt_eq=0.0, lt=1.0)

    def _check(self) -> list[str]:
        if self.slip_low > self.slip_high:
            return [f'scenario.slip_low with value {self.slip_low!r} must be less than or equal '
                    f'to scenario.slip_high ({self.slip_high!r})']
        return []


SCENARIOS: dict[str, ScenarioParams] = {
    'ideal': ScenarioParams(),
    'noise': ScenarioParams(noise=True),
    'noise_slip': ScenarioParams(noise=True, slip=True),
}


def make_scenario(name: str, overrides: Mapping[str, Any] | None = None) -> ScenarioParams:
    """A named scenario with optional field overrides; unknown names are a ConfigError."""
    base = SCENARIOS.get(name)
    if base is None:
        raise ConfigError(f'unknown scenario {name!r}; valid: {", ".join(SCENARIOS)}')
    return base.replace(**dict(overrides or {})) if overrides else base


def stream_seed(base_seed: int, trajectory: str, trial: int,
                stream: int) -> np.random.SeedSequence:
    """The seed of one random stream of one trial (stable across machines and numpy versions)."""
    if base_seed < 0 or trial < 0:
        raise ConfigError(f'seed and trial must be >= 0, got seed={base_seed}, trial={trial}')
    return np.random.SeedSequence(entropy=int(base_seed),
                                  spawn_key=(trajectory_key(trajectory), int(trial), stream))


class MeasurementModel(Protocol):
    def measure(self, k: int, pose: FloatArray) -> FloatArray: ...


class ActuationModel(Protocol):
    def actuate(self, k: int, cmd: FloatArray) -> FloatArray: ...


class _Chunked:
    """Per-robot standard normals of shape (cols,) per step, drawn many steps per generator call.

    The chunk is held step-major, ``(chunk, robots, cols)``, so a step reads one contiguous
    ``(N, cols)`` block (a robot-major chunk makes that a gather from N cache lines per step at
    large N); each robot's draw goes through one small contiguous buffer (``out=`` needs one)
    into its column. ``transform`` (in place, elementwise, on the step-major chunk) turns each
    drawn chunk into what a step needs, e.g. the scaled noise: the same values as applying it
    step by step, in one numpy call per chunk.
    """

    def __init__(self, gens: Sequence[np.random.Generator], cols: int,
                 transform: Callable[[FloatArray], object] | None = None) -> None:
        self._gens = list(gens)
        self._cols = cols
        self._transform = transform
        n = max(len(self._gens), 1)
        self.chunk = int(min(CHUNK, max(16, CHUNK_ELEMENTS // (n * cols))))
        self._first = 0
        self._next = 0
        self._draw = np.empty((self.chunk, cols))
        self._steps = np.empty((self.chunk, len(self._gens), cols))

    def at(self, k: int) -> FloatArray:
        out: FloatArray = self.block(k)[k - self._first]
        return out

    @property
    def first(self) -> int:
        """The first step of the chunk :meth:`block` last returned."""
        return self._first

    def block(self, k: int) -> FloatArray:
        """The drawn (and transformed) chunk holding step k, step-major ``(chunk, robots,
        cols)`` (step k is its row ``k - first``); valid until a later chunk is read."""
        if k < self._first:
            raise ValueError('disturbance streams are read forward only')
        while k >= self._next:        # skipped chunks are drawn so the stream stays fixed
            for i, g in enumerate(self._gens):
                g.standard_normal(out=self._draw)
                self._steps[:, i] = self._draw
            if self._transform is not None:
                self._transform(self._steps)
            self._first, self._next = self._next, self._next + self.chunk
        steps: FloatArray = self._steps
        return steps


class GaussianNoise:
    """Measured pose = true pose + N(0, diag(sigma_xy^2, sigma_xy^2, sigma_theta^2))."""

    def __init__(self, scenario: ScenarioParams, gens: Sequence[np.random.Generator]) -> None:
        self.sigma = np.array([scenario.sigma_xy, scenario.sigma_xy, scenario.sigma_theta])
        self._noise = _Chunked(gens, 3, lambda raw: np.multiply(raw, self.sigma, out=raw))

    def measure(self, k: int, pose: FloatArray) -> FloatArray:
        return self._noise.at(k) + pose      # chunks hold sigma * N(0, 1)

    @property
    def stream(self) -> _Chunked:
        """The chunked noise sigma * N(0, 1), ``(chunk, robots, 3)``: measured = it + true."""
        return self._noise


class WheelSlip:
    """v_exec = (1 - s_v[k]) v, omega_exec = (1 - s_w[k]) omega.

    Per trial S_v, S_w ~ U(slip_low, slip_high) once; per step s[k] = clip(S + N(0, jitter^2), 0,
    slip_max).
    """

    def __init__(self, scenario: ScenarioParams, gens: Sequence[np.random.Generator]) -> None:
        self.scenario = scenario
        self.mean = np.stack([g.uniform(scenario.slip_low, scenario.slip_high, size=2)
                              for g in gens]) if gens else np.empty((0, 2))
        self._slip = _Chunked(gens, 2, self._to_slip)

    def _to_slip(self, raw: FloatArray) -> None:
        """Chunk of normals (chunk, N, 2) -> clip(S + jitter z, 0, slip_max), in place."""
        sc = self.scenario
        np.multiply(raw, sc.slip_jitter, out=raw)
        raw += self.mean[None, :, :]
        np.maximum(raw, 0.0, out=raw)
        np.minimum(raw, sc.slip_max, out=raw)

    def actuate(self, k: int, cmd: FloatArray) -> FloatArray:
        return (1.0 - self._slip.at(k)) * cmd

    @property
    def stream(self) -> _Chunked:
        """The chunked slip s, ``(chunk, robots, 2)``: executed = (1 - s) commanded."""
        return self._slip


class DisturbanceSource(Protocol):
    """What the simulator needs of a batch's disturbances (``Disturbances`` or a composition of
    several, e.g. the study's batches that span scenarios)."""

    @property
    def n(self) -> int: ...

    def measure(self, k: int, pose: FloatArray) -> FloatArray: ...

    def actuate(self, k: int, cmd: FloatArray) -> FloatArray: ...


class Disturbances:
    """The disturbance pipeline of a batch of trials (one robot per trial)."""

    def __init__(self, scenario: ScenarioParams, *, trajectory: str, trials: Sequence[int],
                 base_seed: int = 0) -> None:
        self.scenario = scenario
        self.trials = [int(j) for j in trials]
        self.measurement: list[MeasurementModel] = []
        self.actuation: list[ActuationModel] = []
        if scenario.noise:
            gens = [np.random.default_rng(stream_seed(base_seed, trajectory, j, _NOISE_STREAM))
                    for j in self.trials]
            self.measurement.append(GaussianNoise(scenario, gens))
        if scenario.slip:
            gens = [np.random.default_rng(stream_seed(base_seed, trajectory, j, _SLIP_STREAM))
                    for j in self.trials]
            self.actuation.append(WheelSlip(scenario, gens))

    @property
    def n(self) -> int:
        return len(self.trials)

    def measure(self, k: int, pose: FloatArray) -> FloatArray:
        for m in self.measurement:
            pose = m.measure(k, pose)
        return pose

    def actuate(self, k: int, cmd: FloatArray) -> FloatArray:
        for a in self.actuation:
            cmd = a.actuate(k, cmd)
        return cmd

    def pose_covariance(self) -> FloatArray:
        """Diagonal (x, y, theta) variance of the measurement noise (for nav_msgs covariance)."""
        sc = self.scenario
        if not sc.noise:
            return np.zeros(3)
        return np.array([sc.sigma_xy ** 2, sc.sigma_xy ** 2, sc.sigma_theta ** 2])
