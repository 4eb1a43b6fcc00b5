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
   like the robot clips a command (|v|, |omega|, then each wheel speed, whose round trip is
   evaluated only where a wheel exceeds the rim limit; Nav2 bounds its noises the same way) and
   ``eps^k`` recomputed as ``U^k - u`` (the bounded noise).
2. Rollout from the measured pose, each step along its mid-step heading (the protocol's arc
   without its sinc(omega dt / 2) chord factor, 1 - 1e-4 at the largest turn rate): poses
   ``q^k_{j+1}``. The samples, their costs per step and their weighted mean are evaluated in
   float32 (as Nav2 does), each sample's cost summed over the horizon in float64. The rollout
   runs in the measured pose's body frame (position 0, heading 0) against the reference carried
   into that frame in float64 (positions rotated by -theta, headings wrapped relative to it):
   the costs are the same in exact arithmetic, and the float32 work no longer depends on the
   branch of the measured heading (theta and theta + 2 pi, as a quaternion sends it, give the
   same command). The mid-step headings are the running sums of ``(w_{j-1} + w_j) dt / 2``
   (``w_{-1} = 0``), the positions ``dt`` times the running sums of ``v (cos, sin)(heading)``;
   each robot's terms (its reference in its body frame, the heading critic's ``(cos, sin)`` of
   the reference heading, the effort critic's centres, see below) are evaluated in float64 once
   per call for every robot of the call, elementwise, then rounded to float32.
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
drawn from ``numpy.random.default_rng([seed, n])`` (Box-Muller pairs of its raw bits, see
:meth:`Mppi.noise`), n the call counter kept in the state, so a run is reproducible, a batch row
equals the same robot run alone bit for bit, and every trial and law comparison sees the same
sampling (the runs stay paired). The arithmetic is elementwise per robot
and its sums run over one robot's samples (no matrix products, whose blocking could depend on the
batch size). The samples are laid out ``(v or omega, robot, horizon step, sample)``, so the
rollout's running sums are vector adds over contiguous rows, one robot at a time.

A call may take one time per robot (``row_times``: ``t`` an ``(N,)`` array), each robot's horizon
reference sampled at its own times; a robot's terms are the same as at its time alone.

Compiled loops: with numba installed, the bounding, rollout and stage costs of step 1-3 and the
noise's exact operations run compiled (:mod:`~pkblc_ros.core.laws.mppi_kernels`), the same IEEE
operations in the same order as the numpy stages here, so the same bits; what numpy rounds its own
way (log, cos, sin, exp, sums over the samples, the weighted mean) stays numpy in both.

The law has no exact feedforward (a sampled optimum is not (v_d, omega_d) at zero error) and is
model based (it predicts the timed reference).
"""
from __future__ import annotations

import dataclasses
import threading
from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt

from pkblc_ros.core.arrays import FloatArray, wrap
from pkblc_ros.core.laws.base import Law, Reference, State, stack_cmd
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.trajectories import Trajectory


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


CHUNK_ROWS = 1
"""Robots whose samples are evaluated together: one robot's float32 work arrays ``(2, 1, H, K)``
(about 0.25 MB each at the default sizes) stay in a core's L2 cache."""

COMPILED_ROWS = 16
"""Robots whose samples the compiled loops evaluate together (one numpy ``sin`` and ``cos`` of
their headings, one weighted mean): the work arrays of at most 16 robots (about 0.5 MB a robot
at the default sizes) at a time."""

TINY_WEIGHT = 1e-30
"""Sample weights below this are taken as 0: in float32 they would be subnormal numbers, which
multiply about a hundred times slower, and their share of the mean is below float32 resolution."""

NOISE_KEPT = 40
"""Noise draws a law keeps, the latest call numbers (about 0.24 MB each at the default sizes).
A loop whose rows run behind each other by up to this many calls (the plant's sensing-delay
groups: the rows of a delay of d steps make call n at step n + d) draws each number once."""

ROW_BUFFER = 16
"""NumPy's ufunc buffer size (elements) while the float32 samples are worked on (the caller's is
restored before the float64 sums): smaller than a row of K samples. For an elementwise operation
whose operands are not all contiguous arrays of one shape (a term per horizon step against every
sample, a slice along the horizon) NumPy's iterator copies operands through buffers of its
default 8192 elements when the rows are shorter than that; with buffers smaller than a row it
loops over the rows in place. Buffers only copy (these operations have no casts), so every value
is the same."""

_SCRATCH = threading.local()


