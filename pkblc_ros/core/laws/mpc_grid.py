"""Grid-search MPC: the seed paper's 'MPC Simplified' baseline (section VI), named as such.

Not a solver-based (N)MPC: at every step the law evaluates a fixed grid of CONSTANT commands
``(v, omega)`` around the feedforward ``(v_d, omega_d)`` over a short horizon and applies the best
one (receding horizon, one move held over the horizon; cf. the sampling-based 'dynamic window' of
Fox, Burgard, Thrun, IEEE RAM 4(1), 1997, scored against a timed reference instead of a goal).

Candidates (``n_v x n_omega``, both odd so that the centre ``(v_d, omega_d)`` is on the grid
exactly)::

    v_i     = v_d + v_span g(u_i),        u_i uniform in [-1, 1], i = 1..n_v
    omega_k = omega_d + omega_span g(u_k),  g(u) = sign(u) |u|^grid_power

(``grid_power > 1`` puts more candidates near the feedforward.) Rollout: exact arcs of the unicycle
(the same integration as the robot model), from the measured pose ``(x, y, theta)`` at
``tau_j = j dt``, j = 1..H::

    p_j = p + R(theta) v [sin(omega tau_j) / omega, (1 - cos(omega tau_j)) / omega]
    theta_j = theta + omega tau_j

with the numerically safe forms ``sin(a)/omega = tau sinc(a)``, ``(1 - cos a)/omega =
tau sin(a/2) sinc(a/2)`` (a = omega tau, sinc(x) = sin(x)/x, sinc(0) = 1). Cost against the TIMED
reference ``r_j = p_d(t + tau_j)``, ``theta_d,j = theta_d(t + tau_j)``::

    J = w_pos sum_j |p_j - r_j|^2 + w_theta sum_j 2 (1 - cos(theta_j - theta_d,j))
        + w_v (v - v_d)^2 + w_omega (omega - omega_d)^2

and the law returns ``argmin J`` per robot. Evaluation: since the omega grid is centred on the
shared omega_d, the body-frame displacement tables ``sin(a)/omega``, ``(1 - cos a)/omega`` are
robot independent per step; with ``d_j = R(theta)^T (r_j - p)`` (the reference in each robot's body
frame) the position term is ``v^2 sum_j (S^2 + C^2) - 2 v sum_j (S d_x + C d_y) + sum_j |d_j|^2``
and the heading term separates likewise, so everything is arrays over (horizon, robot, omega) and
(robot, v, omega): no Python loop over candidates or horizon steps. Sums over the horizon run over
the first axis (sequential, independent of the batch size), so a batch equals its single runs
bit for bit.

No exact feedforward (at zero error the best constant command over the horizon is the centre only
when the reference has constant curvature); model based (it predicts with the kinematic model and
follows the timed reference).
"""
from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt

from pkblc_ros.core import compiled as _compiled
from pkblc_ros.core.arrays import FloatArray, sinc
from pkblc_ros.core.laws.base import Law, Reference, State, stack_cmd
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.trajectories import Trajectory


