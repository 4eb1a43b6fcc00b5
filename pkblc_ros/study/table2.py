"""Table 2: the steady state and the transient apart (protocol v3), beside the paper study's
Table 1.

A study with ``report.table2: true`` (``config/study_realistic.yaml``) reports per law, over all
its runs: the steady-state RMSE (samples at t >= ``metrics.steady_after``), the transient IAE
(t < it), the settling time into the band (mean over the runs that settle, and the share that
do), the in-tolerance mean and the acceptance rate (our rule), next to that law's Table-1 RMSE and
rank in the paper study. Table 1 is read from the paper study's generated page
(``report.table1_from``; ``docs/study.md`` in the realistic config), so the two tables are of the
same tuned gains and nothing is typed by hand. A per-scenario breakdown gives the steady-state
RMSE of each law under each scenario.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from pkblc_ros.errors import ConfigError
from pkblc_ros.study import report
from pkblc_ros.study.runner import StudyResult

TABLE1_HEADING = '## Table 1: this study beside the paper'
"""The heading of the paper study's page above its Table 1 (``pkblc_ros.study.docpage``)."""

TABLE2_HEADER = ('Controller', 'Steady RMSE (m)', 'Transient IAE (m s)', 'Settling time (s)',
                 'Settled (%)', 'In tol. mean (%)', 'Acceptance rate (%)', 'RMSE mean (m)',
                 'Rank (steady RMSE)', 'Table 1 RMSE (m)', 'Table 1 rank')


def read_table1(path: Path) -> dict[str, float]:
    """Controller display name -> mean RMSE of the paper study, from its generated page."""
    try:
        text = path.read_text(encoding='utf-8')
    except OSError as err:
        raise ConfigError(f'report.table1_from: cannot read {path}: '
                          f'{err.strerror or err}') from err
    lines = text.splitlines()
    if TABLE1_HEADING not in lines:
        raise ConfigError(f'report.table1_from: {path} has no {TABLE1_HEADING!r} table')
    out: dict[str, float] = {}
    rows = 0
    for line in lines[lines.index(TABLE1_HEADING) + 1:]:
        if line.startswith('|'):
            rows += 1
            cells = [c.strip() for c in line.strip('|').split('|')]
            if rows > 2:                          # skip the header and the rule
                out[cells[0]] = float(cells[1])
        elif rows:
            break
    return out


def _ranks(values: dict[str, float], digits: int = 4) -> dict[str, str]:
    """Competition ranks of the values as shown (equal shown values share a rank, marked '=')."""
    shown = {k: round(v, digits) if math.isfinite(v) else math.inf for k, v in values.items()}
    out = {}
    for k, v in shown.items():
        better = sum(1 for w in shown.values() if w < v)
        ties = sum(1 for w in shown.values() if w == v)
        out[k] = f'{better + 1}{"=" if ties > 1 else ""}'
    return out


def table2(result: StudyResult, table1: dict[str, float] | None = None) -> list[dict[str, Any]]:
    """Per law (config order): the Table-2 figures over all its runs, and its Table-1 RMSE."""
    cfg, tab = result.config, result.table
    rows: list[dict[str, Any]] = []
    for spec in cfg.laws:
        mask = tab.select(law=spec.label)
        settle = tab.column('settling_time')[mask]
        fin = settle[np.isfinite(settle)]
        steady = tab.column('steady_rmse')[mask]
        name = report.display_name(cfg, spec.label)
        rows.append({
            'law': spec.label, 'controller': name, 'runs': int(mask.sum()),
            'steady_rmse_mean': float(np.nanmean(steady)) if np.isfinite(steady).any()
            else float('nan'),
            'transient_iae_mean': float(tab.column('transient_iae')[mask].mean()),
            'settling_time_mean': float(fin.mean()) if fin.size else float('nan'),
            'settled_pct': float(100.0 * np.isfinite(settle).mean()) if settle.size
            else float('nan'),
            'in_tolerance_mean': float(tab.column('in_tolerance_pct')[mask].mean()),
            'acceptance_pct': float(100.0 * tab.column('accepted')[mask].mean()),
            'rmse_mean': float(tab.column('rmse')[mask].mean()),
            'table1_rmse': (table1 or {}).get(name, float('nan')),
        })
    steady_rank = _ranks({str(r['law']): float(r['steady_rmse_mean']) for r in rows})
    t1 = {str(r['law']): float(r['table1_rmse']) for r in rows
          if math.isfinite(float(r['table1_rmse']))}
    t1_rank = _ranks(t1)
    for r in rows:
        r['rank'] = steady_rank[str(r['law'])]
        r['table1_rank'] = t1_rank.get(str(r['law']), '-')
    return rows


