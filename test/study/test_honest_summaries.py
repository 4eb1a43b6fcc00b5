"""Honest summaries: ties are named as ties, equal values rank equal, run counts add up."""
from __future__ import annotations

from pathlib import Path

from pkblc_ros.study.config import load_config
from pkblc_ros.study.docpage import _ranked, leaders, run_count, runs_text

ROOT = Path(__file__).resolve().parents[2]


def _pct(values):
    return {k: f'{v:.2f} %' for k, v in values.items()}


def test_a_tie_at_the_top_is_named_as_a_tie_never_as_one_law_best():
    acc = {'P-KBLC': 100.0, 'LQR': 100.0, 'PID': 99.17, 'SMC': 100.0, 'NMPC': 100.0}
    text = leaders(acc, _pct(acc), highest=True)
    assert text == '4 laws tied at 100.00 %: P-KBLC, LQR, SMC and NMPC'
    assert leaders({'P-KBLC': 1.0, 'LQR': 0.5}, _pct({'P-KBLC': 1.0, 'LQR': 0.5}),
                   highest=True) == 'P-KBLC (1.00 %)'


def test_equal_shown_values_are_a_tie_even_when_the_floats_differ():
    rmse = {'A': 0.021001, 'B': 0.020996, 'C': 0.0300}
    shown = {k: f'{v:.4f} m' for k, v in rmse.items()}
    assert leaders(rmse, shown, highest=False) == '2 laws tied at 0.0210 m: A and B'
    assert _ranked(rmse, shown) == 'B = A 0.0210 m, C 0.0300 m'


def test_the_pages_count_the_runs_of_their_config_with_the_capped_laws_named():
    pages = (('study_paper.yaml', 'study.md'), ('study_realistic.yaml', 'realistic.md'))
    for config, page in pages:
        cfg = load_config(ROOT / 'config' / config)
        text = (ROOT / 'docs' / page).read_text()
        capped = [law.label for law in cfg.laws if law.trials is not None]
        full = len(cfg.laws) - len(capped)
        n = (full * cfg.study.trials + len(capped)) * len(cfg.trajectories) * len(cfg.scenarios)
        assert all(law.trials == 1 for law in cfg.laws if law.trials is not None)
        assert run_count(cfg) == n
        header = runs_text(cfg, n)
        assert header.endswith(f' x {cfg.study.trials} trials ({", ".join(capped)}: 1 trial)')
        assert f'({header}, seed {cfg.study.seed}).' in text, page
    paper = load_config(ROOT / 'config' / 'study_paper.yaml')
    many = f'{run_count(paper, 100):,}'.replace(',', ' ')
    text = (ROOT / 'docs' / 'study.md').read_text()
    assert f'--trials 100 --workers 2        # {many} runs' in text
