"""Closed-loop simulation of the order of operations of docs/protocol.md, vectorised over N robots.

One Python loop over time; every robot of the batch (trials x scenarios x gain sets) is a row. Per
step k, with t_k = k dt (computed, never accumulated):

1. reference at t_k (the whole table is sampled up front from the analytic derivatives),
2. the metric sample uses the TRUE pose before the step (recorded here, evaluated in metrics),
3. measurement = true pose + disturbances (noise),
4.-5. the law maps the measured pose and the reference to a raw command,
6. saturation (robot model, the same for every law), then the rate limit (protocol v3 step 6b,
   off unless ``robot.accel_v`` / ``robot.accel_omega`` are set),
7. the energy index uses the commanded (saturated) command (recorded here),
8. actuation disturbances (slip),
9. exact arc integration over dt.
"""
from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from typing import Any, Literal, NamedTuple

import numpy as np
import numpy.typing as npt

from pkblc_ros.core import compiled
from pkblc_ros.core.arrays import BoolArray, FloatArray, as_batch
from pkblc_ros.core.disturbances import DisturbanceSource
from pkblc_ros.core.laws.base import Law, Reference
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.plant import PlantBlock, PlantParams, SensorStreams, simulate_plant
from pkblc_ros.core.robot import arc_integrator, rate_limit, RobotParams, saturator
from pkblc_ros.core.tracking import body_errors
from pkblc_ros.core.trajectories import RefSample, Trajectory
from pkblc_ros.errors import ShapeError

Record = Literal['full', 'metrics', 'none']


@dataclasses.dataclass(frozen=True)
class LoopParams(Params):
    """Control loop and initial condition (docs/protocol.md 'Robot and loop', 'Initial pose')."""

    PREFIX = 'loop'

    dt: float = spec(0.02, description='control period (zero-order hold)', unit='s', gt=0.0)
    initial_dx: float = spec(-0.10, description='initial offset along the reference heading',
                             unit='m')
    initial_dy: float = spec(0.15, description='initial offset left of the reference', unit='m')
    initial_dtheta: float = spec(0.15, description='initial heading offset', unit='rad')


def n_steps(trajectory: Trajectory, dt: float) -> int:
    """N = round(T / dt) control steps."""
    return int(round(trajectory.span / dt))


def initial_pose(trajectory: Trajectory, loop: LoopParams, n: int = 1) -> FloatArray:
    """The reference pose at t_start displaced by (dx, dy, dtheta) in the reference body frame."""
    r = trajectory.sample(np.array([trajectory.t_start])).row(0)
    c, s = np.cos(r.theta), np.sin(r.theta)
    pose = np.array([r.x + c * loop.initial_dx - s * loop.initial_dy,
                     r.y + s * loop.initial_dx + c * loop.initial_dy,
                     r.theta + loop.initial_dtheta])
    return np.tile(pose, (n, 1))


@dataclasses.dataclass
class SimResult:
    """Histories of one batch. Shapes: N robots, K steps.

    Always (unless ``record='none'``): ``t (K,)``, ``ref (K, 5)`` [x, y, theta, v, omega],
    ``pose (N, K, 3)`` true pose before step k, ``cmd (N, K, 2)`` commanded (saturated, then
    rate-limited),
    ``saturated (N, K)``. With ``record='full'`` also ``pose_meas``, ``cmd_raw``,
    ``errors (N, K, 3)`` [e_x, e_y, e_theta] from the measured pose and ``V (N, K)`` (NaN when the
    law defines none); when the run was asked for ``trace_rows``, these four hold only those rows,
    in that order (first axis ``len(trace_rows)``), and ``trace_rows`` says which.
    With the v3 plant (``plant.active``) and ``record='full'``, ``cmd_exec`` holds the executed
    (ground) twist of the traced rows; at a step where the law was not called (k < d_s)
    ``pose_meas``, ``errors`` and ``V`` are NaN and ``cmd_raw`` is the (0, 0) the protocol
    prescribes; with ``plant.predictor: model`` ``pose_meas`` is the predicted pose the law
    acted on.
    ``final_pose (N, 3)`` is the pose after the last step. ``law_seconds`` is the wall time spent
    inside ``law.step``.
    """

    dt: float
    t: FloatArray
    ref: FloatArray
    pose: FloatArray | None
    cmd: FloatArray | None
    saturated: BoolArray | None
    final_pose: FloatArray
    law_seconds: float
    pose_meas: FloatArray | None = None
    cmd_raw: FloatArray | None = None
    errors: FloatArray | None = None
    V: FloatArray | None = None
    trace_rows: tuple[int, ...] | None = None
    cmd_exec: FloatArray | None = None

    @property
    def n(self) -> int:
        return int(self.final_pose.shape[0])

    def position_error(self) -> FloatArray:
        """e_k = hypot(x_d - x_k, y_d - y_k) of the true pose, (N, K)."""
        if self.pose is None:
            raise ValueError('run was not recorded')
        return np.hypot(self.ref[None, :, 0] - self.pose[:, :, 0],
                        self.ref[None, :, 1] - self.pose[:, :, 1])

    def robot(self, i: int) -> SimResult:
        """Robot i of the batch as a batch of one."""
        def pick(a: np.ndarray | None, j: int | None = i) -> np.ndarray | None:
            return None if a is None or j is None else a[j:j + 1]
        j = i if self.trace_rows is None else (
            self.trace_rows.index(i) if i in self.trace_rows else None)
        return dataclasses.replace(
            self, pose=pick(self.pose), cmd=pick(self.cmd), saturated=pick(self.saturated),
            final_pose=self.final_pose[i:i + 1], pose_meas=pick(self.pose_meas, j),
            cmd_raw=pick(self.cmd_raw, j), errors=pick(self.errors, j), V=pick(self.V, j),
            cmd_exec=pick(self.cmd_exec, j), trace_rows=None)


