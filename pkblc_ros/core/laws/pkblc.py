"""P-KBLC: preview-kinematic backstepping Lyapunov control (the seed paper, section IV).

A Kanayama-style law (Kanayama, Kimura, Miyazaki, Noguchi, ICRA 1990) on the body-frame error of
section III::

    v     = v_d cos(e_theta) + k_x e_x                                  (IV, eq. 1)
    omega = omega_d + v_d (k_y e_y + k_theta sin(e_theta))              (IV, eq. 2)

Lyapunov function (section 4.1) and its derivative along the nominal closed loop::

    V     = e_x^2 / 2 + e_y^2 / 2 + (1 - cos(e_theta)) / k_y
    V_dot = -k_x e_x^2 - v_d (k_theta / k_y) sin^2(e_theta)  <= 0

Derivation (check of the paper's signs): with e_x' = v_d cos e_theta - v + omega e_y,
e_y' = v_d sin e_theta - omega e_x, e_theta' = omega_d - omega, the omega e_x e_y terms cancel, the
v-term gives -k_x e_x^2, and (sin e_theta / k_y)(omega_d - omega) = -v_d e_y sin e_theta
- v_d (k_theta / k_y) sin^2 e_theta, whose first part cancels e_y v_d sin e_theta.

What this proves, and under which conditions (the paper states the result without them):

* V_dot <= 0 is only negative SEMI-definite: it contains neither e_y nor, where v_d = 0, e_theta.
  It alone gives boundedness (every error stays in the level set V <= V(0)), not convergence.
* Convergence of e_x and sin(e_theta) to 0, and then of e_y (from e_theta' -> 0), needs Barbalat's
  lemma: v_d >= v_min > 0 and v_d, omega_d and their derivatives bounded, so that V_ddot is
  bounded (V_dot uniformly continuous). It holds on the protocol's five trajectories (the
  speed never drops to 0), not for a reference that stops.
* Guaranteed convergence needs V(0) < 2 / k_y (0.08 at k_y = 25): the heading term
  (1 - cos e_theta) / k_y reaches 2 / k_y only at e_theta = pi, so V(t) <= V(0) < 2 / k_y keeps
  |e_theta| < pi, where sin(e_theta) = 0 means e_theta = 0. Outside it, (0, 0, pi) is an
  (unstable) equilibrium: the law drives the reference backwards, v = -v_d, omega = omega_d.
* Under slip or any other disturbance the nominal closed loop is not the real one: only
  ultimate boundedness holds (the errors settle in a neighbourhood set by the disturbance), and
  the discrete 50 Hz loop with saturation follows the continuous argument only approximately.

``test/unit/test_lyapunov_conditions.py`` runs inside and outside V(0) < 2 / k_y and shows what
is guaranteed and what is only observed.

Gain scheduling (section 4.2) keeps k_y constant so V is unchanged and the bound holds pointwise::

    k_x(e_x) = k_x0 + k_x1 |e_x|,   k_theta(e_theta) = k_theta0 + k_theta1 |e_theta|

The nominal (unscheduled) law is ``k_x1 = k_theta1 = 0``.
"""
from __future__ import annotations

import dataclasses
from typing import Protocol

import numpy as np

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.laws.base import Law, Reference, State, stack_cmd
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.tracking import body_errors


@dataclasses.dataclass(frozen=True)
class PkblcParams(Params):
    """Gains of P-KBLC. All positive (non-negative for the scheduling slopes)."""

    PREFIX = 'pkblc'

    k_x0: float = spec(5.792410289964888, description='longitudinal gain at zero error, k_x(0); '
                       'v += k_x e_x (sec. IV eq. 1, 4.2)', unit='1/s', gt=0.0)
    k_x1: float = spec(2.89914643718792, description='slope of the scheduled longitudinal gain, '
                       'k_x = k_x0 + k_x1 |e_x| (sec. 4.2); 0 = nominal law', unit='1/(m s)',
                       gt_eq=0.0)
    k_y: float = spec(
        25.580199972045648, description='lateral gain (constant, sec. 4.2: gamma_y); '
        'omega += v_d k_y e_y', unit='1/m^2', gt=0.0)
    k_theta0: float = spec(4.841334332331899, description='heading gain at zero error; '
                           'omega += v_d k_theta sin(e_theta)', unit='1/m', gt=0.0)
    k_theta1: float = spec(1.6820188242449008, description='slope of the scheduled heading gain, '
                           'k_theta = k_theta0 + k_theta1 |e_theta| (sec. 4.2); 0 = nominal law',
                           unit='1/(m rad)', gt_eq=0.0)


