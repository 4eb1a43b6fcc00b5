"""What the geometric laws (pure pursuit, adaptive pure pursuit, Stanley) share.

They follow the PATH GEOMETRY (:class:`~pkblc_ros.core.trajectories.PathGeometry`), not the clock:

* **Progress-tracked closest point.** ``state['segment'] (N,)`` holds the path segment of the
  previous step and is the ``hint`` of ``PathGeometry.closest``, whose search window (the
  segments from 0.1 m behind the hint to 0.25 m ahead of it, counted at the path's mean segment
  length) keeps the progress on the right branch where the path crosses itself (the
  figure-eight). On the first step (``segment = -1``) the progress is initialised either at
  the reference time's point (``initial_search = 'clock'``, the default: a window search around the
  segment of ``geometry.t`` at t) or by a global nearest-point search (``'global'``). The default
  matters at the figure-eight, whose start is its crossing point (the protocol's initial offset
  puts the robot closer to the wrong branch, which a global search picks) and on closed paths
  (circle, ellipse: start and end coincide, and a global search may pick the end).
* **Reference speed at the closest point**: ``v_c = v_d(t_c)``, the trajectory's speed at the time
  ``t_c`` of the closest point. The classic laws (``*_classic``, :class:`PathFollower`) command
  ``v = v_c`` and keep no time: under slip they fall behind the clock and stay behind.
* **Keeping to the clock** (:class:`TimedPathFollower`, the laws without ``_classic``): a speed
  loop on the along-track lag to the timed point, the "virtual vehicle" of Egerstedt, Hu and
  Stotsky ("Path planning and flight controller scheduling for a virtual vehicle", IEEE TAC 46(11),
  2001), as Stanley's authors (Hoffmann et al., ACC 2007) and Autoware's pure pursuit run a
  separate speed controller beside the steering law::

      ds    = s_clock(t) - s_c                 (m; positive when the robot lags the clock)
      I    += ds dt,   |I| <= i_max            (conditional integration, see below)
      v     = max(0, v_c + k_s ds + k_i I)

  ``s_clock(t)`` is the arc length of the timed reference point at t and ``s_c`` that of the
  closest point. The robot never reverses to fall back onto the clock (``v >= 0``): ahead of the
  clock it slows down or waits. The integrator's increment of a step is taken back when the
  command actually sent (:meth:`Law.commanded`: after the floor, saturation and the rate limit)
  falls short of the law's speed in the direction the increment pushed (anti-windup by
  conditional integration). A constant along-track speed loss (a constant slip on v) is removed
  by the integrator: at rest in the loop, ``ds -> 0`` and ``k_i I`` supplies the lost speed.
* **Measured speed**: the laws' lookahead and softening terms are scheduled on the robot's own
  speed, which a pose-only loop knows as the command it sent last step (told by
  :meth:`Law.commanded`; the law's own last speed when a loop does not tell it; 0 at start),
  not on this step's commanded speed (which the lag term would inflate).
* **Lookahead point** at arc length ``s_c + L_d``, clamped to the path end by
  ``PathGeometry.at_arclength``.

These laws have no exact feedforward (``has_feedforward = False``). The classic ones follow only
the geometry (``model_based = False``); the timed ones follow the timed reference as well
(``model_based = True``: they enter the band from the contract's grid of initial errors).
"""
from __future__ import annotations

import dataclasses
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from pkblc_ros.core.arrays import clip, FloatArray
from pkblc_ros.core.laws.base import Law, Reference, State
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.trajectories import Closest, PathGeometry, Trajectory


@dataclasses.dataclass(frozen=True)
class PathFollowerParams(Params):
    """Fields every geometric law has (its own gains follow in the subclass)."""

    initial_search: str = spec('clock', description='first-step closest point: "clock" = '
                               'window search around the reference point at t, "global" = '
                               'nearest point of the whole path', one_of=('clock', 'global'))


def k_s_spec(default: float) -> Any:
    """The along-track lag gain (each timed law declares it with its own tuned default)."""
    return spec(default, description='along-track lag gain, v = v_c + k_s ds + k_i I, '
                'ds = s_clock - s_c', unit='1/s', gt_eq=0.0)


def k_i_spec(default: float) -> Any:
    """The integral gain on the along-track lag."""
    return spec(default, description='integral gain on the along-track lag, v += k_i I, '
                'I = integral of ds dt', unit='1/s^2', gt_eq=0.0)


def i_max_spec(default: float) -> Any:
    """The clamp on the lag integrator."""
    return spec(default, description='clamp on the lag integrator |I|', unit='m s', gt=0.0)


@dataclasses.dataclass(frozen=True)
class TimedPathFollowerParams(PathFollowerParams):
    """The speed loop on the along-track lag of the timed geometric laws."""

    k_s: float = k_s_spec(3.0)
    k_i: float = k_i_spec(1.0)
    i_max: float = i_max_spec(0.5)


