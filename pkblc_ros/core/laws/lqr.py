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

Discrete algebraic Riccati equation (:func:`solve_dare`, batched structure-preserving doubling;
it agrees with scipy.linalg.solve_discrete_are to ~1e-13) with
``Q = diag(q_x, q_y, q_theta)``, ``R = diag(r_v, r_omega)``::

    P = A_d' P A_d - A_d' P B_d (R + B_d' P B_d)^-1 B_d' P A_d + Q
    K = (R + B_d' P B_d)^-1 B_d' P A_d,      u = -K e

so that (signs: ``v = v_d cos e_theta - u1``, ``omega = omega_d - u2``)::

    v     = v_d cos(e_theta) + K[0] . e
    omega = omega_d + K[1] . e

Zero error gives exactly (v_d, omega_d) (feedforward). The gain depends only on
(v_d, omega_d, dt) and the weights, which every robot of a batch shares (the reference is common);
it is computed once per distinct key and kept in an LRU cache, so a batch, and every later trial on
the same reference, reuses it: no Riccati solve per robot per step. On the first step on a
trajectory the law solves the gains of the whole sampled reference (t_start + k dt) in one batch;
a design is bitwise the same whichever batch computed it, so results never depend on the order.

Controllability: with v_d = 0 and omega_d = 0 the lateral error is not controllable (the pair
(A, B) loses rank), so the linearisation uses ``v_lin = max(v_d, v_floor)``; the feedforward still
uses the true v_d. With ``v_lin > 0`` the pair is controllable for every omega_d.
"""
from __future__ import annotations

import collections
import dataclasses
import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.linalg import expm

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.laws.base import Law, Reference, State, stack_cmd
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.tracking import body_errors

_CACHE_SIZE = 65536
SCHEDULE_POINTS = 4000
"""Most gain-schedule points per prepared path (:meth:`Lqr.prepare`)."""


@dataclasses.dataclass(frozen=True)
class LqrParams(Params):
    """Weights of the discrete LQR and the linearisation floor."""

    PREFIX = 'lqr'

    q_x: float = spec(
        30.171319063248706, description='state weight Q[0, 0] on the longitudinal error e_x',
        unit='1/m^2', gt=0.0)
    q_y: float = spec(
        33.4042843338304, description='state weight Q[1, 1] on the lateral error e_y',
        unit='1/m^2', gt=0.0)
    q_theta: float = spec(
        0.686414941108622, description='state weight Q[2, 2] on the heading error e_theta',
        unit='1/rad^2', gt=0.0)
    r_v: float = spec(1.0, description='input weight R[0, 0] on u1 = v_d cos e_theta - v',
                      unit='s^2/m^2', gt=0.0)
    r_omega: float = spec(
        0.41032517613845265, description='input weight R[1, 1] on u2 = omega_d - omega',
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


def discretize_batch(v: FloatArray, omega: FloatArray,
                     dt: float) -> tuple[FloatArray, FloatArray]:
    """(A_d (M, 3, 3), B_d (M, 3, 2)) of :func:`discretize` for M references at once, in closed
    form (the rotation block of A is ``[[0, w], [-w, 0]]``; with ``c = cos(w dt)``,
    ``s = sin(w dt)``)::

        A_d = [[c, s, v (1 - c) / w], [-s, c, v s / w], [0, 0, 1]]
        B_d = [[s / w, v (w dt - s) / w^2], [-(1 - c) / w, v (1 - c) / w^2], [0, dt]]

    with the series of each ratio where ``|w dt| < 1e-3`` (to rounding there).
    """
    v = np.asarray(v, dtype=np.float64)
    w = np.asarray(omega, dtype=np.float64)
    x = w * dt
    c, s = np.cos(x), np.sin(x)
    small = np.abs(x) < 1e-3
    ws = np.where(small, 1.0, w)
    x2 = x * x
    # s / w, (1 - c) / w, (w dt - s) / w^2, (1 - c) / w^2
    s_w = np.where(small, dt * (1.0 - x2 / 6.0 + x2 * x2 / 120.0), s / ws)
    c_w = np.where(small, dt * x * (0.5 - x2 / 24.0), (1.0 - c) / ws)
    r_w2 = np.where(small, dt * dt * x * (1.0 / 6.0 - x2 / 120.0), (x - s) / (ws * ws))
    c_w2 = np.where(small, dt * dt * (0.5 - x2 / 24.0), (1.0 - c) / (ws * ws))
    m = v.shape[0]
    a_d = np.zeros((m, 3, 3))
    a_d[:, 0, 0], a_d[:, 0, 1], a_d[:, 0, 2] = c, s, v * c_w
    a_d[:, 1, 0], a_d[:, 1, 1], a_d[:, 1, 2] = -s, c, v * s_w
    a_d[:, 2, 2] = 1.0
    b_d = np.zeros((m, 3, 2))
    b_d[:, 0, 0], b_d[:, 0, 1] = s_w, v * r_w2
    b_d[:, 1, 0], b_d[:, 1, 1] = -c_w, v * c_w2
    b_d[:, 2, 1] = dt
    return a_d, b_d


def _mm(a: npt.NDArray[np.floating[Any]], b: npt.NDArray[np.floating[Any]]) -> FloatArray:
    """Stacked matrix product by broadcasting (fixed summation order: bitwise the same result for
    a matrix whatever the batch it is in, unlike BLAS)."""
    out: FloatArray = (a[..., :, :, None] * b[..., None, :, :]).sum(axis=-2)
    return out


def solve_dare(a_d: FloatArray, b_d: FloatArray, q: FloatArray, r: FloatArray, *,
               tol: float = 1e-14, max_iter: int = 100) -> FloatArray:
    """Stabilising solutions P (M, n, n) of M discrete algebraic Riccati equations at once.

    ``P = A' P A - A' P B (R + B' P B)^-1 B' P A + Q`` for each ``A = a_d[m]`` (M, n, n),
    ``B = b_d[m]`` (M, n, k) and diagonal ``Q = diag(q)``, ``R = diag(r)``. Structure-preserving
    doubling (Chu, Fan, Lin, Linear Algebra Appl. 396, 2005)::

        A_0 = A,  G_0 = B R^-1 B',  H_0 = Q,   W_i = I + G_i H_i
        A_i+1 = A_i W_i^-1 A_i,  G_i+1 = G_i + A_i W_i^-1 G_i A_i',
        H_i+1 = H_i + A_i' H_i W_i^-1 A_i

    H_i converges quadratically to P; each equation stops on its own (max |H_i+1 - H_i| <= tol
    max |H_i+1|), so a matrix gets bitwise the same P alone or in any batch.

    Raises
    ------
    ArithmeticError
        If an equation has not converged after ``max_iter`` doublings (no stabilising solution).
    """
    m, n = a_d.shape[0], a_d.shape[-1]
    ak = np.array(a_d, dtype=np.float64)
    gk = _mm(b_d / r, np.swapaxes(b_d, -1, -2))
    hk = np.broadcast_to(np.diag(q), ak.shape).copy()
    eye = np.eye(n)
    out = np.empty_like(ak)
    active = np.arange(m)
    for _ in range(max_iter):
        a, g, h = ak[active], gk[active], hk[active]
        w = eye + _mm(g, h)
        wa = np.linalg.solve(w, a)
        wg = np.linalg.solve(w, g)
        at = np.swapaxes(a, -1, -2)
        h_new = h + _mm(_mm(at, h), wa)
        done = (np.abs(h_new - h).max(axis=(-1, -2))
                <= tol * np.abs(h_new).max(axis=(-1, -2)))
        out[active[done]] = h_new[done]
        keep = ~done
        active = active[keep]
        if active.size == 0:
            return out
        ak[active] = _mm(a[keep], wa[keep])
        gk[active] = g[keep] + _mm(_mm(a[keep], wg[keep]), at[keep])
        hk[active] = h_new[keep]
    raise ArithmeticError(f'DARE: no convergence after {max_iter} doublings for {active.size} '
                          'reference(s); is (A, B) stabilisable?')


Design = tuple[FloatArray, FloatArray, FloatArray, FloatArray]
_CACHE: collections.OrderedDict[tuple[float, float, float, tuple[float, ...], tuple[float, ...]],
                                Design] = collections.OrderedDict()


def _designs(keys: list[tuple[float, float]], dt: float, q: tuple[float, float, float],
             r: tuple[float, float]) -> list[Design]:
    """(K, P, A_d, B_d) of every (v_lin, omega_d) key: cached, the missing ones in one batch."""
    full = [(v, w, dt, q, r) for v, w in keys]
    missing = list(dict.fromkeys(k for k in full if k not in _CACHE))
    if missing:
        pairs = [discretize(*error_model(v, w), dt) for v, w, *_ in missing]
        a_d = np.stack([a for a, _ in pairs])
        b_d = np.stack([b for _, b in pairs])
        q_v, r_v = np.array(q), np.array(r)
        p = solve_dare(a_d, b_d, q_v, r_v)
        btp = _mm(np.swapaxes(b_d, -1, -2), p)
        k = np.linalg.solve(np.diag(r_v) + _mm(btp, b_d), _mm(btp, a_d))
        for i, key in enumerate(missing):
            design = (k[i].copy(), p[i].copy(), pairs[i][0], pairs[i][1])
            for arr in design:
                arr.setflags(write=False)
            _CACHE[key] = design
        while len(_CACHE) > _CACHE_SIZE:
            _CACHE.popitem(last=False)
    return [_CACHE[key] for key in full]


def lqr_design(v_d: float, omega_d: float, dt: float, params: LqrParams) -> Design:
    """(K (2, 3), P (3, 3), A_d, B_d) for the reference (v_d, omega_d) and period dt (cached).

    The returned arrays are read-only and shared through the cache.
    """
    return lqr_designs([v_d], [omega_d], dt, params)[0]


def lqr_designs(v_d: Any, omega_d: Any, dt: float, params: LqrParams) -> list[Design]:
    """Designs for many references at once (the missing ones solved in one batch)."""
    keys = [(max(float(v), params.v_floor), float(w)) for v, w in zip(v_d, omega_d)]
    return _designs(keys, float(dt), (params.q_x, params.q_y, params.q_theta),
                    (params.r_v, params.r_omega))


class Lqr(Law[LqrParams]):
    """Discrete LQR on the linearised body-frame error, gain scheduled on (v_d, omega_d)."""

    name = 'lqr'
    Params = LqrParams
    has_feedforward = True
    model_based = True
    _scheduled: tuple[int, float] | None = None

    def __init__(self, params: LqrParams | Mapping[str, Any] | None = None,
                 robot: RobotParams | None = None) -> None:
        super().__init__(params, robot)
        self._flat: dict[tuple[float, float, float], FloatArray] = {}
        self._prepared: list[tuple[Any, float, float, float, FloatArray]] = []

    def prepare(self, trajectory: Any, dt: float) -> None:
        """The gain schedule of ``trajectory`` for period ``dt``, solved once (one batched DARE
        over the reference at ``t_start + k h``, ``h = max(dt, span / (SCHEDULE_POINTS - 1))``,
        closed-form discretisation) and kept for the two latest paths; :meth:`step` then
        interpolates the gains linearly in time inside the span (no Riccati solve per step)."""
        p = self.params
        span = float(trajectory.span)
        h = max(float(dt), span / (SCHEDULE_POINTS - 1))
        k = int(math.floor(span / h + 1e-9)) + 1
        t = trajectory.t_start + np.arange(k, dtype=np.float64) * h
        if t[-1] < trajectory.t_end:
            t = np.append(t, trajectory.t_end)
        v_d, omega_d = trajectory.speed_and_turn_rate(t)
        a_d, b_d = discretize_batch(np.maximum(v_d, p.v_floor), omega_d, dt)
        q = np.array([p.q_x, p.q_y, p.q_theta])
        r = np.array([p.r_v, p.r_omega])
        pp = solve_dare(a_d, b_d, q, r)
        btp = _mm(np.swapaxes(b_d, -1, -2), pp)
        gains: FloatArray = np.linalg.solve(np.diag(r) + _mm(btp, b_d),
                                            _mm(btp, a_d)).reshape(-1, 6).astype(np.float64)
        self._prepared = [(trajectory, float(dt), float(t[0]), h, gains)] + self._prepared[:1]

    def _scheduled_gains(self, trajectory: Any, t: float, dt: float) -> FloatArray | None:
        """The prepared schedule's gains at t (None: not prepared, or t outside the span)."""
        for traj, h_dt, t0, h, gains in self._prepared:
            if traj is trajectory and h_dt == dt:
                u = (t - t0) / h
                last = gains.shape[0] - 1
                if not 0.0 <= u <= last:
                    return None
                i = min(int(u), last - 1) if last > 0 else 0
                f = u - i
                out: FloatArray = (gains[i] if f == 0.0 or last == 0
                                   else gains[i] + f * (gains[i + 1] - gains[i]))
                return out
        return None

    def _schedule(self, trajectory: Any, dt: float) -> None:
        """Solve the gains of the whole sampled reference t_start + k dt in one batch (once per
        trajectory and period): the simulator and a lock-step controller then only hit the
        cache. Results are bitwise those of one-by-one designs (see solve_dare)."""
        key = (id(trajectory), float(dt))
        if self._scheduled == key:
            return
        self._scheduled = key
        from pkblc_ros.core.sim import n_steps, reference_table
        steps = n_steps(trajectory, dt) + 1
        if not 1 < steps <= _CACHE_SIZE // 2:
            return
        table = reference_table(trajectory, dt, steps)
        lqr_designs(np.asarray(table.v).tolist(), np.asarray(table.omega).tolist(), dt,
                    self.params)

    def _gains(self, v_d: np.ndarray, omega_d: np.ndarray, dt: float, n: int) -> FloatArray:
        """Gain entries for every robot, (6, N) or (6,) when the reference is shared."""
        p = self.params
        if v_d.ndim == 0 and omega_d.ndim == 0:
            key = (float(v_d), float(omega_d), float(dt))
            gains = self._flat.get(key)
            if gains is None:      # the cached design, flattened once (the same array values)
                if len(self._flat) >= _CACHE_SIZE:
                    self._flat.clear()
                gains = lqr_design(key[0], key[1], key[2], p)[0].reshape(6)
                self._flat[key] = gains
            return gains
        vv = np.broadcast_to(v_d, (n,))
        ww = np.broadcast_to(omega_d, (n,))
        designs = lqr_designs(vv.tolist(), ww.tolist(), dt, p)  # per-robot references
        return np.stack([d[0].reshape(6) for d in designs], axis=1)

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        r = ref.sample
        v_d = np.asarray(r.v, dtype=np.float64)
        omega_d = np.asarray(r.omega, dtype=np.float64)
        e_x, e_y, e_th = body_errors(pose, r)
        k = None
        if self._prepared and v_d.ndim == 0:
            k = self._scheduled_gains(ref.trajectory, float(t), float(dt))
        if k is None:
            self._schedule(ref.trajectory, dt)
            k = self._gains(v_d, omega_d, dt, pose.shape[0])
        v = v_d * np.cos(e_th) + (k[0] * e_x + k[1] * e_y + k[2] * e_th)
        omega = omega_d + (k[3] * e_x + k[4] * e_y + k[5] * e_th)
        return stack_cmd(v, omega), state
