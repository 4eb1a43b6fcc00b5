"""What the geometric laws (pure pursuit, adaptive pure pursuit, Stanley) share.

They follow the PATH GEOMETRY (:class:`~pkblc_ros.core.trajectories.PathGeometry`), not the clock:

* **Progress-tracked closest point.** ``state['segment'] (N,)`` holds the path segment of the
  previous step and is the ``hint`` of ``PathGeometry.closest``, whose search window
  (``[s - 0.3 m, s + 1.0 m]``) keeps the progress on the right branch where the path crosses itself
  (the figure-eight). On the first step (``segment = -1``) the progress is initialised either at
  the reference time's point (``initial_search = 'clock'``, the default: a window search around the
  segment of ``geometry.t`` at t) or by a global nearest-point search (``'global'``). The default
  matters at the figure-eight, whose start is its crossing point (the protocol's initial offset
  puts the robot closer to the wrong branch, which a global search picks) and on closed paths
  (circle, ellipse: start and end coincide, and a global search may pick the end).
* **Reference speed at the closest point**: ``v_c = v_d(t_c)``, the trajectory's speed at the time
  ``t_c`` of the closest point.
* **Optional along-track timing term** (beyond the classic laws, docs/protocol.md 'Laws')::

      v = v_c + k_s (s_clock(t) - s_c)

  where ``s_clock(t)`` is the arc length of the timed reference point at t and ``s_c`` that of the
  closest point (metres; positive when the robot lags the clock). ``k_s = 0`` (default) is the
  classic law, which keeps no time.
* **Lookahead point** at arc length ``s_c + L_d``, clamped to the path end by
  ``PathGeometry.at_arclength``.

These laws have no exact feedforward (``has_feedforward = False``) and are not model based.
"""
from __future__ import annotations

import dataclasses
from typing import TypeVar

import numpy as np
import numpy.typing as npt

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.laws.base import Law, Reference, State
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.trajectories import Closest, PathGeometry, Trajectory


@dataclasses.dataclass(frozen=True)
class PathFollowerParams(Params):
    """Fields every geometric law has (its own gains follow in the subclass)."""

    k_s: float = spec(0.0, description='along-track timing gain, v = v_c + k_s (s_clock - s_c); '
                      '0 = the classic law, which keeps no time', unit='1/s', gt_eq=0.0)
    initial_search: str = spec('clock', description='first-step closest point: "clock" = '
                               'window search around the reference point at t, "global" = '
                               'nearest point of the whole path', one_of=('clock', 'global'))


@dataclasses.dataclass(frozen=True)
class Progress:
    """The path quantities of one step for N robots."""

    closest: Closest
    v: FloatArray          # commanded speed: v_c + k_s (s_clock - s_c), (N,)
    v_ref: FloatArray      # v_d(t_c), (N,)
    omega_ref: FloatArray  # omega_d(t_c), (N,)


def _clock_segment(geometry: PathGeometry, t: float, n: int) -> npt.NDArray[np.intp]:
    nseg = len(geometry.seg)
    idx = int(np.clip(np.searchsorted(geometry.t, t, side='right') - 1, 0, nseg - 1))
    return np.full(n, idx, dtype=np.intp)


def _select(mask: npt.NDArray[np.bool_], a: Closest, b: Closest) -> Closest:
    """Rows of ``a`` where mask, else of ``b``."""
    return Closest(**{f.name: np.where(mask[:, None] if getattr(a, f.name).ndim == 2 else mask,
                                       getattr(a, f.name), getattr(b, f.name))
                      for f in dataclasses.fields(Closest)})


def body_point(pose: FloatArray, point: FloatArray) -> tuple[FloatArray, FloatArray]:
    """World point (N, 2) in each robot's body frame: (forward, left)."""
    c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
    dx = point[:, 0] - pose[:, 0]
    dy = point[:, 1] - pose[:, 1]
    return c * dx + s * dy, c * dy - s * dx


PF = TypeVar('PF', bound=PathFollowerParams)


class PathFollower(Law[PF]):
    """Base of the geometric laws: progress state, closest point, speed, lookahead."""

    has_feedforward = False
    model_based = False

    def init_state(self, n: int) -> State:
        return {'segment': np.full(n, -1, dtype=np.intp)}

    def prepare(self, trajectory: Trajectory, dt: float) -> None:
        """The path's arc-length table, built now rather than on the first step."""
        trajectory.geometry

    def closest(self, t: float, pose: FloatArray, geometry: PathGeometry,
                segment: npt.NDArray[np.intp]) -> Closest:
        """Closest point with the progress hint (first step: see the module docstring)."""
        xy = pose[:, :2]
        fresh = segment < 0
        if not fresh.any():
            return geometry.closest(xy, segment)
        if self.params.initial_search == 'clock':
            hint = np.where(fresh, _clock_segment(geometry, t, len(xy)), segment)
            return geometry.closest(xy, hint)
        first = geometry.closest(xy)
        if fresh.all():
            return first
        return _select(fresh, first, geometry.closest(xy, np.where(fresh, 0, segment)))

    def progress(self, t: float, pose: FloatArray, ref: Reference,
                 state: State) -> tuple[Progress, State]:
        """Closest point, reference speed there, commanded speed; and the new state."""
        geometry = ref.geometry
        cl = self.closest(t, pose, geometry, state['segment'])
        v_ref, omega_ref = ref.trajectory.speed_and_turn_rate(cl.t)
        k_s = self.params.k_s
        if k_s > 0.0:
            s_clock = np.interp(t, geometry.t, geometry.s)
            v = v_ref + k_s * (s_clock - cl.s)
        else:
            v = v_ref
        prog = Progress(closest=cl, v=v, v_ref=v_ref, omega_ref=omega_ref)
        return prog, {'segment': np.asarray(cl.index, dtype=np.intp).copy()}

    @staticmethod
    def lookahead_point(geometry: PathGeometry, cl: Closest,
                        distance: FloatArray) -> FloatArray:
        """Point (N, 2) at arc length s_c + distance, clamped to the path end."""
        return geometry.at_arclength(cl.s + distance)[0]
