"""Monte Carlo runner: work units of vectorised trials on a local process pool or a Dask cluster.

A work unit is one law on one trajectory for a bounded batch of rows ``(scenario, trial)``: every
trial of every scenario of that (law, trajectory) goes through ONE core ``simulate()`` call as long
as it fits in ``study.batch_rows`` robots; larger studies are split into consecutive sub-batches of
about equal size. The rows of a batch may belong to different scenarios: each scenario's rows get
the core :class:`~pkblc_ros.core.disturbances.Disturbances` of that scenario (streams keyed by
``(seed, trajectory, trial)``), so a robot's result does not depend on the batch it ran in, the
batch size, the number of workers or the scheduler. The trials of a scenario that draws no random
number (no noise, no slip, the v2 plant) are one run: a unit simulates it once and gives each of
them its metrics (:func:`deterministic`). The units are assembled in canonical order
``(law, trajectory, scenario, trial)`` whatever order they finish in.

Executors: in-process (``workers=1``), a local process pool (``forkserver`` start method, so no
worker inherits a forked thread state), or ``dask.distributed`` (``scheduler='tcp://host:8786'``;
the workers need pkblc_ros importable). Wall-clock figures (``law_seconds``) are kept apart from
the metrics, which are bit-for-bit reproducible.
"""
from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import math
import multiprocessing
import os
import sys
import threading
import time
from collections.abc import Callable, Collection, Iterator, Sequence
from typing import Any

import numpy as np

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.core.disturbances import Disturbances, GaussianNoise, ScenarioParams, WheelSlip
from pkblc_ros.core.laws import make_law
from pkblc_ros.core.metrics import ALL_METRIC_NAMES, MetricParams, sim_metrics
from pkblc_ros.core.plant import PlantBlock, PlantParams, SensorStreams
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.sim import LoopParams, initial_pose, n_steps, simulate
from pkblc_ros.core.trajectories import make_trajectory, Trajectory
from pkblc_ros.errors import ConfigError
from pkblc_ros.study.config import StudyConfig

TRACE_FIELDS = ('pose', 'pose_meas', 'cmd', 'cmd_raw', 'errors', 'V', 'error', 'saturated')
"""Per-step arrays of a kept run (besides the shared ``t`` and ``ref``)."""

BLAS_ENV = ('OPENBLAS_NUM_THREADS', 'OMP_NUM_THREADS', 'MKL_NUM_THREADS')
"""Set to 1 for the workers (unless the user set them): the laws solve many tiny (3 x 3) problems,
where a multi-threaded BLAS is several times slower than one thread (LQR: about 4x here)."""

COST_HINT = {'mppi': 45.0, 'nmpc': 15.0, 'mpc_grid': 4.5, 'pure_pursuit': 3.0,
             'adaptive_pure_pursuit': 3.0, 'stanley': 3.0, 'pid': 1.5, 'lqr': 1.5,
             'sliding_mode': 1.1}
"""Relative cost of a robot-step per law (P-KBLC = 1; measured work-unit wall times of the paper
study and of 12 000 runs; the sampling and solver laws, which pay per robot, at the paper study's
three rows a unit), only used to start the slowest units first: the results never depend on it,
the tail of a run on a small pool does."""


@dataclasses.dataclass(frozen=True)
class WorkUnit:
    """One ``simulate()`` batch, in plain data (cheap to pickle, rebuilt in the worker)."""

    index: int
    law_label: str
    law: str
    gains: dict[str, Any]
    trajectory: str
    trajectory_type: str
    trajectory_params: dict[str, Any]
    scenarios: tuple[tuple[str, dict[str, Any], dict[str, Any], dict[str, Any]], ...]
    """Per scenario: name, disturbance params, v3 plant keys, robot keys (rate limits)."""
    rows: tuple[tuple[int, int], ...]
    seed: int
    robot: dict[str, Any]
    loop: dict[str, Any]
    metrics: dict[str, Any]
    keep_trial: int | None
    steps: int

    @property
    def cost(self) -> float:
        return len(self.rows) ** 0.5 * self.steps * COST_HINT.get(self.law, 1.0)


