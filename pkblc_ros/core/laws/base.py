"""The one contract every tracking law honours (docs/design.md 'The law contract').

A law is a class bound to its frozen, self-validating ``Params`` and the robot model::

    law = make_law('pkblc', {'k_y': 25.0})
    state = law.init_state(n)                                 # dict of (N, ...) arrays
    cmd, state = law.step(t, pose_meas, ref, state, dt)       # cmd (N, 2) = [v, omega]

* ``pose_meas`` is the measured pose ``(N, 3)`` ``[x, y, theta]``; ``ref`` is a :class:`Reference`.
* ``step`` never mutates its inputs and returns a new state; state arrays have the batch as their
  first axis, so robot i of a batch is ``{k: v[i:i+1]}`` and a batch of N equals N single calls.
* Saturation is NOT inside a law: the robot model applies it the same way for every law, then the
  rate limit; a law that needs the command actually sent overrides :meth:`Law.commanded`.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any, cast, ClassVar, Generic, TypeVar

import numpy as np

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.params import Params
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.trajectories import PathGeometry, RefSample, Trajectory

State = dict[str, np.ndarray]


@dataclasses.dataclass(frozen=True)
class Reference:
    """Everything a law may legitimately look at: the sample at t and the whole timed path."""

    t: float
    sample: RefSample
    trajectory: Trajectory

    def at(self, t: Any) -> RefSample:
        """The reference at any other time(s) t' (preview)."""
        return self.trajectory.sample(t)

    @property
    def geometry(self) -> PathGeometry:
        return self.trajectory.geometry

    @classmethod
    def of(cls, trajectory: Trajectory, t: float) -> Reference:
        """The reference of ``trajectory`` at time t (sample fields as plain floats)."""
        return cls(t=float(t), sample=trajectory.sample(np.array([float(t)])).row(0),
                   trajectory=trajectory)


P = TypeVar('P', bound=Params)
"""A law's parameters class."""


class Law(Generic[P]):
    """Base class, generic in its parameters (``class Pkblc(Law[PkblcParams])``): subclasses set
    ``name``, ``Params`` (the class of ``P``), the flags, and implement ``step``."""

    name: ClassVar[str] = ''
    Params: ClassVar[type[Params]]
    has_feedforward: ClassVar[bool] = True
    """Zero tracking error gives exactly (v_d, omega_d)."""
    model_based: ClassVar[bool] = True
    """Follows the timed reference (not only the path geometry)."""
    row_times: ClassVar[bool] = False
    """``step`` also takes one time per robot: ``t`` an ``(N,)`` array and ``ref.sample`` fields
    ``(N,)`` arrays, row i at its own time, each row computed as it would be alone. A loop whose
    rows see different times (the plant's delay groups) then calls the law once per step instead
    of once per group; the others are called per group."""

    def __init__(self, params: P | Mapping[str, Any] | None = None,
                 robot: RobotParams | None = None) -> None:
        made = (self.Params.from_mapping(params or {})
                if params is None or isinstance(params, Mapping) else params)
        if not isinstance(made, self.Params):
            raise TypeError(
                f'{self.name} needs {self.Params.__name__}, got {type(made).__name__}')
        self.params: P = cast(P, made)   # Params is the class of P
        self.robot = robot if robot is not None else RobotParams()

    def init_state(self, n: int) -> State:
        """Initial state of n robots (empty for a stateless law)."""
        return {}

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        raise NotImplementedError

    def commanded(self, state: State, cmd: FloatArray) -> State:
        """Told the command ``(N, 2)`` actually sent for this step (after saturation and the rate
        limit), so laws with integrators can unwind (anti-windup). The loop calls it only when a
        law overrides it; the default keeps the state as it is."""
        return state

    def lyapunov(self, errors: tuple[FloatArray, FloatArray, FloatArray]) -> FloatArray | None:
        """The law's Lyapunov function of the body-frame errors, if it has one."""
        return None

    def lyapunov_rate(self, errors: tuple[FloatArray, FloatArray, FloatArray],
                      v_d: FloatArray) -> FloatArray | None:
        """The nominal time derivative of :meth:`lyapunov` along the closed loop at these errors
        and reference speeds, where the law's proof gives one (None by default)."""
        return None

    def prepare(self, trajectory: Trajectory, dt: float) -> None:
        """Precompute what the law needs per trajectory and period (a gain schedule), so that
        :meth:`step` does no design work; called by a node when a new path is installed, off its
        control thread where it can. The default does nothing; a law that was not prepared
        still works (it designs on demand)."""

    def __repr__(self) -> str:
        return f'{type(self).__name__}({self.params!r})'


def stack_cmd(v: FloatArray, omega: FloatArray) -> FloatArray:
    out = np.empty((v.shape[0], 2))
    out[:, 0] = v
    out[:, 1] = omega
    return out
