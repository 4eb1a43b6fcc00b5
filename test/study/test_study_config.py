"""The study config is validated through the core dataclasses, before anything runs."""
from __future__ import annotations

from pathlib import Path

import pytest

from pkblc_ros.core.laws import LAW_NAMES
from pkblc_ros.errors import ConfigError
from pkblc_ros.study.config import config_from_mapping, load_config
from study_helpers import write_config

ROOT = Path(__file__).resolve().parents[2]


def test_paper_config_is_the_protocol():
    cfg = load_config(ROOT / 'config' / 'study_paper.yaml')
    assert cfg.law_labels == LAW_NAMES
    assert cfg.trajectory_names == ('circle', 'ellipse', 'figure_eight', 'sine', 'line')
    assert cfg.scenario_names == ('ideal', 'noise', 'noise_slip')
    assert cfg.study.trials == 8 and cfg.loop.dt == 0.02
    assert cfg.robot.wheel_speed_max == 25.0 and cfg.metrics.accept_fraction == 0.9
    slip = cfg.scenarios[2].params
    assert slip.noise and slip.slip and (slip.slip_low, slip.slip_high) == (0.05, 0.25)
    assert cfg.scenarios[0].params.noise is False


@pytest.mark.parametrize('patch, needle', [
    ({'study': {'trails': 3}}, "study.trails (did you mean 'trials'?)"),
    ({'studdy': {}}, "studdy (did you mean 'study'?)"),
    ({'study': {'trials': 0}}, 'study.trials with value 0 must be greater than 0'),
    ({'scenarios': {'noise': {'sigma_xy': -0.1}}},
     'scenarios.noise: scenario.sigma_xy with value -0.1 must be greater than or equal to 0.0'),
    ({'scenarios': {'noise': {'sigma_xyz': 0.1}}}, 'scenarios.noise.sigma_xyz'),
    ({'scenarios': {'windy': {}}}, "unknown scenario 'windy'"),
    ({'laws': {'pkblc': {}, 'lqrr': {}}}, "unknown law 'lqrr'"),
    ({'laws': {'pkblc': {'gains': {'k_y': -1.0}}}}, 'pkblc.k_y with value -1.0 must be greater'),
    ({'laws': {'pkblc': {'gains': {'k_yy': 1.0}}}}, 'laws.pkblc.gains.k_yy'),
    ({'trajectories': {'circle': {'radius': 0.0}}}, 'circle.radius with value 0.0'),
    ({'trajectories': {'spiral': {}}}, "unknown trajectory type 'spiral'"),
    ({'robot': {'v_max': 'fast'}}, "robot.v_max with value 'fast' must be a number"),
    ({'study': {'keep_trial': 5}}, 'study.keep_trial with value 5 must be less than study.trials'),
    ({'report': {'figure_trajectory': 'line'}}, "report.figure_trajectory 'line' is not one"),
])
def test_bad_config_names_the_key(small_data, patch, needle):
    for section, value in patch.items():
        if isinstance(value, dict) and isinstance(small_data.get(section), dict):
            for k, v in value.items():
                if isinstance(v, dict) and isinstance(small_data[section].get(k), dict):
                    small_data[section][k] = {**small_data[section][k], **v}
                else:
                    small_data[section][k] = v
        else:
            small_data[section] = value
    with pytest.raises(ConfigError) as info:
        config_from_mapping(small_data)
    assert needle in str(info.value)
    assert '\n' not in str(info.value)


def test_duplicate_key_is_an_error(tmp_path):
    path = tmp_path / 'dup.yaml'
    path.write_text('study:\n  trials: 2\n  trials: 3\nlaws: [pkblc]\n', encoding='utf-8')
    with pytest.raises(ConfigError, match="duplicate key 'trials' at line 3"):
        load_config(path)


def test_missing_file_and_bad_yaml_are_one_line(tmp_path):
    with pytest.raises(ConfigError, match='cannot read'):
        load_config(tmp_path / 'nope.yaml')
    bad = tmp_path / 'bad.yaml'
    bad.write_text('study: [1, 2\n', encoding='utf-8')
    with pytest.raises(ConfigError, match='invalid YAML'):
        load_config(bad)


def test_gains_file_then_inline_gains(tmp_path, small_data):
    (tmp_path / 'gains.yaml').write_text(
        'gains:\n  pkblc: {k_y: 30.0, k_x0: 2.0}\n  pid: {k_px: 2.0}\n', encoding='utf-8')
    small_data['gains'] = 'gains.yaml'
    small_data['laws'] = {'pkblc': {'gains': {'k_x0': 3.0}}, 'pid': {},
                          'nominal': {'law': 'pkblc', 'gains': {'k_x1': 0.0, 'k_theta1': 0.0}}}
    cfg = load_config(write_config(tmp_path, small_data))
    assert cfg.law('pkblc').params.k_y == 30.0 and cfg.law('pkblc').params.k_x0 == 3.0
    assert cfg.law('pid').params.k_px == 2.0
    nominal = cfg.law('nominal')
    assert nominal.law == 'pkblc' and nominal.params.k_x1 == 0.0 and nominal.params.k_y == 30.0


def test_gains_file_typo_is_named(tmp_path, small_data):
    (tmp_path / 'gains.yaml').write_text('gains:\n  pkblc: {k_why: 30.0}\n', encoding='utf-8')
    small_data['gains'] = 'gains.yaml'
    with pytest.raises(ConfigError, match=r'gains\.pkblc\.k_why'):
        load_config(write_config(tmp_path, small_data))


def test_resolved_config_loads_back_equal(small_config):
    cfg = load_config(small_config)
    again = config_from_mapping(cfg.as_mapping())
    assert again.as_mapping() == cfg.as_mapping()


def test_overrides_are_validated(small_config):
    cfg = load_config(small_config)
    assert cfg.with_overrides(trials=5).study.trials == 5
    assert cfg.with_overrides(laws=['pid']).law_labels == ('pid',)
    with pytest.raises(ConfigError, match='study.trials with value 0'):
        cfg.with_overrides(trials=0)
    with pytest.raises(ConfigError, match="unknown law 'lqr' in --laws"):
        cfg.with_overrides(laws=['lqr'])
