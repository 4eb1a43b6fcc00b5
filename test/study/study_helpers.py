"""Small study configs for the tests: a couple of laws, short trajectories, two trials."""
from __future__ import annotations

from pathlib import Path

import yaml

SMALL = {
    'study': {'name': 'small', 'seed': 3, 'trials': 2, 'batch_rows': 256, 'keep_trial': 0},
    'loop': {'dt': 0.02},
    'trajectories': {'circle': {'duration': 4.0}, 'sine': {'duration': 3.0}},
    'scenarios': {'ideal': {}, 'noise': {}, 'noise_slip': {}},
    'laws': {'pkblc': {}, 'pid': {}},
    'report': {'bootstrap': 200, 'figure_trajectory': 'circle', 'figure_scenario': 'noise_slip'},
}


def write_config(folder: Path, data: dict, name: str = 'study.yaml') -> Path:
    path = folder / name
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding='utf-8')
    return path
