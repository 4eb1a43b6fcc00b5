"""Sliding-mode control with a boundary layer on the body-frame error (kinematic level).

After the structure of Yang & Kim, "Sliding mode control for trajectory tracking of nonholonomic
wheeled mobile robots", IEEE Trans. Robotics and Automation 15(3):578-587, 1999: one surface on the
longitudinal error and one that couples the heading error to the lateral error, so that on the
surface the lateral error decays; a saturation ``sat(s / phi)`` (boundary layer, Slotine & Li,
*Applied Nonlinear Control*, 1991, sec. 7.3) replaces ``sign(s)`` to limit chattering. Yang & Kim
write their surfaces on error rates and design torque-level (acceleration) inputs; the seed paper
compares velocity-level laws, so this is the first-order, velocity-level member of that family,
derived here on the error model of the seed paper (section III)::

    e_x' = v_d cos(e_theta) - v + omega e_y,   e_y' = v_d sin(e_theta) - omega e_x,
    e_theta' = omega_d - omega

Surfaces (``beta`` is the lateral term; ``beta' = k_0 / (1 + (k_0 e_y)^2)``)::

    s_1 = e_x
    s_2 = e_theta + beta(e_y),   beta(e_y) = arctan(k_0 e_y)

On ``s_2 = 0`` and ``s_1 = 0``: ``e_y' = -v_d sin(arctan(k_0 e_y))``, so e_y decays for v_d > 0
(sign: e_y > 0 means the reference is to the left, the surface asks for e_theta < 0, i.e. a heading
turned left of the reference direction).

Reaching law ``s_i' = -q_i s_i - p_i sat(s_i / phi_i)`` (proportional plus boundary-layer
switching term), ``sat(z) = clip(z, -1, 1)``. Solving for the inputs::

    omega = omega_d + beta'(e_y) v_d sin(e_theta) + q_2 s_2 + p_2 sat(s_2 / phi_2)
    v     = v_d cos(e_theta) + omega e_y + q_1 s_1 + p_1 sat(s_1 / phi_1)

The exact s_2' also holds ``-beta'(e_y) omega e_x``; it is left out of omega (including it would
divide by ``1 + beta' e_x``, singular for ``e_x <= -1/k_0``) and acts as a matched perturbation
that vanishes with s_1 = e_x and is dominated by the switching gain p_2 near the surface. Zero
error gives exactly (v_d, omega_d) (``sat(0) = 0``). Signs: every gain is positive.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from pkblc_ros.core.arrays import clip, FloatArray
from pkblc_ros.core.laws.base import Law, Reference, State, stack_cmd
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.tracking import body_errors


@dataclasses.dataclass(frozen=True)
class SlidingModeParams(Params):
    """Surface slope, reaching-law gains and boundary-layer widths."""

    PREFIX = 'sliding_mode'

    k_0: float = spec(
        4.142795305300394, description='lateral slope of the surface s_2 = e_theta + '
        'arctan(k_0 e_y)', unit='1/m', gt=0.0)
    q_1: float = spec(3.160312270993042, description='proportional reaching gain on s_1 = e_x '
                      '(v += q_1 s_1)', unit='1/s', gt_eq=0.0)
    p_1: float = spec(
        0.04559390358518164, description='switching gain on s_1 (v += p_1 sat(s_1 / phi_1))',
        unit='m/s', gt_eq=0.0)
    phi_1: float = spec(0.05, description='boundary-layer width of s_1', unit='m', gt=0.0)
    q_2: float = spec(
        1.754479584594346, description='proportional reaching gain on s_2 (omega += q_2 s_2)',
        unit='1/s', gt_eq=0.0)
    p_2: float = spec(
        0.07312680239913776, description='switching gain on s_2 (omega += p_2 sat(s_2 / phi_2))',
        unit='rad/s', gt_eq=0.0)
    phi_2: float = spec(0.1, description='boundary-layer width of s_2', unit='rad', gt=0.0)


def sat(z: FloatArray) -> FloatArray:
    """Boundary-layer saturation sat(z) = clip(z, -1, 1) (replaces sign(z))."""
    return clip(z, -1.0, 1.0)


def surfaces(e_x: FloatArray, e_y: FloatArray, e_theta: FloatArray,
             k_0: float) -> tuple[FloatArray, FloatArray]:
    """(s_1, s_2) = (e_x, e_theta + arctan(k_0 e_y))."""
    return e_x, e_theta + np.arctan(k_0 * e_y)


class SlidingMode(Law[SlidingModeParams]):
    """Boundary-layer sliding-mode tracking law (velocity level)."""

    name = 'sliding_mode'
    Params = SlidingModeParams
    row_times = True
    has_feedforward = True
    model_based = True

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        p = self.params
        r = ref.sample
        e_x, e_y, e_th = body_errors(pose, r)
        s_1, s_2 = surfaces(e_x, e_y, e_th, p.k_0)
        ky = p.k_0 * e_y
        beta_dot = p.k_0 / (1.0 + ky * ky)
        omega = r.omega + (beta_dot * (r.v * np.sin(e_th)) + p.q_2 * s_2
                           + p.p_2 * sat(s_2 / p.phi_2))
        v = r.v * np.cos(e_th) + (omega * e_y + p.q_1 * s_1 + p.p_1 * sat(s_1 / p.phi_1))
        return stack_cmd(v, omega), state
