"""Pure pursuit (Coulter, "Implementation of the Pure Pursuit Path Tracking Algorithm",
CMU-RI-TR-92-01, 1992), on the path geometry of the reference.

Goal point: the point of the path at arc length ``s_c + L_d`` past the robot's closest point
(progress-tracked, see :mod:`pkblc_ros.core.laws._geometric`), clamped to the path end. In the
robot's body frame the goal is ``(x_l, y_l)`` (forward, left) at distance ``l``; the arc through
the robot tangent to its heading and through the goal has curvature (Coulter eq. 1)::

    kappa = 2 y_l / l^2

and the law commands::

    v     = v_c + k_s (s_clock - s_c)     (v_c: reference speed at the closest point)
    omega = v kappa

Near the path end the goal clamps to the end point and comes closer than ``L_d``; the denominator
is then floored at ``(L_d / 2)^2`` so that omega stays bounded as the robot reaches the end.
Signs: y_l > 0 (goal to the left) turns left (omega > 0 for v > 0). Not model based, no exact
feedforward: on a curved path the chord to the goal differs from the tangent arc of omega_d.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.laws._geometric import body_point, PathFollower, PathFollowerParams, PF
from pkblc_ros.core.laws.base import Reference, State, stack_cmd
from pkblc_ros.core.params import spec

GOAL_FLOOR = 0.5
"""Floor of the goal distance in the curvature, as a fraction of the lookahead distance."""


@dataclasses.dataclass(frozen=True)
class PurePursuitParams(PathFollowerParams):
    """Lookahead distance and the shared geometric-law fields."""

    PREFIX = 'pure_pursuit'

    lookahead: float = spec(
        0.4242640687119285,
        description='lookahead distance L_d along the path from the closest point', unit='m',
        gt=0.0)


def pursuit_curvature(pose: FloatArray, goal: FloatArray, lookahead: FloatArray) -> FloatArray:
    """kappa = 2 y_l / max(l^2, (GOAL_FLOOR L_d)^2) of the goal (N, 2) seen from pose (N, 3)."""
    x_l, y_l = body_point(pose, goal)
    floor = GOAL_FLOOR * lookahead
    return 2.0 * y_l / np.maximum(x_l * x_l + y_l * y_l, floor * floor)


class Pursuit(PathFollower[PF]):
    """Pure pursuit's step, whatever rule sets the lookahead distance."""

    def lookahead_distance(self, v: FloatArray) -> FloatArray:
        """L_d for the commanded speed v."""
        raise NotImplementedError

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        prog, new_state = self.progress(t, pose, ref, state)
        dist = self.lookahead_distance(prog.v)
        goal = self.lookahead_point(ref.geometry, prog.closest, dist)
        omega = prog.v * pursuit_curvature(pose, goal, dist)
        return stack_cmd(prog.v, omega), new_state


class PurePursuit(Pursuit[PurePursuitParams]):
    """Classic pure pursuit with a fixed lookahead distance."""

    name = 'pure_pursuit'
    Params = PurePursuitParams

    def lookahead_distance(self, v: FloatArray) -> FloatArray:
        """L_d for the commanded speed v (constant here)."""
        return np.full(v.shape, self.params.lookahead)
