"""The realistic plant of docs/protocol.md v3: delays, wheel lag, true geometry, encoders, gyro,
fix.

One place for the whole chain, used by the study, ``pkblc-sim`` and the simulator node. Every
value is a key of :class:`PlantParams` (config group ``plant``); with every key at its default the
simulator runs the v2 loop unchanged (:func:`PlantParams.active` is False), so a run is bit for
bit a v2 run. When any key is on, step k replaces v2 steps 4 to 9 by (protocol v3)::

    4'. k >= d_s: the law is called at t_{k-d_s} with the reference at t_{k-d_s} and the
        measurement taken at step k-d_s; k < d_s: raw command (0, 0), the law is not called
    5'. law -> raw command;  6'. saturation (v2 step 6)
    6b. rate limit (robot.accel_v, robot.accel_omega; core.robot.rate_limit, which keeps the
        wheel-speed limit) -> (v_k, omega_k)
    7'. E_u += (v_k^2 + omega_k^2) dt (recorded command)
    7b. the wheels get (v_{k-d_a}, omega_{k-d_a}) ((0, 0) for k < d_a), as wheel speeds with the
        nominal r, L: phi*_R = (2v + L omega) / (2r), phi*_L = (2v - L omega) / (2r)
    7c. lag: phi[k] = a phi[k-1] + (1 - a) phi*, a = exp(-dt / lag_tau) (0 when off), phi[-1] = 0
    8'. ground motion with the true geometry r_R = r (1 + e_r), r_L = r (1 - e_r),
        L_t = L (1 + e_L): v_e = (r_R phi_R + r_L phi_L) / 2,
        omega_e = (r_R phi_R - r_L phi_L) / L_t,
        then slip (v2 step 8: encoders see the wheel, not the ground)
    9'. exact arc integration (v2 step 9)

With no lag and the nominal geometry, step 7b-8' hands the command to the ground as it is (the
wheel round trip is the identity in exact arithmetic), so a pure delay shifts the executed
commands by exactly d_a steps.

The measurement of step k is, by ``odometry``: ``pose`` the true pose + the scenario's noise (v2
step 3); ``encoders`` the dead-reckoned pose from quantised wheel ticks (nominal r, L, starts at
the true initial pose, no white noise). With ``estimator: ekf`` it is the estimate of the batched
EKF (:mod:`pkblc_ros.core.ekf`), which runs on the robot: it integrates the encoders' distance
and the gyro's rate of every step without delay and takes the 1 Hz absolute fix, which arrives
``d_s`` steps late, by re-running from its buffered state at the fix's stamp. The law then sees
that estimate through the sensing delay like any other measurement.

Gyro: omega_g[k] = omega_exec[k] + b + N(0, gyro_sigma^2), b ~ N(0, gyro_bias_sigma^2) once per
trial. Fix: every ``fix_period`` the true pose + N(0, fix_sigma_xy^2) m, N(0, fix_sigma_theta^2)
rad. Both come from their own seeded streams keyed by (seed, trajectory, trial), like the noise and
the slip, so every law sees the same realisation.

Predictor (``predictor: model``): the measured pose of step k-d_s is integrated forward over the
loop delay d_s + d_a with the commands that will be executed meanwhile (the command history,
nominal model), and the law is called at t_{k+d_a} with that pose: it acts on the pose the robot
will have when its command lands.
"""
from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Sequence
from typing import Any, TYPE_CHECKING

import numpy as np

from pkblc_ros.core.arrays import as_batch, FloatArray, sinc
from pkblc_ros.core.disturbances import _Chunked, DisturbanceSource, stream_seed
from pkblc_ros.core.laws.base import Law, Reference
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.robot import integrate_arc, rate_limit, RobotParams, saturate
from pkblc_ros.core.trajectories import RefSample, Trajectory
from pkblc_ros.errors import ConfigError, ShapeError

if TYPE_CHECKING:   # sim imports this module: its result type only for the annotations
    from pkblc_ros.core.sim import SimResult

GYRO_STREAM, FIX_STREAM = 2, 3
"""Stream numbers of the gyro and the fix (after the noise's 0 and the slip's 1)."""


