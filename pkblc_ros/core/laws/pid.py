"""Kinematic PID on the body-frame errors, with reference feedforward and anti-windup.

The seed paper's 'PID Kinematic' baseline (section VI): two PID channels on the body-frame errors
of section III, no model-based design (gains are not derived from the error dynamics, hence no
stability guarantee; Astrom & Hagglund, *Advanced PID Control*, 2006, ch. 3 for the anti-windup and
derivative filter used here)::

    v     = v_d cos(e_theta) + k_px e_x + k_ix I_x + k_dx D_x
    omega = omega_d + k_py e_y + k_ptheta e_theta + k_iy I_y + k_dtheta D_theta

Integrators (forward Euler) ``I_x += e_x dt``, ``I_y += e_y dt``, each clamped to ``+-i_max``.
Derivatives: the backward difference of the error, low-pass filtered with time constant
``tau_d`` (``D_k = a D_{k-1} + (1 - a)(e_k - e_{k-1}) / dt``, ``a = tau_d / (tau_d + dt)``); on the
first step there is no previous error and ``D = 0``. The derivative acts on the error, not on the
measurement alone: the reference moves, so the measured pose's rate is not the error's rate.

Anti-windup by conditional integration: the command is evaluated with the updated integrators;
where it would saturate under ``self.robot`` (the same clip the robot model applies), an integrator
keeps its previous value unless its error drives it back toward zero. The same rule applies, per
channel, where the command actually sent differs from the saturated output (a rate limit acted;
:meth:`Pid.commanded`). The law itself never clips its output.

Signs: all gains >= 0; e_y > 0 (reference to the left) turns left, e_theta > 0 turns left.
State: ``integral (N, 2)`` [I_x, I_y], ``prev_error (N, 3)``, ``deriv (N, 2)`` [D_x, D_theta],
``has_prev (N,)``, and this step's ``integral_before (N, 2)`` and output ``out (N, 2)`` (for
:meth:`Pid.commanded`). Zero error from the initial state gives exactly (v_d, omega_d).
"""
from __future__ import annotations

import dataclasses

import numpy as np

from pkblc_ros.core import compiled
from pkblc_ros.core.arrays import clip, FloatArray
from pkblc_ros.core.laws.base import Law, Reference, State, stack_cmd
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.robot import saturator
from pkblc_ros.core.tracking import body_errors
from pkblc_ros.core.trajectories import Trajectory


@dataclasses.dataclass(frozen=True)
class PidParams(Params):
    """PID gains of the two channels, integrator clamp and derivative filter."""

    PREFIX = 'pid'

    k_px: float = spec(
        3.1196771850537477, description='proportional gain on e_x (v += k_px e_x)', unit='1/s',
        gt_eq=0.0)
    k_ix: float = spec(
        0.2565371154673223, description='integral gain on e_x (v += k_ix I_x)', unit='1/s^2',
        gt_eq=0.0)
    k_dx: float = spec(0.0, description='derivative gain on e_x (v += k_dx D_x)', unit='1',
                       gt_eq=0.0)
    k_py: float = spec(
        8.92955805827776, description='proportional gain on e_y (omega += k_py e_y)',
        unit='rad/(m s)', gt_eq=0.0)
    k_iy: float = spec(0.15852518316609074, description='integral gain on e_y (omega += k_iy I_y)',
                       unit='rad/(m s^2)', gt_eq=0.0)
    k_ptheta: float = spec(2.0284534746036074, description='proportional gain on e_theta '
                           '(omega += k_ptheta e_theta)', unit='1/s', gt_eq=0.0)
    k_dtheta: float = spec(0.07054967543584546, description='derivative gain on e_theta '
                           '(omega += k_dtheta D_theta)', unit='1', gt_eq=0.0)
    i_max: float = spec(0.5, description='clamp on each integrator |I|', unit='m s', gt=0.0)
    tau_d: float = spec(0.1, description='time constant of the derivative low-pass filter; '
                        '0 = raw difference', unit='s', gt_eq=0.0)


def _columns(*cols: FloatArray) -> FloatArray:
    """``np.stack(cols, axis=1)`` without its Python-level overhead."""
    out = np.empty((len(cols[0]), len(cols)))
    for i, c in enumerate(cols):
        out[:, i] = c
    return out