@dataclasses.dataclass
class UnitResult:
    """What a worker sends back: metrics of every row, traces of the kept rows, timing."""

    index: int
    metrics: FloatArray
    traces: dict[int, dict[str, np.ndarray]]
    t: FloatArray | None
    ref: FloatArray | None
    law_seconds: float
    wall_seconds: float
    rows: int
    """Runs of the unit (its rows)."""
    simulated: int
    """Rows simulated: the runs of a :func:`deterministic` scenario are one."""
    steps: int


@dataclasses.dataclass
class RunTable:
    """Per-run metrics in canonical order (law, trajectory, scenario, trial); ``values`` has one
    column per :data:`~pkblc_ros.core.metrics.ALL_METRIC_NAMES` entry."""

    law: list[str]
    trajectory: list[str]
    scenario: list[str]
    trial: list[int]
    values: FloatArray

    def __len__(self) -> int:
        return len(self.law)

    def column(self, name: str) -> FloatArray:
        return self.values[:, ALL_METRIC_NAMES.index(name)]

    def select(self, **where: str) -> np.ndarray:
        """Boolean mask of the runs matching ``law=..., trajectory=..., scenario=...``."""
        mask = np.ones(len(self), dtype=bool)
        for key, value in where.items():
            mask &= np.asarray(getattr(self, key)) == value
        return mask


@dataclasses.dataclass
class StudyResult:
    config: StudyConfig
    table: RunTable
    traces: dict[tuple[str, str, str], dict[str, np.ndarray]]
    timing: list[dict[str, Any]]
    wall_seconds: float
    executor: str


def plan(config: StudyConfig, *, keep: bool = True) -> list[WorkUnit]:
    """The work units of a study, in canonical order."""
    st = config.study
    scenarios = tuple((s.name, s.params.as_dict(), s.plant.as_dict(), dict(s.robot))
                      for s in config.scenarios)
    units: list[WorkUnit] = []
    for law in config.laws:
        for traj in config.trajectories:
            rows = [(si, j) for si in range(len(scenarios))
                    for j in range(law.trial_count(st.trials))]
            n_batches = math.ceil(len(rows) / st.batch_rows)
            steps = n_steps(traj.trajectory, config.loop.dt)
            for chunk in np.array_split(np.arange(len(rows)), n_batches):
                units.append(WorkUnit(
                    index=len(units), law_label=law.label, law=law.law,
                    gains=law.params.as_dict(), trajectory=traj.name, trajectory_type=traj.type,
                    trajectory_params=traj.params.as_dict(), scenarios=scenarios,
                    rows=tuple(rows[i] for i in chunk), seed=st.seed,
                    robot=config.robot.as_dict(), loop=config.loop.as_dict(),
                    metrics=config.metrics.as_dict(), keep_trial=st.keep_trial if keep else None,
                    steps=steps))
    return units


