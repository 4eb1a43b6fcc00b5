"""MPPI: Model Predictive Path Integral control on the unicycle, tracking the TIMED reference.

The sampling-based MPC of Williams, Drews, Goldfain, Rehg, Theodorou ("Information theoretic MPC
for model-based reinforcement learning", ICRA 2017; and "Information-theoretic model predictive
control: theory and applications to autonomous driving", IEEE T-RO 34(6), 2018), in the form of
Nav2's default controller, ``nav2_mppi_controller`` (Macenski et al.): sample K control sequences
around a nominal one, clip them to the robot's limits, roll them out, score them with critics,
and move the nominal sequence to the softmax-weighted mean of the samples. Nav2's critics follow
a path and a goal; here they are adapted to a timed reference (each predicted pose is compared
with the reference at the same future time).

One control step, horizon H steps of the control period dt (Nav2: ``model_dt`` should be the
control period), nominal sequence ``u_j = (v_j, omega_j)``, j = 0..H-1:

1. Samples ``U^k_j = clip(u_j + eps^k_j)``, ``eps ~ N(0, diag(std_v^2, std_omega^2))``, clipped
   like the robot clips a command (|v|, |omega|, then each wheel speed; Nav2 bounds its noises
   the same way) and ``eps^k`` recomputed as ``U^k - u`` (the bounded noise).
2. Rollout from the measured pose, each step along its mid-step heading (the protocol's arc
   without its sinc(omega dt / 2) chord factor, 1 - 1e-4 at the largest turn rate): poses
   ``q^k_{j+1}``. The samples are evaluated in float32 (as Nav2 does), the sums in float64.
3. Cost of sample k, with the reference ``(x_d, y_d)`` at ``t + (j+1) dt`` (poses),
   ``theta_d`` at mid-step ``t + (j + 1/2) dt`` (the heading the step moves along) and
   ``(v_d, omega_d)`` at ``t + j dt`` (commands)::

       S^k = sum_j [ w_pos |p^k_{j+1} - p_d|^2                  (tracking the timed point)
                   + w_theta (1 - cos(theta^k_mid - theta_d,mid))    (heading, Nav2 PathAngle)
                   + w_effort ((v - v_d)^2 + (omega - omega_d)^2) ]  (effort, about (v_d, omega_d))
           + w_smooth sum_j |U^k_j - U^k_{j-1}|^2 / dt           (smoothness; U_{-1} = last sent)
           + gamma sum_j (u_j . eps^k_j) / std^2                 (control cost: Williams, Nav2)

4. Weights ``w^k = exp(-(S^k - min S) / temperature)`` normalised; the new nominal sequence is
   ``u_j <- sum_k w^k U^k_j`` (Nav2 takes the weighted mean of the bounded samples); the command
   is its first element, ``u_0``.
5. Warm start: the sequence is shifted by one step for the next call and its last element set to
   the feedforward ``(v_d, omega_d)`` there; the very first sequence is the feedforward.

Random numbers: deterministic and the same for every robot of a batch. The noise of a call is
drawn from ``numpy.random.default_rng([seed, n])``, n the call counter kept in the state, so a run
is reproducible, a batch row equals the same robot run alone bit for bit, and every trial and law
comparison sees the same sampling (the runs stay paired). The arithmetic is elementwise per robot
(no matrix products, whose blocking could depend on the batch size).

The law has no exact feedforward (a sampled optimum is not (v_d, omega_d) at zero error) and is
model based (it predicts the timed reference).
"""
from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import numpy.typing as npt

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.laws.base import Law, Reference, State, stack_cmd
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.trajectories import RefSample


