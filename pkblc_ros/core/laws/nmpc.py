"""NMPC: solver-based nonlinear model predictive control of the unicycle on the TIMED reference.

Formulation (multiple shooting; Bock and Plitt, IFAC 1984), horizon ``T = H h`` (default 20 x
0.05 s = 1 s), states ``q_k = (x, y, theta)``, controls ``u_k = (v, omega)``, the reference
``(x_d, y_d, theta_d, v_d, omega_d)`` sampled at the node times ``t + k h``::

    min   sum_{k=0}^{H-1} [ w_pos |p_k - p_d,k|^2 + w_theta 2 (1 - cos(theta_k - theta_d,k))
                            + w_v (v_k - v_d,k)^2 + w_omega (omega_k - omega_d,k)^2
                            + w_dv (v_k - v_{k-1})^2 + w_domega (omega_k - omega_{k-1})^2 ]
          + w_terminal (|p_H - p_d,H|^2 + 2 (1 - cos(theta_H - theta_d,H)))
    s.t.  q_0 = measured pose,   q_{k+1} = F(q_k, u_k)      (midpoint arc over h)
          |v_k| <= v_max,  |omega_k| <= omega_max,  |2 v_k +- L omega_k| / (2 r) <= wheel limit
          |v_k - v_{k-1}| <= accel_v h_k,  |omega_k - omega_{k-1}| <= accel_omega h_k
                            (only when RobotParams.accel_v / accel_omega are set; u_{-1} is the
                             command sent last step and h_0 the control period)

with ``F(q, u) = q + h (v cos(theta + omega h / 2), v sin(theta + omega h / 2), omega)``. Every
command constraint is linear in u, so the command the law returns satisfies them to the QP
solver's accuracy, and a final projection onto the same box, wheel and rate sets removes what is
left of that accuracy: the robot's saturation and rate limit never act.

Solver: real-time iteration (Diehl, Bock, Schloeder, Findeisen, Nagy, Allgoewer, "Real-time
optimization and nonlinear model predictive control of processes governed by differential-
algebraic equations", J. Process Control 12(4), 2002; Diehl, Bock, Schloeder, SIAM J. Control
Optim. 43(5), 2005; Gros, Zanon, Quirynen, Bemporad, Diehl, "From linear to nonlinear MPC:
bridging the gap via the real-time iteration", Int. J. Control 93(1), 2020): ``sqp_iterations``
(default 1) SQP steps per control step on the NLP in ``w = (q_0 .. q_H, u_0 .. u_{H-1})``, warm
started from the previous solution shifted by one control period (primal variables and
multipliers), the shifted states put on the branch of the measured heading. The first call,
which has no previous solution, starts from the reference and takes ``first_iterations`` SQP
steps.

Each SQP step is CasADi's ``sqpmethod`` iteration (Andersson, Gillis, Horn, Rawlings, Diehl,
"CasADi: a software framework for nonlinear optimization and optimal control", Math. Prog. Comp.
11, 2019) with the Gauss-Newton Hessian: at the iterate w (multipliers lam) it stops when the
bounds' violation and the Lagrangian's gradient are both below 1e-9 or the last step was below
1e-12; otherwise it solves the QP

    min_dw  1/2 dw' 2 J'J dw + grad f' dw   s.t.  lb - (w, g(w)) <= (dw, G dw) <= ub - (w, g(w))

(J the residuals' Jacobian, G the constraints'), takes the step ``t dw`` with t the first of 1,
0.8, 0.64 that passes the Armijo test on the l1 merit ``f + sigma |violation|_1`` (the third
whatever its merit; ``sigma = max(sigma, 1.01 |QP multipliers|_inf)``) and moves the multipliers
to ``(1 - t) lam + t lam_QP``. The QP is solved condensed (Bock and Plitt 1984; Jerez, Kerrigan,
Constantinides, "A condensed and sparse QP formulation for predictive control", IEEE CDC-ECC
2011): its equality rows, the dynamics linearised at the iterate ``dq_{k+1} = A_k dq_k + B_k
du_k + (F(q_k, u_k) - q_{k+1})`` (closed form; the defect in brackets is not zero for a shifted
warm start) with ``dq_0 = pose - q_0``, make the state steps affine in the control steps, ``dq =
M du + c``; ``A_k = I + [a_k; 0] e_3'`` (only the heading moves the position), so M's heading
rows are constant and its position rows running sums. What is left is a dense QP in the 2 H
control steps: Hessian ``M_u' 2 J'J M_u`` (``M_u = [M; I]``), the box as simple bounds, the rims
and rates as rows, no equality. Its solution is the full QP's control step; the state step is
``M du + c``, and the multipliers of the dynamics and of ``q_0`` follow from the full QP's
stationarity in the states, a backward (adjoint) recursion. The result is the full-space SQP
iterate to rounding (a test runs CasADi's sqpmethod on the full NLP next to it).

The cost is a sum of squared residuals (``2 (1 - cos(a - b)) = (cos a - cos b)^2 + (sin a -
sin b)^2``) and the QP's Hessian is its Gauss-Newton approximation ``2 J^T J`` (Gros et al.
2020): free of the multipliers and, for positive weights, positive definite (the condensed one
too: it contains the control weights' block), so each SQP step's QP is strictly convex, has one
solution, and that solution is a continuous function of the pose, the reference and the warm
start. The condensed QP is solved by DAQP (Arnstroem, Bemporad, Axehill, "A dual active-set
solver for embedded quadratic programming using recursive LDL^T updates", IEEE Trans. Autom.
Control 67(8), 2022) through CasADi's ``conic`` interface, its arrays shared in place (a
``FunctionBuffer``). DAQP starts every solve afresh from the unconstrained minimum: the command
is a function of the call's inputs and the law's state only, never of the solver's earlier calls
(a qpOASES hot start would carry the previous call's working set, of another robot in a batch).
The step is thereby continuous in its inputs: the node's odometry and spline reference, a few
1e-16 off the core's, give the core's commands to rounding. (An active-set QP solver that stops
short of the solution on degenerate active sets, as CasADi's ``qrqp`` does on these QPs, returns
a point that jumps with the last bit of its data, and the closed loop carries the jump on.)

Batch: N robots are N independent solves (a loop), each with its own warm start in the state, so
a batch row equals the same robot run alone, bit for bit. Model based; no exact feedforward at
zero error only up to the solver tolerance (has_feedforward False).
"""
from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping
from typing import Any

