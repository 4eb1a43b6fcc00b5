"""Stanley, adapted to a unicycle (Hoffmann, Tomlin, Montemerlo, Thrun, "Autonomous Automobile
Trajectory Tracking for Off-Road Driving: Controller Design, Experimental Validation and Racing",
American Control Conference 2007; Thrun et al., "Stanley: The robot that won the DARPA Grand
Challenge", J. Field Robotics 23(9), 2006).

The car law steers the front wheels by::

    delta = psi_e + arctan(k e / (k_soft + v))

(psi_e: path heading minus vehicle heading; e: cross-track error of the front axle, positive to
the right of the path so that a positive delta steers back), with a steady-state yaw term for the
path curvature. Adaptation to a unicycle, which has no steering angle and no front axle:

* the reference point is the robot centre and its closest point on the path (progress-tracked,
  :mod:`pkblc_ros.core.laws._geometric`); ``e_ct`` is the signed cross-track offset, positive when
  the robot is LEFT of the path, so the Stanley error is ``e = -e_ct``;
* delta is the heading correction the robot should turn through, applied as a first-order heading
  rate with gain ``k_delta``; the curvature feedforward (Hoffmann's steady-state yaw) is the path
  curvature at the closest point times the commanded speed::

      delta = wrap(theta_p - theta) + arctan(k_e (-e_ct) / (k_soft + |u|))
      omega = k_ff v kappa_c + k_delta delta,     kappa_c = omega_d(t_c) / max(v_d(t_c), 1e-6)

Two laws: ``stanley`` keeps to the clock with the speed loop of :mod:`._geometric`,
``v = max(0, v_c + k_s ds + k_i I)``, and softens with the measured speed ``u`` (the speed sent
last step); ``stanley_classic`` keeps no time, ``v = v_c``, and softens with ``u = v``.

Linearised on a straight path (``psi_e = wrap(theta_p - theta)``, ``e = -e_ct``):
``e' = v psi_e``, ``psi_e' = -k_delta (psi_e + k_e e / (k_soft + v))``, so for k_delta > 0 and
k_e > 0 the cross-track error decays (characteristic polynomial
``s^2 + k_delta s + k_delta k_e v / (k_soft + v)``). No exact feedforward (the closest point of a
polyline, not the timed reference).
"""
from __future__ import annotations

import dataclasses
from typing import Any, TypeVar

import numpy as np

from pkblc_ros.core.arrays import FloatArray, wrap
from pkblc_ros.core.laws._geometric import (i_max_spec, k_i_spec, k_s_spec, PathFollower,
                                            PathFollowerParams, TimedPathFollower,
                                            TimedPathFollowerParams)
from pkblc_ros.core.laws.base import Reference, State, stack_cmd
from pkblc_ros.core.params import spec

_V_EPS = 1e-6


def _k_e(default: float) -> Any:
    return spec(default, description='cross-track gain k in arctan(k e / (k_soft + v))',
                unit='1/s', gt_eq=0.0)


def _k_soft(default: float) -> Any:
    return spec(default, description='softening speed k_soft in arctan(k e / (k_soft + v)) '
                '(keeps the term bounded at low speed)', unit='m/s', gt=0.0)


def _k_delta(default: float) -> Any:
    return spec(default, description='heading-rate gain, omega += k_delta delta', unit='1/s',
                gt=0.0)


def _k_ff(default: float) -> Any:
    return spec(default, description='weight of the path-curvature feedforward omega += k_ff v '
                'kappa_c (1 = Hoffmann steady-state yaw, 0 = none)', unit='1', gt_eq=0.0)


@dataclasses.dataclass(frozen=True)
class StanleyClassicParams(PathFollowerParams):
    """Stanley gains (unicycle adaptation) and the shared geometric-law fields."""

    PREFIX = 'stanley_classic'

    k_e: float = _k_e(1.0)
    k_soft: float = _k_soft(0.11892071150027211)
    k_delta: float = _k_delta(0.75)
    k_ff: float = _k_ff(1.0)


@dataclasses.dataclass(frozen=True)
class StanleyParams(TimedPathFollowerParams, StanleyClassicParams):
    """Stanley gains (unicycle adaptation) and the speed loop on the along-track lag."""

    PREFIX = 'stanley'

    k_s: float = k_s_spec(2.241122844619301)
    k_i: float = k_i_spec(0.21913011222819523)
    i_max: float = i_max_spec(0.5)
    k_e: float = _k_e(1.854683417747981)
    k_soft: float = _k_soft(0.0942735579744754)
    k_delta: float = _k_delta(2.2141979303907084)
    k_ff: float = _k_ff(1.0)


SP = TypeVar('SP', bound=StanleyClassicParams)


class StanleyLaw(PathFollower[SP]):
    """Stanley's step, with or without the clock (the params say which)."""

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        p = self.params
        prog, new_state = self.progress(t, pose, ref, state, dt)
        cl = prog.closest
        v = prog.v
        delta = wrap(cl.heading - pose[:, 2]) + np.arctan(
            p.k_e * (-cl.cross_track) / (p.k_soft + np.abs(prog.v_sched)))
        kappa = prog.omega_ref / np.maximum(prog.v_ref, _V_EPS)
        omega = p.k_ff * v * kappa + p.k_delta * delta
        return stack_cmd(v, omega), new_state


class StanleyClassic(StanleyLaw[StanleyClassicParams]):
    """Stanley law for a unicycle: heading + arctan cross-track correction as a turn rate."""

    name = 'stanley_classic'
    Params = StanleyClassicParams


class Stanley(TimedPathFollower[StanleyParams], StanleyLaw[StanleyParams]):
    """Stanley for a unicycle that keeps to the clock (speed loop on the lag)."""

    name = 'stanley'
    Params = StanleyParams
