"""The study report: per-run metrics, the Table-1 summary beside the paper's, breakdowns, paired
bootstrap comparisons, and the exact config and versions used.

Every metric file is a pure function of the per-run metrics (which are reproducible bit for bit),
written with fixed formatting: running the same study twice gives byte-identical ``runs.csv``,
``summary.{md,csv,json}``, ``by_trajectory.*``, ``by_scenario.*``, ``metrics_by_law.csv`` and
``comparisons.*``. The wall-clock figures go to ``timing.csv`` only.
"""
from __future__ import annotations

import csv
import io
import json
import math
import platform
import sys
import zlib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pkblc_ros.core.metrics import ALL_METRIC_NAMES, METRIC_NAMES, PHASE_METRIC_NAMES
from pkblc_ros.study.config import StudyConfig
from pkblc_ros.study.runner import RunTable, StudyResult

DISPLAY_NAMES = {
    'pkblc': 'P-KBLC', 'lqr': 'LQR', 'sliding_mode': 'Sliding Mode Control',
    'pid': 'PID Kinematic', 'mpc_grid': 'MPC Simplified', 'stanley': 'Stanley (timed)',
    'adaptive_pure_pursuit': 'Adaptive Pure Pursuit (timed)',
    'pure_pursuit': 'Pure Pursuit (timed)', 'stanley_classic': 'Stanley (classic)',
    'adaptive_pure_pursuit_classic': 'Adaptive Pure Pursuit (classic)',
    'pure_pursuit_classic': 'Pure Pursuit (classic)', 'pkblc_i': 'P-KBLC + integral',
    'mppi': 'MPPI', 'nmpc': 'NMPC',
}
"""Registry name -> the controller's name in the tables (the paper's names for its eight; its
geometric laws kept no time, which our ``*_classic`` laws reproduce)."""

PAPER_TABLE1: dict[str, tuple[float, float, float, float, float]] = {
    # law: (RMSE mean, RMSE std, MAE mean, In tol. mean %, Acceptance rate %); the seed paper's
    # Table 1, copied as data. The paper does not define its acceptance rule.
    'pkblc': (0.0517, 0.0240, 0.0466, 81.97, 50.00),
    'lqr': (0.0503, 0.0087, 0.0475, 70.99, 10.00),
    'sliding_mode': (0.0580, 0.0112, 0.0518, 63.31, 0.83),
    'pid': (0.1245, 0.0377, 0.1057, 21.46, 0.00),
    'mpc_grid': (0.3122, 0.1289, 0.2889, 6.74, 0.00),
    'stanley_classic': (0.3195, 0.1328, 0.2926, 8.21, 0.00),
    'adaptive_pure_pursuit_classic': (0.3250, 0.1391, 0.3010, 0.34, 0.00),
    'pure_pursuit_classic': (0.3255, 0.1397, 0.3025, 1.19, 0.00),
}

TABLE1_HEADER = ('Controller', 'RMSE mean', 'RMSE std', 'MAE mean', 'In tol. mean (%)',
                 'Acceptance rate (%)')
SUMMARY_KEYS = ('runs', 'rmse_mean', 'rmse_std', 'mae_mean', 'in_tolerance_mean',
                'acceptance_pct')
METRIC_FILES = ('runs.csv', 'summary.md', 'summary.csv', 'summary.json', 'by_trajectory.md',
                'by_trajectory.csv', 'by_scenario.md', 'by_scenario.csv', 'metrics_by_law.csv',
                'comparisons.md', 'comparisons.csv')
"""The deterministic metric tables of a results folder (plus ``table2.md|csv`` when
``report.table2`` is on)."""


def display_name(config: StudyConfig, label: str) -> str:
    spec = config.law(label)
    name = DISPLAY_NAMES.get(spec.law, spec.law)
    return name if label == spec.law else f'{name} ({label})'


def acceptance_note(config: StudyConfig) -> str:
    m = config.metrics
    return (f'Acceptance is our rule, not the paper\'s (the paper defines none): a run is '
            f'accepted when at least {100 * m.accept_fraction:g} % of its samples are within the '
            f'{m.tolerance:g} m band.')