def _f(value: float, digits: int) -> str:
    return 'nan' if not math.isfinite(value) else f'{value:.{digits}f}'


def table2_markdown(result: StudyResult, table1: dict[str, float] | None = None,
                    source: str = '') -> str:
    """Table 2 as Markdown, with its note."""
    rows = table2(result, table1)
    body = [[r['controller'], _f(r['steady_rmse_mean'], 4), _f(r['transient_iae_mean'], 4),
             _f(r['settling_time_mean'], 2), _f(r['settled_pct'], 1),
             _f(r['in_tolerance_mean'], 2), _f(r['acceptance_pct'], 2), _f(r['rmse_mean'], 4),
             r['rank'], _f(r['table1_rmse'], 4) if math.isfinite(r['table1_rmse']) else '-',
             r['table1_rank']] for r in rows]
    cfg = result.config
    split = cfg.metrics.steady_after
    t1 = (f'Table 1 columns: the paper study\'s mean RMSE and rank ({source}).' if table1
          else 'Table 1 columns: not available (no report.table1_from).')
    note = (f'Over {len(cfg.trajectories)} trajectories x {len(cfg.scenarios)} scenarios '
            f'({", ".join(cfg.scenario_names)}) x {cfg.study.trials} trials per law (seed '
            f'{cfg.study.seed}). Steady RMSE: over t >= {split:g} s; transient IAE: over '
            f't < {split:g} s; settling time: last entry into the {cfg.metrics.tolerance:g} m '
            f'band, mean over the runs that settle (Settled: their share). Ranks are by the value '
            f'shown; equal values share a rank (=). {t1} ' + report.acceptance_note(cfg))
    return report._md_table(TABLE2_HEADER, body) + '\n' + note + '\n'


def by_scenario(result: StudyResult) -> list[dict[str, Any]]:
    """Steady-state RMSE and transient IAE per (law, scenario)."""
    cfg, tab = result.config, result.table
    out = []
    for spec in cfg.laws:
        for s in cfg.scenario_names:
            mask = tab.select(law=spec.label, scenario=s)
            steady = tab.column('steady_rmse')[mask]
            out.append({'law': spec.label, 'scenario': s,
                        'steady_rmse_mean': float(np.nanmean(steady))
                        if np.isfinite(steady).any() else float('nan'),
                        'transient_iae_mean': float(tab.column('transient_iae')[mask].mean()),
                        'rmse_mean': float(tab.column('rmse')[mask].mean())})
    return out


def by_scenario_markdown(result: StudyResult) -> str:
    """Steady-state RMSE (m), law x scenario."""
    cfg = result.config
    cells = {(r['law'], r['scenario']): r for r in by_scenario(result)}
    header = ['Controller'] + list(cfg.scenario_names)
    body = [[report.display_name(cfg, spec.label)]
            + [_f(cells[(spec.label, s)]['steady_rmse_mean'], 4) for s in cfg.scenario_names]
            for spec in cfg.laws]
    return report._md_table(header, body)


def table2_csv(result: StudyResult, table1: dict[str, float] | None = None) -> str:
    keys = ['law', 'controller', 'runs', 'steady_rmse_mean', 'transient_iae_mean',
            'settling_time_mean', 'settled_pct', 'in_tolerance_mean', 'acceptance_pct',
            'rmse_mean', 'rank', 'table1_rmse', 'table1_rank']
    body = [[report.fmt(r[k]) if isinstance(r[k], float) else r[k] for k in keys]
            for r in table2(result, table1)]
    return report._csv(keys, body)


def load_table1(result: StudyResult) -> tuple[dict[str, float] | None, str]:
    """The paper study's Table 1 named by ``report.table1_from`` (relative to the config file)."""
    src = result.config.report.table1_from
    if not src:
        return None, ''
    base = Path(result.config.source).parent if result.config.source else Path('.')
    path = Path(src) if Path(src).is_absolute() else base / src
    return read_table1(path), src


def files(result: StudyResult) -> dict[str, str]:
    """The Table-2 files of a results folder."""
    t1, src = load_table1(result)
    return {'table2.md': '# Table 2\n\n' + table2_markdown(result, t1, src)
            + '\n## Steady-state RMSE by scenario (m)\n\n' + by_scenario_markdown(result),
            'table2.csv': table2_csv(result, t1)}