@dataclasses.dataclass(frozen=True)
class Progress:
    """The path quantities of one step for N robots."""

    closest: Closest
    v: FloatArray          # commanded speed, (N,)
    v_ref: FloatArray      # v_d(t_c), (N,)
    omega_ref: FloatArray  # omega_d(t_c), (N,)
    v_sched: FloatArray    # speed the lookahead / softening is scheduled on, (N,)


def _clock_segment(geometry: PathGeometry, t: Any, n: int) -> npt.NDArray[np.intp]:
    """The segment of the reference point at t (a time, or one per robot), for n robots."""
    nseg = len(geometry.seg)
    idx = np.clip(np.searchsorted(geometry.t, t, side='right') - 1, 0, nseg - 1)
    return np.broadcast_to(np.asarray(idx, dtype=np.intp), (n,)).copy()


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
TPF = TypeVar('TPF', bound=TimedPathFollowerParams)


class PathFollower(Law[PF]):
    """Base of the geometric laws: progress state, closest point, speed, lookahead."""

    has_feedforward = False
    model_based = False
    row_times = True

    def init_state(self, n: int) -> State:
        return {'segment': np.full(n, -1, dtype=np.intp)}

    def prepare(self, trajectory: Trajectory, dt: float) -> None:
        """The path's arc-length table built and its compiled queries loaded (or, the first time
        on a machine, compiled: :mod:`~pkblc_ros.core.trajectories.window_kernel`) now, by two
        steps of one robot at the path's start (the first step's search, clock or global, then
        the hinted search of every later step), so that none of a node's control steps waits
        for them."""
        t = trajectory.t_start
        ref = Reference.of(trajectory, t)
        pose = np.array([[ref.sample.x, ref.sample.y, ref.sample.theta]])
        state = self.step(t, pose, ref, self.init_state(1), dt)[1]
        self.step(t, pose, ref, state, dt)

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

    def progress(self, t: float, pose: FloatArray, ref: Reference, state: State,
                 dt: float) -> tuple[Progress, State]:
        """Closest point, reference speed there, commanded speed; and the new state."""
        geometry = ref.geometry
        cl = self.closest(t, pose, geometry, state['segment'])
        v_ref, omega_ref = ref.trajectory.speed_and_turn_rate(cl.t)
        prog = Progress(closest=cl, v=v_ref, v_ref=v_ref, omega_ref=omega_ref, v_sched=v_ref)
        return prog, {'segment': np.asarray(cl.index, dtype=np.intp).copy()}

    @staticmethod
    def lookahead_point(geometry: PathGeometry, cl: Closest,
                        distance: FloatArray) -> FloatArray:
        """Point (N, 2) at arc length s_c + distance, clamped to the path end."""
        return geometry.at_arclength(cl.s + distance)[0]


class TimedPathFollower(PathFollower[TPF]):
    """Base of the timed geometric laws: the classic geometry plus the along-track speed loop."""

    model_based = True

    def init_state(self, n: int) -> State:
        return {'segment': np.full(n, -1, dtype=np.intp), 'integral': np.zeros(n),
                'increment': np.zeros(n), 'v_law': np.zeros(n), 'v_meas': np.zeros(n)}

    def progress(self, t: float, pose: FloatArray, ref: Reference, state: State,
                 dt: float) -> tuple[Progress, State]:
        p = self.params
        geometry = ref.geometry
        cl = self.closest(t, pose, geometry, state['segment'])
        v_ref, omega_ref = ref.trajectory.speed_and_turn_rate(cl.t)
        lag = np.interp(t, geometry.t, geometry.s) - cl.s
        old = state['integral']
        integral = clip(old + lag * dt, -p.i_max, p.i_max)
        v_law = v_ref + p.k_s * lag + p.k_i * old
        prog = Progress(closest=cl, v=np.maximum(v_law, 0.0), v_ref=v_ref, omega_ref=omega_ref,
                        v_sched=state['v_meas'])
        new_state = {'segment': np.asarray(cl.index, dtype=np.intp).copy(),
                     'integral': integral, 'increment': integral - old, 'v_law': v_law,
                     'v_meas': prog.v.copy()}
        return prog, new_state

    def commanded(self, state: State, cmd: FloatArray) -> State:
        """Anti-windup: take back the step's increment where the speed sent fell short of the
        law's in the direction the increment pushed; remember the speed sent."""
        sent = cmd[:, 0]
        short = state['v_law'] - sent
        undo = (np.abs(short) > 1e-12) & (short * state['increment'] > 0.0)
        out = dict(state)
        out['integral'] = np.where(undo, state['integral'] - state['increment'],
                                   state['integral'])
        out['v_meas'] = np.array(sent, dtype=np.float64)
        return out