@dataclasses.dataclass(frozen=True)
class PlantParams(Params):
    """Protocol v3's plant keys (every one off by default: a v2 run)."""

    PREFIX = 'plant'

    sensing_delay: float = spec(0.0, description='the law sees the measurement of '
                                'round(sensing_delay / dt) steps ago', unit='s', gt_eq=0.0)
    actuation_delay: float = spec(0.0, description='the wheels execute the command of '
                                  'round(actuation_delay / dt) steps ago', unit='s', gt_eq=0.0)
    lag_tau: float = spec(0.0, description='first-order lag of each wheel speed (0 = off)',
                          unit='s', gt_eq=0.0)
    odometry: str = spec('pose', description='measured pose: pose (true pose + noise) or '
                         'encoders (dead reckoning from wheel ticks)', one_of=('pose', 'encoders'))
    encoder_ticks: int = spec(4096, description='encoder ticks per wheel revolution (0 = '
                              'infinite resolution)', gt_eq=0)
    radius_error: float = spec(0.0, description='true r_R = r (1 + e), r_L = r (1 - e)', gt=-1.0,
                               lt=1.0)
    separation_error: float = spec(0.0, description='true L_t = L (1 + e)', gt=-1.0)
    gyro_sigma: float = spec(0.005, description='std of the gyro noise per sample', unit='rad/s',
                             gt_eq=0.0)
    gyro_bias_sigma: float = spec(0.002, description='std of the per-trial gyro bias',
                                  unit='rad/s', gt_eq=0.0)
    fix_period: float = spec(1.0, description='period of the absolute fix', unit='s', gt=0.0)
    fix_sigma_xy: float = spec(0.03, description='std of the fix position noise', unit='m',
                               gt_eq=0.0)
    fix_sigma_theta: float = spec(0.02, description='std of the fix heading noise', unit='rad',
                                  gt_eq=0.0)
    estimator: str = spec('none', description='what the law is fed: none (the odometry) or ekf',
                          one_of=('none', 'ekf'))
    ekf_ds_sigma: float = spec(1e-4, description='EKF: std of each step\'s encoder distance',
                               unit='m', gt=0.0)
    ekf_ds_rel: float = spec(0.05, description='EKF: relative std of each step\'s encoder '
                             'distance (slip jitter)', gt_eq=0.0)
    ekf_scale_sigma: float = spec(0.15, description='EKF: prior std of the ground / encoder '
                                  'distance scale (slip, radius error)', gt=0.0)
    ekf_scale_walk: float = spec(0.001, description='EKF: random walk of the distance scale',
                                 unit='1/sqrt(s)', gt_eq=0.0)
    ekf_bias_walk: float = spec(1e-5, description='EKF: random walk of the gyro bias',
                                unit='rad/s/sqrt(s)', gt_eq=0.0)
    predictor: str = spec('none', description='delay predictor: none or model (integrate the '
                          'measured pose over the loop delay with the command history)',
                          one_of=('none', 'model'))

    def _check(self) -> list[str]:
        if self.estimator == 'ekf' and self.odometry != 'encoders':
            return ['plant.estimator ekf needs plant.odometry encoders (it fuses the encoders, '
                    'the gyro and the fix)']
        return []

    @property
    def active(self) -> bool:
        """True when any key differs from v2 (the rate limit is the robot's, not counted)."""
        return (self.sensing_delay > 0.0 or self.actuation_delay > 0.0 or self.lag_tau > 0.0
                or self.odometry != 'pose' or self.radius_error != 0.0
                or self.separation_error != 0.0 or self.estimator != 'none'
                or self.predictor != 'none')

    def delay_steps(self, dt: float) -> tuple[int, int]:
        """(d_s, d_a) = (round(sensing_delay / dt), round(actuation_delay / dt))."""
        return int(round(self.sensing_delay / dt)), int(round(self.actuation_delay / dt))

    def fix_steps(self, dt: float) -> int:
        """Steps between two fixes, round(fix_period / dt), at least 1."""
        return max(1, int(round(self.fix_period / dt)))


