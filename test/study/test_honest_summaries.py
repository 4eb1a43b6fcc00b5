"""Honest summaries: ties are named as ties, equal values rank equal."""
from __future__ import annotations

from pkblc_ros.study.docpage import _ranked, leaders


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