def reference_table(trajectory: Trajectory, dt: float, k: int) -> RefSample:
    """The reference at t_k = t_start + k dt for k = 0..K-1."""
    t = trajectory.t_start + np.arange(k, dtype=np.float64) * dt
    return trajectory.sample(t)


def _errors_and_v(law: Law[Any], table: RefSample, meas: FloatArray, errors: FloatArray,
                  v_out: FloatArray) -> None:
    """Fill ``errors (M, K, 3)`` and ``v_out (M, K)`` from the measured poses ``meas (M, K, 3)``:
    body_errors and the law's Lyapunov function, elementwise, so evaluating them once over all
    (row, step) pairs after the loop gives the values a per-step evaluation gives, bit for bit."""
    m, k = meas.shape[:2]
    if m * k == 0:
        return
    flat = meas.reshape(m * k, 3)
    ref = dataclasses.replace(table, x=np.tile(np.asarray(table.x), m),
                              y=np.tile(np.asarray(table.y), m),
                              theta=np.tile(np.asarray(table.theta), m))
    errs = body_errors(flat, ref)
    for i in range(3):
        errors[:, :, i] = errs[i].reshape(m, k)
    v_lyap = law.lyapunov(errs)
    if v_lyap is not None:
        v_out[:] = np.asarray(v_lyap).reshape(m, k)


class Traces(NamedTuple):
    """The histories every closed loop keeps at a record level (None: not kept): pose, command
    and saturation of every row (``record != 'none'``), the raw command of the trace rows
    (``record='full'``); ``rows``/``sel`` the trace rows (None: every row), ``nf`` their count."""

    rows: tuple[int, ...] | None
    sel: npt.NDArray[np.intp] | None
    nf: int
    pose: FloatArray | None
    cmd: FloatArray | None
    saturated: BoolArray | None
    raw: FloatArray | None

    @classmethod
    def make(cls, n: int, k_total: int, record: str,
             trace_rows: Sequence[int] | None) -> Traces:
        full = record == 'full'
        keep = record != 'none'
        rows = tuple(int(i) for i in trace_rows) if (full and trace_rows is not None) else None
        if rows is not None and not all(0 <= i < n for i in rows):
            raise ShapeError(f'trace_rows {rows} are not rows of a batch of {n}')
        sel = None if rows is None else np.asarray(rows, dtype=np.intp)
        nf = n if rows is None else len(rows)
        return cls(rows=rows, sel=sel, nf=nf,
                   pose=np.empty((n, k_total, 3)) if keep else None,
                   cmd=np.empty((n, k_total, 2)) if keep else None,
                   saturated=np.empty((n, k_total), dtype=bool) if keep else None,
                   raw=np.empty((nf, k_total, 2)) if full else None)