class ScenarioBatch:
    """Disturbances of a batch whose consecutive row blocks belong to different scenarios.

    Each block is handled by its own core :class:`Disturbances`, so row i sees exactly the draws
    it would see in a batch of its scenario alone. The blocks are consecutive and cover the batch
    in order (as :func:`run_unit` builds them). When every block's models are the study's
    (Gaussian noise, wheel slip) with one chunk size, the blocks' chunks are gathered into one
    table per chunk of steps: measured = noise + true pose (``-0.0`` for a block without noise,
    which adds nothing, bit for bit), executed = ``(1 - s)`` commanded (``1.0`` for a block
    without slip); otherwise a step concatenates the blocks' own results.
    """

    def __init__(self, parts: Sequence[tuple[slice, Disturbances]]) -> None:
        self.parts = list(parts)
        start = 0
        for sl, d in self.parts:
            if sl.start != start or sl.stop - sl.start != d.n or sl.step not in (None, 1):
                raise ValueError('scenario blocks must be consecutive and cover the batch')
            start = sl.stop
        self._measure = [(s, d) for s, d in self.parts if d.measurement]
        self._actuate = [(s, d) for s, d in self.parts if d.actuation]
        self._noise = _Gathered(start, 3, -0.0, [
            (s, d.measurement) for s, d in self._measure], GaussianNoise, lambda c: c)
        self._slip = _Gathered(start, 2, 1.0, [
            (s, d.actuation) for s, d in self._actuate], WheelSlip, lambda c: 1.0 - c)

    @property
    def n(self) -> int:
        return sum(d.n for _, d in self.parts)

    def measure(self, k: int, pose: FloatArray) -> FloatArray:
        if not self._measure:
            return pose
        if self._noise.ok:
            return self._noise.at(k) + pose
        return np.concatenate([d.measure(k, pose[sl]) for sl, d in self.parts])

    def actuate(self, k: int, cmd: FloatArray) -> FloatArray:
        if not self._actuate:
            return cmd
        if self._slip.ok:
            return self._slip.at(k) * cmd
        return np.concatenate([d.actuate(k, cmd[sl]) for sl, d in self.parts])


class _Gathered:
    """One model type's per-step values of every block of a :class:`ScenarioBatch`, gathered
    chunk by chunk into one step-major ``(chunk, rows, cols)`` table (``fill`` for the rows of
    the blocks without the model); ``ok`` is False when a block's models are not exactly one of
    ``kind`` or the chunk sizes differ (then the batch concatenates per step)."""

    def __init__(self, n: int, cols: int, fill: float, parts: Sequence[tuple[slice, Any]],
                 kind: Any, value: Callable[[FloatArray], FloatArray]) -> None:
        self._parts = [(sl, models[0].stream) for sl, models in parts
                       if len(models) == 1 and type(models[0]) is kind]
        chunks = {stream.chunk for _, stream in self._parts}
        self.ok = len(self._parts) == len(parts) and len(chunks) == 1
        self._chunk = chunks.pop() if self.ok else 0
        self._value = value
        self._table = np.full((self._chunk, n, cols), fill) if self.ok else None
        self._first = 0
        self._next = 0

    def at(self, k: int) -> FloatArray:
        table = self._table
        assert table is not None
        if not self._first <= k < self._next:
            for sl, stream in self._parts:
                table[:, sl] = self._value(stream.block(k))
                self._first = stream.first
            self._next = self._first + self._chunk
        out: FloatArray = table[k - self._first]
        return out


_TRAJ_CACHE: dict[tuple[str, tuple[tuple[str, Any], ...]], Trajectory] = {}
_CACHE_LOCK = threading.Lock()


def _trajectory(kind: str, params: dict[str, Any]) -> Trajectory:
    """The trajectory object, cached per process so its path geometry is built once."""
    key = (kind, tuple(sorted(params.items())))
    with _CACHE_LOCK:
        traj = _TRAJ_CACHE.get(key)
        if traj is None:
            traj = make_trajectory(kind, params)
            _TRAJ_CACHE[key] = traj
    return traj


def deterministic(scenario: ScenarioParams, plant: PlantParams) -> bool:
    """True when a scenario's rows draw no random number: no noise, no slip and the v2 plant.
    Every trial of such a scenario is then the same run (one initial pose, no stream keyed by
    the trial), and a batch row equals the robot run alone bit for bit (the law contract), so
    :func:`run_unit` simulates one row for all of them and gives each trial its metrics."""
    return not (scenario.noise or scenario.slip or plant.active)


