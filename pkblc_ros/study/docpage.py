"""The study's results page (``docs/study.md``), generated from a run: no number is typed by hand.

``pkblc-study run config/study_paper.yaml --out results/paper --docs docs/study.md`` rewrites the
page from the run's tables; the figures are copied next to it (``docs/figures/study_*.png``). The
study's benchmark figures live in ``docs/benchmarks.md`` (``benchmarks/bench_study.py``).
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Any

import numpy as np


from pkblc_ros.study import report
from pkblc_ros.study.config import StudyConfig
from pkblc_ros.study.figures import FIGURES
from pkblc_ros.study.runner import StudyResult

BENCH = ('## Compute time\n\nThis run\'s own wall-clock figures are in its `timing.csv`; the '
         'study\'s compute time per law, wall time, memory and throughput beside their ceilings '
         'are in [benchmarks.md](benchmarks.md) (`python -m benchmarks.bench_study --docs '
         'docs/benchmarks.md`).\n')
GEOMETRIC = ('pure_pursuit', 'adaptive_pure_pursuit', 'stanley')
CLASSIC = tuple(g + '_classic' for g in GEOMETRIC)


def leaders(values: dict[str, float], text: dict[str, str], *, highest: bool) -> str:
    """The law(s) with the best value as shown (``text``): one name, or a tie named as a tie
    (never "best" for one of several equal values)."""
    best = (max if highest else min)(values.values())
    shown = {k: t for k, t in text.items()}
    best_text = next(shown[k] for k, v in values.items() if v == best)
    tied = [k for k in values if shown[k] == best_text]
    if len(tied) == 1:
        return f'{tied[0]} ({best_text})'
    return (f'{len(tied)} laws tied at {best_text}: ' + ', '.join(tied[:-1])
            + f' and {tied[-1]}')


def _ranked(values: dict[str, float], text: dict[str, str]) -> str:
    """Names in increasing order, equal shown values joined by '='."""
    groups: list[list[str]] = []
    for k in sorted(values, key=lambda k: values[k]):
        if groups and text[groups[-1][0]] == text[k]:
            groups[-1].append(k)
        else:
            groups.append([k])
    return ', '.join(' = '.join(g) + f' {text[g[0]]}' for g in groups)


def _rows_by_law(result: StudyResult) -> dict[str, dict[str, Any]]:
    return {r['law']: r for r in report.table1(result)}


def _mean(result: StudyResult, law: str, metric: str, **where: str) -> float:
    tab = result.table
    return float(tab.column(metric)[tab.select(law=law, **where)].mean())


def _observations(result: StudyResult) -> list[str]:
    """Facts read off this run's tables (each sentence is computed, not typed)."""
    cfg = result.config
    rows = _rows_by_law(result)
    name = {lab: report.display_name(cfg, lab) for lab in cfg.law_labels}
    st = cfg.study
    subset = {name[s.label] for s in cfg.laws if s.trial_count(st.trials) < st.trials}
    rmse = {name[k]: r['rmse_mean'] for k, r in rows.items() if name[k] not in subset}
    out = ['Ranking by mean RMSE (equal values to the digits shown joined by "="; a difference '
           'is only a finding where the paired comparison below distinguishes it): '
           + _ranked(rmse, {k: f'{v:.4f} m' for k, v in rmse.items()}) + '.']
    if subset:
        parts = [f'{name[k]} {r["rmse_mean"]:.4f} m over {r["runs"]} runs'
                 for k, r in rows.items() if name[k] in subset]
        out.append('Run on a subset of the trials (their means are over other runs, so they are '
                   'not ranked with the rest; their paired comparisons below use only the runs '
                   'they share): ' + ', '.join(parts) + '.')
    tol = {name[k]: r['in_tolerance_mean'] for k, r in rows.items()}
    acc = {name[k]: r['acceptance_pct'] for k, r in rows.items()}
    out.append('Highest in-tolerance mean: '
               + leaders(tol, {k: f'{v:.2f} %' for k, v in tol.items()}, highest=True)
               + '; highest acceptance rate (our rule): '
               + leaders(acc, {k: f'{v:.2f} %' for k, v in acc.items()}, highest=True) + '.')
    ref = cfg.report.reference_law
    comps = [c for c in report.comparisons(result) if c['group'] == 'all']
    if comps:
        parts = []
        for c in comps:
            parts.append(f'{name[c["law"]]} {c["rmse_diff_mean"]:+.4f} m '
                         f'[{c["ci_low"]:+.4f}, {c["ci_high"]:+.4f}] ({c["verdict"]})')
        out.append(f'Paired RMSE difference against {name[ref]} (law - {name[ref]}, '
                   f'{100 * cfg.report.confidence:g} % bootstrap CI): ' + '; '.join(parts) + '.')
    if ref in rows:
        per = []
        for s in cfg.scenario_names:
            per.append(f'{s} {_mean(result, ref, "rmse", scenario=s):.4f} m')
        out.append(f'{name[ref]} mean RMSE per scenario: ' + ', '.join(per) + '.')
    geo = [g for g in GEOMETRIC + CLASSIC if g in rows]
    if geo:
        parts = [f'{name[g]} timed RMSE {rows[g]["rmse_mean"]:.4f} m vs contour RMSE '
                 f'{_mean(result, g, "cross_track_rmse"):.4f} m' for g in geo]
        out.append('Geometric laws, timed error against distance to the path: '
                   + '; '.join(parts) + '.')
    tv = {lab: _mean(result, lab, 'omega_tv') for lab in cfg.law_labels}
    order = sorted(tv, key=lambda label: tv[label])
    out.append('Control smoothness (total variation of omega per second, mean over runs): '
               + ', '.join(f'{name[lab]} {tv[lab]:.3f} rad/s^2' for lab in order) + '.')
    sat = {lab: _mean(result, lab, 'saturated_pct') for lab in cfg.law_labels}
    worst = max(sat, key=lambda label: sat[label])
    out.append(f'Most saturated law: {name[worst]} ({sat[worst]:.2f} % of steps).')
    return out


