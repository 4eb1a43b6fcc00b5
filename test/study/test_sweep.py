"""pkblc-study sweep: settings, delay margins, files and the page section."""
from __future__ import annotations

import math

import pytest

from pkblc_ros.cli.study import main
from pkblc_ros.study import sweep
from pkblc_ros.study.config import config_from_mapping
from study_helpers import SMALL, write_config


def test_settings_split_the_loop_delay_like_latency():
    pts = {p.name: p for p in sweep.settings(0.02)}
    p = pts['delay_60ms']
    assert p.plant.delay_steps(0.02) == (2, 1)
    assert pts['delay_300ms_predictor'].plant.predictor == 'model'
    assert pts['delay_300ms'].plant.delay_steps(0.02) == (10, 5)
    assert 'delay_0ms_predictor' not in pts and 'lag_0s' not in pts
    assert pts['lag_0.5s'].plant.lag_tau == 0.5


def _row(value, rmse, diverged=0.0, predictor=False):
    return {'law': 'a', 'kind': 'delay', 'value': value, 'predictor': predictor,
            'rmse_mean': rmse, 'diverged_pct': diverged}


def test_delay_margin_is_the_first_delay_past_the_bound_or_diverged():
    rows = [_row(0.0, 0.02), _row(100.0, 0.1), _row(200.0, 0.3), _row(300.0, 0.2)]
    assert sweep.margins(rows, ['a']) == {'a': 200.0}
    rows = [_row(0.0, 0.02), _row(100.0, 0.1, diverged=12.5), _row(300.0, 0.2)]
    assert sweep.margins(rows, ['a']) == {'a': 100.0}
    assert sweep.margins([_row(0.0, 0.02), _row(300.0, 0.2)], ['a']) == {'a': math.inf}


def test_sweep_writes_its_files_and_page_section(tmp_path, monkeypatch):
    data = {**SMALL, 'trajectories': {'circle': {'duration': 3.0}}, 'laws': {'pkblc': {}},
            'report': {**SMALL['report'], 'figure_scenario': 'noise'}}
    cfg = config_from_mapping(data)
    monkeypatch.setattr(sweep, 'DELAYS_MS', (0, 100, 300))
    monkeypatch.setattr(sweep, 'LAGS_S', (0.0, 0.3))
    page = tmp_path / 'page.md'
    page.write_text('# page\n\n<!-- sweep:begin -->\nold\n<!-- sweep:end -->\n\ntail\n')
    orig = sweep.settings
    monkeypatch.setattr(sweep, 'settings', lambda dt: orig(dt, (0, 100, 300), (0.0, 0.3)))
    result, rows = sweep.run_sweep(cfg, tmp_path / 'out', trials=2, trajectories=('circle',),
                                   workers=1, docs=page, progress=False, command='cmd')
    assert len(rows) == 1 * (1 + 2 * 2 + 1)
    for name in ('sweep.csv', 'timing.csv', 'margins.md') + sweep.FIGURES:
        assert (tmp_path / 'out' / name).stat().st_size > 0
    text = page.read_text()
    assert 'old' not in text and text.endswith('tail\n') and '## Delay and lag sweeps' in text
    assert (tmp_path / 'figures' / 'realistic_fig4_delay.png').exists()
    rmse = {(r['setting']): r['rmse_mean'] for r in rows}
    assert rmse['delay_300ms'] > rmse['delay_0ms']


def test_sweep_cli_errors_are_one_line(tmp_path, capsys):
    cfg = write_config(tmp_path, SMALL)
    assert main(['sweep', str(cfg), '--trials', '0']) == 2
    assert 'must be at least 1' in capsys.readouterr().err
    assert main(['sweep', str(cfg)]) == 2          # SMALL has no figure_eight
    assert 'sweep trajectories figure_eight are not in the config' in capsys.readouterr().err


@pytest.mark.parametrize('bad', ['--laws', '--workers'])
def test_sweep_cli_rejects_bad_options(tmp_path, capsys, bad):
    cfg = write_config(tmp_path, SMALL)
    value = 'nope' if bad == '--laws' else '0'
    assert main(['sweep', str(cfg), bad, value]) == 2
    assert capsys.readouterr().err.startswith('pkblc-study: error:')


def test_kendall_tau_counts_concordant_minus_discordant_pairs():
    assert sweep.kendall_tau([1, 2, 3, 4], [10, 20, 30, 40]) == 1.0
    assert sweep.kendall_tau([1, 2, 3, 4], [4, 3, 2, 1]) == -1.0
    assert sweep.kendall_tau([1, 2, 3], [1, 3, 2]) == pytest.approx(1 / 3)   # (2 - 1) / 3
