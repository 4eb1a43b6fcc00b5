"""The tuned gains are the defaults everywhere: code, study config and the controller's YAML."""
from __future__ import annotations

import pathlib

import pytest
import yaml

from pkblc_ros.core.laws import LAW_NAMES, law_class

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _yaml(name: str) -> dict:
    return yaml.safe_load((ROOT / 'config' / name).read_text())


@pytest.mark.parametrize('law', LAW_NAMES)
def test_params_defaults_are_the_frozen_tuned_gains(law):
    tuned = _yaml('tuned_gains.yaml')['gains'][law]
    assert law_class(law).Params().as_dict() == tuned


def test_tuning_starts_from_the_documented_starting_gains_not_from_its_own_output():
    """Re-running `pkblc-study tune` must start where the protocol says (docs/protocol.md)."""
    laws = _yaml('tuning.yaml')['laws']
    assert laws['pkblc']['start'] == {'k_x0': 1.5, 'k_x1': 1.0, 'k_y': 25.0, 'k_theta0': 8.0,
                                      'k_theta1': 2.0}
    for name, entry in laws.items():   # every tuned gain starts from a stated value, not from
        if 'tune' in entry:            # the Params defaults the last tuning wrote
            assert set(entry['tune']) <= set(entry['start']), name