def fmt(value: float) -> str:
    """Shortest round-trip text of a float (fixed across runs and machines); NaN -> 'nan'."""
    v = float(value)
    if math.isnan(v):
        return 'nan'
    return repr(v)


def _fixed(value: float, digits: int) -> str:
    v = float(value)
    return 'nan' if math.isnan(v) else f'{v:.{digits}f}'


def summarize_mask(table: RunTable, mask: np.ndarray) -> dict[str, float]:
    """Table-1 row of the selected runs: runs, RMSE mean and population std, MAE mean,
    in-tolerance mean, acceptance %."""
    rmse = table.column('rmse')[mask]
    n = int(mask.sum())
    if n == 0:
        nan = float('nan')
        return {'runs': 0, 'rmse_mean': nan, 'rmse_std': nan, 'mae_mean': nan,
                'in_tolerance_mean': nan, 'acceptance_pct': nan}
    return {
        'runs': n,
        'rmse_mean': float(rmse.mean()),
        'rmse_std': float(rmse.std()),
        'mae_mean': float(table.column('mae')[mask].mean()),
        'in_tolerance_mean': float(table.column('in_tolerance_pct')[mask].mean()),
        'acceptance_pct': float(100.0 * table.column('accepted')[mask].mean()),
    }


def table1(result: StudyResult) -> list[dict[str, Any]]:
    """Per law (config order): our Table-1 row and the paper's, if the paper has the law."""
    cfg, tab = result.config, result.table
    rows = []
    for spec in cfg.laws:
        row: dict[str, Any] = {'law': spec.label, 'controller': display_name(cfg, spec.label)}
        row.update(summarize_mask(tab, tab.select(law=spec.label)))
        paper = PAPER_TABLE1.get(spec.law) if spec.label == spec.law else None
        row['paper'] = (dict(zip(SUMMARY_KEYS[1:], paper)) if paper is not None else None)
        rows.append(row)
    return rows


def _md_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    out = ['| ' + ' | '.join(header) + ' |',
           '| ' + ' | '.join('---' if i == 0 else '---:' for i in range(len(header))) + ' |']
    out += ['| ' + ' | '.join(r) + ' |' for r in rows]
    return '\n'.join(out) + '\n'


def _ours(row: Mapping[str, Any]) -> list[str]:
    return [_fixed(row['rmse_mean'], 4), _fixed(row['rmse_std'], 4), _fixed(row['mae_mean'], 4),
            _fixed(row['in_tolerance_mean'], 2), _fixed(row['acceptance_pct'], 2)]


def _paper(row: Mapping[str, Any]) -> list[str]:
    p = row['paper']
    if p is None:
        return ['-'] * 5
    return [f'{p["rmse_mean"]:.4f}', f'{p["rmse_std"]:.4f}', f'{p["mae_mean"]:.4f}',
            f'{p["in_tolerance_mean"]:.2f}', f'{p["acceptance_pct"]:.2f}']


def table1_markdown(result: StudyResult) -> str:
    """Our Table 1 (paper layout) with the paper's numbers beside it, as Markdown."""
    rows = table1(result)
    header = list(TABLE1_HEADER) + ['Runs', 'Paper RMSE mean', 'Paper RMSE std',
                                    'Paper MAE mean', 'Paper in tol. (%)', 'Paper acceptance (%)']
    body = [[r['controller']] + _ours(r) + [str(r['runs'])] + _paper(r) for r in rows]
    cfg = result.config
    st = cfg.study
    lines = [_md_table(header, body), '',
             f'Monte Carlo summary over {len(cfg.trajectories)} trajectories x '
             f'{len(cfg.scenarios)} scenarios x {st.trials} trials per law (seed {st.seed}). '
             f'RMSE std is the population standard deviation over runs. '
             f'Paper columns: the seed paper\'s Table 1 as published. ' + acceptance_note(cfg),
             '']
    subset = [s for s in cfg.laws if s.trial_count(st.trials) < st.trials]
    if subset:
        lines[-1:-1] = [
            'Run on a subset (their cost per run is out of the study\'s budget; the Runs column '
            'counts them): ' + ', '.join(
                f'{display_name(cfg, s.label)} on the first {s.trial_count(st.trials)} of the '
                f'{st.trials} trials' for s in subset) + '.', '']
    return '\n'.join(lines)