def lyapunov(e_x: FloatArray, e_y: FloatArray, e_theta: FloatArray, k_y: float) -> FloatArray:
    """V = e_x^2 / 2 + e_y^2 / 2 + (1 - cos e_theta) / k_y (section 4.1)."""
    return 0.5 * (e_x * e_x + e_y * e_y) + (1.0 - np.cos(e_theta)) / k_y


class PkblcGains(Protocol):
    """The five gains of P-KBLC's error feedback (:class:`PkblcParams`, and the P-KBLC part of
    the laws built on it)."""

    @property
    def k_x0(self) -> float: ...
    @property
    def k_x1(self) -> float: ...
    @property
    def k_y(self) -> float: ...
    @property
    def k_theta0(self) -> float: ...
    @property
    def k_theta1(self) -> float: ...


def scheduled_gains(e_x: FloatArray, e_theta: FloatArray,
                    gains: PkblcGains) -> tuple[FloatArray, FloatArray]:
    """The scheduled gains of section 4.2.

    Parameters
    ----------
    e_x, e_theta : FloatArray
        Body-frame along-track (m) and heading (rad) errors, ``(N,)``.
    gains : PkblcGains
        ``k_x0, k_x1, k_theta0, k_theta1`` are read.

    Returns
    -------
    k_x, k_theta : FloatArray
        ``k_x0 + k_x1 |e_x|`` and ``k_theta0 + k_theta1 |e_theta|``, ``(N,)``.
    """
    return (gains.k_x0 + gains.k_x1 * np.abs(e_x),
            gains.k_theta0 + gains.k_theta1 * np.abs(e_theta))


def feedback(e_x: FloatArray, e_y: FloatArray, e_theta: FloatArray, v_d: FloatArray,
             omega_d: FloatArray, gains: PkblcGains
             ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """P-KBLC's command at the body-frame errors (section IV, eqs. 1-2, scheduled gains).

    Parameters
    ----------
    e_x, e_y, e_theta : FloatArray
        Body-frame errors (m, m, rad), ``(N,)``.
    v_d, omega_d : FloatArray
        Reference speed (m/s) and turn rate (rad/s), scalars or ``(N,)``.
    gains : PkblcGains
        The law's gains.

    Returns
    -------
    v, omega : FloatArray
        ``v_d cos(e_theta) + k_x(e_x) e_x`` and ``omega_d + v_d sigma``, ``(N,)``.
    sigma : FloatArray
        The turn law's error signal ``k_y e_y + k_theta(e_theta) sin(e_theta)`` (1/m), ``(N,)``.
    """
    k_x, k_th = scheduled_gains(e_x, e_theta, gains)
    sigma = gains.k_y * e_y + k_th * np.sin(e_theta)
    return v_d * np.cos(e_theta) + k_x * e_x, omega_d + v_d * sigma, sigma


def lyapunov_rate(e_x: FloatArray, e_theta: FloatArray, v_d: FloatArray,
                  params: PkblcGains) -> FloatArray:
    """Nominal V_dot = -k_x(e_x) e_x^2 - v_d (k_theta(e_theta) / k_y) sin^2(e_theta) (sec. 4.2)."""
    k_x, k_th = scheduled_gains(e_x, e_theta, params)
    s = np.sin(e_theta)
    return -k_x * e_x * e_x - v_d * (k_th / params.k_y) * s * s


class Pkblc(Law[PkblcParams]):
    """P-KBLC (nominal and gain-scheduled)."""

    name = 'pkblc'
    Params = PkblcParams
    row_times = True

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        p = self.params
        r = ref.sample
        e_x, e_y, e_th = body_errors(pose, r)
        v, omega, _ = feedback(e_x, e_y, e_th, r.v, r.omega, p)
        return stack_cmd(v, omega), state

    def lyapunov(self, errors: tuple[FloatArray, FloatArray, FloatArray]) -> FloatArray:
        k_y = self.params.k_y
        return lyapunov(errors[0], errors[1], errors[2], k_y)

    def lyapunov_rate(self, errors: tuple[FloatArray, FloatArray, FloatArray],
                      v_d: FloatArray) -> FloatArray:
        return lyapunov_rate(errors[0], errors[2], v_d, self.params)
