"""Bag metrics equal the core simulation's (one definition of every metric)."""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from pkblc_ros.cli.bag import main
from pkblc_ros.core.metrics import METRIC_NAMES
from pkblc_ros.offline.metrics import bag_metrics, BagTopics, load_run
from pkblc_ros.offline.synthetic import write_run_bag


def _close(a: object, b: object) -> bool:
    if a is None or b is None:
        return a is b
    if isinstance(a, bool):
        return a == b
    return math.isclose(float(a), float(b), rel_tol=1e-7, abs_tol=1e-9)


def test_bag_metrics_equal_core_metrics(run_bag: tuple[Path, dict, object]) -> None:
    path, core, _ = run_bag
    rec = bag_metrics([path])[0]
    assert rec['samples'] == 300 and rec['pose_source'] == 'ground_truth'
    assert rec['dt'] == pytest.approx(0.02, abs=1e-12)
    assert abs(rec['metrics']['rmse'] - core['rmse']) < 1e-6
    for name in METRIC_NAMES:
        assert _close(rec['metrics'][name], core[name]), (name, rec['metrics'][name], core[name])
    assert rec['law'] == 'pkblc' and rec['scenario'] == 'noise_slip' and rec['seed'] == 7


def test_commands_and_saturation_come_from_the_bag(run_bag: tuple[Path, dict, object]) -> None:
    path, _, res = run_bag
    run = load_run(path)
    np.testing.assert_array_equal(run.cmd, res.cmd[0])
    np.testing.assert_array_equal(run.saturated > 0.5, res.saturated[0])
    np.testing.assert_array_equal(run.pose[:, :2], res.pose[0, :, :2])


def test_without_ground_truth_the_measured_odometry_is_used_and_noted(
        run_bag: tuple[Path, dict, object]) -> None:
    path, core, _ = run_bag
    rec = bag_metrics([path], BagTopics(truth='no/such/topic'))[0]
    assert rec['pose_source'] == 'odometry'
    assert any('no ground truth' in n for n in rec['notes'])
    assert rec['metrics']['rmse'] != pytest.approx(core['rmse'], abs=1e-6)   # noisy poses


def test_table_one_over_several_bags_and_csv_json(tmp_path: Path, make_core_run: Any,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    bags = []
    for trial in (0, 1):
        rc, res, _ = make_core_run(trial=trial, duration=3.0)
        bags.append(str(write_run_bag(tmp_path / f'r{trial}', res, rc.trajectory,
                                      run_description=rc.describe())))
    assert main(['metrics', *bags, '--csv', str(tmp_path / 'm.csv')]) == 0
    out = capsys.readouterr().out
    assert '| Controller | RMSE mean | RMSE std | MAE mean | In tol. mean (%) |' in out
    row = [line for line in out.splitlines() if line.startswith('| pkblc |')]
    assert len(row) == 1 and row[0].rstrip().endswith('| 2 |')
    with open(tmp_path / 'm.csv', newline='') as f:
        rows = list(csv.DictReader(f))
    assert [r['bag'] for r in rows] == ['r0', 'r1'] and set(METRIC_NAMES) <= set(rows[0])
    assert main(['metrics', *bags, '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [r['trial'] for r in doc['runs']] == [0, 1]
    rmse = [r['metrics']['rmse'] for r in doc['runs']]
    assert rmse[0] != rmse[1]


def test_tolerance_option_changes_in_tolerance(run_bag: tuple[Path, dict, object],
                                               capsys: pytest.CaptureFixture[str]) -> None:
    path, _, _ = run_bag
    assert main(['metrics', str(path), '--json', '--tolerance', '0.5']) == 0
    wide = json.loads(capsys.readouterr().out)['runs'][0]['metrics']['in_tolerance_pct']
    assert main(['metrics', str(path), '--json', '--tolerance', '0.01']) == 0
    narrow = json.loads(capsys.readouterr().out)['runs'][0]['metrics']['in_tolerance_pct']
    assert wide == 100.0 and narrow < wide