import numpy as np

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.laws.base import Law, Reference, State, stack_cmd
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.robot import RobotParams


@dataclasses.dataclass(frozen=True)
class NmpcParams(Params):
    """Horizon, weights and solver settings of the NMPC."""

    PREFIX = 'nmpc'

    horizon: int = spec(20, description='shooting intervals H', gt=0)
    interval: float = spec(0.05, description='length h of a shooting interval (horizon H h)',
                           unit='s', gt=0.0)
    w_pos: float = spec(50.0, description='weight of the squared position error at each node',
                        unit='1/m^2', gt_eq=0.0)
    w_theta: float = spec(1.0, description='weight of the heading error 2 (1 - cos(theta - '
                          'theta_d)) at each node', unit='1', gt_eq=0.0)
    w_v: float = spec(0.1, description='weight of (v - v_d)^2 at each node', unit='s^2/m^2',
                      gt_eq=0.0)
    w_omega: float = spec(0.02, description='weight of (omega - omega_d)^2 at each node',
                          unit='s^2/rad^2', gt_eq=0.0)
    w_dv: float = spec(1.0, description='weight of the speed change (v_k - v_{k-1})^2',
                       unit='s^2/m^2', gt_eq=0.0)
    w_domega: float = spec(3.0, description='weight of the turn-rate change '
                           '(omega_k - omega_{k-1})^2', unit='s^2/rad^2', gt_eq=0.0)
    w_terminal: float = spec(100.0, description='weight of the terminal position and heading '
                             'error', unit='1/m^2', gt_eq=0.0)
    sqp_iterations: int = spec(1, description='SQP iterations per control step (1 = real-time '
                               'iteration)', gt=0)
    first_iterations: int = spec(10, description='SQP iterations of the first (cold) solve',
                                 gt=0)


