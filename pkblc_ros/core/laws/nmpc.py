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
(default 1) SQP steps per control step with CasADi's ``sqpmethod`` (Andersson, Gillis, Horn,
Rawlings, Diehl, "CasADi: a software framework for nonlinear optimization and optimal control",
Math. Prog. Comp. 11, 2019), warm started from the previous solution shifted by one control
period (primal variables and multipliers). The first call, which has no previous solution, starts
from the reference and takes ``first_iterations`` SQP steps.

The cost is a sum of squared residuals (``2 (1 - cos(a - b)) = (cos a - cos b)^2 + (sin a -
sin b)^2``) and the QP's Hessian is its Gauss-Newton approximation ``2 J^T J`` (Gros et al.
2020): free of the multipliers and, for positive weights, positive definite, so each SQP
step's QP is strictly convex, has one solution, and that solution is a continuous function of
the pose, the reference and the warm start. The QP is solved by DAQP (Arnstroem, Bemporad,
Axehill, "A dual active-set solver for embedded quadratic programming using recursive LDL^T
updates", IEEE Trans. Autom. Control 67(8), 2022), which starts every solve afresh: the command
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

from pkblc_ros.core.arrays import clip, FloatArray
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


@functools.lru_cache(maxsize=16)
def _solver(horizon: int, interval: float, weights: tuple[float, ...], robot: RobotParams,
            iterations: int) -> Any:
    """The CasADi SQP solver of the NLP (built once per configuration and process)."""
    import casadi as ca  # the one heavy import of the package, only when an NMPC is built

    w_pos, w_theta, w_v, w_omega, w_dv, w_domega, w_terminal = weights
    h = interval
    q = ca.SX.sym('q', 3, horizon + 1)
    u = ca.SX.sym('u', 2, horizon)
    # parameters: reference nodes (x, y, theta) x (H+1), (v_d, omega_d) x H, last sent u
    ref_q = ca.SX.sym('ref_q', 3, horizon + 1)
    ref_u = ca.SX.sym('ref_u', 2, horizon)
    prev = ca.SX.sym('prev', 2)

    def pose_res(k: int, w_p: float, w_h: float) -> list[Any]:
        # 2 (1 - cos(a - b)) = (cos a - cos b)^2 + (sin a - sin b)^2: a sum of squares
        sp, sh = float(np.sqrt(w_p)), float(np.sqrt(w_h))
        return [sp * (q[0, k] - ref_q[0, k]), sp * (q[1, k] - ref_q[1, k]),
                sh * (ca.cos(q[2, k]) - ca.cos(ref_q[2, k])),
                sh * (ca.sin(q[2, k]) - ca.sin(ref_q[2, k]))]

    res: list[Any] = []
    g: list[Any] = []
    u_last = prev
    for k in range(horizon):
        res += pose_res(k, w_pos, w_theta)
        res += [float(np.sqrt(w_v)) * (u[0, k] - ref_u[0, k]),
                float(np.sqrt(w_omega)) * (u[1, k] - ref_u[1, k]),
                float(np.sqrt(w_dv)) * (u[0, k] - u_last[0]),
                float(np.sqrt(w_domega)) * (u[1, k] - u_last[1])]
        mid = q[2, k] + 0.5 * h * u[1, k]
        nxt = ca.vertcat(q[0, k] + h * u[0, k] * ca.cos(mid), q[1, k] + h * u[0, k] * ca.sin(mid),
                         q[2, k] + h * u[1, k])
        g.append(q[:, k + 1] - nxt)
        u_last = u[:, k]
    res += pose_res(horizon, w_terminal, w_terminal)
    r = ca.vertcat(*res)
    cost = ca.dot(r, r)
    half = 0.5 * robot.wheel_separation
    for k in range(horizon):      # wheel rim speeds v +- (L / 2) omega
        g.append(u[0, k] + half * u[1, k])
        g.append(u[0, k] - half * u[1, k])
    rate = robot.accel_v > 0.0 or robot.accel_omega > 0.0
    if rate:
        u_last = prev
        for k in range(horizon):
            g.append(u[:, k] - u_last)
            u_last = u[:, k]
    w = ca.vertcat(ca.reshape(q, -1, 1), ca.reshape(u, -1, 1))
    p = ca.vertcat(ca.reshape(ref_q, -1, 1), ca.reshape(ref_u, -1, 1), prev)
    nlp: dict[str, Any] = {'x': w, 'p': p, 'f': cost, 'g': ca.vertcat(*g)}
    # Gauss-Newton Hessian 2 J' J of the residuals: free of the multipliers, positive definite
    # for positive weights, so every QP is strictly convex and has one solution
    jac = ca.jacobian(r, w)
    lam_f = ca.SX.sym('lam_f')
    lam_g = ca.SX.sym('lam_g', sum(int(e.numel()) for e in g))
    hess = ca.Function('nmpc_gn_hessian', [w, p, lam_f, lam_g],
                       [2 * lam_f * ca.mtimes(jac.T, jac)])
    opts: dict[str, Any] = {
        'qpsol': 'daqp', 'hess_lag': hess, 'max_iter': iterations, 'print_header': False,
        'print_iteration': False, 'print_status': False, 'print_time': False,
        'error_on_fail': False, 'tol_pr': 1e-9, 'tol_du': 1e-9, 'min_step_size': 1e-12,
        'qpsol_options': {'error_on_fail': False}}
    return ca.nlpsol('nmpc', 'sqpmethod', nlp, opts), rate


class Nmpc(Law[NmpcParams]):
    """Multiple-shooting NMPC, solved by Gauss-Newton real-time iteration (CasADi SQP +
    DAQP)."""

    name = 'nmpc'
    Params = NmpcParams
    has_feedforward = False
    model_based = True

    def __init__(self, params: NmpcParams | Mapping[str, Any] | None = None,
                 robot: RobotParams | None = None) -> None:
        super().__init__(params, robot)
        p = self.params
        h = p.horizon
        self._nq = 3 * (h + 1)
        self._nw = self._nq + 2 * h
        r = self.robot
        rim = r.wheel_speed_max * r.wheel_radius
        lbx = np.full(self._nw, -np.inf)
        ubx = np.full(self._nw, np.inf)
        lbx[self._nq::2], ubx[self._nq::2] = -r.v_max, r.v_max
        lbx[self._nq + 1::2], ubx[self._nq + 1::2] = -r.omega_max, r.omega_max
        self._lbx, self._ubx = lbx, ubx
        self._rim = rim
        self._weights = (p.w_pos, p.w_theta, p.w_v, p.w_omega, p.w_dv, p.w_domega, p.w_terminal)
        self._ng = 3 * h + 2 * h + (2 * h if r.accel_v > 0.0 or r.accel_omega > 0.0 else 0)

    def _get(self, iterations: int) -> Any:
        p = self.params
        return _solver(p.horizon, p.interval, self._weights, self.robot, iterations)[0]

    def init_state(self, n: int) -> State:
        return {'w': np.zeros((n, self._nw)), 'lam_x': np.zeros((n, self._nw)),
                'lam_g': np.zeros((n, self._ng)), 'fresh': np.ones(n, dtype=bool),
                'last': np.zeros((n, 2)), 'status': np.zeros(n, dtype=np.int64)}

    def _bounds_g(self, dt: float, last: FloatArray) -> tuple[FloatArray, FloatArray]:
        p = self.params
        h, r = p.horizon, self.robot
        lbg = np.zeros(self._ng)
        ubg = np.zeros(self._ng)
        lbg[3 * h:5 * h] = -self._rim
        ubg[3 * h:5 * h] = self._rim
        if self._ng > 5 * h:
            av = r.accel_v if r.accel_v > 0.0 else np.inf
            aw = r.accel_omega if r.accel_omega > 0.0 else np.inf
            steps = np.full(h, p.interval)
            steps[0] = dt
            lim = np.empty(2 * h)
            lim[0::2] = av * steps
            lim[1::2] = aw * steps
            lbg[5 * h:] = -lim
            ubg[5 * h:] = lim
        return lbg, ubg

    def _project(self, u: FloatArray, last: FloatArray, dt: float) -> FloatArray:
        """The first control, projected onto the box, wheel and rate sets (solver residuals)."""
        r = self.robot
        v = float(clip(u[0], -r.v_max, r.v_max))
        w = float(clip(u[1], -r.omega_max, r.omega_max))
        if r.accel_v > 0.0:
            v = float(clip(v, last[0] - r.accel_v * dt, last[0] + r.accel_v * dt))
        if r.accel_omega > 0.0:
            w = float(clip(w, last[1] - r.accel_omega * dt, last[1] + r.accel_omega * dt))
        half = 0.5 * r.wheel_separation
        excess = abs(v) + half * abs(w) - self._rim
        if excess > 0.0:                 # shrink toward the last command (feasible by induction)
            scale = 1.0 - excess / max(abs(v) + half * abs(w), 1e-12)
            v, w = v * scale, w * scale
        return np.array([v, w])

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        p = self.params
        h = p.horizon
        nodes = t + p.interval * np.arange(h + 1, dtype=np.float64)
        fut = ref.at(nodes)
        ref_q = np.stack([np.asarray(fut.x), np.asarray(fut.y), np.asarray(fut.theta)], axis=1)
        ref_u = np.stack([np.asarray(fut.v)[:h], np.asarray(fut.omega)[:h]], axis=1)
        n = pose.shape[0]
        out = np.empty((n, 2))
        new = {k: np.array(v, copy=True) for k, v in state.items()}
        for i in range(n):
            last = state['last'][i]
            # the cost sees the heading through cos only; the initial guess needs it continuous
            # along the nodes and within pi of the robot's
            rq = ref_q.copy()
            rq[:, 2] = np.unwrap(rq[:, 2])
            rq[:, 2] += 2 * np.pi * np.round((pose[i, 2] - rq[0, 2]) / (2 * np.pi))
            par = np.concatenate([rq.ravel(), ref_u.ravel(), last])
            lbx, ubx = self._lbx.copy(), self._ubx.copy()
            lbx[:3] = ubx[:3] = pose[i]
            lbg, ubg = self._bounds_g(dt, last)
            if state['fresh'][i]:
                w0 = np.concatenate([rq.ravel(), ref_u.ravel()])
                w0[:3] = pose[i]
                sol = self._get(p.first_iterations)(x0=w0, p=par, lbx=lbx, ubx=ubx, lbg=lbg,
                                                    ubg=ubg)
            else:
                # the guess on the branch of the measured heading (odometry wraps it, the
                # shifted solution does not): the same problem whichever way theta is written
                w0 = np.array(state['w'][i], copy=True)
                w0[2:self._nq:3] += 2 * np.pi * np.round((pose[i, 2] - w0[2]) / (2 * np.pi))
                sol = self._get(p.sqp_iterations)(
                    x0=w0, p=par, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg,
                    lam_x0=state['lam_x'][i], lam_g0=state['lam_g'][i])
            w = np.asarray(sol['x']).ravel()
            cmd = self._project(w[self._nq:self._nq + 2], last, dt)
            out[i] = cmd
            new['w'][i] = self._shift(w, dt)
            new['lam_x'][i] = np.asarray(sol['lam_x']).ravel()
            new['lam_g'][i] = np.asarray(sol['lam_g']).ravel()
            new['fresh'][i] = False
            new['last'][i] = cmd
            new['status'][i] = 0 if np.isfinite(w).all() else 1
        return stack_cmd(out[:, 0].copy(), out[:, 1].copy()), new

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