class SensorStreams:
    """The gyro and fix noise of a batch of trials, from their own seeded per-trial streams."""

    def __init__(self, plant: PlantParams, *, trajectory: str, trials: Sequence[int],
                 base_seed: int = 0) -> None:
        self.plant = plant
        self.trials = [int(j) for j in trials]
        gyro = [np.random.default_rng(stream_seed(base_seed, trajectory, j, GYRO_STREAM))
                for j in self.trials]
        fix = [np.random.default_rng(stream_seed(base_seed, trajectory, j, FIX_STREAM))
               for j in self.trials]
        self.bias = np.array([g.standard_normal() for g in gyro]) * plant.gyro_bias_sigma
        sg = plant.gyro_sigma
        self._gyro = _Chunked(gyro, 1, lambda raw: np.multiply(raw, sg, out=raw))
        sf = np.array([plant.fix_sigma_xy, plant.fix_sigma_xy, plant.fix_sigma_theta])
        self._fix = _Chunked(fix, 3, lambda raw: np.multiply(raw, sf, out=raw))

    @property
    def n(self) -> int:
        return len(self.trials)

    def gyro(self, k: int, omega: FloatArray) -> FloatArray:
        """omega_g[k] = omega + b + N(0, gyro_sigma^2), ``(N,)``."""
        return omega + self.bias + self._gyro.at(k)[:, 0]

    def fix(self, index: int, pose: FloatArray) -> FloatArray:
        """Fix number ``index`` of the true pose ``(N, 3)``: pose + noise."""
        return pose + self._fix.at(index)


def integrate_increment(pose: FloatArray, ds: FloatArray, dth: FloatArray) -> FloatArray:
    """Exact arc of a travelled distance ``ds`` and turn ``dth`` (each ``(N,)``): h = dth / 2,
    x += ds sinc(h) cos(theta + h), y += ds sinc(h) sin(theta + h), theta += dth."""
    h = 0.5 * dth
    c = ds * sinc(h / np.pi)
    mid = pose[:, 2] + h
    out = np.empty_like(pose)
    np.add(pose[:, 0], c * np.cos(mid), out=out[:, 0])
    np.add(pose[:, 1], c * np.sin(mid), out=out[:, 1])
    np.add(pose[:, 2], dth, out=out[:, 2])
    return out


class Encoders:
    """Wheel angles, quantised counts and the dead-reckoned pose (nominal r, L)."""

    def __init__(self, pose0: FloatArray, plant: PlantParams, robot: RobotParams) -> None:
        n = pose0.shape[0]
        self.pose = pose0.copy()
        self.angle = np.zeros((n, 2))             # [left, right], rad
        self.counts = np.zeros((n, 2))
        self.ticks = plant.encoder_ticks
        self.r = robot.wheel_radius
        self.sep = robot.wheel_separation

    def advance(self, wheels: FloatArray, dt: float) -> tuple[FloatArray, FloatArray]:
        """Turn the wheels at ``wheels (N, 2)`` [left, right] rad/s over dt; return this step's
        odometry increments (ds, dth) and move the odometry pose by them."""
        if self.ticks:
            self.angle = self.angle + wheels * dt
            counts = np.floor(self.angle * (self.ticks / (2.0 * np.pi)))
            d_angle = (counts - self.counts) * (2.0 * np.pi / self.ticks)
            self.counts = counts
        else:
            d_angle = wheels * dt
            self.angle = self.angle + d_angle
        ds = self.r * (d_angle[:, 1] + d_angle[:, 0]) * 0.5
        dth = self.r * (d_angle[:, 1] - d_angle[:, 0]) / self.sep
        self.pose = integrate_increment(self.pose, ds, dth)
        return ds, dth