# CasADi's sqpmethod constants that the iteration below reproduces: the stopping tests and the
# Armijo backtracking on the l1 merit function (at most 3 trials: t = 1, 0.8, 0.64, the last one
# taken whatever its merit)
_TOL = 1e-9
_TWO_PI = 2.0 * np.pi
_MIN_STEP = 1e-12
_LS_TRIALS, _LS_C1, _LS_BETA = 3, 1e-4, 0.8


def _constraint_matrix(horizon: int, half: float, rate: bool) -> FloatArray:
    """The command constraints' rows on the stacked controls ``(v_0, omega_0, v_1, ...)``: the
    wheel rims ``v_k +- (L / 2) omega_k`` and, with rate limits, the changes ``u_k - u_{k-1}``."""
    nu = 2 * horizon
    k = np.arange(horizon)
    rims = np.zeros((nu, nu))
    rims[2 * k, 2 * k] = rims[2 * k + 1, 2 * k] = 1.0
    rims[2 * k, 2 * k + 1], rims[2 * k + 1, 2 * k + 1] = half, -half
    if not rate:
        return rims
    return np.vstack([rims, np.eye(nu) - np.eye(nu, k=-2)])


@functools.lru_cache(maxsize=16)
def _qp_solver(nu: int, na: int) -> Any:
    """DAQP through CasADi's conic interface, for a dense QP in ``nu`` variables with ``na`` rows
    (built once per size and process)."""
    import casadi as ca  # the one heavy import of the package, only when an NMPC is built

    return ca.conic('nmpc_qp', 'daqp', {'h': ca.Sparsity.dense(nu, nu),
                                        'a': ca.Sparsity.dense(na, nu)}, {'error_on_fail': False})