def simulate(law: Law[Any], trajectory: Trajectory, pose0: FloatArray, *,
             disturbances: DisturbanceSource | None = None, robot: RobotParams | None = None,
             dt: float = 0.02, steps: int | None = None, record: Record = 'metrics',
             trace_rows: Sequence[int] | None = None,
             plant: PlantParams | Sequence[PlantBlock] | None = None,
             sensors: SensorStreams | None = None) -> SimResult:
    """Run the closed loop of ``law`` on ``trajectory`` for the robots ``pose0 (N, 3)``.

    ``trace_rows`` (with ``record='full'``) keeps the per-step extras (measured pose, raw
    command, errors, V) of those rows only: the same values, without evaluating them for every
    robot of a large batch. ``plant`` (protocol v3, :mod:`pkblc_ros.core.plant`) runs the
    realistic plant chain when any of its keys is on (``sensors``: the gyro and fix streams, needed
    by the EKF), or, as a list of :class:`~pkblc_ros.core.plant.PlantBlock`, a different plant per
    block of rows; with every key off this is the v2 loop, bit for bit.
    """
    robot = robot if robot is not None else law.robot
    if plant is not None:
        if isinstance(plant, PlantParams):
            blocks = [PlantBlock(slice(0, len(np.atleast_2d(pose0))), plant, robot, sensors)]
        else:
            blocks = list(plant)
        if any(b.plant.active or b.robot != robot for b in blocks):
            k_plant = n_steps(trajectory, dt) if steps is None else int(steps)
            return simulate_plant(
                law, trajectory, pose0, blocks=blocks, disturbances=disturbances, robot=robot,
                dt=dt, k_total=k_plant, record=record, trace_rows=trace_rows)
    pose = as_batch(pose0, 3, 'pose0').copy()
    n = pose.shape[0]
    if disturbances is not None and disturbances.n != n:
        raise ShapeError(f'disturbances are for {disturbances.n} robots, pose0 has {n}')
    k_total = n_steps(trajectory, dt) if steps is None else int(steps)
    table = reference_table(trajectory, dt, k_total)
    rows = table.rows()
    tr = Traces.make(n, k_total, record, trace_rows)
    rows_t, sel, nf = tr.rows, tr.sel, tr.nf
    hist_pose, hist_cmd, hist_sat, hist_raw = tr.pose, tr.cmd, tr.saturated, tr.raw
    full = record == 'full'
    hist_meas = np.empty((nf, k_total, 3)) if full else None
    hist_err = np.empty((nf, k_total, 3)) if full else None
    hist_v = np.full((nf, k_total), np.nan) if full else None
    state = law.init_state(n)
    limited = robot.rate_limited
    use = compiled.for_run(k_total)     # compiled when numba is loaded or the run pays its import
    saturate = saturator(robot, compiled=use)
    integrate = arc_integrator(dt, compiled=use)
    prev = np.zeros((n, 2))
    told = type(law).commanded is not Law.commanded
    law_time = 0.0
    clock = time.perf_counter
    for k in range(k_total):
        sample = rows[k]
        if hist_pose is not None:
            hist_pose[:, k] = pose
        meas = disturbances.measure(k, pose) if disturbances is not None else pose
        ref = Reference(t=sample.t, sample=sample, trajectory=trajectory)
        t0 = clock()
        raw, state = law.step(sample.t, meas, ref, state, dt)
        law_time += clock() - t0
        cmd, sat = saturate(raw)
        if limited:
            cmd, _ = rate_limit(cmd, prev, robot, dt)
            prev = cmd
        if told:
            state = law.commanded(state, cmd)
        if hist_cmd is not None and hist_sat is not None:
            hist_cmd[:, k] = cmd
            hist_sat[:, k] = sat
        if hist_meas is not None and hist_raw is not None:
            hist_meas[:, k] = meas if sel is None else meas[sel]
            hist_raw[:, k] = raw if sel is None else raw[sel]
        exe = disturbances.actuate(k, cmd) if disturbances is not None else cmd
        pose = integrate(pose, exe)
    if hist_meas is not None and hist_err is not None and hist_v is not None:
        _errors_and_v(law, table, hist_meas, hist_err, hist_v)
    ref_arr = np.stack([np.asarray(table.x), np.asarray(table.y), np.asarray(table.theta),
                        np.asarray(table.v), np.asarray(table.omega)], axis=1)
    return SimResult(dt=dt, t=np.asarray(table.t), ref=ref_arr, pose=hist_pose, cmd=hist_cmd,
                     saturated=hist_sat, final_pose=pose, law_seconds=law_time,
                     pose_meas=hist_meas, cmd_raw=hist_raw, errors=hist_err, V=hist_v,
                     trace_rows=rows_t)
