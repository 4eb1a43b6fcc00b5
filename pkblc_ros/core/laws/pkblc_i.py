"""P-KBLC with integral action (``pkblc_i``): the paper's law plus an integrator on each command
channel, with what the Lyapunov argument does and does not cover.

Law (body-frame errors of section III, gains scheduled as in :mod:`.pkblc`)::

    sigma = k_y e_y + k_theta(e_theta) sin(e_theta)          (the turn law's own error signal)
    v     = v_d cos(e_theta) + k_x(e_x) e_x + k_iv z_v,        z_v' = e_x
    omega = omega_d + v_d sigma + k_iw z_w,                    z_w' = sigma

**The speed channel is proven.** With the executed speed ``v_e = v - d_v`` (d_v a constant
additive loss) and any executed turn rate omega_e, the errors obey ``e_x' = omega_e e_y - v_e
+ v_d cos e_theta``, ``e_y' = -omega_e e_x + v_d sin e_theta``, ``e_theta' = omega_d - omega_e``.
With k_iw = 0 take::

    V_I = e_x^2 / 2 + e_y^2 / 2 + (1 - cos e_theta) / k_y + (k_iv / 2) (z_v - d_v / k_iv)^2

The omega_e e_x e_y terms cancel as in P-KBLC, ``e_x e_x'`` brings ``-k_x e_x^2 - k_iv e_x
(z_v - d_v / k_iv)``, which the estimate term cancels exactly, and the heading term is P-KBLC's::

    V_I_dot = -k_x(e_x) e_x^2 - v_d (k_theta(e_theta) / k_y) sin^2(e_theta)  <= 0

Conditions, all needed: V_I_dot is only negative SEMI-definite (no e_y, no estimate error in it);
it holds for a constant additive d_v while no command saturates and the integrator clamp is
inactive, with v_d >= 0. Then every error and the estimate stay in the level set V_I <= V_I(0), and
V_I(0) < 2 / k_y keeps |e_theta| < pi for all time ((1 - cos e_theta) / k_y reaches 2 / k_y only at
e_theta = pi). Convergence of e_x and sin e_theta to 0 follows from Barbalat's lemma with
v_d >= v_min > 0 and bounded v_d, omega_d and their derivatives (V_I_ddot bounded); the along-track
loss is then rejected (e_x -> 0 whatever constant d_v). e_y -> 0 needs more (as for P-KBLC, from
e_theta' -> 0), and is not claimed here.

**The turn channel is outside the proof.** The integrand that the argument above would cover for
a turn-rate loss d_w is sin(e_theta) (the estimate term ``(k_iw / (2 k_y)) (z_w - d_w / k_iw)^2``
cancels the heading term's cross product exactly). We do not use it: LaSalle's invariant set of
that loop is a LINE of equilibria on which a lateral offset is held by offsets of the estimates
(``v_d k_y e_y + k_iw (z_w - d_w / k_iw) = 0``), and in simulation the loop settles on it with a
lateral error of several centimetres. Integrating sigma instead pins the equilibrium at
e_y = e_theta = 0 (sigma = 0 and e_y' = v_d sin e_theta = 0 there) but breaks the exact
cancellation: with k_iw > 0 we state no Lyapunov result; the rejection of the turn-rate loss is
observed (test and study), not guaranteed.

**Under the protocol's slip** (``v_e = (1 - s_v) v``, jittering) the loss ``d_v = s_v v`` is
constant only while v is: at best ultimate boundedness holds, with a residual driven by the
variation of the loss and by the measurement noise.

Anti-windup: conditional integration on the command actually sent (:meth:`Law.commanded`): where
the sent command falls short of the law's in the direction an increment pushed, the increment is
taken back. Each integral contribution is clamped, ``|k_iv z_v| <= u_v_max`` and
``|k_iw z_w| <= u_w_max``. Zero error from the initial (zero) integrator state gives exactly
(v_d, omega_d).
"""
from __future__ import annotations

import dataclasses

import numpy as np

from pkblc_ros.core.arrays import clip, FloatArray
from pkblc_ros.core.laws.base import Law, Reference, State, stack_cmd
from pkblc_ros.core.laws.pkblc import feedback, lyapunov
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.tracking import body_errors