@dataclasses.dataclass(frozen=True)
class MpcGridParams(Params):
    """Candidate grid, horizon and cost weights of the grid-search MPC."""

    PREFIX = 'mpc_grid'

    n_v: int = spec(11, description='number of speed candidates (odd: the centre is v_d)',
                    gt_eq=1)
    n_omega: int = spec(21, description='number of turn-rate candidates (odd: the centre is '
                        'omega_d)', gt_eq=1)
    v_span: float = spec(
        0.42416648653080913, description='half-width of the speed grid around v_d', unit='m/s',
        gt=0.0)
    omega_span: float = spec(
        2.2445188432592302, description='half-width of the turn-rate grid around omega_d',
        unit='rad/s', gt=0.0)
    grid_power: float = spec(2.0, description='grid spacing exponent g(u) = sign(u)|u|^p '
                             '(1 = uniform, > 1 = denser near the feedforward)', unit='1',
                             gt_eq=1.0)
    horizon: int = spec(10, description='prediction horizon H in control periods', gt_eq=1)
    w_pos: float = spec(1.0, description='weight of the squared position error to the timed '
                        'reference, summed over the horizon', unit='1/m^2', gt=0.0)
    w_theta: float = spec(
        0.006055704919169596,
        description='weight of the heading error 2 (1 - cos e_theta), summed over the horizon',
        unit='1', gt_eq=0.0)
    w_v: float = spec(
        0.004334930858049988, description='effort weight on (v - v_d)^2', unit='s^2/m^2',
        gt_eq=0.0)
    w_omega: float = spec(
        0.0031672296557783953, description='effort weight on (omega - omega_d)^2',
        unit='s^2/rad^2', gt_eq=0.0)

    def _check(self) -> list[str]:
        out = []
        for name in ('n_v', 'n_omega'):
            value = getattr(self, name)
            if value % 2 == 0:
                out.append(f'{self.PREFIX}.{name} with value {value!r} must be odd (the grid '
                           f'includes its centre)')
        return out