def _geometric_note(result: StudyResult) -> str:
    rows = _rows_by_law(result)
    geo = [g for g in CLASSIC if g in rows]
    if not geo:
        return ''
    ours = [rows[g]['rmse_mean'] for g in geo]
    contour = [_mean(result, g, 'cross_track_rmse') for g in geo]
    paper = [report.PAPER_TABLE1[g][0] for g in geo]
    scen = {s: np.mean([_mean(result, g, 'rmse', scenario=s) for g in geo])
            for s in result.config.scenario_names}
    note = (f'Here the classic laws\' mean timed RMSE is {min(ours):.3f}-{max(ours):.3f} m '
            f'(paper: '
            f'{min(paper):.3f}-{max(paper):.3f} m) while their contour RMSE is '
            f'{min(contour):.3f}-{max(contour):.3f} m; their timed RMSE per scenario (mean of the '
            'three): ' + ', '.join(f'{k} {v:.3f} m' for k, v in scen.items()) + ', hence '
            'the large std.')
    timed = [g for g in GEOMETRIC if g in rows]
    if timed:
        t_rmse = [rows[g]['rmse_mean'] for g in timed]
        note += (' The same laws with a speed loop on the along-track lag (the timed rows, '
                 f'Pure Pursuit, Adaptive Pure Pursuit and Stanley) reach {min(t_rmse):.3f}-'
                 f'{max(t_rmse):.3f} m: the paper\'s gap between the geometric laws and the '
                 'model-based ones is mostly the missing clock, not the steering law.')
    return note


def _mpc_note(result: StudyResult) -> str:
    rows = _rows_by_law(result)
    if 'mpc_grid' not in rows:
        return ''
    r = rows['mpc_grid']
    tv = {lab: _mean(result, lab, 'omega_tv') for lab in result.config.law_labels}
    tv_rank = sorted(tv, key=lambda k: -tv[k]).index('mpc_grid') + 1
    return (f'Because it follows the clock, its mean RMSE here is {r["rmse_mean"]:.4f} m against '
            f'the paper\'s {report.PAPER_TABLE1["mpc_grid"][0]:.4f} m. The paper does not give '
            'its MPC\'s cost or horizon, so we cannot tell why it scored like the geometric laws; '
            'one explanation consistent with that is a cost on the path rather than on the '
            f'clock. Its command is quantised to the '
            f'grid (omega total variation: rank {tv_rank} of {len(tv)}, highest first) and its '
            'cost grows with n_v x n_omega x horizon (figures in benchmarks.md).')


def _slip_note(result: StudyResult) -> str:
    cfg = result.config
    if 'noise_slip' not in cfg.scenario_names:
        return ''
    per = {report.display_name(cfg, lab): _mean(result, lab, 'rmse', scenario='noise_slip')
           for lab in cfg.law_labels}
    text = {k: f'{v:.4f} m' for k, v in per.items()}
    return (f'Mean RMSE under noise_slip: {_ranked(per, text)}; the lowest there: '
            f'{leaders(per, text, highest=False)} (see the paired comparisons for which '
            'differences are distinguishable).')