@dataclasses.dataclass(frozen=True)
class MppiParams(Params):
    """Sampling, horizon and critic weights of MPPI."""

    PREFIX = 'mppi'

    samples: int = spec(1000, description='sampled control sequences K (Nav2 batch_size)', gt=0)
    horizon: int = spec(30, description='prediction horizon H in control periods (Nav2 '
                        'time_steps, with model_dt = the control period)', gt=0)
    std_v: float = spec(0.2, description='sampling standard deviation of v (Nav2 vx_std)',
                        unit='m/s', gt=0.0)
    std_omega: float = spec(0.4, description='sampling standard deviation of omega (Nav2 '
                            'wz_std)', unit='rad/s', gt=0.0)
    temperature: float = spec(1.0, description='softmax temperature of the sample weights '
                              'exp(-(S - min S) / temperature) (Nav2: 0.3)', unit='1', gt=0.0)
    gamma: float = spec(0.015, description='weight of the control cost gamma (u . eps) / std^2 '
                        '(Williams et al. 2018; Nav2 gamma)', unit='1', gt_eq=0.0)
    w_pos: float = spec(200.0, description='weight of the squared position error to the timed '
                        'reference, summed over the horizon', unit='1/m^2', gt_eq=0.0)
    w_theta: float = spec(2.0, description='weight of the heading error 1 - cos(theta - '
                          'theta_d), summed over the horizon', unit='1', gt_eq=0.0)
    w_effort: float = spec(0.5, description='weight of (v - v_d)^2 + (omega - omega_d)^2, summed '
                           'over the horizon', unit='s^2/m^2', gt_eq=0.0)
    w_smooth: float = spec(0.0005, description='weight of the squared command rate '
                           '|U_j - U_{j-1}|^2 / dt, summed over the horizon', unit='s^3/m^2',
                           gt_eq=0.0)
    seed: int = spec(0, description='seed of the sampling noise (the stream is keyed by '
                     '(seed, call counter))', gt_eq=0)


def bound_commands(v: npt.NDArray[Any], omega: npt.NDArray[Any],
                   robot: RobotParams) -> tuple[npt.NDArray[Any], npt.NDArray[Any]]:
    """Clip (v, omega) arrays of any shape as the robot does (box, then each wheel speed), in
    their own dtype; the inputs are overwritten."""
    np.minimum(np.maximum(v, -robot.v_max, out=v), robot.v_max, out=v)
    np.minimum(np.maximum(omega, -robot.omega_max, out=omega), robot.omega_max, out=omega)
    lim = robot.wheel_speed_max * robot.wheel_radius       # wheel rim speed limit
    half = 0.5 * robot.wheel_separation
    if robot.v_max + half * robot.omega_max <= lim:
        return v, omega                                     # the box keeps the wheels inside
    turn = half * omega
    right = v + turn
    left = v - turn
    np.minimum(np.maximum(right, -lim, out=right), lim, out=right)
    np.minimum(np.maximum(left, -lim, out=left), lim, out=left)
    np.add(right, left, out=v)
    v *= 0.5
    np.subtract(right, left, out=omega)
    omega *= 1.0 / robot.wheel_separation
    return v, omega