def run_unit(unit: WorkUnit) -> UnitResult:
    """Simulate one work unit and compute the metrics of every row (runs in a worker).

    The rows of a :func:`deterministic` scenario are simulated once (the first of them); the
    metrics and traces of the others are that row's."""
    start = time.perf_counter()
    robot = RobotParams.from_mapping(unit.robot)
    loop = LoopParams.from_mapping(unit.loop)
    mparams = MetricParams.from_mapping(unit.metrics)
    traj = _trajectory(unit.trajectory_type, unit.trajectory_params)
    law = make_law(unit.law, unit.gains, robot)
    parts: list[tuple[slice, Disturbances]] = []
    blocks: list[PlantBlock] = []
    sim_row: list[int] = []          # unit row -> simulated row
    first = 0
    n = 0                            # simulated rows
    for i in range(1, len(unit.rows) + 1):
        if i == len(unit.rows) or unit.rows[i][0] != unit.rows[first][0]:
            si = unit.rows[first][0]
            _, sc_params, plant_keys, robot_keys = unit.scenarios[si]
            scenario = ScenarioParams.from_mapping(sc_params)
            plant = PlantParams.from_mapping(plant_keys)
            trials = [j for _, j in unit.rows[first:i]]
            if deterministic(scenario, plant):
                trials = trials[:1]
            size = len(trials)
            sim_row.extend(n + min(r, size - 1) for r in range(i - first))
            rows = slice(n, n + size)
            parts.append((rows, Disturbances(
                scenario, trajectory=unit.trajectory, trials=trials, base_seed=unit.seed)))
            sensors = (SensorStreams(plant, trajectory=unit.trajectory, trials=trials,
                                     base_seed=unit.seed) if plant.estimator == 'ekf' else None)
            blocks.append(PlantBlock(rows, plant,
                                     robot.replace(**robot_keys) if robot_keys else robot,
                                     sensors))
            n += size
            first = i
    dist: Disturbances | ScenarioBatch = parts[0][1] if len(parts) == 1 else ScenarioBatch(parts)
    keep = [i for i, (_, j) in enumerate(unit.rows) if j == unit.keep_trial]
    traced = sorted({sim_row[i] for i in keep})
    res = simulate(law, traj, initial_pose(traj, loop, n),
                   disturbances=dist,
                   robot=robot, dt=loop.dt, steps=unit.steps,
                   record='full' if keep else 'metrics', trace_rows=traced or None,
                   plant=blocks)
    metrics = sim_metrics(res, traj, mparams)
    values = np.column_stack([np.asarray(metrics[name], dtype=np.float64)
                              for name in ALL_METRIC_NAMES])[sim_row]
    traces: dict[int, dict[str, np.ndarray]] = {}
    if keep:
        rows_of = {'pose': None, 'cmd': None, 'error': None, 'saturated': None}
        arrays = {'pose': res.pose, 'pose_meas': res.pose_meas, 'cmd': res.cmd,
                  'cmd_raw': res.cmd_raw, 'errors': res.errors, 'V': res.V,
                  'error': res.position_error(), 'saturated': res.saturated}
        for i in keep:                     # the per-step extras hold the traced rows only
            r = sim_row[i]
            traces[i] = {name: np.array(arr[r if name in rows_of else traced.index(r)])
                         for name, arr in arrays.items() if arr is not None}
    return UnitResult(index=unit.index, metrics=values, traces=traces,
                      t=res.t if keep else None, ref=res.ref if keep else None,
                      law_seconds=res.law_seconds, wall_seconds=time.perf_counter() - start,
                      rows=len(unit.rows), simulated=n, steps=unit.steps)


def single_threaded_blas() -> None:
    """Ask for single-threaded BLAS in processes started from now on (and in this one, if numpy
    is not imported yet)."""
    for name in BLAS_ENV:
        os.environ.setdefault(name, '1')


def _warm() -> None:
    """Worker initialiser: import the laws once so the first unit does not pay for it."""
    from pkblc_ros.core import laws  # noqa: F401