class _Predictor:
    """The delay predictor of every predicting row of a batch at once (protocol v3).

    Row i predicts from the measurement of step k - d_s[i] over its loop delay L_i = d_s[i] +
    d_a[i] with the commands of steps k - L_i .. k - 1, in that order (one
    :func:`~pkblc_ros.core.robot.integrate_arc` each: the nominal model's exact arcs).
    All rows run over the longest window L at once, a row's steps before its own window with a
    zero command, which moves nothing (``x + 0.0 = x``). The arcs of :func:`integrate_arc` are
    chained by running sums along the window (``cumsum`` adds in order, so each row's sums are
    the same additions as its arcs one by one): the same numbers as the loop.
    """

    def __init__(self, ds_row: np.ndarray, da_row: np.ndarray, mask: np.ndarray) -> None:
        self.rows = np.flatnonzero(mask)
        span = ds_row[self.rows] + da_row[self.rows]
        self.ds = ds_row[self.rows]
        self.longest = int(span.max()) if self.rows.size else 0
        steps = np.arange(self.longest)[:, None]
        self.idle = steps < (self.longest - span)[None, :]        # (L, P): before the window
        self.position = np.full(ds_row.shape[0], -1, dtype=np.intp)
        self.position[self.rows] = np.arange(self.rows.size)

    def poses(self, plant: PlantStepper, k: int, dt: float) -> FloatArray | None:
        """The predicted poses of step k of the predicting rows (in :attr:`rows` order)."""
        if not self.rows.size:
            return None
        rows, big = self.rows, self.longest
        pose: FloatArray = plant.meas_ring[(k - self.ds) % plant.meas_depth, rows]
        if not big:
            return pose
        slots = (k - big + np.arange(big)) % plant.depth
        cmd = plant.cmd_ring[slots[:, None], rows[None, :]]            # (L, P, 2)
        cmd[self.idle] = 0.0
        h = 0.5 * dt * cmd[..., 1]
        c = dt * cmd[..., 0] * sinc(h / np.pi)
        chain = np.empty((3, big + 1, rows.size))
        chain[:, 0] = pose.T
        np.multiply(h, 2.0, out=chain[2, 1:])
        np.cumsum(chain[2], axis=0, out=chain[2])                      # headings
        mid = chain[2, :-1] + h
        np.multiply(c, np.cos(mid), out=chain[0, 1:])
        np.multiply(c, np.sin(mid), out=chain[1, 1:])
        np.cumsum(chain[:2], axis=1, out=chain[:2])                    # positions
        out: FloatArray = np.ascontiguousarray(chain[:, -1].T)
        return out

    def pick(self, predicted: FloatArray | None, idx: np.ndarray) -> FloatArray:
        """The predicted poses of the batch rows ``idx``."""
        assert predicted is not None
        out: FloatArray = predicted[self.position[idx]]
        return out


@dataclasses.dataclass(frozen=True)
class PlantBlock:
    """Consecutive rows ``rows`` of a batch that share one plant, one robot (its rate limits) and,
    for the EKF, one set of gyro / fix streams (``sensors``, of those rows' trials)."""

    rows: slice
    plant: PlantParams
    robot: RobotParams
    sensors: SensorStreams | None = None


def _wheel_targets(cmd: FloatArray, r: float, sep: float) -> FloatArray:
    """Nominal wheel speeds [left, right] of the command (protocol v3 step 7b)."""
    two_v = 2.0 * cmd[:, 0]
    lw = sep * cmd[:, 1]
    return np.stack(((two_v - lw) / (2.0 * r), (two_v + lw) / (2.0 * r)), axis=1)