def _csv(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator='\n')
    w.writerow(header)
    for r in rows:
        w.writerow(r)
    return buf.getvalue()


def table1_csv(result: StudyResult) -> str:
    rows = table1(result)
    header = ['law'] + list(TABLE1_HEADER) + ['Runs', 'Paper RMSE mean', 'Paper RMSE std',
                                              'Paper MAE mean', 'Paper in tol. (%)',
                                              'Paper acceptance (%)']
    body = []
    for r in rows:
        p = r['paper']
        paper = ([fmt(p[k]) for k in SUMMARY_KEYS[1:]] if p is not None else [''] * 5)
        body.append([r['law'], r['controller']] + [fmt(r[k]) for k in SUMMARY_KEYS[1:]]
                    + [r['runs']] + paper)
    return _csv(header, body)


def summary_json(result: StudyResult) -> str:
    """Per law: runs, rmse_mean, rmse_std, mae_mean, in_tolerance_mean, acceptance_pct, paper."""
    out: dict[str, Any] = {}
    for r in table1(result):
        entry = {k: r[k] for k in SUMMARY_KEYS}
        entry['controller'] = r['controller']
        entry['paper'] = r['paper']
        out[r['law']] = _json_clean(entry)
    return json.dumps(out, indent=2, sort_keys=False) + '\n'


def _json_clean(value: Any) -> Any:
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, Mapping):
        return {k: _json_clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_clean(v) for v in value]
    return value


def breakdown(result: StudyResult, by: str) -> list[dict[str, Any]]:
    """Table-1 rows per (law, trajectory) or (law, scenario), with contour error and energy."""
    cfg, tab = result.config, result.table
    groups = cfg.trajectory_names if by == 'trajectory' else cfg.scenario_names
    rows = []
    for spec in cfg.laws:
        for g in groups:
            mask = tab.select(law=spec.label, **{by: g})
            row: dict[str, Any] = {'law': spec.label, by: g}
            row.update(summarize_mask(tab, mask))
            row['cross_track_rmse_mean'] = float(tab.column('cross_track_rmse')[mask].mean())
            row['energy_mean'] = float(tab.column('energy')[mask].mean())
            rows.append(row)
    return rows


_BREAK_KEYS = SUMMARY_KEYS + ('cross_track_rmse_mean', 'energy_mean')


def breakdown_files(result: StudyResult, by: str) -> tuple[str, str]:
    rows = breakdown(result, by)
    cfg = result.config
    header = ['Controller', by.capitalize(), 'Runs', 'RMSE mean', 'RMSE std', 'MAE mean',
              'In tol. mean (%)', 'Acceptance rate (%)', 'Contour RMSE mean', 'E_u mean']
    md_rows = [[display_name(cfg, r['law']), r[by], str(r['runs']), _fixed(r['rmse_mean'], 4),
                _fixed(r['rmse_std'], 4), _fixed(r['mae_mean'], 4),
                _fixed(r['in_tolerance_mean'], 2), _fixed(r['acceptance_pct'], 2),
                _fixed(r['cross_track_rmse_mean'], 4), _fixed(r['energy_mean'], 3)]
               for r in rows]
    md = (f'# Breakdown by {by}\n\n' + _md_table(header, md_rows) + '\n'
          + acceptance_note(cfg) + ' Contour RMSE: RMS distance to the path as a set.\n')
    body = [[r['law'], r[by]] + [fmt(r[k]) if k != 'runs' else r[k] for k in _BREAK_KEYS]
            for r in rows]
    return md, _csv(['law', by] + list(_BREAK_KEYS), body)


def run_metric_names(config: StudyConfig) -> tuple[str, ...]:
    """The per-run metric columns of the results files: the paper study's, plus the steady-state /
    transient split when ``report.table2`` is on (so a v2 study's files keep their bytes)."""
    return METRIC_NAMES + (PHASE_METRIC_NAMES if config.report.table2 else ())