def _kernels() -> Any:
    """:mod:`~pkblc_ros.core.laws.mppi_kernels` when its compiled loops run (numba installed and
    not switched off), else None (the numpy stages). Imported on first use: numba's import is
    paid only by a process that runs MPPI."""
    from pkblc_ros.core import compiled
    return compiled.loops('pkblc_ros.core.laws.mppi_kernels', None, "MPPI's compiled loops")


def _scratch(name: str, shape: tuple[int, ...]) -> npt.NDArray[np.float32]:
    """A float32 work array of this shape, kept per thread and reused by every call (its contents
    never outlive the call that fills it): fresh large arrays cost a page fault per 4 KB."""
    bufs: dict[tuple[str, tuple[int, ...]], Any] | None = getattr(_SCRATCH, 'bufs', None)
    if bufs is None:
        bufs = _SCRATCH.bufs = {}
    arr = bufs.get((name, shape))
    if arr is None:
        arr = bufs[(name, shape)] = np.empty(shape, dtype=np.float32)
    return arr


def wheels_may_exceed(robot: RobotParams) -> bool:
    """Whether a command inside the box can exceed a wheel's rim limit (``v_max + omega_max L /
    2 > r wheel_speed_max``, in float64): where it cannot, :func:`bound_commands` skips the wheel
    test."""
    return bool(robot.v_max + 0.5 * robot.wheel_separation * robot.omega_max
                > robot.wheel_speed_max * robot.wheel_radius)


def bound_commands(v: npt.NDArray[Any], omega: npt.NDArray[Any], robot: RobotParams,
                   work: npt.NDArray[Any] | None = None
                   ) -> tuple[npt.NDArray[Any], npt.NDArray[Any]]:
    """Clip (v, omega) arrays of any shape as the robot does (box, then each wheel speed), in
    their own dtype; the inputs are overwritten. ``work``, of shape ``(2,) + v.shape`` and v's
    dtype, is used for the wheel test if given.

    Like :func:`~pkblc_ros.core.robot.saturate`, the wheel round trip (wheel speeds, clipped,
    back to (v, omega)) is evaluated only where a wheel exceeds the rim limit, i.e. where
    ``|v| + |omega| L / 2 > r wheel_speed_max`` (in floating point the larger wheel speed is
    exactly that sum); every other element keeps its box-clipped value bit for bit."""
    np.clip(v, -robot.v_max, robot.v_max, out=v)
    np.clip(omega, -robot.omega_max, robot.omega_max, out=omega)
    lim = robot.wheel_speed_max * robot.wheel_radius       # wheel rim speed limit
    half = 0.5 * robot.wheel_separation
    if not wheels_may_exceed(robot):
        return v, omega                                     # the box keeps the wheels inside
    wheels = np.empty((2,) + v.shape, dtype=v.dtype) if work is None else work
    fast, turn = wheels[0], wheels[1]
    np.abs(v, out=fast)
    np.abs(omega, out=turn)
    turn *= half
    fast += turn                                            # the larger wheel rim speed
    hit = fast > lim
    if not hit.any():
        return v, omega
    if v.flags.c_contiguous and omega.flags.c_contiguous:
        at = np.flatnonzero(hit)                            # a few elements: index them
        v_flat, w_flat = v.reshape(-1), omega.reshape(-1)
        vh, wh = v_flat[at], w_flat[at]
    else:
        vh, wh = v[hit], omega[hit]
    left = wh * half
    right = vh + left
    left = vh - left
    np.clip(right, -lim, lim, out=right)
    np.clip(left, -lim, lim, out=left)
    vh = right + left
    vh *= 0.5
    wh = right - left
    wh *= 1.0 / robot.wheel_separation
    if v.flags.c_contiguous and omega.flags.c_contiguous:
        v_flat[at] = vh
        w_flat[at] = wh
    else:
        v[hit] = vh
        omega[hit] = wh
    return v, omega


def _running_sum(name: str, a: npt.NDArray[np.float32], axis: int) -> None:
    """In place along ``axis`` of a work array (a view of :func:`_scratch` ``name``): one vector
    add per horizon step over contiguous slabs (the same sums, in the same order, as ``cumsum``,
    which is slow along a short axis); the slab views are made once per work array."""
    bufs = _SCRATCH.bufs
    key = (f'slabs {name} {axis}', a.shape)
    where = (a.__array_interface__['data'][0], a.strides)
    made = bufs.get(key)
    if made is None or made[0] != where:
        lead = (slice(None),) * axis
        made = bufs[key] = (where, [(a[lead + (j - 1,)], a[lead + (j,)])
                                    for j in range(1, a.shape[axis])])
    add = np.add
    for prev, cur in made[1]:
        add(prev, cur, cur)


