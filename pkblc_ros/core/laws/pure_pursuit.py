"""Pure pursuit (Coulter, "Implementation of the Pure Pursuit Path Tracking Algorithm",
CMU-RI-TR-92-01, 1992), on the path geometry of the reference.

Goal point: the point of the path at arc length ``s_c + L_d`` past the robot's closest point
(progress-tracked, see :mod:`pkblc_ros.core.laws._geometric`), clamped to the path end. In the
robot's body frame the goal is ``(x_l, y_l)`` (forward, left) at distance ``l``; the arc through
the robot tangent to its heading and through the goal has curvature (Coulter eq. 1)::

    kappa = 2 y_l / l^2

and the law commands::

    v     = v_c                            (classic: reference speed at the closest point)
    v     = max(0, v_c + k_s ds + k_i I)   (timed: the speed loop of :mod:`._geometric`)
    omega = v kappa

Near the path end the goal clamps to the end point and comes closer than ``L_d``; the denominator
is then floored at ``(L_d / 2)^2`` so that omega stays bounded as the robot reaches the end.
Signs: y_l > 0 (goal to the left) turns left (omega > 0 for v > 0). No exact feedforward: on a
curved path the chord to the goal differs from the tangent arc of omega_d.

Two laws: ``pure_pursuit`` keeps to the clock (:class:`PurePursuit`), ``pure_pursuit_classic``
is Coulter's law, which keeps no time (:class:`PurePursuitClassic`).
"""
from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.laws._geometric import (body_point, i_max_spec, k_i_spec, k_s_spec,
                                            PathFollower, PathFollowerParams, PF,
                                            TimedPathFollower, TimedPathFollowerParams)
from pkblc_ros.core.laws.base import Reference, State, stack_cmd
from pkblc_ros.core.params import spec

GOAL_FLOOR = 0.5
"""Floor of the goal distance in the curvature, as a fraction of the lookahead distance."""


def _lookahead(default: float) -> Any:
    return spec(default, description='lookahead distance L_d along the path from the closest '
                'point', unit='m', gt=0.0)


@dataclasses.dataclass(frozen=True)
class PurePursuitClassicParams(PathFollowerParams):
    """Lookahead distance and the shared geometric-law fields."""

    PREFIX = 'pure_pursuit_classic'

    lookahead: float = _lookahead(0.4242640687119285)


@dataclasses.dataclass(frozen=True)
class PurePursuitParams(TimedPathFollowerParams):
    """Lookahead distance and the speed loop on the along-track lag."""

    PREFIX = 'pure_pursuit'

    k_s: float = k_s_spec(5.889608393850865)
    k_i: float = k_i_spec(0.10581345055025151)
    i_max: float = i_max_spec(0.5)
    lookahead: float = _lookahead(0.30311908216624334)


def pursuit_curvature(pose: FloatArray, goal: FloatArray, lookahead: FloatArray) -> FloatArray:
    """kappa = 2 y_l / max(l^2, (GOAL_FLOOR L_d)^2) of the goal (N, 2) seen from pose (N, 3)."""
    x_l, y_l = body_point(pose, goal)
    floor = GOAL_FLOOR * lookahead
    return 2.0 * y_l / np.maximum(x_l * x_l + y_l * y_l, floor * floor)


class Pursuit(PathFollower[PF]):
    """Pure pursuit's step, whatever rule sets the lookahead distance."""

    def lookahead_distance(self, v: FloatArray) -> FloatArray:
        """L_d for the speed v it is scheduled on."""
        raise NotImplementedError

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        prog, new_state = self.progress(t, pose, ref, state, dt)
        dist = self.lookahead_distance(prog.v_sched)
        goal = self.lookahead_point(ref.geometry, prog.closest, dist)
        omega = prog.v * pursuit_curvature(pose, goal, dist)
        return stack_cmd(prog.v, omega), new_state


class PurePursuitClassic(Pursuit[PurePursuitClassicParams]):
    """Classic pure pursuit with a fixed lookahead distance (keeps no time)."""

    name = 'pure_pursuit_classic'
    Params = PurePursuitClassicParams

    def lookahead_distance(self, v: FloatArray) -> FloatArray:
        """L_d (constant)."""
        return np.full(v.shape, self.params.lookahead)


class PurePursuit(TimedPathFollower[PurePursuitParams], Pursuit[PurePursuitParams]):
    """Pure pursuit with a fixed lookahead that keeps to the clock (speed loop on the lag)."""

    name = 'pure_pursuit'
    Params = PurePursuitParams

    def lookahead_distance(self, v: FloatArray) -> FloatArray:
        """L_d (constant)."""
        return np.full(v.shape, self.params.lookahead)
