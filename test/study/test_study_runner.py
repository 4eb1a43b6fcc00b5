"""The runner: results independent of batching, workers and scheduler; rows equal core runs."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pkblc_ros.core.disturbances import Disturbances
from pkblc_ros.core.laws import make_law
from pkblc_ros.core.metrics import ALL_METRIC_NAMES, sim_metrics
from pkblc_ros.core.sim import initial_pose, simulate
from pkblc_ros.study import runner
from pkblc_ros.study.config import load_config
from pkblc_ros.study.runner import Early, plan, run_study
from study_helpers import write_config


def _same(a, b):
    assert a.table.law == b.table.law and a.table.trajectory == b.table.trajectory
    assert a.table.scenario == b.table.scenario and a.table.trial == b.table.trial
    assert np.array_equal(a.table.values, b.table.values, equal_nan=True)


def test_canonical_order_and_size(small_config):
    cfg = load_config(small_config)
    res = run_study(cfg, workers=1, progress=False)
    n = len(cfg.laws) * len(cfg.trajectories) * len(cfg.scenarios) * cfg.study.trials
    assert len(res.table) == n
    keys = list(zip(res.table.law, res.table.trajectory, res.table.scenario, res.table.trial))
    expected = [(law, t, s, j) for law in cfg.law_labels for t in cfg.trajectory_names
                for s in cfg.scenario_names for j in range(cfg.study.trials)]
    assert keys == expected
    assert set(res.traces) == {(law, t, s) for law in cfg.law_labels
                               for t in cfg.trajectory_names for s in cfg.scenario_names}


def test_row_equals_a_single_core_run(small_config):
    """Row (law, trajectory, scenario, trial) is the core simulate() of that trial alone."""
    cfg = load_config(small_config)
    res = run_study(cfg, workers=1, progress=False, keep=False)
    traj = cfg.trajectories[1].params
    scen = cfg.scenarios[2]
    law = make_law('pid', cfg.law('pid').params, cfg.robot)
    dist = Disturbances(scen.params, trajectory='sine', trials=[1], base_seed=cfg.study.seed)
    sim = simulate(law, traj, initial_pose(traj, cfg.loop, 1), disturbances=dist,
                   robot=cfg.robot, dt=cfg.loop.dt, record='metrics')
    m = sim_metrics(sim, traj, cfg.metrics)
    row = res.table.select(law='pid', trajectory='sine', scenario='noise_slip')
    row &= np.asarray(res.table.trial) == 1
    got = res.table.values[row][0]
    want = np.array([m[name][0] for name in ALL_METRIC_NAMES])
    assert np.array_equal(got, want, equal_nan=True)


def test_sub_batching_does_not_change_results(small_config):
    cfg = load_config(small_config).with_overrides(trials=3)
    whole = run_study(cfg, workers=1, progress=False, keep=False)
    for rows in (1, 5):   # 5: a batch that spans two scenarios (ideal + noise)
        small = dataclasses.replace(cfg, study=cfg.study.replace(batch_rows=rows))
        units = plan(small, keep=False)
        assert max(len(u.rows) for u in units) <= rows
        _same(whole, run_study(small, workers=1, progress=False, keep=False))


def test_deterministic_rows_simulated_once_equal_single_core_runs(small_data, tmp_path):
    """The trials of a scenario that draws no random number are one run, simulated once: every
    row's metrics and the kept trial's traces equal the core simulate() of that trial alone, also
    when the kept trial is not the first of its block and blocks are split over sub-batches."""
    data = dict(small_data, laws={'pid': {}, 'stanley': {}})
    data['study'] = dict(data['study'], trials=3, keep_trial=1, batch_rows=2)
    cfg = load_config(write_config(tmp_path, data))
    assert [runner.deterministic(s.params, s.plant) for s in cfg.scenarios] == [
        True, False, False]
    res = run_study(cfg, workers=1, progress=False)
    # 3 scenarios x 3 trials per (law, trajectory) in sub-batches of 2, rows (scenario, trial)
    # in order: the ideal block's three runs fall in two sub-batches (2 + 1 rows) and are
    # simulated once in each, 8 simulated rows of 9; the timing says so
    runs = sum(t['rows'] for t in res.timing)
    simulated = sum(t['simulated_rows'] for t in res.timing)
    pairs = len(cfg.laws) * len(cfg.trajectories)
    assert runs == len(res.table) == 9 * pairs and simulated == 8 * pairs
    for law_name in ('pid', 'stanley'):
        law = make_law(law_name, cfg.law(law_name).params, cfg.robot)
        for spec in cfg.trajectories:
            traj = spec.params
            for scen in cfg.scenarios:
                for trial in range(3):
                    dist = Disturbances(scen.params, trajectory=spec.name, trials=[trial],
                                        base_seed=cfg.study.seed)
                    sim = simulate(law, traj, initial_pose(traj, cfg.loop, 1),
                                   disturbances=dist, robot=cfg.robot, dt=cfg.loop.dt,
                                   record='full')
                    m = sim_metrics(sim, traj, cfg.metrics)
                    row = res.table.select(law=law_name, trajectory=spec.name,
                                           scenario=scen.name)
                    row &= np.asarray(res.table.trial) == trial
                    want = np.array([m[name][0] for name in ALL_METRIC_NAMES])
                    assert np.array_equal(res.table.values[row][0], want, equal_nan=True)
                    if trial == 1:
                        kept = res.traces[(law_name, spec.name, scen.name)]
                        for name, arr in (('pose', sim.pose), ('cmd_raw', sim.cmd_raw),
                                          ('V', sim.V)):
                            assert np.array_equal(kept[name], arr[0], equal_nan=True), name


def test_two_workers_equal_one(small_config):
    cfg = load_config(small_config)
    one = run_study(cfg, workers=1, progress=False)
    two = run_study(cfg, workers=2, progress=False)
    assert two.executor.startswith('process pool')
    _same(one, two)
    for key, tr in one.traces.items():
        for name, arr in tr.items():
            assert np.array_equal(arr, two.traces[key][name], equal_nan=True), (key, name)


def test_dask_local_cluster_equals_local_run(small_config):
    distributed = pytest.importorskip('distributed')
    cfg = load_config(small_config)
    local = run_study(cfg, workers=1, progress=False)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  host='127.0.0.1', protocol='tcp', dashboard_address=None,
                                  scheduler_port=0) as cluster:
        address = cluster.scheduler_address
        assert address.startswith('tcp://127.0.0.1:')
        remote = run_study(cfg, scheduler=address, progress=False)
    assert remote.executor == f'dask {address}'
    _same(local, remote)


def test_kept_trace_matches_its_metrics(small_config):
    cfg = load_config(small_config)
    res = run_study(cfg, workers=1, progress=False)
    tr = res.traces[('pkblc', 'circle', 'noise')]
    mask = res.table.select(law='pkblc', trajectory='circle', scenario='noise')
    mask &= np.asarray(res.table.trial) == cfg.study.keep_trial
    rmse = res.table.column('rmse')[mask][0]
    assert np.sqrt(np.mean(tr['error'] ** 2)) == rmse
    assert tr['pose'].shape == (len(tr['t']), 3) and np.isfinite(tr['V']).all()
    assert not np.array_equal(tr['pose_meas'], tr['pose'])   # the law saw noisy measurements


def test_a_batch_across_scenarios_reads_each_block_s_own_streams():
    """The gathered tables give, bit for bit, what each block's own Disturbances gives, over a
    chunk boundary (ideal rows measured as the true pose, unslipped rows as commanded)."""
    from pkblc_ros.core.disturbances import CHUNK, SCENARIOS
    from pkblc_ros.study.runner import ScenarioBatch

    def blocks():
        return [(slice(2 * i, 2 * i + 2),
                 Disturbances(SCENARIOS[name], trajectory='circle', trials=[0, 3], base_seed=5))
                for i, name in enumerate(('ideal', 'noise_slip', 'noise'))]

    batch, alone = ScenarioBatch(blocks()), blocks()
    rng = np.random.default_rng(0)
    for k in (0, 1, CHUNK - 1, CHUNK, CHUNK + 7):
        pose = rng.standard_normal((6, 3))
        pose[0, 0] = -0.0
        cmd = rng.standard_normal((6, 2))
        for got, want in ((batch.measure(k, pose), [d.measure(k, pose[s]) for s, d in alone]),
                          (batch.actuate(k, cmd), [d.actuate(k, cmd[s]) for s, d in alone])):
            want = np.concatenate(want)
            assert got.tobytes() == want.tobytes()


def test_idle_is_called_once_and_changes_nothing(small_config):
    cfg = load_config(small_config)
    calls = []
    with_idle = run_study(cfg, workers=2, progress=False, keep=False,
                          idle=lambda: calls.append(len(calls)))
    assert calls == [0]
    _same(with_idle, run_study(cfg, workers=1, progress=False, keep=False))


def test_early_work_sees_the_study_of_its_units_alone(small_config):
    cfg = load_config(small_config)
    traj = cfg.trajectory_names[-1]
    seen = []
    res = run_study(cfg, workers=2, progress=False,
                    early=Early(wants=lambda unit: unit.trajectory == traj, then=seen.append))
    assert len(seen) == 1
    part = seen[0]
    mask = np.asarray(res.table.trajectory) == traj
    assert set(part.table.trajectory) == {traj} and len(part.table) == mask.sum()
    assert np.array_equal(part.table.values, res.table.values[mask], equal_nan=True)
    assert part.traces.keys() == {key for key in res.traces if key[1] == traj}
    _same(res, run_study(cfg, workers=1, progress=False))