def grid_offsets(n: int, span: float, power: float) -> FloatArray:
    """Offsets span g(u), u uniform in [-1, 1] (n odd), with the centre exactly 0."""
    u = np.linspace(-1.0, 1.0, n)
    u[n // 2] = 0.0
    return span * np.sign(u) * np.abs(u) ** power


def _kernel(compiled: bool | None) -> Any:
    """:mod:`.mpc_grid_kernel` for ``compiled`` True (an error without numba) or None when its
    loop runs (:data:`pkblc_ros.core.compiled.ENABLED`, read now); else None (numpy)."""
    return _compiled.loops('pkblc_ros.core.laws.mpc_grid_kernel', compiled,
                           'the compiled grid search')


class MpcGrid(Law[MpcGridParams]):
    """Grid-search MPC over constant (v, omega) candidates, vectorised over candidates, robots."""

    name = 'mpc_grid'
    Params = MpcGridParams
    has_feedforward = False
    model_based = True

    def __init__(self, params: MpcGridParams | Mapping[str, Any] | None = None,
                 robot: RobotParams | None = None) -> None:
        super().__init__(params, robot)
        p = self.params
        self._dv = grid_offsets(p.n_v, p.v_span, p.grid_power)
        self._dw = grid_offsets(p.n_omega, p.omega_span, p.grid_power)
        self._effort = (p.w_v * self._dv * self._dv)[:, None] + (
            p.w_omega * self._dw * self._dw)[None, :]
        self._tau: dict[float, FloatArray] = {}

    def candidates(self, v_d: float, omega_d: float) -> tuple[FloatArray, FloatArray]:
        """The grid (v (n_v,), omega (n_omega,)) around (v_d, omega_d)."""
        return v_d + self._dv, omega_d + self._dw

    def cost(self, t: float, pose: FloatArray, ref: Reference,
             dt: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """J (N, n_v, n_omega) and the candidates v (N or 1, n_v), omega (N or 1, n_omega)."""
        p = self.params
        v_c, w_c, sq, cross, dist, head = self._terms(t, pose, ref, dt)
        vv = v_c[:, :, None]                                 # (1|N, V, 1)
        j_pos = (vv * vv) * sq[:, None, :] - 2.0 * vv * cross[:, None, :] + dist[:, None, None]
        total = p.w_pos * j_pos + (p.w_theta * head)[:, None, :] + self._effort[None, :, :]
        return total, v_c, w_c

    def _terms(self, t: float, pose: FloatArray, ref: Reference, dt: float
               ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray,
                          FloatArray]:
        """The candidates v (1|N, V), omega (1|N, W) and the horizon sums J is made of:
        ``sq`` (1|N, W), ``cross`` (N, W), ``dist`` (N,), ``head`` (N, W)."""
        p = self.params
        r = ref.sample
        v_d = np.atleast_1d(np.asarray(r.v, dtype=np.float64))
        w_d = np.atleast_1d(np.asarray(r.omega, dtype=np.float64))
        v_c = v_d[:, None] + self._dv[None, :]              # (1|N, V)
        w_c = w_d[:, None] + self._dw[None, :]              # (1|N, W)
        tau = self._tau.get(dt)
        if tau is None:
            tau = self._tau.setdefault(dt, dt * np.arange(1, p.horizon + 1, dtype=np.float64))
        tau3 = tau[:, None, None]
        a = tau3 * w_c[None, :, :]                          # (H, 1|N, W)
        s_tab = tau3 * sinc(a / np.pi)                      # sin(a) / omega
        c_tab = tau3 * np.sin(0.5 * a) * sinc(a / (2.0 * np.pi))   # (1 - cos a) / omega
        cos_a, sin_a = np.cos(a), np.sin(a)
        fut_x, fut_y, fut_th = ref.trajectory.pose_at(t + tau)    # the reference at t + tau_j
        th = pose[:, 2]
        c, s = np.cos(th), np.sin(th)
        gx = np.asarray(fut_x)[:, None] - pose[None, :, 0]  # (H, N)
        gy = np.asarray(fut_y)[:, None] - pose[None, :, 1]
        d_x = c[None, :] * gx + s[None, :] * gy             # reference in the body frame
        d_y = c[None, :] * gy - s[None, :] * gx
        b = np.asarray(fut_th)[:, None] - th[None, :]       # theta_d,j - theta
        sq = (s_tab * s_tab + c_tab * c_tab).sum(axis=0)    # (1|N, W)
        cross = (d_x[:, :, None] * s_tab + d_y[:, :, None] * c_tab).sum(axis=0)   # (N, W)
        dist = (d_x * d_x + d_y * d_y).sum(axis=0)          # (N,)
        align = (np.cos(b)[:, :, None] * cos_a + np.sin(b)[:, :, None] * sin_a).sum(axis=0)
        head = 2.0 * (p.horizon - align)                    # sum_j 2 (1 - cos(e_theta,j))
        return v_c, w_c, sq, cross, dist, head

    def prepare(self, trajectory: Trajectory, dt: float) -> None:
        """Load (or, the first time on a machine, compile) the compiled choice now, by one step
        of one robot at the trajectory's start, so that a node's first control step does not
        wait for it (a no-op without numba)."""
        if _kernel(None) is None:
            return
        t = trajectory.t_start
        ref = Reference.of(trajectory, t)
        pose = np.array([[ref.sample.x, ref.sample.y, ref.sample.theta]])
        self.step(t, pose, ref, self.init_state(1), dt)

    def choose(self, t: float, pose: FloatArray, ref: Reference, dt: float, *,
               compiled: bool | None = None
               ) -> tuple[npt.NDArray[np.intp], FloatArray, FloatArray]:
        """The flat index ``a n_omega + b`` of the first smallest J (the first NaN, as
        ``argmin``) per robot, and the candidates v (1|N, V), omega (1|N, W). ``compiled``:
        the compiled loop of :mod:`.mpc_grid_kernel` (True), ``argmin`` of :meth:`cost`
        (False) or the loop when it runs (None); both give the same values."""
        p = self.params
        kernel = _kernel(compiled)
        if kernel is None:
            total, v_c, w_c = self.cost(t, pose, ref, dt)
            n = pose.shape[0]
            return np.argmin(total.reshape(n, p.n_v * p.n_omega), axis=1), v_c, w_c
        v_c, w_c, sq, cross, dist, head = self._terms(t, pose, ref, dt)
        best = np.empty(pose.shape[0], dtype=np.intp)
        kernel.best_candidate(v_c, sq, cross, dist, head, self._effort, p.w_pos, p.w_theta, best)
        return best, v_c, w_c

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        p = self.params
        best, v_c, w_c = self.choose(t, pose, ref, dt)
        n = pose.shape[0]
        i_v, i_w = np.divmod(best, p.n_omega)
        rows = np.arange(n) if v_c.shape[0] == n else np.zeros(n, dtype=np.intp)
        return stack_cmd(v_c[rows, i_v], w_c[rows, i_w]), state