def metrics_by_law_csv(result: StudyResult) -> str:
    """Mean of every per-run metric per law (settling time over the runs that settle)."""
    cfg, tab = result.config, result.table
    names = run_metric_names(cfg)
    header = ['law'] + [f'{m}_mean' for m in names] + ['settled_pct']
    body = []
    for spec in cfg.laws:
        mask = tab.select(law=spec.label)
        vals = []
        for m in names:
            col = tab.column(m)[mask]
            fin = col[np.isfinite(col)]
            vals.append(fmt(fin.mean()) if fin.size else 'nan')
        settle = tab.column('settling_time')[mask]
        vals.append(fmt(100.0 * float(np.isfinite(settle).mean())) if settle.size else 'nan')
        body.append([spec.label] + vals)
    return _csv(header, body)


def _stable_key(text: str) -> int:
    return zlib.crc32(text.encode('utf-8'))


def bootstrap_ci(diff: np.ndarray, *, resamples: int, confidence: float,
                 seed_sequence: np.random.SeedSequence) -> tuple[float, float]:
    """Percentile bootstrap interval of the mean of paired differences (seeded, chunked)."""
    n = diff.size
    rng = np.random.default_rng(seed_sequence)
    means = np.empty(resamples)
    per = max(1, 2_000_000 // max(n, 1))
    for a in range(0, resamples, per):
        b = min(resamples, a + per)
        idx = rng.integers(0, n, size=(b - a, n))
        means[a:b] = diff[idx].mean(axis=1)
    alpha = 0.5 * (1.0 - confidence)
    lo, hi = np.quantile(means, [alpha, 1.0 - alpha])
    return float(lo), float(hi)


def comparisons(result: StudyResult) -> list[dict[str, Any]]:
    """Paired RMSE differences (law - reference) by (trajectory, scenario, trial), overall and
    per scenario, with bootstrap confidence intervals. Empty if the reference law did not run."""
    cfg, tab = result.config, result.table
    rp = cfg.report
    ref = rp.reference_law
    if ref not in cfg.law_labels:
        return []
    rmse = tab.column('rmse')
    keys = list(zip(tab.trajectory, tab.scenario, tab.trial))
    ref_idx = {k: i for i, (k, lab) in enumerate(zip(keys, tab.law)) if lab == ref}
    out = []
    for spec in cfg.laws:
        if spec.label == ref:
            continue
        idx = [i for i, lab in enumerate(tab.law) if lab == spec.label]
        pairs = np.array([[rmse[i], rmse[ref_idx[keys[i]]]] for i in idx])
        scen = np.array([keys[i][1] for i in idx])
        for group in ('all',) + cfg.scenario_names:
            sel = np.ones(len(idx), dtype=bool) if group == 'all' else scen == group
            d = pairs[sel, 0] - pairs[sel, 1]
            ss = np.random.SeedSequence(rp.bootstrap_seed,
                                        spawn_key=(_stable_key(spec.label), _stable_key(group)))
            lo, hi = bootstrap_ci(d, resamples=rp.bootstrap, confidence=rp.confidence,
                                  seed_sequence=ss)
            verdict = ('worse' if lo > 0 else 'better' if hi < 0 else 'not distinguishable')
            out.append({'law': spec.label, 'reference': ref, 'group': group, 'pairs': int(d.size),
                        'rmse_diff_mean': float(d.mean()), 'ci_low': lo, 'ci_high': hi,
                        'law_better_pct': float(100.0 * np.mean(d < 0)),
                        'verdict': verdict})
    return out


def comparison_files(result: StudyResult) -> tuple[str, str]:
    rows = comparisons(result)
    cfg = result.config
    pct = f'{100 * cfg.report.confidence:g} %'
    header = ['Controller', 'Scenarios', 'Pairs', 'RMSE diff mean (m)', f'{pct} CI low',
              f'{pct} CI high', 'Pairs where law is better (%)', f'vs {cfg.report.reference_law}']
    md_rows = [[display_name(cfg, r['law']), r['group'], str(r['pairs']),
                f'{r["rmse_diff_mean"]:+.4f}', f'{r["ci_low"]:+.4f}', f'{r["ci_high"]:+.4f}',
                f'{r["law_better_pct"]:.1f}', r['verdict']] for r in rows]
    if rows:
        md = (f'# Paired comparisons against {cfg.report.reference_law}\n\n'
              + _md_table(header, md_rows)
              + f'\nRMSE difference = law - {cfg.report.reference_law}, paired by (trajectory, '
              f'scenario, trial): common random numbers give both laws the same noise and slip. '
              f'Percentile bootstrap over pairs, {cfg.report.bootstrap} resamples, seed '
              f'{cfg.report.bootstrap_seed}; "worse" / "better" when the interval excludes 0.\n')
    else:
        md = (f'# Paired comparisons\n\nThe reference law {cfg.report.reference_law!r} is not in '
              f'this study, so there is nothing to compare with.\n')
    keys = ['law', 'reference', 'group', 'pairs', 'rmse_diff_mean', 'ci_low', 'ci_high',
            'law_better_pct', 'verdict']
    body = [[fmt(r[k]) if isinstance(r[k], float) else r[k] for k in keys] for r in rows]
    return md, _csv(keys, body)


def runs_csv(table: RunTable, names: Sequence[str] = METRIC_NAMES) -> str:
    """Per-run metrics ``names`` (a subset of ALL_METRIC_NAMES, in its order), canonical order,
    shortest round-trip floats (accepted as 0/1)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator='\n')
    w.writerow(['law', 'trajectory', 'scenario', 'trial'] + list(names))
    cols = [ALL_METRIC_NAMES.index(m) for m in names]
    for i in range(len(table)):
        row = table.values[i]
        vals = [str(int(row[j])) if m == 'accepted' else fmt(row[j]) for m, j in zip(names, cols)]
        w.writerow([table.law[i], table.trajectory[i], table.scenario[i], table.trial[i]] + vals)
    return buf.getvalue()


def timing_csv(result: StudyResult) -> str:
    """Wall-clock figures (NOT reproducible, hence apart from the metric tables). ``rows`` are a
    unit's runs, ``simulated_rows`` the robots it simulated (the runs of a scenario that draws no
    random number are one); the per-robot-step figure counts simulated robots."""
    header = ['law', 'trajectory', 'scenarios', 'rows', 'simulated_rows', 'steps', 'law_seconds',
              'wall_seconds', 'law_us_per_robot_step', 'law_ms_per_control_step']
    body = []
    for t in result.timing:
        rs = t['simulated_rows'] * t['steps']
        body.append([t['law'], t['trajectory'], t['scenarios'], t['rows'], t['simulated_rows'],
                     t['steps'], f'{t["law_seconds"]:.6f}', f'{t["wall_seconds"]:.6f}',
                     f'{1e6 * t["law_seconds"] / rs:.3f}',
                     f'{1e3 * t["law_seconds"] / t["steps"]:.4f}'])
    return _csv(header, body)


def versions(config: StudyConfig) -> dict[str, Any]:
    import matplotlib
    import scipy

    import pkblc_ros
    return {'pkblc_ros': pkblc_ros.__version__, 'python': platform.python_version(),
            'numpy': np.__version__, 'scipy': scipy.__version__,
            'matplotlib': matplotlib.__version__, 'platform': platform.platform(),
            'seed': config.study.seed, 'trials': config.study.trials,
            'config': config.source, 'gains': config.gains_source,
            'argv': list(sys.argv)}


def write_report(result: StudyResult, out: str | Path) -> dict[str, Path]:
    """Write the whole results folder; returns the written files by name."""
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    files: dict[str, str] = {
        'runs.csv': runs_csv(result.table, run_metric_names(result.config)),
        'summary.md': '# Table 1\n\n' + table1_markdown(result),
        'summary.csv': table1_csv(result),
        'summary.json': summary_json(result),
        'metrics_by_law.csv': metrics_by_law_csv(result),
        'timing.csv': timing_csv(result),
        'config_used.yaml': result.config.to_yaml(),
        'versions.json': json.dumps(versions(result.config), indent=2) + '\n',
    }
    for by in ('trajectory', 'scenario'):
        md, text = breakdown_files(result, by)
        files[f'by_{by}.md'] = md
        files[f'by_{by}.csv'] = text
    md, text = comparison_files(result)
    files['comparisons.md'] = md
    files['comparisons.csv'] = text
    if result.config.report.table2:
        from pkblc_ros.study import table2
        files.update(table2.files(result))
    written = {}
    for name, text in files.items():
        path = folder / name
        path.write_text(text, encoding='utf-8')
        written[name] = path
    return written
