"""Adaptive pure pursuit: pure pursuit with a speed-adaptive lookahead distance.

Coulter 1992 (CMU-RI-TR-92-01) with the lookahead scheduled on speed, as in the regulated /
adaptive pure pursuit of Macenski, Singh, Martin, Gines, "Regulated Pure Pursuit for Robot Path
Tracking", Autonomous Robots 47, 2023 (nav2's ``use_velocity_scaled_lookahead_dist``)::

    L_d   = clip(L_0 + k_v |u|, L_min, L_max)
    kappa = 2 y_l / max(l^2, (L_d / 2)^2),    omega = v kappa

with the goal point at arc length ``s_c + L_d`` (see :mod:`.pure_pursuit` and :mod:`._geometric`).
Faster motion looks further ahead (smoother, cuts corners more); slow motion looks closer
(tighter). No exact feedforward. Two laws:

* ``adaptive_pure_pursuit`` keeps to the clock, ``v = max(0, v_c + k_s ds + k_i I)``, and schedules
  the lookahead on the measured speed ``u`` (the speed sent last step, as nav2 schedules it on
  the odometry speed);
* ``adaptive_pure_pursuit_classic`` keeps no time, ``v = v_c``, and schedules on ``u = v``, this
  step's commanded speed.
"""
from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from pkblc_ros.core.arrays import clip, FloatArray
from pkblc_ros.core.laws._geometric import (i_max_spec, k_i_spec, k_s_spec, PathFollowerParams,
                                            TimedPathFollower, TimedPathFollowerParams)
from pkblc_ros.core.laws.pure_pursuit import Pursuit
from pkblc_ros.core.params import spec


def _l0(default: float) -> Any:
    return spec(default, description='lookahead at zero speed L_0 (L_d = L_0 + k_v |v|, '
                'clipped)', unit='m', gt_eq=0.0)


def _kv(default: float) -> Any:
    return spec(default, description='lookahead per unit speed (L_d = L_0 + k_v |v|)', unit='s',
                gt_eq=0.0)


def _lmin(default: float) -> Any:
    return spec(default, description='lower clip L_min of the lookahead', unit='m', gt=0.0)


def _lmax(default: float) -> Any:
    return spec(default, description='upper clip L_max of the lookahead', unit='m', gt=0.0)


def _check_clips(prefix: str, lo: float, hi: float) -> list[str]:
    if lo > hi:
        return [f'{prefix}.lookahead_min with value {lo!r} must be less than or equal to '
                f'{prefix}.lookahead_max ({hi!r})']
    return []


@dataclasses.dataclass(frozen=True)
class AdaptivePurePursuitClassicParams(PathFollowerParams):
    """Speed-scheduled lookahead and the shared geometric-law fields."""

    PREFIX = 'adaptive_pure_pursuit_classic'

    lookahead_0: float = _l0(0.3)
    k_v: float = _kv(0.5)
    lookahead_min: float = _lmin(0.15)
    lookahead_max: float = _lmax(0.5)

    def _check(self) -> list[str]:
        return _check_clips(self.PREFIX, self.lookahead_min, self.lookahead_max)


@dataclasses.dataclass(frozen=True)
class AdaptivePurePursuitParams(TimedPathFollowerParams):
    """Speed-scheduled lookahead and the speed loop on the along-track lag."""

    PREFIX = 'adaptive_pure_pursuit'

    k_s: float = k_s_spec(2.7020156450456114)
    k_i: float = k_i_spec(0.10807347093705465)
    i_max: float = i_max_spec(0.5)
    lookahead_0: float = _l0(0.12030164881602493)
    k_v: float = _kv(0.46912797507846354)
    lookahead_min: float = _lmin(0.15)
    lookahead_max: float = _lmax(1.6095032589462168)

    def _check(self) -> list[str]:
        return _check_clips(self.PREFIX, self.lookahead_min, self.lookahead_max)


def adaptive_lookahead(v: FloatArray, l_0: float, k_v: float, l_min: float,
                       l_max: float) -> FloatArray:
    """L_d = clip(L_0 + k_v |v|, L_min, L_max)."""
    return clip(l_0 + k_v * np.abs(v), l_min, l_max)


class AdaptivePurePursuitClassic(Pursuit[AdaptivePurePursuitClassicParams]):
    """Pure pursuit with L_d = clip(L_0 + k_v |v|, L_min, L_max) (keeps no time)."""

    name = 'adaptive_pure_pursuit_classic'
    Params = AdaptivePurePursuitClassicParams

    def lookahead_distance(self, v: FloatArray) -> FloatArray:
        p = self.params
        return adaptive_lookahead(v, p.lookahead_0, p.k_v, p.lookahead_min, p.lookahead_max)


class AdaptivePurePursuit(TimedPathFollower[AdaptivePurePursuitParams],
                          Pursuit[AdaptivePurePursuitParams]):
    """Adaptive pure pursuit that keeps to the clock, lookahead on the measured speed."""

    name = 'adaptive_pure_pursuit'
    Params = AdaptivePurePursuitParams

    def lookahead_distance(self, v: FloatArray) -> FloatArray:
        p = self.params
        return adaptive_lookahead(v, p.lookahead_0, p.k_v, p.lookahead_min, p.lookahead_max)
