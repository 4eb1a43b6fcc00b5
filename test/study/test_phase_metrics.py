"""The steady-state / transient split in the results files: present only when asked for."""
from __future__ import annotations

import csv

import numpy as np

from pkblc_ros.core.metrics import METRIC_NAMES, PHASE_METRIC_NAMES
from pkblc_ros.study import report
from pkblc_ros.study.config import config_from_mapping
from pkblc_ros.study.runner import run_study
from study_helpers import SMALL


def _header(text):
    return next(csv.reader(text.splitlines()))


def test_phase_columns_only_with_table2(small_data):
    small_data['laws'] = {'pkblc': {}}
    small_data['metrics'] = {'steady_after': 1.0}
    off = run_study(config_from_mapping(small_data), workers=1, progress=False, keep=False)
    names = report.run_metric_names(off.config)
    assert _header(report.runs_csv(off.table, names))[4:] == list(METRIC_NAMES)
    small_data['report'] = {**SMALL['report'], 'table2': True}
    on = run_study(config_from_mapping(small_data), workers=1, progress=False, keep=False)
    names = report.run_metric_names(on.config)
    rows = list(csv.reader(report.runs_csv(on.table, names).splitlines()))
    assert rows[0][4:] == list(METRIC_NAMES + PHASE_METRIC_NAMES)
    # the v2 columns are the same bytes either way
    v2 = report.runs_csv(off.table, report.run_metric_names(off.config)).splitlines()
    assert [r[:4 + len(METRIC_NAMES)] for r in rows] == list(csv.reader(v2))
    steady = np.array([float(r[-2]) for r in rows[1:]])
    assert np.all(steady <= on.table.column('max_error') + 1e-15)
    assert 'steady_rmse_mean' in report.metrics_by_law_csv(on)
    assert 'steady_rmse_mean' not in report.metrics_by_law_csv(off)
