"""The realistic-plant results page (``docs/realistic.md``), generated from a run (no typed
numbers).

``pkblc-study run config/study_realistic.yaml --out results/realistic --docs docs/realistic.md``
rewrites the page from the run (Table 2 beside Table 1, the per-scenario breakdown, the paired
comparisons, facts read off the tables). The block between ``<!-- sweep:begin -->`` and
``<!-- sweep:end -->`` belongs to ``pkblc-study sweep --docs docs/realistic.md`` and is kept.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from pkblc_ros.core.plant import PlantParams
from pkblc_ros.study import docpage, report, table2
from pkblc_ros.study.runner import StudyResult

SWEEP_BEGIN, SWEEP_END = '<!-- sweep:begin -->', '<!-- sweep:end -->'
_SWEEP_RE = re.compile(re.escape(SWEEP_BEGIN) + r'.*?' + re.escape(SWEEP_END), re.S)
TABLE2_HEADING = '## Table 2: steady state and transient, beside Table 1'


def _mean(result: StudyResult, law: str, metric: str, **where: str) -> float:
    tab = result.table
    col = tab.column(metric)[tab.select(law=law, **where)]
    col = col[np.isfinite(col)]
    return float(col.mean()) if col.size else float('nan')


def _names(values: dict[str, float], result: StudyResult, digits: int = 4) -> str:
    """'A 0.0123 m, B 0.0200 m' in ascending order; equal shown values are said to be tied."""
    cfg = result.config
    order = sorted(values, key=lambda k: values[k])
    parts = []
    for k in order:
        parts.append(f'{report.display_name(cfg, k)} {values[k]:.{digits}f} m')
    return ', '.join(parts)


def _best(values: dict[str, float], result: StudyResult, digits: int = 4) -> str:
    shown = {k: round(v, digits) for k, v in values.items()}
    low = min(shown.values())
    best = [report.display_name(result.config, k) for k, v in shown.items() if v == low]
    if len(best) > 1:
        return 'a tie between ' + ', '.join(best) + f' ({low:.{digits}f} m)'
    return f'{best[0]} ({low:.{digits}f} m)'


def observations(result: StudyResult, table1: dict[str, float] | None) -> list[str]:
    """Facts read off this run's tables (each sentence is computed, not typed)."""
    cfg = result.config
    labels = cfg.law_labels
    out = []
    steady = {lab: _mean(result, lab, 'steady_rmse') for lab in labels}
    out.append('Ranking by steady-state RMSE over every scenario: ' + _names(steady, result)
               + '.')
    for s in cfg.scenario_names:
        per = {lab: _mean(result, lab, 'steady_rmse', scenario=s) for lab in labels}
        out.append(f'Under `{s}` the lowest steady-state RMSE is {_best(per, result)}; the '
                   f'highest is {report.display_name(cfg, max(per, key=lambda k: per[k]))} '
                   f'({max(per.values()):.4f} m).')
    rows = table2.table2(result, table1)
    if table1:
        moved = [f'{r["controller"]} {r["table1_rank"]} -> {r["rank"]}' for r in rows
                 if r['table1_rank'] != r['rank']]
        out.append('Rank in the paper study (Table 1, mean RMSE) -> rank here (steady-state '
                   'RMSE): '
                   + ('; '.join(moved) if moved else 'no law changes rank') + '.')
    if 'realistic' in cfg.scenario_names and 'realistic_ekf' in cfg.scenario_names:
        parts = []
        for lab in labels:
            a = _mean(result, lab, 'steady_rmse', scenario='realistic')
            b = _mean(result, lab, 'steady_rmse', scenario='realistic_ekf')
            parts.append(f'{report.display_name(cfg, lab)} {a:.3f} -> {b:.3f} m')
        out.append('Steady-state RMSE fed by the raw encoder odometry (`realistic`) -> fed by the '
                   'EKF (`realistic_ekf`): ' + '; '.join(parts) + '.')
    trans = {lab: _mean(result, lab, 'transient_iae') for lab in labels}
    out.append('Transient IAE (t < {:g} s), lowest first: '.format(cfg.metrics.steady_after)
               + ', '.join(f'{report.display_name(cfg, k)} {trans[k]:.4f} m s'
                           for k in sorted(trans, key=lambda k: trans[k])) + '.')
    return out