class Mppi(Law[MppiParams]):
    """MPPI with Nav2-style critics adapted to a timed reference."""

    name = 'mppi'
    Params = MppiParams
    has_feedforward = False
    model_based = True

    def init_state(self, n: int) -> State:
        p = self.params
        return {'sequence': np.zeros((n, p.horizon, 2)), 'fresh': np.ones(n, dtype=bool),
                'last': np.zeros((n, 2)), 'count': np.zeros(n, dtype=np.int64)}

    def noise(self, count: int) -> npt.NDArray[np.float32]:
        """The sampling noise ``(2, K, H)`` (v, omega; std applied) of call number ``count``."""
        p = self.params
        eps = np.random.default_rng([p.seed, count]).standard_normal(
            (2, p.samples, p.horizon), dtype=np.float32)
        eps[0] *= np.float32(p.std_v)
        eps[1] *= np.float32(p.std_omega)
        return eps

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        p = self.params
        n, h = pose.shape[0], p.horizon
        times = t + dt * np.arange(2 * h + 1, dtype=np.float64) * 0.5
        fut = ref.at(times)                       # every half step: poses, mid-step headings
        v_ff = np.asarray(fut.v)[0::2]
        w_ff = np.asarray(fut.omega)[0::2]
        seq = state['sequence']
        fresh = state['fresh']
        if fresh.any():
            ff = np.empty((h, 2))
            ff[:, 0] = v_ff[:h]
            ff[:, 1] = w_ff[:h]
            seq = np.where(fresh[:, None, None], ff[None], seq)
        counts = state['count']
        groups = np.unique(counts)
        if len(groups) == 1:
            eps = self.noise(int(groups[0]))[:, None]
        else:
            eps = np.empty((2, n, p.samples, h), dtype=np.float32)
            for c in groups:
                eps[:, counts == c] = self.noise(int(c))[:, None]
        u = seq.astype(np.float32)
        u_v = u[:, None, :, 0]
        u_w = u[:, None, :, 1]
        v, w = bound_commands(u_v + eps[0], u_w + eps[1], self.robot)
        cost = self._cost(pose, v, w, fut, v_ff[:h], w_ff[:h], state['last'], dt)
        if p.gamma > 0.0:
            eps_v = v - u_v
            eps_v *= u_v
            eps_w = w - u_w
            eps_w *= u_w
            cost += (p.gamma / (p.std_v * p.std_v)) * eps_v.sum(axis=2, dtype=np.float64)
            cost += (p.gamma / (p.std_omega * p.std_omega)) * eps_w.sum(axis=2, dtype=np.float64)
        cost -= cost.min(axis=1, keepdims=True)
        cost *= -1.0 / p.temperature
        weights = np.exp(cost)
        weights /= weights.sum(axis=1, keepdims=True)
        wk = weights.astype(np.float32)[:, :, None]
        new = np.empty((n, h, 2))
        new[:, :, 0] = (wk * v).sum(axis=1, dtype=np.float64)
        new[:, :, 1] = (wk * w).sum(axis=1, dtype=np.float64)
        cmd = stack_cmd(new[:, 0, 0].copy(), new[:, 0, 1].copy())
        shifted = np.empty_like(new)
        shifted[:, :-1] = new[:, 1:]
        shifted[:, -1, 0] = v_ff[h]
        shifted[:, -1, 1] = w_ff[h]
        return cmd, {'sequence': shifted, 'fresh': np.zeros(n, dtype=bool), 'last': cmd.copy(),
                     'count': counts + 1}

    def _cost(self, pose: FloatArray, v: npt.NDArray[Any], w: npt.NDArray[Any],
              fut: RefSample, v_ff: FloatArray, w_ff: FloatArray, last: FloatArray,
              dt: float) -> FloatArray:
        """S^k of every sample (N, K) without the control cost; v, w are (N, K, H) float32."""
        p = self.params
        f32 = np.float32
        x_d = np.asarray(fut.x, dtype=f32)[2::2]
        y_d = np.asarray(fut.y, dtype=f32)[2::2]
        th_mid = np.asarray(fut.theta)[1::2]
        turn = w * f32(dt)
        theta = np.cumsum(turn, axis=2)
        theta += pose[:, 2, None, None].astype(f32)
        turn *= f32(0.5)
        theta -= turn                                   # mid-step heading
        c = np.cos(theta)
        s = np.sin(theta)
        step = v * f32(dt)
        x = np.cumsum(step * c, axis=2)
        x += (pose[:, 0, None, None] - x_d).astype(f32)
        y = np.cumsum(step * s, axis=2)
        y += (pose[:, 1, None, None] - y_d).astype(f32)
        x *= x
        y *= y
        x += y
        stage = x
        stage *= f32(p.w_pos)
        if p.w_theta > 0.0:
            c *= np.cos(th_mid).astype(f32)
            s *= np.sin(th_mid).astype(f32)
            c += s                                       # cos(theta_mid - theta_d(mid))
            c *= f32(-p.w_theta)
            c += f32(p.w_theta)
            stage += c
        if p.w_effort > 0.0:
            ev = v - v_ff.astype(f32)
            ev *= ev
            ew = w - w_ff.astype(f32)
            ew *= ew
            ev += ew
            ev *= f32(p.w_effort)
            stage += ev
        if p.w_smooth > 0.0:
            dv = np.diff(v, axis=2, prepend=np.broadcast_to(
                last[:, None, None, 0].astype(f32), v.shape[:2] + (1,)))
            dw = np.diff(w, axis=2, prepend=np.broadcast_to(
                last[:, None, None, 1].astype(f32), w.shape[:2] + (1,)))
            dv *= dv
            dw *= dw
            dv += dw
            dv *= f32(p.w_smooth / dt)
            stage += dv
        cost: FloatArray = stage.sum(axis=2, dtype=np.float64)
        return cost