@dataclasses.dataclass(frozen=True)
class PkblcIParams(Params):
    """Gains of P-KBLC (see :mod:`.pkblc`) and of its two integrators."""

    PREFIX = 'pkblc_i'

    k_x0: float = spec(3.26522752539274, description='longitudinal gain at zero error, k_x(0); '
                       'v += k_x e_x', unit='1/s', gt=0.0)
    k_x1: float = spec(
        0.19078948759887085, description='slope of the scheduled longitudinal gain, '
        'k_x = k_x0 + k_x1 |e_x|', unit='1/(m s)', gt_eq=0.0)
    k_y: float = spec(
        29.00693659529346, description='lateral gain (constant); omega += v_d k_y e_y',
        unit='1/m^2', gt=0.0)
    k_theta0: float = spec(6.407702444392145, description='heading gain at zero error; '
                           'omega += v_d k_theta sin(e_theta)', unit='1/m', gt=0.0)
    k_theta1: float = spec(1.7673199876951502, description='slope of the scheduled heading gain, '
                           'k_theta = k_theta0 + k_theta1 |e_theta|', unit='1/(m rad)',
                           gt_eq=0.0)
    k_iv: float = spec(
        0.9039597073055672, description='integral gain of the speed channel, v += k_iv z_v, '
        'z_v = integral of e_x dt', unit='1/s^2', gt_eq=0.0)
    k_iw: float = spec(0.1382289397457113, description='integral gain of the turn-rate channel, '
                       'omega += k_iw z_w, z_w = integral of (k_y e_y + k_theta sin e_theta) dt',
                       unit='1/(m s)', gt_eq=0.0)
    u_v_max: float = spec(0.3, description='clamp on the speed integral contribution '
                          '|k_iv z_v|', unit='m/s', gt=0.0)
    u_w_max: float = spec(0.5, description='clamp on the turn-rate integral contribution '
                          '|k_iw z_w|', unit='rad/s', gt=0.0)


def lyapunov_speed_integral(e_x: FloatArray, e_y: FloatArray, e_theta: FloatArray,
                            z_v: FloatArray, d_v: float, params: PkblcIParams) -> FloatArray:
    """V_I of the module docstring (k_iw = 0, a constant additive speed loss d_v; k_iv > 0)."""
    zv = z_v - d_v / params.k_iv
    return lyapunov(e_x, e_y, e_theta, params.k_y) + 0.5 * params.k_iv * zv * zv


def _columns(a: FloatArray, b: FloatArray) -> FloatArray:
    out = np.empty((len(a), 2))
    out[:, 0] = a
    out[:, 1] = b
    return out


class PkblcI(Law[PkblcIParams]):
    """P-KBLC plus integral action on the speed and turn-rate channels."""

    name = 'pkblc_i'
    Params = PkblcIParams
    row_times = True

    def init_state(self, n: int) -> State:
        return {'z': np.zeros((n, 2)), 'increment': np.zeros((n, 2)), 'raw': np.zeros((n, 2))}

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        p = self.params
        r = ref.sample
        e_x, e_y, e_th = body_errors(pose, r)
        z = state['z']
        v_p, omega_p, sigma = feedback(e_x, e_y, e_th, r.v, r.omega, p)
        v = v_p + p.k_iv * z[:, 0]
        omega = omega_p + p.k_iw * z[:, 1]
        z_v = z[:, 0] + e_x * dt
        z_w = z[:, 1] + sigma * dt
        if p.k_iv > 0.0:
            lim = p.u_v_max / p.k_iv
            z_v = clip(z_v, -lim, lim)
        if p.k_iw > 0.0:
            lim = p.u_w_max / p.k_iw
            z_w = clip(z_w, -lim, lim)
        new_z = _columns(z_v, z_w)
        cmd = stack_cmd(v, omega)
        return cmd, {'z': new_z, 'increment': new_z - z, 'raw': cmd}

    def commanded(self, state: State, cmd: FloatArray) -> State:
        """Conditional integration: take back a channel's increment where the command sent fell
        short of the law's in the direction the increment pushed."""
        short = state['raw'] - cmd
        inc = state['increment']
        undo = (np.abs(short) > 1e-12) & (short * inc > 0.0)
        if not undo.any():
            return state
        out = dict(state)
        out['z'] = np.where(undo, state['z'] - inc, state['z'])
        return out

    def lyapunov(self, errors: tuple[FloatArray, FloatArray, FloatArray]) -> FloatArray:
        """The P-KBLC part V of V_I (the estimate term needs the unknown disturbance)."""
        p = self.params
        return lyapunov(errors[0], errors[1], errors[2], p.k_y)
