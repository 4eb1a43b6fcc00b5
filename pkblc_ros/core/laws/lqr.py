"""LQR: discrete linear-quadratic regulator on the linearised body-frame error model.

Standard design for the unicycle tracking problem (Kanayama et al. 1990's error model, linearised
as in e.g. Klancar, Zdesar, Blazic, Skrjanc, *Wheeled Mobile Robotics*, 2017, sec. 3.3; the seed
paper's baseline 'LQR', section VI).

Error model (seed paper, section III), with inputs ``u1 = v_d cos(e_theta) - v`` and
``u2 = omega_d - omega``::

    e_x'     = v_d cos(e_theta) - v + omega e_y = u1 + omega_d e_y - u2 e_y
    e_y'     = v_d sin(e_theta) - omega e_x
    e_theta' = omega_d - omega = u2

Linearised around zero error and zero input (the ``u2 e_y`` and ``u2 e_x`` products are second
order, ``sin e_theta ~ e_theta``)::

    e' = A e + B u,   A = [[0, w_d, 0], [-w_d, 0, v_d], [0, 0, 0]],   B = [[1, 0], [0, 0], [0, 1]]

Exact zero-order-hold discretisation over the control period dt (matrix exponential of the
augmented matrix)::

    expm([[A, B], [0, 0]] dt) = [[A_d, B_d], [0, I]]

Discrete algebraic Riccati equation (scipy.linalg.solve_discrete_are) with
``Q = diag(q_x, q_y, q_theta)``, ``R = diag(r_v, r_omega)``::

    P = A_d' P A_d - A_d' P B_d (R + B_d' P B_d)^-1 B_d' P A_d + Q
    K = (R + B_d' P B_d)^-1 B_d' P A_d,      u = -K e

so that (signs: ``v = v_d cos e_theta - u1``, ``omega = omega_d - u2``)::

    v     = v_d cos(e_theta) + K[0] . e
    omega = omega_d + K[1] . e

Zero error gives exactly (v_d, omega_d) (feedforward). The gain depends only on
(v_d, omega_d, dt) and the weights, which every robot of a batch shares (the reference is common);
it is computed once per distinct key and kept in an LRU cache, so a batch, and every later trial on
the same reference, reuses it: no Riccati solve per robot per step.

Controllability: with v_d = 0 and omega_d = 0 the lateral error is not controllable (the pair
(A, B) loses rank), so the linearisation uses ``v_lin = max(v_d, v_floor)``; the feedforward still
uses the true v_d. With ``v_lin > 0`` the pair is controllable for every omega_d.
"""
from __future__ import annotations

import dataclasses
import functools

import numpy as np
from scipy.linalg import expm, solve_discrete_are

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.laws.base import Law, Reference, State, stack_cmd
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.tracking import body_errors

_CACHE_SIZE = 65536


@dataclasses.dataclass(frozen=True)
class LqrParams(Params):
    """Weights of the discrete LQR and the linearisation floor."""

    PREFIX = 'lqr'

    q_x: float = spec(
        23.78414230005442, description='state weight Q[0, 0] on the longitudinal error e_x',
        unit='1/m^2', gt=0.0)
    q_y: float = spec(
        84.08964152537145, description='state weight Q[1, 1] on the lateral error e_y',
        unit='1/m^2', gt=0.0)
    q_theta: float = spec(0.125, description='state weight Q[2, 2] on the heading error e_theta',
                          unit='1/rad^2', gt=0.0)
    r_v: float = spec(1.0, description='input weight R[0, 0] on u1 = v_d cos e_theta - v',
                      unit='s^2/m^2', gt=0.0)
    r_omega: float = spec(1.0, description='input weight R[1, 1] on u2 = omega_d - omega',
                          unit='s^2/rad^2', gt=0.0)
    v_floor: float = spec(0.05, description='floor on v_d in the linearisation, '
                          'v_lin = max(v_d, v_floor), so (A, B) stays controllable', unit='m/s',
                          gt=0.0)


def error_model(v_d: float, omega_d: float) -> tuple[FloatArray, FloatArray]:
    """Continuous linearised error model (A (3, 3), B (3, 2)) around (v_d, omega_d)."""
    a = np.array([[0.0, omega_d, 0.0], [-omega_d, 0.0, v_d], [0.0, 0.0, 0.0]])
    b = np.array([[1.0, 0.0], [0.0, 0.0], [0.0, 1.0]])
    return a, b


def discretize(a: FloatArray, b: FloatArray, dt: float) -> tuple[FloatArray, FloatArray]:
    """Exact zero-order-hold discretisation: expm of the augmented matrix [[A, B], [0, 0]] dt."""
    n, m = b.shape
    aug = np.zeros((n + m, n + m))
    aug[:n, :n] = a
    aug[:n, n:] = b
    phi = expm(aug * dt)
    return phi[:n, :n], phi[:n, n:]


@functools.lru_cache(maxsize=_CACHE_SIZE)
def _gain_cached(v_lin: float, omega_d: float, dt: float, q: tuple[float, float, float],
                 r: tuple[float, float]) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    a_d, b_d = discretize(*error_model(v_lin, omega_d), dt)
    q_m, r_m = np.diag(q), np.diag(r)
    p = solve_discrete_are(a_d, b_d, q_m, r_m)
    k = np.linalg.solve(r_m + b_d.T @ p @ b_d, b_d.T @ p @ a_d)
    for arr in (k, p, a_d, b_d):
        arr.setflags(write=False)
    return k, p, a_d, b_d


def lqr_design(v_d: float, omega_d: float, dt: float,
               params: LqrParams) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(K (2, 3), P (3, 3), A_d, B_d) for the reference (v_d, omega_d) and period dt (cached).

    The returned arrays are read-only and shared through the cache.
    """
    v_lin = max(float(v_d), params.v_floor)
    return _gain_cached(v_lin, float(omega_d), float(dt), (params.q_x, params.q_y, params.q_theta),
                        (params.r_v, params.r_omega))


class Lqr(Law):
    """Discrete LQR on the linearised body-frame error, gain scheduled on (v_d, omega_d)."""

    name = 'lqr'
    Params = LqrParams
    has_feedforward = True
    model_based = True

    def _gains(self, v_d: np.ndarray, omega_d: np.ndarray, dt: float, n: int) -> FloatArray:
        """Gain entries for every robot, (6, N) or (6,) when the reference is shared."""
        p: LqrParams = self.params  # type: ignore[assignment]
        if v_d.ndim == 0 and omega_d.ndim == 0:
            return lqr_design(float(v_d), float(omega_d), dt, p)[0].reshape(6)
        vv = np.broadcast_to(v_d, (n,))
        ww = np.broadcast_to(omega_d, (n,))
        out = np.empty((6, n))
        for i in range(n):   # per-robot references: one cached design per distinct pair
            out[:, i] = lqr_design(float(vv[i]), float(ww[i]), dt, p)[0].reshape(6)
        return out

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        r = ref.sample
        v_d = np.asarray(r.v, dtype=np.float64)
        omega_d = np.asarray(r.omega, dtype=np.float64)
        e_x, e_y, e_th = body_errors(pose, r)
        k = self._gains(v_d, omega_d, dt, pose.shape[0])
        v = v_d * np.cos(e_th) + (k[0] * e_x + k[1] * e_y + k[2] * e_th)
        omega = omega_d + (k[3] * e_x + k[4] * e_y + k[5] * e_th)
        return stack_cmd(v, omega), state
