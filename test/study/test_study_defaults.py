"""Writing tuned gains back as the defaults: the law sources and config/controller.yaml."""
from __future__ import annotations

from pathlib import Path

import pytest

from pkblc_ros.core.laws import LAW_NAMES, law_class, make_law
from pkblc_ros.study import defaults
from pkblc_ros.errors import ConfigError

ROOT = Path(__file__).resolve().parents[2]


def test_the_controller_yaml_is_what_the_generator_writes_from_the_defaults():
    text = (ROOT / 'config' / 'controller.yaml').read_text()
    params = {n: make_law(n).params for n in LAW_NAMES}
    assert defaults.controller_yaml(text, params) == text


def test_rewrite_changes_only_the_named_literals_of_that_class(tmp_path):
    src = (ROOT / 'pkblc_ros' / 'core' / 'laws' / 'pure_pursuit.py').read_text()
    new = defaults.rewrite_source(src, 'pure_pursuit', {'k_s': 2.5, 'lookahead': 0.3})
    assert new.count('k_s_spec(2.5)') == 1 and new.count('_lookahead(0.3)') == 1
    assert '_lookahead(0.4242640687119285)' in new          # the classic law's is untouched
    changed = [(a, b) for a, b in zip(src.splitlines(), new.splitlines()) if a != b]
    assert len(changed) == 2
    with pytest.raises(ConfigError, match='pure_pursuit.initial_search: no literal default'):
        defaults.rewrite_source(src, 'pure_pursuit', {'initial_search': 'global'})


def test_apply_defaults_writes_sources_and_yaml_that_load_back(tmp_path):
    package = tmp_path / 'pkblc_ros'
    (package / 'core' / 'laws').mkdir(parents=True)
    name = law_class('stanley').__module__.split('.')[-1] + '.py'
    (package / 'core' / 'laws' / name).write_text(
        (ROOT / 'pkblc_ros' / 'core' / 'laws' / name).read_text())
    controller = tmp_path / 'controller.yaml'
    controller.write_text((ROOT / 'config' / 'controller.yaml').read_text())
    changed = defaults.apply_defaults({'stanley': {'k_e': 1.75}}, controller, package)
    assert len(changed) == 2
    assert 'k_e: float = _k_e(1.75)' in (package / 'core' / 'laws' / name).read_text()
    assert '      k_e: 1.75  #' in controller.read_text()
