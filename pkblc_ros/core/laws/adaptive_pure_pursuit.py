"""Adaptive pure pursuit: pure pursuit with a speed-adaptive lookahead distance.

Coulter 1992 (CMU-RI-TR-92-01) with the lookahead scheduled on speed, as in the regulated /
adaptive pure pursuit of Macenski, Singh, Martin, Gines, "Regulated Pure Pursuit for Robot Path
Tracking", Autonomous Robots 47, 2023 (nav2's ``use_velocity_scaled_lookahead_dist``)::

    L_d   = clip(L_0 + k_v |v|, L_min, L_max)
    kappa = 2 y_l / max(l^2, (L_d / 2)^2),    omega = v kappa
    v     = v_c + k_s (s_clock - s_c)

with v the commanded speed of this step (reference speed at the closest point plus the optional
timing term) and the goal point at arc length ``s_c + L_d`` (see :mod:`.pure_pursuit` and
:mod:`._geometric`). Faster motion looks further ahead (smoother, cuts corners more); slow motion
looks closer (tighter). Not model based, no exact feedforward.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from pkblc_ros.core.arrays import clip, FloatArray
from pkblc_ros.core.laws._geometric import PathFollowerParams
from pkblc_ros.core.laws.pure_pursuit import Pursuit
from pkblc_ros.core.params import spec


@dataclasses.dataclass(frozen=True)
class AdaptivePurePursuitParams(PathFollowerParams):
    """Speed-scheduled lookahead and the shared geometric-law fields."""

    PREFIX = 'adaptive_pure_pursuit'

    lookahead_0: float = spec(0.3, description='lookahead at zero speed L_0 '
                              '(L_d = L_0 + k_v |v|, clipped)', unit='m', gt_eq=0.0)
    k_v: float = spec(0.5, description='lookahead per unit speed (L_d = L_0 + k_v |v|)',
                      unit='s', gt_eq=0.0)
    lookahead_min: float = spec(0.15, description='lower clip L_min of the lookahead',
                                unit='m', gt=0.0)
    lookahead_max: float = spec(0.5, description='upper clip L_max of the lookahead', unit='m',
                                gt=0.0)

    def _check(self) -> list[str]:
        if self.lookahead_min > self.lookahead_max:
            return [f'{self.PREFIX}.lookahead_min with value {self.lookahead_min!r} must be less '
                    f'than or equal to {self.PREFIX}.lookahead_max ({self.lookahead_max!r})']
        return []


class AdaptivePurePursuit(Pursuit[AdaptivePurePursuitParams]):
    """Pure pursuit with L_d = clip(L_0 + k_v |v|, L_min, L_max)."""

    name = 'adaptive_pure_pursuit'
    Params = AdaptivePurePursuitParams

    def lookahead_distance(self, v: FloatArray) -> FloatArray:
        p = self.params
        return clip(p.lookahead_0 + p.k_v * np.abs(v), p.lookahead_min, p.lookahead_max)