class PlantStepper:
    """The plant of a batch, one step at a time: everything of protocol v3's step k but the law.

    Per step k, in this order: :meth:`sense` (the measurement of step k: odometry or the EKF's
    estimate, the fix that arrives at k applied first), then the law's command (its input is
    :meth:`measurement` of step k - d_s), :meth:`limit` (saturation and the rate limit, 6' and
    6b) and :meth:`actuate` (7b to 9': actuation delay, wheel lag, true geometry, slip, arc;
    the encoders and the EKF's prediction). :func:`simulate_plant` and the simulator node both
    step the plant with it. ``blocks`` as for :func:`simulate_plant`.
    """

    def __init__(self, pose0: FloatArray, blocks: Sequence[PlantBlock],
                 disturbances: DisturbanceSource | None, robot: RobotParams,
                 dt: float) -> None:
        from pkblc_ros.core.ekf import BatchEkf
        pose = as_batch(pose0, 3, 'pose0').copy()
        n = pose.shape[0]
        self.n = n
        self.dt = dt
        self.robot = robot
        self.disturbances = disturbances
        self.pose = pose
        ds_row = np.zeros(n, dtype=np.intp)
        da_row = np.zeros(n, dtype=np.intp)
        for b in blocks:
            ds_row[b.rows], da_row[b.rows] = b.plant.delay_steps(dt)
        self.da_row = da_row
        limiters: list[tuple[slice, RobotParams]] = []    # contiguous blocks of one robot merged
        for b in blocks:
            if not b.robot.rate_limited:
                continue
            if limiters and limiters[-1][0].stop == b.rows.start and limiters[-1][1] == b.robot:
                limiters[-1] = (slice(limiters[-1][0].start, b.rows.stop), b.robot)
            else:
                limiters.append((b.rows, b.robot))
        self.limiters = limiters
        self.prev = np.zeros((n, 2))
        self.zero_cmd = np.zeros((n, 2))
        self.meas_depth = int(ds_row.max()) + 1
        self.meas_ring = np.zeros((self.meas_depth, n, 3))
        self.depth = int((ds_row + da_row).max()) + 1
        self.cmd_ring = np.zeros((self.depth, n, 2))
        self.every = np.arange(n)
        self.a_row = np.zeros((n, 1))
        self.r_right = np.empty(n)
        self.r_left = np.empty(n)
        self.sep_true = np.empty(n)
        direct = np.ones(n, dtype=bool)
        # encoder odometry of contiguous blocks with the same ticks and robot in one object; the
        # EKFs (one per block) read their rows of it (slice relative to the group)
        enc_keys: list[tuple[slice, int, RobotParams, PlantParams]] = []
        for b in blocks:
            if b.plant.odometry != 'encoders':
                continue
            if (enc_keys and enc_keys[-1][0].stop == b.rows.start
                    and enc_keys[-1][1] == b.plant.encoder_ticks and enc_keys[-1][2] == b.robot):
                enc_keys[-1] = (slice(enc_keys[-1][0].start, b.rows.stop),) + enc_keys[-1][1:]
            else:
                enc_keys.append((b.rows, b.plant.encoder_ticks, b.robot, b.plant))
        self.encoders: list[tuple[slice, Encoders,
                                  list[tuple[slice, slice, BatchEkf, SensorStreams]]]] = [
            (sl, Encoders(pose[sl], pl, rb), []) for sl, _, rb, pl in enc_keys]
        self.ekfs: list[tuple[slice, BatchEkf, SensorStreams, int, int,
                              dict[int, FloatArray]]] = []
        pose_rows = np.zeros(n, dtype=bool)
        for b in blocks:
            pl = b.plant
            a = math.exp(-dt / pl.lag_tau) if pl.lag_tau > 0.0 else 0.0
            self.a_row[b.rows] = a
            self.r_right[b.rows] = b.robot.wheel_radius * (1.0 + pl.radius_error)
            self.r_left[b.rows] = b.robot.wheel_radius * (1.0 - pl.radius_error)
            self.sep_true[b.rows] = b.robot.wheel_separation * (1.0 + pl.separation_error)
            direct[b.rows] = a == 0.0 and pl.radius_error == 0.0 and pl.separation_error == 0.0
            if pl.odometry == 'encoders':
                if pl.estimator == 'ekf' and b.sensors is not None:
                    d_s, _ = pl.delay_steps(dt)
                    ekf = BatchEkf(pose[b.rows], pl, dt, history=d_s + 1)
                    self.ekfs.append((b.rows, ekf, b.sensors, d_s, pl.fix_steps(dt), {}))
                    for sl, _, owned in self.encoders:
                        if sl.start <= b.rows.start and b.rows.stop <= sl.stop:
                            rel = slice(b.rows.start - sl.start, b.rows.stop - sl.start)
                            owned.append((rel, b.rows, ekf, b.sensors))
            else:
                pose_rows[b.rows] = True
        self.direct = direct
        self.any_pose = bool(pose_rows.any())
        self.all_direct = bool(direct.all())
        self.wheels = np.zeros((n, 2))
        self.fixes: list[tuple[int, slice, FloatArray]] = []
        """The fixes taken at the last :meth:`sense` (step, rows, fix ``(m, 3)``)."""
        self.gyro: list[tuple[slice, FloatArray]] = []
        """The gyro rates of the last :meth:`actuate` (rows, ``(m,)``)."""

    def sense(self, k: int) -> FloatArray:
        """The measurement of step k (before its motion), kept for :meth:`measurement`."""
        pose = self.pose
        if self.any_pose and self.disturbances is not None:
            m = self.disturbances.measure(k, pose)
        else:
            m = pose.copy()
        for sl, enc, _ in self.encoders:
            m[sl] = enc.pose
        self.fixes = []
        for sl, ekf, sensors, d_s, fix_every, pending in self.ekfs:
            if k % fix_every == 0:
                pending[k] = sensors.fix(k // fix_every, pose[sl])
                self.fixes.append((k, sl, pending[k]))
            j = k - d_s
            if j >= 0 and j in pending:
                ekf.correct(j, k, pending.pop(j))
            m[sl] = ekf.pose(k)
        self.meas_ring[k % self.meas_depth] = m
        return m

    def measurement(self, j: int) -> FloatArray:
        """The measurement of step j (one of the last d_s + 1 steps sensed)."""
        out: FloatArray = self.meas_ring[j % self.meas_depth]
        return out

    def command(self, i: int) -> FloatArray:
        """The command of step i (one of the last d_s + d_a + 1 steps actuated)."""
        out: FloatArray = self.cmd_ring[i % self.depth]
        return out

    def limit(self, raw: FloatArray) -> tuple[FloatArray, np.ndarray]:
        """Saturation, then the rate limit from the previous command: (command, saturated)."""
        cmd, sat = saturate(raw, self.robot)
        if self.limiters:
            cmd = cmd.copy() if cmd is raw else cmd
            prev = self.prev
            for sl, rb in self.limiters:
                cmd[sl], _ = rate_limit(cmd[sl], prev[sl], rb, self.dt)
            self.prev = cmd
        return cmd, sat

    def actuate(self, k: int, cmd: FloatArray) -> FloatArray:
        """Step k's command goes in the actuation queue; the wheels execute the command of
        k - d_a, the robot moves over dt. Returns the executed ground twist ``(N, 2)``."""
        depth = self.depth
        self.cmd_ring[k % depth] = cmd
        da_row = self.da_row
        wheel_cmd = self.cmd_ring[(k - da_row) % depth, self.every]
        wheel_cmd[da_row > k] = 0.0
        if self.all_direct and not self.encoders:
            twist = wheel_cmd
        else:
            r, sep = self.robot.wheel_radius, self.robot.wheel_separation
            target = _wheel_targets(wheel_cmd, r, sep)
            wheels = self.a_row * self.wheels + (1.0 - self.a_row) * target
            self.wheels = wheels
            twist = np.stack(((self.r_right * wheels[:, 1] + self.r_left * wheels[:, 0]) * 0.5,
                              (self.r_right * wheels[:, 1] - self.r_left * wheels[:, 0])
                              / self.sep_true), axis=1)
            if self.direct.any():
                twist[self.direct] = wheel_cmd[self.direct]
        d = self.disturbances
        exe = d.actuate(k, twist) if d is not None else twist
        self.pose = integrate_arc(self.pose, exe, self.dt)
        self.gyro = []
        for sl, enc, owned in self.encoders:
            ds, _ = enc.advance(self.wheels[sl], self.dt)
            for rel, rows_, ekf_, sensors_ in owned:
                rate = sensors_.gyro(k, exe[rows_, 1])
                self.gyro.append((rows_, rate))
                ekf_.predict(k, ds[rel], rate)
        return exe


def _rows_of(state: dict[str, np.ndarray], idx: np.ndarray) -> dict[str, np.ndarray]:
    """Rows ``idx`` of a law state (every array is batch-first)."""
    return {key: v[idx] for key, v in state.items()}


def _put_rows(state: dict[str, np.ndarray], idx: np.ndarray,
              sub: dict[str, np.ndarray]) -> None:
    """Write the state ``sub`` of rows ``idx`` into ``state``, in place."""
    for key, v in sub.items():
        state[key][idx] = v


def simulate_plant(law: Law[Any], trajectory: Trajectory, pose0: FloatArray, *,
                   blocks: Sequence[PlantBlock], disturbances: DisturbanceSource | None,
                   robot: RobotParams, dt: float, k_total: int, record: str,
                   trace_rows: Sequence[int] | None) -> SimResult:
    """The closed loop with the v3 plant chain (see the module docstring); called by
    :func:`pkblc_ros.core.sim.simulate` when a plant key is on. ``blocks`` cover the batch in
    order; rows of different blocks may have different delays, lags, geometry, odometry and
    estimator (the law is called once per distinct (sensing delay, predictor lead) per step, on
    those rows: the law contract makes a sub-batch equal the rows of the batch). ``robot`` is the
    saturation; each block's robot gives its rate limits. Returns a ``SimResult``."""
    from pkblc_ros.core.sim import _errors_and_v, reference_table, SimResult, Traces
    pose = as_batch(pose0, 3, 'pose0').copy()
    n = pose.shape[0]
    if disturbances is not None and disturbances.n != n:
        raise ShapeError(f'disturbances are for {disturbances.n} robots, pose0 has {n}')
    start = 0
    for b in blocks:
        if b.rows.start != start or b.rows.step not in (None, 1) or b.rows.stop <= start:
            raise ShapeError('plant blocks must be consecutive, non-empty and cover the batch')
        start = b.rows.stop
        m = b.rows.stop - b.rows.start
        if b.plant.estimator == 'ekf' and b.sensors is None:
            raise ConfigError('plant.estimator ekf needs the gyro and fix streams '
                              '(SensorStreams)')
        if b.sensors is not None and b.sensors.n != m:
            raise ShapeError(f'sensor streams are for {b.sensors.n} robots, the block has {m}')
    if start != n:
        raise ShapeError(f'plant blocks cover {start} rows, pose0 has {n}')
    ds_row = np.zeros(n, dtype=np.intp)
    da_row = np.zeros(n, dtype=np.intp)
    lead_row = np.full(n, -1, dtype=np.intp)          # d_a with the predictor, -1 without
    for b in blocks:
        d_s, d_a = b.plant.delay_steps(dt)
        ds_row[b.rows], da_row[b.rows] = d_s, d_a
        lead_row[b.rows] = d_a if b.plant.predictor == 'model' else -1
    groups: dict[tuple[int, int], list[int]] = {}
    for i in range(n):
        groups.setdefault((int(ds_row[i]), int(lead_row[i])), []).append(i)
    calls = [(d_s, lead, np.asarray(idx, dtype=np.intp)) for (d_s, lead), idx in groups.items()]
    whole = len(calls) == 1
    predictor = _Predictor(ds_row, da_row, lead_row >= 0)
    at_once = law.row_times and not whole
    lead_max = max(0, int(lead_row.max()))
    table = reference_table(trajectory, dt, k_total + lead_max)
    rows = table.rows()
    table_cols = [np.asarray(getattr(table, f.name), dtype=np.float64)
                  for f in dataclasses.fields(RefSample)]
    tr = Traces.make(n, k_total, record, trace_rows)
    rows_t, sel, nf = tr.rows, tr.sel, tr.nf
    hist_pose, hist_cmd, hist_sat, hist_raw = tr.pose, tr.cmd, tr.saturated, tr.raw
    full = record == 'full'
    hist_meas = np.full((n, k_total, 3), np.nan) if full else None
    hist_exec = np.empty((nf, k_total, 2)) if full else None
    # reference row each call group's law saw at step k (-1: not called), and each row's group
    used = np.full((len(calls), k_total), -1, dtype=np.intp)
    group_of = np.empty(n, dtype=np.intp)
    for gi, (_, _, idx) in enumerate(calls):
        group_of[idx] = gi
    state = law.init_state(n)
    told = type(law).commanded is not Law.commanded
    plant = PlantStepper(pose, blocks, disturbances, robot, dt)
    zero_cmd = plant.zero_cmd
    law_time = 0.0
    clock = time.perf_counter
    for k in range(k_total):
        if hist_pose is not None:
            hist_pose[:, k] = plant.pose
        plant.sense(k)
        predicted = predictor.poses(plant, k, dt)
        # the law calls of step k: (rows, reference sample, what they see); a law with one time
        # per robot gets every called row in one call, the others one call per delay group
        step_calls: list[tuple[np.ndarray, RefSample, FloatArray]] = []
        if at_once:
            live = np.flatnonzero(k >= ds_row)
            if live.size:
                ahead = lead_row[live] >= 0
                j_rows = np.where(ahead, k + lead_row[live], k - ds_row[live])
                seen = plant.meas_ring[(k - ds_row[live]) % plant.meas_depth, live]
                if ahead.any():
                    seen[ahead] = predictor.pick(predicted, live[ahead])
                step_calls.append((live, RefSample(*(col[j_rows] for col in table_cols)), seen))
        else:
            for d_s, lead, idx in calls:
                if k < d_s:
                    continue
                if lead >= 0:                  # the predictor, over d_s + d_a = d_s + lead
                    seen, j = predictor.pick(predicted, idx), k + lead
                else:
                    seen, j = plant.measurement(k - d_s), k - d_s
                    seen = seen if whole else seen[idx]
                step_calls.append((idx, rows[j], seen))
        raw = zero_cmd if whole else zero_cmd.copy()
        new_state: dict[str, np.ndarray] | None = None
        for idx, sample, seen in step_calls:
            every_row = idx.size == n
            sub = state if every_row else _rows_of(state, idx)
            t0 = clock()
            out, sub = law.step(sample.t, seen, Reference(t=sample.t, sample=sample,
                                                          trajectory=trajectory), sub, dt)
            law_time += clock() - t0
            if every_row:
                raw, state = out, sub
            else:                 # the calls' rows are disjoint: each reads the old state
                raw[idx] = out
                if new_state is None:
                    new_state = {key: v.copy() for key, v in state.items()}
                _put_rows(new_state, idx, sub)
            if hist_meas is not None:
                hist_meas[idx, k] = seen
        if new_state is not None:
            state = new_state
        for gi, (d_s, lead, _) in enumerate(calls):
            if k >= d_s:
                used[gi, k] = k + lead if lead >= 0 else k - d_s
        cmd, sat = plant.limit(raw)
        if told:
            called = used[group_of, k] >= 0
            if called.all():
                state = law.commanded(state, cmd)
            elif called.any():
                idx = np.flatnonzero(called)
                sub = law.commanded(_rows_of(state, idx), cmd[idx])
                state = {key: v.copy() for key, v in state.items()}
                _put_rows(state, idx, sub)
        if hist_cmd is not None and hist_sat is not None:
            hist_cmd[:, k] = cmd
            hist_sat[:, k] = sat
        if hist_raw is not None:
            hist_raw[:, k] = raw if sel is None else raw[sel]
        exe = plant.actuate(k, cmd)
        if hist_exec is not None:
            hist_exec[:, k] = exe if sel is None else exe[sel]
    pose = plant.pose
    hist_err = np.full((nf, k_total, 3), np.nan) if full else None
    hist_v = np.full((nf, k_total), np.nan) if full else None
    meas_out = None
    if hist_meas is not None and hist_err is not None and hist_v is not None:
        pick = np.arange(n) if sel is None else sel
        meas_out = hist_meas[pick]
        for out_i, i in enumerate(pick):
            idx = np.flatnonzero(used[group_of[i]] >= 0)
            if not idx.size:
                continue
            at = used[group_of[i], idx]
            tab = dataclasses.replace(table, x=np.asarray(table.x)[at],
                                      y=np.asarray(table.y)[at],
                                      theta=np.asarray(table.theta)[at])
            sub_err = np.empty((1, idx.size, 3))
            sub_v = np.full((1, idx.size), np.nan)
            _errors_and_v(law, tab, np.ascontiguousarray(meas_out[out_i:out_i + 1, idx]),
                          sub_err, sub_v)
            hist_err[out_i, idx] = sub_err[0]
            hist_v[out_i, idx] = sub_v[0]
    t_arr = np.asarray(table.t)[:k_total]
    ref_arr = np.stack([np.asarray(table.x)[:k_total], np.asarray(table.y)[:k_total],
                        np.asarray(table.theta)[:k_total], np.asarray(table.v)[:k_total],
                        np.asarray(table.omega)[:k_total]], axis=1)
    return SimResult(dt=dt, t=t_arr, ref=ref_arr, pose=hist_pose, cmd=hist_cmd,
                     saturated=hist_sat, final_pose=pose, law_seconds=law_time,
                     pose_meas=meas_out, cmd_raw=hist_raw, errors=hist_err, V=hist_v,
                     trace_rows=rows_t, cmd_exec=hist_exec)
