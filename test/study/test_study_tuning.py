"""pkblc-study tune: CMA-ES by the protocol, deterministic, energy-bounded, frozen in config."""
from __future__ import annotations

import math

import pytest
import yaml

from pkblc_ros.cli import study as cli
from pkblc_ros.errors import ConfigError
from pkblc_ros.study.config import load_config
from pkblc_ros.study.tuning import load_tuning, reference_energy, run_reference_energy
from study_helpers import write_config


def _tuning(tmp_path, small_data, **search):
    small_data['trajectories'] = {'circle': {'duration': 3.0}, 'figure_eight': {'duration': 3.0}}
    small_data['report']['figure_trajectory'] = 'circle'
    study = write_config(tmp_path, small_data)
    data = {
        'study': study.name,
        'train': {'trajectories': 'circle,figure_eight', 'scenarios': 'ideal,noise',
                  'trials': 2, 'seed': 1},
        'search': {'evaluations': 9, 'popsize': 4, **search},
        'laws': {'pkblc': {'tune': ['k_x0', 'k_theta0'],
                           'start': {'k_x0': 1.5, 'k_theta0': 8.0, 'k_x1': 1.0,
                                     'k_y': 25.0, 'k_theta1': 2.0}}},
        'output': {'gains': 'gains.yaml', 'log': 'log.md'},
    }
    return write_config(tmp_path, data, 'tuning.yaml')


def test_tuning_is_deterministic_and_improves(tmp_path, small_data):
    # 3-s runs are mostly the initial transient: a looser budget keeps the start feasible
    path = _tuning(tmp_path, small_data, budget_factor=3.0)
    assert cli.main(['tune', str(path), '--workers', '1', '--quiet']) == 0
    first = (tmp_path / 'gains.yaml').read_bytes()
    log = (tmp_path / 'log.md').read_text()
    assert cli.main(['tune', str(path), '--workers', '2', '--quiet']) == 0
    assert (tmp_path / 'gains.yaml').read_bytes() == first
    assert (tmp_path / 'log.md').read_text() == log
    doc = yaml.safe_load(first)
    rec = doc['tuning']['laws']['pkblc']
    assert rec['evaluations'] == 9                      # the start + 2 generations of 4
    assert [g['evaluations'] for g in rec['generations']] == [5, 9]
    assert rec['final_excess'] == 0.0 and rec['final_rmse'] < rec['start_rmse']
    assert rec['start']['k_x0'] == 1.5 and rec['start']['k_theta0'] == 8.0
    untouched = {'k_x1', 'k_y', 'k_theta1'}
    assert all(doc['gains']['pkblc'][g] == rec['start'][g] for g in untouched)
    assert doc['gains']['pkblc']['k_x0'] != 1.5
    so_far = [g['so_far_rmse'] for g in rec['generations']]
    assert so_far == sorted(so_far, reverse=True) and so_far[-1] == rec['final_rmse']
    assert '## pkblc' in log and 'E_ref' in log and 'CMA-ES' in log
    # the study consumes the frozen gains
    small_data['gains'] = 'gains.yaml'
    cfg = load_config(write_config(tmp_path, small_data, 'with_gains.yaml'))
    assert cfg.law('pkblc').params.as_dict() == doc['gains']['pkblc']


def test_budget_beats_rmse(tmp_path, small_data):
    """With a budget below the start's energy, the search lowers the excess first, whatever the
    RMSE costs."""
    path = _tuning(tmp_path, small_data, budget_factor=0.5, evaluations=25, sigma0=1.0)
    assert cli.main(['tune', str(path), '--workers', '1', '--quiet']) == 0
    rec = yaml.safe_load((tmp_path / 'gains.yaml').read_text())['tuning']['laws']['pkblc']
    assert rec['start_excess'] > 0.0
    assert rec['final_excess'] < rec['start_excess']
    excess = [g['so_far_excess'] for g in rec['generations']]
    assert excess == sorted(excess, reverse=True)


def test_a_hand_set_law_keeps_its_documented_gains(tmp_path, small_data):
    path = _tuning(tmp_path, small_data, budget_factor=3.0)
    data = yaml.safe_load(path.read_text())
    data['laws'] = {'mppi': {'hand_set': 'too costly to evaluate'}}
    write_config(tmp_path, data, 'tuning.yaml')
    assert cli.main(['tune', str(path), '--workers', '1', '--quiet']) == 0
    doc = yaml.safe_load((tmp_path / 'gains.yaml').read_text())
    from pkblc_ros.core.laws import law_class
    assert doc['gains']['mppi'] == law_class('mppi').Params().as_dict()
    assert doc['tuning']['laws']['mppi']['evaluations'] == 0
    assert 'hand-set: too costly to evaluate' in (tmp_path / 'log.md').read_text()


def test_reference_energy_of_the_circle(tmp_path, small_data):
    cfg = load_tuning(_tuning(tmp_path, small_data))
    circle = cfg.study.trajectories[0].params
    w = 2 * math.pi / circle.period
    n = round(circle.duration / cfg.study.loop.dt)
    expected = ((circle.radius * w) ** 2 + w ** 2) * n * cfg.study.loop.dt
    assert reference_energy(cfg.study)['circle'] == pytest.approx(expected, rel=1e-6)


def test_the_budget_under_slip_is_the_energy_of_executing_the_reference_there(
        tmp_path, small_data):
    """Without slip the reference's own energy is the nominal E_ref; under a constant slip S the
    command that executes the reference is the feedforward / (1 - S), so E_ref / (1 - S)^2; with
    the protocol's random slip it lies between the bounds of its draws."""
    path = _tuning(tmp_path, small_data)
    data = yaml.safe_load(path.read_text())
    data['train']['scenarios'] = 'ideal,noise,noise_slip'
    write_config(tmp_path, data, 'tuning.yaml')
    cfg = load_tuning(path)
    nominal = reference_energy(cfg.study)
    runs = run_reference_energy(cfg.study)
    for traj, e in nominal.items():
        assert runs[(traj, 'ideal')] == e and runs[(traj, 'noise')] == e
        assert 1.0 / 0.95 ** 2 < runs[(traj, 'noise_slip')] / e < 1.0 / 0.75 ** 2
    scen = small_data['scenarios']['noise_slip']
    scen.update(slip_low=0.2, slip_high=0.2, slip_jitter=0.0)
    study = write_config(tmp_path, small_data, 'constant_slip.yaml')
    data['study'] = study.name
    write_config(tmp_path, data, 'tuning.yaml')
    cfg = load_tuning(path)
    runs = run_reference_energy(cfg.study)
    for traj, e in nominal.items():
        assert runs[(traj, 'noise_slip')] == pytest.approx(e / 0.8 ** 2, rel=1e-12)


def test_bad_tuning_config_exits_2(tmp_path, small_data, capsys):
    path = _tuning(tmp_path, small_data)
    data = yaml.safe_load(path.read_text())
    data['laws']['pkblc']['tune'] = ['k_x0', 'k_zeta']
    write_config(tmp_path, data, 'tuning.yaml')
    assert cli.main(['tune', str(path), '--quiet']) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and 'k_zeta' in err
    data['laws']['pkblc']['tune'] = ['k_x0']
    write_config(tmp_path, data, 'tuning.yaml')
    with pytest.raises(ConfigError, match="unknown law 'lqr' in --laws"):
        load_tuning(path, laws=['lqr'])