def run_count(cfg: StudyConfig, trials: int | None = None) -> int:
    """The runs of ``cfg`` with ``trials`` trials (default: the config's), each law on its own
    trial count (a law's ``trials`` caps it)."""
    n = cfg.study.trials if trials is None else trials
    return sum(law.trial_count(n) for law in cfg.laws) * len(cfg.trajectories) \
        * len(cfg.scenarios)


def runs_text(cfg: StudyConfig, n_runs: int) -> str:
    """``'1470 runs: 14 laws x 5 trajectories x 3 scenarios x 8 trials (mppi, nmpc: 1 trial)'``:
    the laws whose trials are capped, grouped by their count."""
    st = cfg.study
    capped: dict[int, list[str]] = {}
    for law in cfg.laws:
        if law.trial_count(st.trials) != st.trials:
            capped.setdefault(law.trial_count(st.trials), []).append(law.label)
    note = '; '.join(f'{", ".join(labels)}: {k} trial{"s" if k > 1 else ""}'
                     for k, labels in sorted(capped.items()))
    text = (f'{n_runs} runs: {len(cfg.laws)} laws x {len(cfg.trajectories)} trajectories x '
            f'{len(cfg.scenarios)} scenarios x {st.trials} trials')
    return text + (f' ({note})' if note else '')


def _breakdown_md(result: StudyResult, by: str) -> str:
    md, _ = report.breakdown_files(result, by)
    return md.split('\n', 2)[2]   # drop the file's own title


