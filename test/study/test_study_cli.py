"""pkblc-study run: the results folder, byte-identical metric tables, one-line config errors."""
from __future__ import annotations

import csv
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from pkblc_ros.cli import study as cli
from pkblc_ros.core.laws.pkblc import PkblcParams
from pkblc_ros.study import runner
from pkblc_ros.study.report import METRIC_FILES, PAPER_TABLE1
from study_helpers import write_config


@pytest.fixture
def no_simulation(monkeypatch):
    def boom(*args, **kwargs):
        raise AssertionError('simulate() was called')
    monkeypatch.setattr(runner, 'simulate', boom)


@pytest.mark.parametrize('patch, argv, needle', [
    ({'laws': {'pkblc': {}, 'kalman': {}}}, [], "unknown law 'kalman'"),
    ({'scenarios': {'noise': {'sigma_theta': -0.01}}}, [], 'sigma_theta with value -0.01'),
    ({'study': {'trials': 0}}, [], 'study.trials with value 0'),
    ({'metrics': {'tolerence': 0.1}}, [], "metrics.tolerence (did you mean 'tolerance'?)"),
    ({}, ['--trials', '0'], 'study.trials with value 0'),
    ({}, ['--laws', 'pkblc,stanly'], "unknown law 'stanly' in --laws"),
    ({}, ['--workers', '0'], '--workers with value 0'),
    ({}, ['--trials', 'many'], "'many' is not an integer"),
])
def test_bad_config_exits_2_with_one_line(tmp_path, small_data, capsys, no_simulation, patch,
                                          argv, needle):
    for section, value in patch.items():
        small_data[section] = {**small_data.get(section, {}), **value} if section != 'laws' \
            else value
    if 'study' in patch:
        small_data['study'] = {**small_data['study'], **patch['study']}
    path = write_config(tmp_path, small_data)
    out = tmp_path / 'out'
    assert _exit_code(['run', str(path), '--out', str(out), '--quiet'] + argv) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and needle in err and 'Traceback' not in err
    assert not out.exists()


def _exit_code(argv):
    try:
        return cli.main(argv)
    except SystemExit as exc:   # argparse usage errors
        return exc.code


def test_console_script_bad_config_no_traceback(tmp_path, small_data):
    small_data['scenarios'] = {'noise': {'sigma_xy': -1.0}}
    path = write_config(tmp_path, small_data)
    proc = subprocess.run([sys.executable, '-m', 'pkblc_ros.cli.study', 'run', str(path),
                           '--out', str(tmp_path / 'o')], capture_output=True, text=True,
                          env={**os.environ, 'PYTHONWARNINGS': 'ignore'}, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.strip().count('\n') == 0 and 'sigma_xy' in proc.stderr
    assert 'Traceback' not in proc.stderr and not (tmp_path / 'o').exists()


def test_run_writes_results_and_is_byte_identical(tmp_path, small_config, capsys):
    a, b = tmp_path / 'a', tmp_path / 'b'
    assert cli.main(['run', str(small_config), '--out', str(a), '--workers', '2']) == 0
    printed = capsys.readouterr().out
    assert cli.main(['run', str(small_config), '--out', str(b), '--workers', '1', '--no-rerun',
                     '--no-figures', '--quiet']) == 0
    for name in METRIC_FILES:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    for name in ('fig1_trajectories.png', 'fig2_error.png', 'fig3_rmse.png', 'study.rrd',
                 'config_used.yaml', 'versions.json', 'timing.csv'):
        assert (a / name).stat().st_size > 0, name
    import rerun as rr
    reader = rr.chunk.RrdReader(a / 'study.rrd')
    assert reader.recordings() and reader.blueprints()
    entities = {c.entity_path for c in reader.stream()}
    for law in ('pkblc', 'pid'):
        for leaf in ('xy/{}/path', 'xy/{}/robot', 'error/{}', 'cmd/{}/v', 'cmd/{}/omega'):
            assert '/circle/noise_slip/' + leaf.format(law) in entities
    assert '/circle/noise_slip/V/pkblc' in entities            # P-KBLC has a Lyapunov function
    assert '/sine/ideal/error/tolerance' in entities and '/sine/ideal/xy/reference' in entities
    summary = json.loads((a / 'summary.json').read_text())
    assert list(summary) == ['pkblc', 'pid']
    # Table 1 recomputed independently from runs.csv, and printed by the command
    rows = list(csv.DictReader((a / 'runs.csv').open()))
    assert len(rows) == 2 * 2 * 3 * 2
    for law, entry in summary.items():
        rmse = np.array([float(r['rmse']) for r in rows if r['law'] == law])
        acc = np.array([int(r['accepted']) for r in rows if r['law'] == law])
        assert entry['runs'] == rmse.size == 12
        assert entry['rmse_mean'] == pytest.approx(rmse.mean(), rel=1e-12)
        assert entry['rmse_std'] == pytest.approx(rmse.std(), rel=1e-12)
        assert entry['acceptance_pct'] == pytest.approx(100 * acc.mean())
        assert entry['paper']['rmse_mean'] == PAPER_TABLE1[law][0]
        assert f'{entry["rmse_mean"]:.4f} | {entry["rmse_std"]:.4f}' in printed
    assert 'the paper defines none' in (a / 'summary.md').read_text()
    used = (a / 'config_used.yaml').read_text()
    assert 'trials: 2' in used and f'k_y: {PkblcParams().k_y!r}' in used
    # the resolved config reproduces the run
    c = tmp_path / 'c'
    assert cli.main(['run', str(a / 'config_used.yaml'), '--out', str(c), '--quiet',
                     '--no-figures', '--no-rerun', '--workers', '1']) == 0
    assert (c / 'runs.csv').read_bytes() == (a / 'runs.csv').read_bytes()


def test_comparisons_are_paired_and_seeded(tmp_path, small_data):
    small_data['laws'] = {'pkblc': {}, 'twin': {'law': 'pkblc'}, 'pid': {}}
    path = write_config(tmp_path, small_data)
    out = tmp_path / 'o'
    assert cli.main(['run', str(path), '--out', str(out), '--quiet', '--no-figures', '--no-rerun',
                     '--workers', '1']) == 0
    rows = list(csv.DictReader((out / 'comparisons.csv').open()))
    twin = [r for r in rows if r['law'] == 'twin']
    assert {r['group'] for r in twin} == {'all', 'ideal', 'noise', 'noise_slip'}
    for r in twin:   # the same law on the same draws: every paired difference is exactly 0
        assert float(r['rmse_diff_mean']) == 0.0 and float(r['ci_low']) == 0.0
        assert float(r['ci_high']) == 0.0 and r['verdict'] == 'not distinguishable'
    pid = next(r for r in rows if r['law'] == 'pid' and r['group'] == 'all')
    assert int(pid['pairs']) == 12
    assert float(pid['ci_low']) <= float(pid['rmse_diff_mean']) <= float(pid['ci_high'])


def test_results_page_is_generated_from_the_run(tmp_path, small_config):
    out, page = tmp_path / 'o', tmp_path / 'docs' / 'study.md'
    argv = ['run', str(small_config), '--out', str(out), '--quiet', '--workers', '1',
            '--no-rerun', '--docs', str(page)]
    assert cli.main(argv) == 0
    text = page.read_text()
    table = (out / 'summary.md').read_text().split('\n', 2)[2]
    assert table in text                                   # the very table the command wrote
    assert (page.parent / 'figures' / 'study_fig3_rmse.png').exists()
    assert '](figures/study_fig1_trajectories.png)' in text
    assert '](benchmarks.md)' in text                      # its timings live there