class Executor:
    """Where work units run: in-process, a local process pool, or a Dask cluster.

    A context manager; the pool or client lives until exit, so many small batches (the tuning)
    do not pay for a new pool each time. :meth:`run` returns results in the order of its units.
    """

    def __init__(self, *, workers: int | None = None, scheduler: str | None = None) -> None:
        self.workers = workers or default_workers()
        self.scheduler = scheduler
        self._pool: cf.ProcessPoolExecutor | None = None
        self._client: Any = None

    @property
    def description(self) -> str:
        if self.scheduler:
            return f'dask {self.scheduler}'
        if self.workers > 1:
            return f'process pool ({self.workers} workers)'
        return 'in-process'

    def __enter__(self) -> Executor:
        if self.scheduler:
            try:
                from distributed import Client
            except ImportError as err:  # pragma: no cover - dask is a pinned dependency
                raise ConfigError(f'--scheduler needs dask.distributed ({err})') from err
            try:
                self._client = Client(self.scheduler, timeout='10s')
            except (OSError, TimeoutError, ValueError) as err:
                raise ConfigError(f'cannot connect to the Dask scheduler {self.scheduler!r}: '
                                  f'{err}') from err
        elif self.workers > 1:
            single_threaded_blas()
            methods = multiprocessing.get_all_start_methods()
            ctx = multiprocessing.get_context('forkserver' if 'forkserver' in methods else 'spawn')
            if 'forkserver' in methods:   # import the worker's modules once, not once per worker
                ctx.set_forkserver_preload(['pkblc_ros.study.runner'])
            self._pool = cf.ProcessPoolExecutor(max_workers=self.workers, mp_context=ctx,
                                                initializer=_warm)
        return self

    def __exit__(self, *exc: object) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
        if self._client is not None:
            self._client.close()
            self._client = None

    def _completed(self, units: Sequence[WorkUnit], idle: Callable[[], object] | None,
                   first: Collection[int]) -> Iterator[tuple[int, UnitResult]]:
        order = sorted(range(len(units)), key=lambda i: (i not in first, -units[i].cost))
        if self._client is not None:
            from distributed import as_completed
            futures = {self._client.submit(run_unit, units[i], pure=False, priority=-rank): i
                       for rank, i in enumerate(order)}
            if idle is not None:
                idle()
            for fut in as_completed(list(futures)):
                yield futures[fut], fut.result()
        elif self._pool is not None and len(units) > 1:
            pfutures = {self._pool.submit(run_unit, units[i]): i for i in order}
            try:
                if idle is not None:
                    idle()
                for fut in cf.as_completed(pfutures):
                    yield pfutures[fut], fut.result()
            except BaseException:
                for fut in pfutures:
                    fut.cancel()
                raise
        else:
            if idle is not None:
                idle()
            for i, unit in enumerate(units):
                yield i, run_unit(unit)

    def run(self, units: Sequence[WorkUnit], *, progress: bool = False,
            idle: Callable[[], object] | None = None, first: Collection[int] = (),
            done: Callable[[int, UnitResult], object] | None = None) -> list[UnitResult]:
        """Run units; results in unit order, whatever order they finish in. ``idle`` is called
        once the units are submitted, while they run (this process would only wait): e.g. the
        imports of what comes after. The units ``first`` (indices) are started before the
        others (each group in decreasing cost); ``done(i, result)`` is called here as each unit
        finishes."""
        bar = _progress(len(units), progress)
        out: list[UnitResult | None] = [None] * len(units)
        try:
            for i, res in self._completed(units, idle, first):
                out[i] = res
                if done is not None:
                    done(i, res)
                bar(1)
        finally:
            bar(0, close=True)
        if any(r is None for r in out):
            raise RuntimeError('a work unit returned no result')
        return [r for r in out if r is not None]


def execute(units: Sequence[WorkUnit], *, workers: int | None = None,
            scheduler: str | None = None, progress: bool = True,
            idle: Callable[[], object] | None = None, first: Collection[int] = (),
            done: Callable[[int, UnitResult], object] | None = None
            ) -> tuple[list[UnitResult], str]:
    """Run units on a fresh executor; results in unit order, and the executor's description
    (``idle``, ``first``, ``done``: see :meth:`Executor.run`)."""
    ex = Executor(workers=min(workers or default_workers(), max(len(units), 1)),
                  scheduler=scheduler)
    with ex:
        return (ex.run(units, progress=progress, idle=idle, first=first, done=done),
                ex.description)