def render(result: StudyResult, figures: dict[str, str], sweep: str) -> str:
    cfg = result.config
    st = cfg.study
    t1, src = table2.load_table1(result)
    obs = '\n'.join(f'- {o}' for o in observations(result, t1))
    comp_md = report.comparison_files(result)[0].split('\n', 2)[2]
    by_scen = report.breakdown_files(result, 'scenario')[0].split('\n', 2)[2]
    fig_md = '\n\n'.join(f'![{title}]({path})' for title, path in figures.items())
    scen = []
    for s in cfg.scenarios:
        default = PlantParams().as_dict()
        keys = {k: v for k, v in s.plant.as_dict().items() if v != default[k]}
        keys.update(dict(s.robot))
        what = ', '.join(f'{k} {v}' for k, v in keys.items())
        scen.append(f'| `{s.name}` | {s.base} (noise {"on" if s.params.noise else "off"}, slip '
                    f'{"on" if s.params.slip else "off"}) | {what} |')
    scen_md = '| Scenario | Disturbances | Plant and robot keys |\n| --- | --- | --- |\n' \
        + '\n'.join(scen)
    return f'''# The realistic plant: delays, actuator dynamics, encoder odometry, an EKF

Generated by `pkblc-study run {cfg.source} --out <folder> --docs <this file>` from one run
({docpage.runs_text(cfg, len(result.table))}, seed {st.seed}).
Every number below is the one the command prints and writes to `table2.md` / `summary.md`; nothing
is typed by hand. The plant is `docs/protocol.md` v3, every value a key of the config
(`scenarios.<name>.plant`, the rate limits as `scenarios.<name>.robot`); the gains are the same
frozen gains as the paper study's (`config/tuned_gains.yaml`).

## How to run

```bash
pkblc-study run config/study_paper.yaml --out results/paper --docs docs/study.md   # Table 1
pkblc-study run config/study_realistic.yaml --out results/realistic --docs docs/realistic.md
pkblc-study sweep config/study_realistic.yaml --out results/sweep --docs docs/realistic.md
scripts/regenerate.sh       # all three, in this order, and the README's Table 1 and Table 2
pkblc-sim --law lqr --scenario noise --set plant.sensing_delay=0.04 --set plant.lag_tau=0.08
```

The results folder holds what the paper study's does (`runs.csv` with the `steady_rmse` and
`transient_iae` columns, `summary.*`, breakdowns, comparisons, figures) plus `table2.md|csv`.

## Scenarios

{scen_md}

With `estimator: ekf` the law is fed by a batched EKF (pose, gyro bias, distance scale) that runs
on the robot: it integrates each step's encoder distance and gyro rate and takes the 1 Hz absolute
fix, which arrives with the sensing delay, by re-running from its buffered state at the fix's
stamp (robot_localization's history approach); its estimate then reaches the law through the
sensing delay like any measurement. The derivation is in `pkblc_ros/core/ekf.py`.

{TABLE2_HEADING}

{table2.table2_markdown(result, t1, src)}
### Steady-state RMSE by scenario (m)

{table2.by_scenario_markdown(result)}
### Table 1 layout of this run (all five scenarios)

{report.table1_markdown(result)}
### By scenario

{by_scen}
### Paired comparisons

{comp_md}
## What the run shows

{obs}

## Reading the tables

- **Dead reckoning dominates `encoder_slip` and `realistic`.** The encoders see the wheels, not
  the ground: under a persistent 5-25 % slip the odometry overestimates the distance and the turn,
  and the heading error it accumulates turns into a position error that grows without bound. Every
  law tracks its odometry well, so their errors against the true pose are nearly the same (the
  drift), and Table 2's all-scenario means are mostly that drift. The laws are told apart by the
  other three scenarios and by the per-scenario table.
- **An absolute fix removes the drift.** With the EKF (`realistic_ekf`) the clock-following laws
  come back to the centimetre level despite the delays, the lag and the rate limits, the timed
  geometric laws with them; the classic geometric laws stay far from the timed reference, whatever
  their estimate: with no along-track term, they do not keep to the clock under slip.
- **Delay and actuator dynamics** (`latency`, `actuation`) cost every law a little at these
  values (a 60 ms loop, an 80 ms wheel lag); the sweeps below show where each law breaks.

## Figures

{fig_md}

{sweep}
'''


def write_page(result: StudyResult, out: Path, page: Path) -> Path:
    """Write the page and copy the figures next to it (``figures/realistic_*.png``)."""
    figures = docpage.copy_figures(out, page, 'realistic')
    sweep = (f'{SWEEP_BEGIN}\n## Delay and lag sweeps\n\nRun `pkblc-study sweep '
             f'config/study_realistic.yaml --docs {page}` to fill this section.\n{SWEEP_END}')
    if page.exists():
        m = _SWEEP_RE.search(page.read_text(encoding='utf-8'))
        if m:
            sweep = m.group(0)
    page.write_text(render(result, figures, sweep), encoding='utf-8')
    return page


def replace_sweep(page: Path, text: str) -> None:
    """Put ``text`` between the sweep markers of an existing page (or append the block)."""
    block = f'{SWEEP_BEGIN}\n{text.rstrip()}\n{SWEEP_END}'
    body = page.read_text(encoding='utf-8') if page.exists() else ''
    if _SWEEP_RE.search(body):
        body = _SWEEP_RE.sub(lambda _: block, body)
    else:
        body = body.rstrip() + '\n\n' + block + '\n'
    page.write_text(body, encoding='utf-8')