class Mppi(Law[MppiParams]):
    """MPPI with Nav2-style critics adapted to a timed reference."""

    name = 'mppi'
    Params = MppiParams
    has_feedforward = False
    model_based = True
    row_times = True

    def __init__(self, params: MppiParams | Mapping[str, Any] | None = None,
                 robot: RobotParams | None = None) -> None:
        super().__init__(params, robot)
        self._kept: dict[int, npt.NDArray[np.float32]] = {}
        """Noise draws by call number (:meth:`_noise_kept`)."""

    def prepare(self, trajectory: Trajectory, dt: float) -> None:
        """Load (or, the first time on a machine, compile) the compiled loops now, by one step of
        a two-sample MPPI on the trajectory, so that a node's first control step does not wait
        for them (a no-op without numba)."""
        if _kernels() is None:
            return
        tiny = Mppi(dataclasses.replace(self.params, samples=2, horizon=2), self.robot)
        t = trajectory.t_start
        pose = np.zeros((1, 3))
        tiny.step(t, pose, Reference.of(trajectory, t), tiny.init_state(1), dt)

    def init_state(self, n: int) -> State:
        p = self.params
        return {'sequence': np.zeros((n, p.horizon, 2)), 'fresh': np.ones(n, dtype=bool),
                'last': np.zeros((n, 2)), 'count': np.zeros(n, dtype=np.int64)}

    def noise(self, count: int,
              out: npt.NDArray[np.float32] | None = None) -> npt.NDArray[np.float32]:
        """The sampling noise ``(2, H, K)`` (v, omega; std applied) of call number ``count``
        (in ``out`` if given, a C-contiguous float32 array of that shape).

        Box-Muller pairs in float32: ``sqrt(-2 ln u1) (cos, sin)(2 pi u2)`` with 24-bit uniforms
        ``u1`` in (0, 1], ``u2`` in [0, 1) from the PCG64 stream seeded ``[seed, count]`` (one
        64-bit word per pair; the tails end at sqrt(48 ln 2) = 5.77 std)."""
        p = self.params
        f32 = np.float32
        h, k = p.horizon, p.samples
        n = h * k
        raw = np.random.default_rng([p.seed, count]).bit_generator.random_raw(n)
        kernels = _kernels()
        if out is None:
            eps = np.empty((2, h, k), dtype=np.float32)
        elif out.shape != (2, h, k) or out.dtype != np.float32 or not out.flags.c_contiguous:
            raise ValueError(f'noise out must be a C-contiguous float32 array of shape '
                             f'{(2, h, k)}')
        else:
            eps = out
        if kernels is not None:                         # the same operations, compiled
            inputs = _scratch('noise inputs', (2, n))
            kernels.noise_inputs(raw, inputs)
            log_u = np.log(inputs[0], out=inputs[0])
            flat = eps.reshape(2, n)
            np.cos(inputs[1], out=flat[0])
            np.sin(inputs[1], out=flat[1])
            kernels.noise_finish(flat, log_u, f32(p.std_v), f32(p.std_omega))
            return eps
        bits = raw.view(np.uint32)
        bits >>= np.uint32(8)                           # 24 bits: exact in float32 (and int32)
        ints = bits.view(np.int32)
        radius = _scratch('radius', (h, k))
        np.copyto(radius, ints[:n].reshape(h, k), casting='unsafe')
        radius += f32(1.0)
        radius *= f32(2.0 ** -24)                       # u1
        np.log(radius, out=radius)
        radius *= f32(-2.0)
        np.sqrt(radius, out=radius)
        angle = eps[1]
        np.copyto(angle, ints[n:].reshape(h, k), casting='unsafe')
        angle *= f32(2.0 * np.pi * 2.0 ** -24)          # 2 pi u2
        np.cos(angle, out=eps[0])
        np.sin(angle, out=angle)
        eps *= radius
        eps[0] *= f32(p.std_v)
        eps[1] *= f32(p.std_omega)
        return eps

    def _noise_kept(self, count: int, keep: bool = True) -> npt.NDArray[np.float32]:
        """:meth:`noise` of ``count`` (a pure function of the parameters and the count: the same
        array whoever asks), kept for the :data:`NOISE_KEPT` latest call numbers when ``keep``:
        a call whose rows are at different call numbers (rows that run behind each other) keeps
        them; one whose rows are all at one number (one robot, a plain batch) draws into a work
        array it reuses on every such call (valid until the next one), as holding arrays it will
        not read again costs it fresh memory on every call."""
        kept = self._kept
        eps = kept.get(count)
        if eps is None:
            p = self.params
            eps = self.noise(count, None if keep else _scratch('noise', (2, p.horizon, p.samples)))
            if keep:
                eps.flags.writeable = False
                kept[count] = eps
                if len(kept) > NOISE_KEPT:
                    del kept[min(kept)]
        return eps

    def step(self, t: float, pose: FloatArray, ref: Reference, state: State,
             dt: float) -> tuple[FloatArray, State]:
        p = self.params
        n, h = pose.shape[0], p.horizon
        offsets = dt * np.arange(2 * h + 1, dtype=np.float64) * 0.5
        # every half step: poses, mid-step headings; one row of times per robot (row_times) or
        # one row for all, the fields (1 | n, 2 H + 1)
        times = np.atleast_1d(np.asarray(t, dtype=np.float64))[:, None] + offsets[None, :]
        sampled = ref.at(times.ravel())
        fut = _Future(*(np.asarray(getattr(sampled, name), dtype=np.float64).reshape(times.shape)
                        for name in ('x', 'y', 'theta', 'v', 'omega')))
        v_ff = fut.v[:, 0::2]
        w_ff = fut.omega[:, 0::2]
        seq = state['sequence']
        fresh = state['fresh']
        if fresh.any():
            ff = np.empty((v_ff.shape[0], h, 2))
            ff[:, :, 0] = v_ff[:, :h]
            ff[:, :, 1] = w_ff[:, :h]
            seq = np.where(fresh[:, None, None], ff, seq)
        rows32 = self._rows(pose, seq, state['last'], fut, v_ff[:, :h], w_ff[:, :h], dt)
        counts = state['count']
        new = np.empty((n, h, 2))
        calls = np.unique(counts)
        kernels = _kernels()                      # the switch, read once a call
        chunk = CHUNK_ROWS if kernels is None else COMPILED_ROWS
        for c in calls:                           # one noise draw per call number
            rows = np.flatnonzero(counts == c)
            eps = self._noise_kept(int(c), keep=calls.size > 1)
            for lo in range(0, len(rows), chunk):
                r = rows[lo:lo + chunk]
                new[r] = self._update(rows32.take(r), eps, dt, kernels)
        cmd = stack_cmd(new[:, 0, 0].copy(), new[:, 0, 1].copy())
        shifted = np.empty_like(new)
        shifted[:, :-1] = new[:, 1:]
        shifted[:, -1, 0] = v_ff[:, h]
        shifted[:, -1, 1] = w_ff[:, h]
        return cmd, {'sequence': shifted, 'fresh': np.zeros(n, dtype=bool), 'last': cmd.copy(),
                     'count': counts + 1}

    @property
    def _unit(self) -> float:
        """The weight the float32 stage costs are measured in (one multiplication less)."""
        p = self.params
        return p.w_effort if p.w_effort > 0.0 else 1.0

    def _rows(self, pose: FloatArray, seq: FloatArray, last: FloatArray, fut: _Future,
              v_ff: FloatArray, w_ff: FloatArray, dt: float) -> _Rows:
        """The per-robot terms of a call in float64, then float32 (elementwise: a robot's
        values do not depend on the batch): the nominal sequences, the reference in each measured
        pose's body frame, the heading critic's factors and the effort critic's centres."""
        p = self.params
        f32 = np.float32
        unit = self._unit
        n, h = seq.shape[0], seq.shape[1]
        xd = fut.x[:, 2::2]                                 # (1 | n, H)
        yd = fut.y[:, 2::2]
        th_mid = fut.theta[:, 1::2]
        u = np.empty((2, n, h), dtype=f32)                  # nominal: v, omega
        u[0] = seq[:, :, 0]
        u[1] = seq[:, :, 1]
        c0, s0 = np.cos(pose[:, 2])[:, None], np.sin(pose[:, 2])[:, None]
        dx = xd - pose[:, 0, None]
        dy = yd - pose[:, 1, None]
        ref = np.empty((2, n, h, 1), dtype=f32)            # body-frame reference / dt
        ref[0, :, :, 0] = (c0 * dx + s0 * dy) / dt
        ref[1, :, :, 0] = (c0 * dy - s0 * dx) / dt
        head = None
        if p.w_theta > 0.0:                                 # -w_theta (cos, sin)(theta_d - theta)
            rel = wrap(th_mid - pose[:, 2, None])           # (n, H)
            weight = -p.w_theta / unit
            head = np.empty((2, n, h, 1), dtype=f32)
            head[0, :, :, 0] = weight * np.cos(rel)
            head[1, :, :, 0] = weight * np.sin(rel)
        g = p.gamma * np.array([1.0 / (p.std_v * p.std_v), 1.0 / (p.std_omega * p.std_omega)])
        u64 = u.astype(np.float64)
        ff = np.stack([v_ff, w_ff])                         # (2, 1 | n, H)
        quad = None
        if p.w_effort > 0.0:
            # w_e (U - u_ff)^2 + g u (U - u) = w_e (U - c)^2 + const, c = u_ff - g u / (2 w_e)
            quad = (ff - (0.5 / p.w_effort) * g[:, None, None] * u64).astype(f32)
        elif p.gamma > 0.0:                                 # g u . U without the constant
            quad = (g[:, None, None] * u64).astype(f32)
        return _Rows(u=u, ref=ref, head=head, quad=None if quad is None else quad[..., None],
                     last=last.T.astype(f32)[..., None])

    def _update(self, rows: _Rows, eps: npt.NDArray[np.float32], dt: float,
                kernels: Any) -> FloatArray:
        """The new nominal sequences ``(m, H, 2)`` of m robots sharing the noise ``eps``, from the
        compiled loops ``kernels`` (:func:`_kernels`) or, None, the numpy stages."""
        p = self.params
        u = rows.u
        m = u.shape[1]
        shape = (2, m, p.horizon, p.samples)
        if kernels is not None:
            vw, cost = self._compiled(kernels, rows, eps, dt)
        else:
            buffer = np.setbufsize(ROW_BUFFER)
            try:
                vw = np.add(u[..., None], eps[:, None], out=_scratch('vw', shape))  # samples
                bound_commands(vw[0], vw[1], self.robot, _scratch('a', shape))
                stage = self._stage(rows, vw, dt)
            finally:
                np.setbufsize(buffer)
            cost = stage.sum(axis=1, dtype=np.float64)
        cost -= cost.min(axis=1, keepdims=True)
        cost *= -self._unit / p.temperature
        weights = np.exp(cost)
        weights /= weights.sum(axis=1, keepdims=True)
        weights[weights < TINY_WEIGHT] = 0.0           # no float32 subnormals (slow to multiply)
        mean = np.einsum('cmhk,mk->cmh', vw, weights.astype(np.float32))
        new = np.empty((m, p.horizon, 2))
        new[:, :, 0] = mean[0]
        new[:, :, 1] = mean[1]
        return new

    def _coefficients(self, dt: float) -> tuple[np.float32, np.float32]:
        """The float32 factors of the position and smoothness terms in units of :attr:`_unit`:
        ``w_pos dt^2`` (the rollout sums are in units of dt) and ``w_smooth / dt``."""
        p = self.params
        unit = self._unit
        return np.float32(p.w_pos * dt * dt / unit), np.float32(p.w_smooth / dt / unit)

    def _compiled(self, kernels: Any, rows: _Rows, eps: npt.NDArray[np.float32],
                  dt: float) -> tuple[npt.NDArray[np.float32], FloatArray]:
        """:meth:`_update`'s bounded samples ``(2, m, H, K)`` and horizon costs ``(m, K)`` from
        the compiled loops (:mod:`~pkblc_ros.core.laws.mppi_kernels`): the values of
        :func:`bound_commands` and :meth:`_stage`, bit for bit (the headings' cos and sin are
        numpy's)."""
        p = self.params
        f32 = np.float32
        rb = self.robot
        m, h, k = rows.u.shape[1], p.horizon, p.samples
        vw = _scratch('vw', (2, m, h, k))
        cs = _scratch('b', (2, m, h, k))
        head = cs[0]
        cost = np.empty((m, k))
        none = np.zeros((2, m, h), dtype=f32)
        mode = 0 if rows.head is None else 1
        if rows.quad is not None:
            mode |= 2 if p.w_effort > 0.0 else 4
        kernels.samples(rows.u, eps, f32(rb.v_max), f32(rb.omega_max),
                        f32(rb.wheel_speed_max * rb.wheel_radius), f32(0.5 * rb.wheel_separation),
                        f32(1.0 / rb.wheel_separation), f32(0.5 * dt), wheels_may_exceed(rb),
                        vw, head)
        np.sin(head, out=cs[1])
        np.cos(head, out=cs[0])
        c_pos, c_smooth = self._coefficients(dt)
        kernels.costs(vw, cs, rows.ref[..., 0], none if rows.head is None else rows.head[..., 0],
                      none if rows.quad is None else rows.quad[..., 0], rows.last[..., 0],
                      c_pos, c_smooth if p.w_smooth > 0.0 else f32(0.0), mode, cost)
        return vw, cost

    def _stage(self, rows: _Rows, vw: npt.NDArray[np.float32],
               dt: float) -> npt.NDArray[np.float32]:
        """The terms of S^k per horizon step ``(m, H, K)`` of every sample (float32; S^k is
        their sum over the horizon in float64), up to a constant per robot (which the weights do
        not see) and in units of :attr:`_unit`; vw holds the bounded samples ``(2, m, H, K)``
        (float32)."""
        p = self.params
        f32 = np.float32
        shape = vw.shape
        v, w = vw[0], vw[1]
        a = _scratch('a', shape)
        b = _scratch('b', shape)
        # mid-step heading relative to the measured one: dt (sum_{i<j} w_i + w_j / 2), the
        # running sum of q_0 = w_0 dt / 2, q_j = (w_{j-1} + w_j) dt / 2
        half = np.multiply(w, f32(0.5 * dt), out=a[1])
        head = a[0]
        head[:, 0] = half[:, 0]
        np.add(half[:, :-1], half[:, 1:], out=head[:, 1:])
        _running_sum('a0', head, 1)
        np.sin(head, out=b[1])
        np.cos(head, out=b[0])                          # b: (cos, sin) of the heading
        xy = np.multiply(b, v, out=a)
        _running_sum('a0', xy[0], 1)                    # position = dt * xy in the body frame
        _running_sum('a1', xy[1], 1)
        xy -= rows.ref
        xy *= xy
        stage: npt.NDArray[np.float32] = np.add(xy[0], xy[1], out=_scratch('stage', shape[1:]))
        c_pos, c_smooth = self._coefficients(dt)
        stage *= c_pos
        if rows.head is not None:                       # w_theta (1 - cos) without the 1
            b *= rows.head                              # -w_theta cos(theta_mid - theta_d(mid))
            stage += b[0]
            stage += b[1]
        if rows.quad is not None:
            if p.w_effort > 0.0:                        # (U - c)^2
                err = np.subtract(vw, rows.quad, out=a)
                err *= err
            else:                                       # g u . U
                err = np.multiply(vw, rows.quad, out=a)
            stage += err[0]
            stage += err[1]
        if p.w_smooth > 0.0:
            rate = a
            np.subtract(vw[:, :, 1:], vw[:, :, :-1], out=rate[:, :, 1:])
            np.subtract(vw[:, :, 0], rows.last, out=rate[:, :, 0])
            rate *= rate
            np.add(rate[0], rate[1], out=rate[0])
            rate[0] *= c_smooth
            stage += rate[0]
        return stage


@dataclasses.dataclass(frozen=True)
class _Future:
    """The reference every half step of the horizon, ``(1 | n, 2 H + 1)`` each: one row for all
    robots, or one per robot (one time per robot)."""

    x: FloatArray
    y: FloatArray
    theta: FloatArray
    v: FloatArray
    omega: FloatArray


@dataclasses.dataclass(frozen=True)
class _Rows:
    """The float32 terms of the robots of a call (robot axis 1)."""

    u: npt.NDArray[np.float32]              # (2, n, H) nominal sequences: v, omega
    ref: npt.NDArray[np.float32]            # (2, n, H, 1) body-frame reference positions / dt
    head: npt.NDArray[np.float32] | None    # (2, n, H, 1) -w_theta (cos, sin) of its heading
    quad: npt.NDArray[np.float32] | None    # (2, n, H, 1) effort centres (or g u without effort)
    last: npt.NDArray[np.float32]           # (2, n, 1) the command sent last

    def take(self, r: npt.NDArray[np.intp]) -> _Rows:
        """Robots r only."""
        return _Rows(u=self.u[:, r], ref=self.ref[:, r],
                     head=None if self.head is None else self.head[:, r],
                     quad=None if self.quad is None else self.quad[:, r], last=self.last[:, r])
