"""The realistic-plant study: scenarios with plant keys, batches of mixed plants, Table 2."""
from __future__ import annotations

import dataclasses
import pathlib

import numpy as np
import pytest

from pkblc_ros.core.disturbances import Disturbances
from pkblc_ros.core.laws import make_law
from pkblc_ros.core.metrics import ALL_METRIC_NAMES, sim_metrics
from pkblc_ros.core.plant import SensorStreams
from pkblc_ros.core.sim import initial_pose, simulate
from pkblc_ros.errors import ConfigError
from pkblc_ros.study import table2
from pkblc_ros.study.config import config_from_mapping, load_config
from pkblc_ros.study.runner import run_study
from study_helpers import SMALL

ROOT = pathlib.Path(__file__).resolve().parents[2]

REALISTIC = {
    **SMALL,
    'metrics': {'steady_after': 1.0},
    'scenarios': {
        'noise': {},
        'latency': {'base': 'noise', 'plant': {'sensing_delay': 0.04, 'actuation_delay': 0.02}},
        'actuation': {'base': 'noise', 'robot': {'accel_v': 1.0, 'accel_omega': 4.0},
                      'plant': {'lag_tau': 0.08}},
        'realistic_ekf': {'base': 'noise_slip', 'noise': False,
                          'robot': {'accel_v': 1.0, 'accel_omega': 4.0},
                          'plant': {'sensing_delay': 0.04, 'actuation_delay': 0.02,
                                    'lag_tau': 0.08, 'odometry': 'encoders',
                                    'radius_error': 0.002, 'separation_error': 0.01,
                                    'estimator': 'ekf'}},
    },
    'report': {**SMALL['report'], 'figure_scenario': 'latency', 'table2': True},
}


def test_mixed_plant_batches_equal_single_trial_runs():
    cfg = config_from_mapping(REALISTIC)
    whole = run_study(cfg, workers=1, progress=False, keep=False)
    alone = run_study(dataclasses.replace(cfg, study=cfg.study.replace(batch_rows=1)),
                      workers=1, progress=False, keep=False)
    assert np.array_equal(whole.table.values, alone.table.values, equal_nan=True)
    # a row is the core simulate() of that trial with that scenario's plant
    scen = cfg.scenarios[3]
    traj = cfg.trajectories[0].params
    robot = scen.robot_params(cfg.robot)
    sim = simulate(make_law('pid', cfg.law('pid').params, cfg.robot), traj,
                   initial_pose(traj, cfg.loop, 1),
                   disturbances=Disturbances(scen.params, trajectory='circle', trials=[1],
                                             base_seed=cfg.study.seed),
                   robot=robot, dt=cfg.loop.dt, plant=scen.plant,
                   sensors=SensorStreams(scen.plant, trajectory='circle', trials=[1],
                                         base_seed=cfg.study.seed))
    m = sim_metrics(sim, traj, cfg.metrics)
    row = whole.table.select(law='pid', trajectory='circle', scenario='realistic_ekf')
    row &= np.asarray(whole.table.trial) == 1
    assert np.array_equal(whole.table.values[row][0],
                          np.array([m[name][0] for name in ALL_METRIC_NAMES]), equal_nan=True)
    # the plant matters: latency and lag cost accuracy against plain noise
    steady = {s: whole.table.column('steady_rmse')[whole.table.select(scenario=s)].mean()
              for s in cfg.scenario_names}
    assert steady['actuation'] > steady['noise']


def test_scenario_plant_keys_are_validated():
    bad = {**REALISTIC, 'scenarios': {'x': {'base': 'noise', 'plant': {'sensing_dealy': 0.1}}}}
    with pytest.raises(ConfigError, match="scenarios.x.plant.sensing_dealy.*'sensing_delay'"):
        config_from_mapping(bad)
    bad = {**REALISTIC, 'scenarios': {'x': {'base': 'noise', 'robot': {'v_max': 2.0}}}}
    with pytest.raises(ConfigError, match='scenarios.x.robot.v_max'):
        config_from_mapping(bad)
    bad = {**REALISTIC, 'scenarios': {'x': {'base': 'noise', 'plant': {'estimator': 'ekf'}}}}
    with pytest.raises(ConfigError, match='needs plant.odometry encoders'):
        config_from_mapping(bad)


def test_table2_ranks_ties_and_reads_table1(tmp_path):
    cfg = config_from_mapping(REALISTIC)
    res = run_study(cfg, workers=1, progress=False, keep=False)
    page = tmp_path / 'study.md'
    page.write_text('# x\n\n' + table2.TABLE1_HEADING + '\n\n| Controller | RMSE mean | x |\n'
                    '| --- | ---: | ---: |\n| P-KBLC | 0.0300 | 1 |\n| PID Kinematic | 0.0300 | '
                    '2 |\n\nnote\n')
    rows = table2.table2(res, table2.read_table1(page))
    assert [r['table1_rank'] for r in rows] == ['1=', '1=']
    assert [r['table1_rmse'] for r in rows] == [0.03, 0.03]
    assert sorted(r['rank'] for r in rows) in (['1', '2'], ['1=', '1='])
    md = table2.table2_markdown(res, table2.read_table1(page), 'study.md')
    assert sum(line.startswith('|') for line in md.splitlines()) == 4 and 'Steady RMSE' in md


def test_realistic_config_loads_with_the_protocol_scenarios():
    cfg = load_config(ROOT / 'config' / 'study_realistic.yaml')
    assert cfg.scenario_names == ('latency', 'actuation', 'encoder_slip', 'realistic',
                                  'realistic_ekf')
    paper = load_config(ROOT / 'config' / 'study_paper.yaml')
    assert cfg.law_labels == paper.law_labels
    assert [s.params for s in cfg.laws] == [s.params for s in paper.laws]   # same gains
    real = dict((s.name, s) for s in cfg.scenarios)['realistic']
    assert real.plant.delay_steps(cfg.loop.dt) == (2, 1)
    assert real.robot_params(cfg.robot).accel_omega == 4.0
    assert cfg.report.table2 and paper.report.table2   # both split steady state / transient