def render(result: StudyResult, figures: dict[str, str], bench: str) -> str:
    cfg = result.config
    st = cfg.study
    n_runs = len(result.table)
    many = f'{run_count(cfg, 100):,}'.replace(',', ' ')
    obs = '\n'.join(f'- {o}' for o in _observations(result))
    comp_md = report.comparison_files(result)[0].split('\n', 2)[2]
    geo, mpc, slip = _geometric_note(result), _mpc_note(result), _slip_note(result)
    steady = ''
    if cfg.report.table2:
        from pkblc_ros.study import table2
        steady = ('## Steady state and transient (protocol v3)\n\nThe paper\'s metrics mix the '
                  'initial transient with the tracking that follows; split at '
                  f'{cfg.metrics.steady_after:g} s:\n\n' + table2.table2_markdown(result) + '\n')
    fig_md = '\n\n'.join(f'![{title}]({path})' for title, path in figures.items())
    return f'''# Monte Carlo study: the paper's Table 1, reproduced

Generated by `pkblc-study run {cfg.source} --out <folder> --docs <this file>` from one run
({runs_text(cfg, n_runs)}, seed {st.seed}).
Every number below is the one the command prints and writes to `summary.md` / `summary.json`;
nothing is typed by hand.
The protocol (robot, noise, slip, initial offset, metrics) is [protocol.md](protocol.md) v2, every
value a key of `config/study_paper.yaml`; the gains are the frozen output of `pkblc-study tune`
(`config/tuned_gains.yaml`, log in `docs/tuning_log.md`).

## How to run

```bash
pkblc-study run config/study_paper.yaml --out results/paper            # prints Table 1
pkblc-study run config/study_paper.yaml --trials 100 --workers 2        # {many} runs
pkblc-study run config/study_paper.yaml --laws pkblc,lqr --scheduler tcp://host:8786   # Dask
pkblc-study tune config/tuning.yaml                                     # re-derive the gains
```

The results folder holds `runs.csv` (per-run metrics, canonical order), `summary.md|csv|json`
(Table 1 beside the paper's), `by_trajectory.*`, `by_scenario.*`, `metrics_by_law.csv`,
`comparisons.*` (paired bootstrap against {cfg.report.reference_law}), `fig1..3*.png`, `study.rrd`
(Rerun), `config_used.yaml` (the resolved config; it reruns the study), `versions.json` and
`timing.csv` (wall-clock figures, the only file that changes between two runs). Two runs of the
same config give byte-identical metric tables, whatever `--workers`, `--scheduler` or
`study.batch_rows` (each trial draws from its own stream keyed by (seed, trajectory, trial); the
tests check 1 vs 2 workers, sub-batches and a Dask `LocalCluster` bit for bit). Across different
machines, expect the last bit only with the same numpy/scipy build and CPU instruction set (the
vectorised transcendental functions may round differently elsewhere).

For a Dask cluster, install pkblc_ros on every worker and start them with
`OPENBLAS_NUM_THREADS=1` (the local pool does this itself: the laws solve thousands of 3 x 3
problems, where a multi-threaded BLAS is about 4x slower). Trials scale to thousands: each
(law, trajectory) is split into sub-batches of at most `study.batch_rows` robots.

## Table 1: this study beside the paper

{report.table1_markdown(result)}
### By scenario

{_breakdown_md(result, 'scenario')}
### By trajectory

{_breakdown_md(result, 'trajectory')}
### Paired comparisons

{comp_md}
{steady}## What the run shows

{obs}

## Why our numbers differ from the paper's

- **The paper gives no robot, noise, slip, gain or acceptance values.** We fixed them in the
  protocol (sigma 0.02 m / 0.02 rad, slip U(0.05, 0.25) per trial plus N(0, 0.05^2) jitter, wheel
  limit 25 rad/s, initial offset (-0.10 m, +0.15 m, +0.15 rad)), so absolute values cannot match;
  the ordering and the ratios are what can be compared.
- **Every law is tuned by the same procedure** (protocol v3: minimum RMSE on circle and
  figure-eight under ideal, noise and noise_slip, energy budget 1.5 x the reference's own E_u on
  each run, i.e. of the command that executes the reference there, E_ref / (1 - s)^2 under slip;
  CMA-ES in log-gain space from the documented starting point with a fixed budget per law;
  `docs/tuning_log.md`; MPPI and NMPC keep documented hand-set gains,
  their cost per run is out of the budget, and the classic geometric laws keep the v2 tuning's
  gains, so that their rows are the v2 study's). The paper does not say how its baseline gains
  were chosen; with one procedure for all, the model-based laws end up within millimetres of each
  other.
- **The initial offset is part of every run.** The first second or two of each run is spent
  outside the band, so the in-tolerance share is bounded below 100 % even in `ideal`, and the
  acceptance rule (>= {100 * cfg.metrics.accept_fraction:g} % of samples within
  {cfg.metrics.tolerance:g} m; ours, the paper defines none) is sensitive to how fast a law
  converges.
- **Wheel slip is a persistent velocity loss.** Under `noise_slip` a law with error feedback but no
  integral action keeps a steady lag that grows with the loss, a law with integral action removes
  most of it, and the laws that ignore the along-track error (the geometric ones) fall ever
  further behind; this scenario dominates the RMSE spread. {slip}
- **The paper's geometric laws do not follow the clock.** The classic Pure Pursuit, Adaptive
  Pure Pursuit and Stanley (the `*_classic` rows, beside which the paper's numbers stand) steer to
  the path and command the reference speed at the closest point. Their distance to the path
  (contour RMSE) stays small, but the error to the TIMED reference, which is what the paper's RMSE
  measures, grows whenever they fall behind (wheel slip, the initial offset) and is never
  recovered. {geo}
- **The simplified MPC** is a grid search over constant (v, omega) candidates around the
  feedforward, with a short horizon, on the TIMED reference (the paper's 'simplified' baseline,
  named as such). {mpc}

## Figures

{fig_md}

{bench}'''


def copy_figures(out: Path, page: Path, prefix: str) -> dict[str, str]:
    """Copy a run's Figures 1-3 from ``out`` to ``figures/<prefix>_*.png`` beside ``page``;
    return {title: path relative to the page} of those that exist."""
    page.parent.mkdir(parents=True, exist_ok=True)
    fig_dir = page.parent / 'figures'
    figures: dict[str, str] = {}
    titles = ('Figure 1: representative trajectories', 'Figure 2: position error',
              'Figure 3: mean RMSE')
    for title, name in zip(titles, FIGURES):
        src = out / name
        if src.exists():
            fig_dir.mkdir(parents=True, exist_ok=True)
            dst = fig_dir / f'{prefix}_{name}'
            shutil.copyfile(src, dst)
            figures[title] = os.path.relpath(dst, page.parent)
    return figures


def write_page(result: StudyResult, out: Path, page: Path) -> Path:
    """Write the results page and copy the figures next to it (``figures/study_*.png``)."""
    figures = copy_figures(out, page, 'study')
    page.write_text(render(result, figures, BENCH), encoding='utf-8')
    return page