def _progress(total: int, enabled: bool) -> Callable[..., None]:
    """A tqdm bar on stderr (only on a terminal); returns ``update(n, close=False)``."""
    if not enabled:
        return lambda n, close=False: None
    from tqdm import tqdm
    bar = tqdm(total=total, desc='pkblc-study', unit='batch', file=sys.stderr, disable=None,
               leave=False, dynamic_ncols=True)

    def update(n: int, close: bool = False) -> None:
        if n:
            bar.update(n)
        if close:
            bar.close()
    return update


def default_workers() -> int:
    """Both cores (or however many this process may use)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


@dataclasses.dataclass(frozen=True)
class Early:
    """Work on part of a study done as soon as that part is: ``wants`` picks the units (they are
    started first), ``then`` is called once, in this process while the other units run, with the
    study of those units alone (the rows and traces the whole study has for them)."""

    wants: Callable[[WorkUnit], bool]
    then: Callable[[StudyResult], object]


def run_study(config: StudyConfig, *, workers: int | None = None, scheduler: str | None = None,
              progress: bool = True, keep: bool = True,
              idle: Callable[[], object] | None = None, early: Early | None = None
              ) -> StudyResult:
    """Run every (law, trajectory, scenario, trial) of a study (``idle``: see
    :meth:`Executor.run`; ``early``: see :class:`Early`)."""
    start = time.perf_counter()
    units = plan(config, keep=keep)
    first = [i for i, unit in enumerate(units) if early is not None and early.wants(unit)]
    got: dict[int, UnitResult] = {}

    def done(i: int, res: UnitResult) -> None:
        if early is None or i not in pending:
            return
        got[i] = res
        pending.discard(i)
        if not pending:
            early.then(_assemble(config, [units[j] for j in first], [got[j] for j in first],
                                 time.perf_counter() - start, ''))

    pending = set(first)
    results, executor = execute(units, workers=workers, scheduler=scheduler, progress=progress,
                                idle=idle, first=pending.copy(), done=done if first else None)
    return _assemble(config, units, results, time.perf_counter() - start, executor)


def _assemble(config: StudyConfig, units: Sequence[WorkUnit], results: Sequence[UnitResult],
              wall_seconds: float, executor: str) -> StudyResult:
    """The study of these units (in this order) and their results."""
    scen = config.scenario_names
    law, traj, scenario, trial, blocks = [], [], [], [], []
    traces: dict[tuple[str, str, str], dict[str, np.ndarray]] = {}
    timing = []
    for unit, res in zip(units, results):
        for i, (si, j) in enumerate(unit.rows):
            law.append(unit.law_label)
            traj.append(unit.trajectory)
            scenario.append(scen[si])
            trial.append(j)
        blocks.append(res.metrics)
        for i, tr in res.traces.items():
            assert res.t is not None and res.ref is not None   # a unit with traces keeps them
            si = unit.rows[i][0]
            traces[(unit.law_label, unit.trajectory, scen[si])] = {
                't': res.t, 'ref': res.ref, **tr}
        timing.append({
            'law': unit.law_label, 'trajectory': unit.trajectory,
            'scenarios': ','.join(sorted({scen[si] for si, _ in unit.rows}, key=scen.index)),
            'rows': res.rows, 'simulated_rows': res.simulated, 'steps': res.steps,
            'law_seconds': res.law_seconds,
            'wall_seconds': res.wall_seconds})
    values = np.vstack(blocks) if blocks else np.empty((0, len(ALL_METRIC_NAMES)))
    table = RunTable(law=law, trajectory=traj, scenario=scenario, trial=trial, values=values)
    return StudyResult(config=config, table=table, traces=traces, timing=timing,
                       wall_seconds=wall_seconds, executor=executor)