class _Qp:
    """The condensed QP's solver with its own input and output arrays, read and written by DAQP
    in place (CasADi's FunctionBuffer: no conversion of the matrices on every call). DAQP
    ignores the initial guesses and starts every solve from the unconstrained minimum."""

    def __init__(self, horizon: int, half: float, rate: bool) -> None:
        a = _constraint_matrix(horizon, half, rate)
        na, nu = a.shape
        self.h = np.zeros((nu, nu))               # symmetric: its column-major order is its own
        self.g, self.lbx, self.ubx = np.zeros(nu), np.zeros(nu), np.zeros(nu)
        self.lba, self.uba = np.zeros(na), np.zeros(na)
        self.x, self.lam_x, self.lam_a = np.zeros(nu), np.zeros(nu), np.zeros(na)
        self._a = np.asfortranarray(a).ravel(order='K')   # column-major, as CasADi reads it
        self._unused = np.zeros(nu), np.zeros(nu), np.zeros(na)
        self._buf, self._eval = _qp_solver(nu, na).buffer()
        args = (self.h, self.g, self._a, self.lba, self.uba, self.lbx, self.ubx) + self._unused
        for i, arr in enumerate(args):           # h, g, a, lba, uba, lbx, ubx, x0, lam_x0, lam_a0
            self._buf.set_arg(i, arr.data)
        for i, arr in ((0, self.x), (2, self.lam_a), (3, self.lam_x)):   # x, cost, lam_a, lam_x
            self._buf.set_res(i, arr.data)

    def solve(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The solution and the multipliers of the bounds and of the rows (copies)."""
        self._eval()
        return self.x.copy(), self.lam_x.copy(), self.lam_a.copy()


class Nmpc(Law[NmpcParams]):
    """Multiple-shooting NMPC, solved by Gauss-Newton real-time iteration (the SQP step's QP
    condensed onto the controls, DAQP)."""

    name = 'nmpc'
    Params = NmpcParams
    has_feedforward = False
    model_based = True

    def __init__(self, params: NmpcParams | Mapping[str, Any] | None = None,
                 robot: RobotParams | None = None) -> None:
        super().__init__(params, robot)
        p = self.params
        hz, h = p.horizon, p.interval
        r = self.robot
        self._nq = 3 * (hz + 1)
        self._nw = self._nq + 2 * hz
        self._rim = r.wheel_speed_max * r.wheel_radius
        self._half = 0.5 * r.wheel_separation
        self._rate = r.accel_v > 0.0 or r.accel_omega > 0.0
        self._ng = 3 * hz + 2 * hz + (2 * hz if self._rate else 0)
        self._ubu = np.tile([r.v_max, r.omega_max], hz)
        # the residuals' scales, as the cost is written: sqrt(w) times each error
        s = np.sqrt
        self._sp = np.append(np.full(hz, s(p.w_pos)), s(p.w_terminal))          # per node
        self._sh = np.append(np.full(hz, s(p.w_theta)), s(p.w_terminal))
        self._su = np.array([s(p.w_v), s(p.w_omega), s(p.w_dv), s(p.w_domega)])  # per interval
        # heading of node k against the controls: h times every omega_j, j < k
        self._m_theta = np.zeros((hz + 1, 2 * hz))
        self._m_theta[:, 1::2] = h * np.tri(hz + 1, hz, k=-1)
        # the control residuals' (constant) Jacobian D_c and their Gauss-Newton block D_c' D_c
        eye = np.eye(2 * hz)
        d_c = np.stack([self._su[0] * eye[0::2], self._su[1] * eye[1::2],
                        self._su[2] * (eye - np.eye(2 * hz, k=-2))[0::2],
                        self._su[3] * (eye - np.eye(2 * hz, k=-2))[1::2]], axis=1)
        self._d_c = d_c.reshape(4 * hz, 2 * hz)
        self._d_c2t = np.ascontiguousarray(2.0 * self._d_c.T)
        # twice the Gauss-Newton weights of the states' steps |d residual / d state|^2: sp^2 on
        # the position, sh^2 (sin^2 + cos^2) = sh^2 on the heading
        self._w2 = 2.0 * np.stack([self._sp ** 2, self._sp ** 2, self._sh ** 2], axis=1).ravel()
        # the constant part of the condensed Hessian: the controls' and the headings' blocks
        self._h_const = 2.0 * (self._d_c.T @ self._d_c
                               + (self._m_theta.T * self._sh ** 2) @ self._m_theta)
        # where B_k (2 x 2, row-major) goes in the (H, 2, 2 H) increments of M's position rows
        k, i, j = np.meshgrid(np.arange(hz), np.arange(2), np.arange(2), indexing='ij')
        self._b_at = ((k * 2 + i) * 2 * hz + 2 * k + j).ravel()
        self._qp: _Qp | None = None
        self._bounds_dt = np.nan
        self._bounds_z = (np.empty(0), np.empty(0))

    def init_state(self, n: int) -> State:
        return {'w': np.zeros((n, self._nw)), 'lam_x': np.zeros((n, self._nw)),
                'lam_g': np.zeros((n, self._ng)), 'fresh': np.ones(n, dtype=bool),
                'last': np.zeros((n, 2)), 'status': np.zeros(n, dtype=np.int64)}

    def _bounds(self, dt: float) -> tuple[FloatArray, FloatArray]:
        """The bounds of (w, g): q_0 (the pose, set by the caller), the box, zero defects, the
        rims and the rate limits (the first over the control period ``dt``); copies."""
        if self._bounds_dt != dt:
            p = self.params
            h, r = p.horizon, self.robot
            nq, nw = self._nq, self._nw
            lbz = np.full(nw + self._ng, -np.inf)
            ubz = np.full(nw + self._ng, np.inf)
            lbz[nq:nw], ubz[nq:nw] = -self._ubu, self._ubu
            lbz[nw:nw + 3 * h] = ubz[nw:nw + 3 * h] = 0.0
            lbz[nw + 3 * h:nw + 5 * h] = -self._rim
            ubz[nw + 3 * h:nw + 5 * h] = self._rim
            if self._rate:
                av = r.accel_v if r.accel_v > 0.0 else np.inf
                aw = r.accel_omega if r.accel_omega > 0.0 else np.inf
                steps = np.full(h, p.interval)
                steps[0] = dt
                lim = np.empty(2 * h)
                lim[0::2] = av * steps
                lim[1::2] = aw * steps
                lbz[nw + 5 * h:] = -lim
                ubz[nw + 5 * h:] = lim
            self._bounds_dt, self._bounds_z = dt, (lbz, ubz)
        return self._bounds_z[0].copy(), self._bounds_z[1].copy()

    def _project(self, u: FloatArray, last: FloatArray, dt: float) -> FloatArray:
        """The first control, projected onto the box, wheel and rate sets (solver residuals)."""
        r = self.robot
        v = min(max(float(u[0]), -r.v_max), r.v_max)
        w = min(max(float(u[1]), -r.omega_max), r.omega_max)
        if r.accel_v > 0.0:
            v = min(max(v, last[0] - r.accel_v * dt), last[0] + r.accel_v * dt)
        if r.accel_omega > 0.0:
            w = min(max(w, last[1] - r.accel_omega * dt), last[1] + r.accel_omega * dt)
        excess = abs(v) + self._half * abs(w) - self._rim
        if excess > 0.0:                 # shrink toward the last command (feasible by induction)
            scale = 1.0 - excess / max(abs(v) + self._half * abs(w), 1e-12)
            v, w = v * scale, w * scale
        return np.array([v, w])

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        p = self.params
        h = p.horizon
        nodes = t + p.interval * np.arange(h + 1, dtype=np.float64)
        fut = ref.at(nodes)
        ref_q = np.empty((h + 1, 3))
        ref_q[:, 0], ref_q[:, 1], ref_q[:, 2] = fut.x, fut.y, fut.theta
        ref_u = np.empty((h, 2))
        ref_u[:, 0], ref_u[:, 1] = np.asarray(fut.v)[:h], np.asarray(fut.omega)[:h]
        # the cost sees the heading through cos only; the initial guess needs it continuous
        # along the nodes (unwrapped: the nodes are 2 pi apart where the heading was wrapped)
        # and within pi of the robot's
        jump = np.diff(ref_q[:, 2])
        ref_q[1:, 2] -= np.cumsum(_TWO_PI * np.round(jump / _TWO_PI))
        n = pose.shape[0]
        out = np.empty((n, 2))
        new = {k: np.array(v, copy=True) for k, v in state.items()}
        lbz, ubz = self._bounds(dt)
        for i in range(n):
            last = state['last'][i]
            rq = ref_q.copy()
            rq[:, 2] += _TWO_PI * np.round((pose[i, 2] - rq[0, 2]) / _TWO_PI)
            if state['fresh'][i]:
                w0 = np.concatenate([rq.ravel(), ref_u.ravel()])
                w0[:3] = pose[i]
                lam = np.zeros(self._nw + self._ng)
                iterations = p.first_iterations
            else:
                # the guess on the branch of the measured heading (odometry wraps it, the
                # shifted solution does not): the same problem whichever way theta is written
                w0 = np.array(state['w'][i], copy=True)
                w0[2:self._nq:3] += _TWO_PI * np.round((pose[i, 2] - w0[2]) / _TWO_PI)
                lam = np.concatenate([state['lam_x'][i], state['lam_g'][i]])
                iterations = p.sqp_iterations
            lbz[:3] = ubz[:3] = pose[i]
            w, lam = self._sqp(w0, lam, iterations, rq, ref_u, last, lbz, ubz)
            cmd = self._project(w[self._nq:self._nq + 2], last, dt)
            out[i] = cmd
            new['w'][i] = self._shift(w, dt)
            new['lam_x'][i] = lam[:self._nw]
            new['lam_g'][i] = lam[self._nw:]
            new['fresh'][i] = False
            new['last'][i] = cmd
            new['status'][i] = 0 if np.isfinite(w).all() else 1
        return stack_cmd(out[:, 0].copy(), out[:, 1].copy()), new

    def _sqp(self, w: FloatArray, lam: FloatArray, iterations: int, rq: FloatArray,
             ru: FloatArray, last: FloatArray, lbz: FloatArray,
             ubz: FloatArray) -> tuple[FloatArray, FloatArray]:
        """``iterations`` Gauss-Newton SQP steps from ``w`` (multipliers ``lam`` = (lam_x,
        lam_g)) within the bounds ``lbz <= (w, g(w)) <= ubz``, each QP condensed onto the
        controls, with the stopping tests and the l1-merit line search of CasADi's sqpmethod;
        returns the last iterate and its multipliers."""
        trig = np.cos(rq[:, 2]), np.sin(rq[:, 2])
        bounds = lbz, ubz
        sigma, dx_norm = 0.0, 0.0
        for it in range(iterations):
            if it >= 1 and dx_norm <= _MIN_STEP:
                break
            ev = self._evaluate(w, rq, ru, last, trig, bounds)
            if (ev['viol'].max() < _TOL
                    and np.abs(self._lagrangian_gradient(ev, lam)).max() < _TOL):
                break
            dz, dlam = self._qp_step(w, ev, lbz, ubz)
            # Armijo backtracking on f + sigma |constraint violation|_1
            sigma = max(sigma, 1.01 * float(np.abs(dlam).max()))
            infeas = float(ev['viol'].sum())
            l1 = ev['f'] + sigma * infeas
            slope = float(dz @ ev['gf']) - sigma * infeas
            t = 1.0
            for trial in range(1, _LS_TRIALS + 1):
                ec = self._evaluate(w + t * dz, rq, ru, last, trig, bounds, linearise=False)
                if (ec['f'] + sigma * float(ec['viol'].sum()) <= l1 + t * _LS_C1 * slope
                        or trial == _LS_TRIALS):
                    break
                t *= _LS_BETA
            lam = lam * (1.0 - t) + t * dlam
            dz = t * dz
            w = w + dz
            dx_norm = float(np.abs(dz).max())
        return w, lam

    def _evaluate(self, w: FloatArray, rq: FloatArray, ru: FloatArray, last: FloatArray,
                  trig: tuple[FloatArray, FloatArray], bounds: tuple[FloatArray, FloatArray],
                  linearise: bool = True) -> dict[str, Any]:
        """Residuals, cost f, constraint values g (dynamics defects, rims, rates) and the bounds'
        violations of (w, g) at ``w`` and, to linearise, the cost gradient and the midpoint-arc
        map's derivatives."""
        hz, h = self.params.horizon, self.params.interval
        nq = self._nq
        q = w[:nq].reshape(hz + 1, 3)
        u = w[nq:].reshape(hz, 2)
        th = q[:, 2]
        c, s = np.cos(th), np.sin(th)
        res = np.empty(4 * (hz + 1) + 4 * hz)          # the residuals, node by node
        r_p = res[:2 * (hz + 1)].reshape(hz + 1, 2)
        np.multiply(self._sp[:, None], q[:, :2] - rq[:, :2], out=r_p)
        r_h = res[2 * (hz + 1):4 * (hz + 1)].reshape(hz + 1, 2)
        np.subtract(c, trig[0], out=r_h[:, 0])
        np.subtract(s, trig[1], out=r_h[:, 1])
        r_h *= self._sh[:, None]
        r_u = res[4 * (hz + 1):].reshape(hz, 4)
        change = np.empty((hz, 2))
        np.subtract(u[0], last, out=change[0])
        np.subtract(u[1:], u[:-1], out=change[1:])
        np.subtract(u, ru, out=r_u[:, :2])
        r_u[:, 2:] = change
        r_u *= self._su
        zg = np.empty(self._nw + self._ng)
        zg[:self._nw] = w
        g = zg[self._nw:]
        mid = th[:-1] + 0.5 * h * u[:, 1]
        cm, sm = np.cos(mid), np.sin(mid)
        hv = h * u[:, 0]
        dyn = g[:3 * hz].reshape(hz, 3)
        dyn[:, 0] = q[1:, 0] - (q[:-1, 0] + hv * cm)
        dyn[:, 1] = q[1:, 1] - (q[:-1, 1] + hv * sm)
        dyn[:, 2] = th[1:] - (th[:-1] + h * u[:, 1])
        rims = g[3 * hz:5 * hz].reshape(hz, 2)
        half_w = self._half * u[:, 1]
        np.add(u[:, 0], half_w, out=rims[:, 0])
        np.subtract(u[:, 0], half_w, out=rims[:, 1])
        if self._rate:
            g[5 * hz:] = change.ravel()
        viol = np.maximum(np.maximum(zg - bounds[1], bounds[0] - zg), 0.0)
        ev: dict[str, Any] = {'f': float(res @ res), 'g': g, 'viol': viol}
        if not linearise:
            return ev
        gf = np.empty(self._nw)
        g_q = gf[:nq].reshape(hz + 1, 3)
        np.multiply(2.0 * self._sp[:, None], r_p, out=g_q[:, :2])
        g_q[:, 2] = 2.0 * self._sh * (c * r_h[:, 1] - s * r_h[:, 0])
        gf[nq:] = self._d_c2t @ res[4 * (hz + 1):]
        a = np.empty((hz, 2))                           # dF_xy / dtheta
        np.multiply(-hv, sm, out=a[:, 0])
        np.multiply(hv, cm, out=a[:, 1])
        b = np.empty((hz, 2, 2))                        # dF_xy / du
        np.multiply(h, cm, out=b[:, 0, 0])
        np.multiply(h, sm, out=b[:, 1, 0])
        np.multiply(0.5 * h, a, out=b[:, :, 1])
        ev.update(q=q, dyn=dyn, gf=gf, a=a, b=b)
        return ev

    def _qp_step(self, w: FloatArray, ev: dict[str, Any], lbz: FloatArray,
                 ubz: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The full-space Gauss-Newton QP's step and multipliers, from its condensed form.

        The linearised dynamics ``dq_{k+1} = A_k dq_k + B_k du_k + (F(q_k, u_k) - q_{k+1})``
        with ``dq_0 = pose - q_0`` make the state step affine in the control step, ``dq = M du +
        c``; ``A_k = I + [a_k; 0] e_3'`` (only the heading moves the position), so the heading
        rows of M are constant and the position rows are running sums. The residuals are then
        affine in ``du``: the QP in the 2 H controls with the box as bounds and the rims and
        rates as rows. The multipliers of the dynamics and of ``q_0`` follow from the
        stationarity in the states, a backward recursion (the adjoint)."""
        hz = self.params.horizon
        nq, nu = self._nq, 2 * hz
        q, a, b = ev['q'], ev['a'], ev['b']
        # M: the heading rows h [j < k] on omega_j; the position rows the sums over j < k of
        # a_j (heading row j) + B_j on u_j's columns
        inc = np.zeros((hz, 2, nu))
        inc.ravel()[self._b_at] = b.ravel()
        inc += a[:, :, None] * self._m_theta[:hz, None, :]
        m = np.empty((hz + 1, 3, nu))
        m[:, 2] = self._m_theta
        m[0, :2] = 0.0
        m[1:, :2] = np.cumsum(inc, axis=0)
        # c: the start's offset and the defects F(q_k, u_k) - q_{k+1} carried along
        dyn = ev['dyn']
        c = np.empty((hz + 1, 3))
        c[0] = lbz[:3] - q[0]
        np.cumsum(dyn[:, 2], out=c[1:, 2])
        np.subtract(c[0, 2], c[1:, 2], out=c[1:, 2])
        np.cumsum(a * c[:-1, 2:] - dyn[:, :2], axis=0, out=c[1:, :2])
        c[1:, :2] += c[0, :2]
        x_p = m[:, :2] * self._sp[:, None, None]
        m_flat, c_flat = m.reshape(nq, nu), c.ravel()
        g_q, w2 = ev['gf'][:nq], self._w2
        x_p = x_p.reshape(2 * (hz + 1), nu)
        qp = self._solver()
        qp.h[:] = 2.0 * (x_p.T @ x_p) + self._h_const
        qp.g[:] = m_flat.T @ (g_q + w2 * c_flat) + ev['gf'][nq:]
        u = w[nq:]
        qp.lbx[:] = lbz[nq:self._nw] - u
        qp.ubx[:] = ubz[nq:self._nw] - u
        rows = ev['g'][3 * hz:]
        qp.lba[:] = lbz[self._nw + 3 * hz:] - rows
        qp.uba[:] = ubz[self._nw + 3 * hz:] - rows
        du, lam_u, lam_a = qp.solve()
        dq = m_flat @ du + c_flat
        # multipliers mu_k of q_{k+1} - F(q_k, u_k) = 0: mu_{k-1} = A_k' mu_k - grad_{q_k}
        grad = (g_q + w2 * dq).reshape(hz + 1, 3)
        mu = np.empty((hz, 3))
        np.cumsum(grad[:0:-1, :2], axis=0, out=mu[::-1, :2])
        mu[:, :2] *= -1.0
        carried = np.empty(hz)
        carried[:-1] = np.sum(a[1:] * mu[1:, :2], axis=1)
        carried[-1] = 0.0
        carried -= grad[1:, 2]
        np.cumsum(carried[::-1], out=mu[::-1, 2])
        dlam = np.zeros(self._nw + self._ng)
        dlam[:2] = mu[0, :2] - grad[0, :2]
        dlam[2] = mu[0, 2] + a[0] @ mu[0, :2] - grad[0, 2]
        dlam[nq:self._nw] = lam_u
        dlam[self._nw:self._nw + 3 * hz] = mu.ravel()
        dlam[self._nw + 3 * hz:] = lam_a
        return np.concatenate([dq, du]), dlam

    def _lagrangian_gradient(self, ev: dict[str, Any], lam: FloatArray) -> FloatArray:
        """``grad f + J_g' lam_g + lam_x`` at the evaluated point (the dual stopping test)."""
        hz, h = self.params.horizon, self.params.interval
        nq = self._nq
        mu = lam[self._nw:self._nw + 3 * hz].reshape(hz, 3)
        rows = lam[self._nw + 3 * hz:]
        a, b = ev['a'], ev['b']
        g_q = ev['gf'][:nq].reshape(hz + 1, 3).copy()
        g_q[1:] += mu                                   # d/dq_{k+1} of the defect k
        g_q[:-1] -= mu
        g_q[:-1, 2] -= np.sum(a * mu[:, :2], axis=1)    # -A_k' mu_k
        g_u = ev['gf'][nq:].reshape(hz, 2).copy()
        g_u -= np.einsum('kij,ki->kj', b, mu[:, :2])   # -B_k' mu_k
        g_u[:, 1] -= h * mu[:, 2]
        rim = rows[:2 * hz].reshape(hz, 2)
        g_u[:, 0] += rim[:, 0] + rim[:, 1]
        g_u[:, 1] += self._half * (rim[:, 0] - rim[:, 1])
        if self._rate:
            rate = rows[2 * hz:].reshape(hz, 2)
            g_u += rate
            g_u[:-1] -= rate[1:]
        return np.concatenate([g_q.ravel(), g_u.ravel()]) + lam[:self._nw]

    def _solver(self) -> _Qp:
        if self._qp is None:
            self._qp = _Qp(self.params.horizon, self._half, self._rate)
        return self._qp

    def _shift(self, w: FloatArray, dt: float) -> FloatArray:
        """The solution moved forward by one control period (linear interpolation between nodes,
        the last node and control held), as the next call's initial guess."""
        p = self.params
        h = p.horizon
        a = dt / p.interval
        q = w[:self._nq].reshape(h + 1, 3)
        u = w[self._nq:].reshape(h, 2)
        qs = q.copy()
        qs[:-1] = (1 - a) * q[:-1] + a * q[1:]
        us = u.copy()
        us[:-1] = (1 - a) * u[:-1] + a * u[1:]
        return np.concatenate([qs.ravel(), us.ravel()])

    def commanded(self, state: State, cmd: FloatArray) -> State:
        """The command actually sent is the u_{-1} of the next solve (smoothness, rate limits)."""
        out = dict(state)
        out['last'] = np.array(cmd, dtype=np.float64, copy=True)
        return out