class Pid(Law[PidParams]):
    """Kinematic PID with feedforward, conditional-integration anti-windup and filtered D."""

    name = 'pid'
    Params = PidParams
    row_times = True
    has_feedforward = True
    model_based = False

    def prepare(self, trajectory: Trajectory, dt: float) -> None:
        """Load (or, the first time on a machine, compile) the compiled saturation now, so that
        a node's first control step does not wait for it."""
        saturator(self.robot)(np.zeros((1, 2)))

    def init_state(self, n: int) -> State:
        return {'integral': np.zeros((n, 2)), 'prev_error': np.zeros((n, 3)),
                'deriv': np.zeros((n, 2)), 'has_prev': np.zeros(n, dtype=bool),
                'integral_before': np.zeros((n, 2)), 'out': np.zeros((n, 2))}

    def _command(self, r_v: FloatArray, r_omega: FloatArray, e: tuple[FloatArray, ...],
                 i_x: FloatArray, i_y: FloatArray, d_x: FloatArray,
                 d_th: FloatArray) -> FloatArray:
        p = self.params
        e_x, e_y, e_th = e
        v = r_v * np.cos(e_th) + (p.k_px * e_x + p.k_ix * i_x + p.k_dx * d_x)
        omega = r_omega + (p.k_py * e_y + p.k_ptheta * e_th + p.k_iy * i_y + p.k_dtheta * d_th)
        return stack_cmd(v, omega)

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        p = self.params
        r = ref.sample
        e = body_errors(pose, r)
        e_x, e_y, e_th = e
        has_prev = state['has_prev']
        prev = state['prev_error']
        a = p.tau_d / (p.tau_d + dt)
        raw_dx = np.where(has_prev, (e_x - prev[:, 0]) / dt, 0.0)
        raw_dth = np.where(has_prev, (e_th - prev[:, 2]) / dt, 0.0)
        d_x = a * state['deriv'][:, 0] + (1.0 - a) * raw_dx
        d_th = a * state['deriv'][:, 1] + (1.0 - a) * raw_dth
        i_old = state['integral']
        i_x_new = clip(i_old[:, 0] + e_x * dt, -p.i_max, p.i_max)
        i_y_new = clip(i_old[:, 1] + e_y * dt, -p.i_max, p.i_max)
        trial = self._command(r.v, r.omega, e, i_x_new, i_y_new, d_x, d_th)
        saturated = saturator(self.robot, compiled=compiled.for_run(None))(trial)[1]
        # conditional integration: freeze where saturated, unless the error unwinds it
        keep_x = saturated & (e_x * i_old[:, 0] >= 0.0)
        keep_y = saturated & (e_y * i_old[:, 1] >= 0.0)
        i_x = np.where(keep_x, i_old[:, 0], i_x_new)
        i_y = np.where(keep_y, i_old[:, 1], i_y_new)
        redo = keep_x | keep_y
        cmd = (np.where(redo[:, None], self._command(r.v, r.omega, e, i_x, i_y, d_x, d_th), trial)
               if redo.any() else trial)
        new_state = {'integral': _columns(i_x, i_y), 'prev_error': _columns(e_x, e_y, e_th),
                     'deriv': _columns(d_x, d_th), 'has_prev': np.ones_like(has_prev),
                     'integral_before': i_old, 'out': cmd}
        return cmd, new_state

    def commanded(self, state: State, cmd: FloatArray) -> State:
        """Anti-windup on the command actually sent: where a channel's command differs from the
        law's saturated output (a rate limit acted), that channel's integrator takes back this
        step's update unless its error unwinds it (the rule of :meth:`step`, per channel: v for
        I_x, omega for I_y). Where nothing differs the state is returned as it is."""
        out = state['out']
        differs = cmd != saturator(self.robot, compiled=compiled.for_run(None))(out)[0]
        if not differs.any():
            return state
        i_old = state['integral_before']
        integral = state['integral']
        err = state['prev_error']   # this step's errors
        keep_x = differs[:, 0] & (err[:, 0] * i_old[:, 0] >= 0.0)
        keep_y = differs[:, 1] & (err[:, 1] * i_old[:, 1] >= 0.0)
        new = dict(state)
        new['integral'] = _columns(np.where(keep_x, i_old[:, 0], integral[:, 0]),
                                   np.where(keep_y, i_old[:, 1], integral[:, 1]))
        return new
