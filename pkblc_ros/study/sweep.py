"""Delay and lag sweeps (protocol v3 'Sweeps'): RMSE against loop delay and wheel lag, per law.

``pkblc-study sweep config/study_realistic.yaml --out results/sweep --docs docs/realistic.md``
runs, for every law of the config with its frozen gains, the scenario ``noise`` (pose
measurement with white noise, no slip, so the delay's effect stands alone) with

* a loop delay d = d_s + d_a from 0 to 300 ms (the protocol's range), and on to 1 s so that the
  delay margins beyond 300 ms are found too, split as the ``latency`` scenario splits its 60 ms
  (d_a = round(d / 3) steps of actuation delay, the rest sensing delay), with and without the
  delay predictor (``plant.predictor: model``);
* a first-order wheel lag ``plant.lag_tau`` from 0 to 0.5 s.

Each setting is a scenario of an ordinary study run (the same runner, batches and seeds: common
random numbers across laws and settings), over the sweep's trajectories and trials. Outputs:
``sweep.csv`` (mean RMSE and steady-state RMSE per law and setting), ``timing.csv`` (the
wall-clock figures of its work units, as a study writes them), Figure 4 (RMSE against delay,
log scale, one line per law; dashed: with the predictor), Figure 5 (RMSE against lag), and the
delay margins: the smallest swept delay at which a law's mean RMSE exceeds 0.25 m or a run
diverges (a non-finite metric or a final error above 1 m).
"""
from __future__ import annotations

import dataclasses
import math
import shutil
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pkblc_ros.core.disturbances import make_scenario
from pkblc_ros.core.plant import PlantParams
from pkblc_ros.errors import ConfigError
from pkblc_ros.study import report
from pkblc_ros.study.config import ScenarioSpec, StudyConfig
from pkblc_ros.study.runner import run_study, StudyResult

DELAYS_MS = (0, 20, 40, 60, 80, 100, 140, 180, 220, 260, 300, 400, 500, 700, 1000)
LAGS_S = (0.0, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5)
TRAJECTORIES = ('circle', 'figure_eight')
MARGIN_RMSE = 0.25
DIVERGED_FINAL = 1.0
FIGURES = ('fig4_delay.png', 'fig5_lag.png')


@dataclasses.dataclass(frozen=True)
class Setting:
    """One swept point: its scenario name, kind ('delay' or 'lag'), value, predictor."""

    name: str
    kind: str
    value: float
    predictor: bool
    plant: PlantParams


def settings(dt: float, delays_ms: Sequence[float] = DELAYS_MS,
             lags: Sequence[float] = LAGS_S) -> list[Setting]:
    out = []
    for ms in delays_ms:
        d = int(round(ms / 1000.0 / dt))
        d_a = int(round(d / 3))
        for pred in (False, True):
            if pred and d == 0:
                continue
            plant = PlantParams(sensing_delay=(d - d_a) * dt, actuation_delay=d_a * dt,
                                predictor='model' if pred else 'none')
            out.append(Setting(f'delay_{ms:g}ms' + ('_predictor' if pred else ''), 'delay',
                               float(ms), pred, plant))
    for tau in lags:
        if tau == 0.0:
            continue                       # the lag's 0 is the delay's 0
        out.append(Setting(f'lag_{tau:g}s', 'lag', float(tau), False, PlantParams(lag_tau=tau)))
    return out


def sweep_config(config: StudyConfig, points: Sequence[Setting], *,
                 trajectories: Sequence[str] = TRAJECTORIES, trials: int = 4) -> StudyConfig:
    """The study config whose scenarios are the sweep's settings (base: noise)."""
    missing = [t for t in trajectories if t not in config.trajectory_names]
    if missing:
        raise ConfigError(f'sweep trajectories {", ".join(missing)} are not in the config '
                          f'({", ".join(config.trajectory_names)})')
    scen = tuple(ScenarioSpec(name=p.name, base='noise', params=make_scenario('noise'),
                              plant=p.plant) for p in points)
    trajs = tuple(t for t in config.trajectories if t.name in trajectories)
    study = config.study.replace(trials=trials, keep_trial=0)
    report_ = config.report.replace(figures=False, rerun=False,
                                    figure_trajectory=trajs[0].name,
                                    figure_scenario=scen[0].name)
    return dataclasses.replace(config, study=study, scenarios=scen, trajectories=trajs,
                               report=report_)


def summarize(result: StudyResult, points: Sequence[Setting]) -> list[dict[str, Any]]:
    """Per (law, setting): mean RMSE, mean steady-state RMSE, share of diverged runs."""
    tab = result.table
    rows = []
    zero = points[0].name
    for spec in result.config.laws:
        for p in [points[0]] + [q for q in points if q.name != zero]:
            mask = tab.select(law=spec.label, scenario=p.name)
            rmse = tab.column('rmse')[mask]
            steady = tab.column('steady_rmse')[mask]
            final = tab.column('final_error')[mask]
            bad = ~np.isfinite(rmse) | ~np.isfinite(final) | (final > DIVERGED_FINAL)
            rows.append({'law': spec.label, 'setting': p.name, 'kind': p.kind,
                         'value': p.value, 'predictor': p.predictor,
                         'rmse_mean': float(np.mean(rmse)),
                         'steady_rmse_mean': (float(np.nanmean(steady))
                                              if np.isfinite(steady).any() else float('nan')),
                         'diverged_pct': float(100.0 * bad.mean())})
    return rows


def _curve(rows: Sequence[dict[str, Any]], law: str, kind: str,
           predictor: bool) -> list[dict[str, Any]]:
    """Points of one line: the zero setting, then the swept ones in order."""
    pts = [r for r in rows if r['law'] == law and (
        r['value'] == 0.0 or (r['kind'] == kind and r['predictor'] == predictor))]
    return sorted(pts, key=lambda r: r['value'])


def margins(rows: Sequence[dict[str, Any]], laws: Sequence[str],
            predictor: bool = False) -> dict[str, float]:
    """Smallest swept delay (ms) with mean RMSE > 0.25 m or a diverged run; inf if none."""
    out = {}
    for law in laws:
        hit = [r['value'] for r in _curve(rows, law, 'delay', predictor)
               if r['rmse_mean'] > MARGIN_RMSE or r['diverged_pct'] > 0.0]
        out[law] = min(hit) if hit else math.inf
    return out


def sweep_csv(rows: Sequence[dict[str, Any]]) -> str:
    keys = ['law', 'setting', 'kind', 'value', 'predictor', 'rmse_mean', 'steady_rmse_mean',
            'diverged_pct']
    body = [[report.fmt(r[k]) if isinstance(r[k], float) else r[k] for k in keys] for r in rows]
    return report._csv(keys, body)


def write_figures(result: StudyResult, rows: Sequence[dict[str, Any]], out: Path) -> None:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    cfg = result.config
    colors = plt.rcParams['axes.prop_cycle'].by_key()['color']
    for name, kind, xlabel in ((FIGURES[0], 'delay', 'loop delay d_s + d_a (ms)'),
                               (FIGURES[1], 'lag', 'wheel lag tau (s)')):
        fig, ax = plt.subplots(figsize=(7.5, 4.6))
        for i, spec in enumerate(cfg.laws):
            c = colors[i % len(colors)]
            pts = _curve(rows, spec.label, kind, False)
            ax.plot([p['value'] for p in pts], [p['rmse_mean'] for p in pts], '-o', ms=3,
                    color=c, label=report.display_name(cfg, spec.label))
            if kind == 'delay':
                pts = _curve(rows, spec.label, kind, True)
                ax.plot([p['value'] for p in pts], [p['rmse_mean'] for p in pts], '--', lw=1.0,
                        color=c)
        ax.axhline(MARGIN_RMSE, color='0.4', lw=0.8, ls=':')
        ax.set_yscale('log')
        ax.set_xlabel(xlabel)
        ax.set_ylabel('mean RMSE (m), log scale')
        extra = '; dashed: with the delay predictor' if kind == 'delay' else ''
        ax.set_title(f'Figure {4 if kind == "delay" else 5}. RMSE against {kind} '
                     f'({", ".join(cfg.trajectory_names)}, noise, {cfg.study.trials} trials)'
                     f'{extra}', fontsize=9)
        ax.grid(alpha=0.3, which='both')
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        fig.savefig(out / name, dpi=110, metadata={'Software': None})
        plt.close(fig)


def _ms(value: float) -> str:
    return f'> {max(DELAYS_MS):g} ms' if math.isinf(value) else f'{value:g} ms'


def margins_markdown(result: StudyResult, rows: Sequence[dict[str, Any]]) -> str:
    """Per law: RMSE over the whole run at 0, 100 and 300 ms (with and without the predictor),
    the steady-state RMSE (t >= 10 s, protocol v3 'Summaries') at 0 and 300 ms, the margins."""
    cfg = result.config
    laws = cfg.law_labels
    plain, pred = margins(rows, laws, False), margins(rows, laws, True)
    body = []
    for lab in laws:
        at0 = _curve(rows, lab, 'delay', False)[0]
        at = {r['value']: r for r in _curve(rows, lab, 'delay', False)}
        atp = {r['value']: r for r in _curve(rows, lab, 'delay', True)}
        k_eff = (math.pi / 2) / (plain[lab] / 1000.0) if math.isfinite(plain[lab]) else 0.0
        body.append([report.display_name(cfg, lab), f'{at0["rmse_mean"]:.4f}',
                     f'{at[100.0]["rmse_mean"]:.4f}', f'{atp[100.0]["rmse_mean"]:.4f}',
                     f'{at[300.0]["rmse_mean"]:.4f}', f'{atp[300.0]["rmse_mean"]:.4f}',
                     f'{at0["steady_rmse_mean"]:.4f}', f'{at[300.0]["steady_rmse_mean"]:.4f}',
                     f'{atp[300.0]["steady_rmse_mean"]:.4f}',
                     _ms(plain[lab]), _ms(pred[lab]),
                     f'{k_eff:.1f}' if k_eff else '-'])
    return report._md_table(
        ['Controller', 'RMSE at 0 ms', 'at 100 ms', 'at 100 ms, predictor', 'at 300 ms',
         'at 300 ms, predictor', 'steady RMSE at 0 ms', 'steady at 300 ms',
         'steady at 300 ms, predictor', 'Delay margin', 'Delay margin, predictor',
         'pi / (2 margin) (1/s)'], body)


def lag_markdown(result: StudyResult, rows: Sequence[dict[str, Any]]) -> str:
    cfg = result.config
    lags = sorted({r['value'] for r in rows if r['kind'] == 'lag'})
    body = []
    for lab in cfg.law_labels:
        pts = {r['value']: r['rmse_mean'] for r in _curve(rows, lab, 'lag', False)}
        body.append([report.display_name(cfg, lab)] + [f'{pts[v]:.4f}' for v in [0.0] + lags])
    return report._md_table(['Controller'] + [f'tau {v:g} s' for v in [0.0] + lags], body)


def discussion(result: StudyResult, rows: Sequence[dict[str, Any]]) -> list[str]:
    """Facts read off the sweep (computed sentences)."""
    cfg = result.config
    laws = cfg.law_labels
    name = {lab: report.display_name(cfg, lab) for lab in laws}
    plain, pred = margins(rows, laws, False), margins(rows, laws, True)
    at = {lab: {r['value']: r['rmse_mean'] for r in _curve(rows, lab, 'delay', False)}
          for lab in laws}
    out = []
    order = sorted(laws, key=lambda k: (plain[k], -at[k][300.0]))
    out.append('Delay margin, smallest first: ' + ', '.join(
        f'{name[k]} {_ms(plain[k])}' for k in order) + '.')
    growth = {k: at[k][100.0] / at[k][0.0] for k in laws}
    g_order = sorted(laws, key=lambda k: -growth[k])
    out.append('RMSE at 100 ms over RMSE at 0 ms, largest loss first: ' + ', '.join(
        f'{name[k]} x{growth[k]:.2f}' for k in g_order) + '.')
    rank0 = sorted(laws, key=lambda k: at[k][0.0])
    rank100 = sorted(laws, key=lambda k: at[k][100.0])
    rank300 = sorted(laws, key=lambda k: at[k][300.0])
    out.append('Ranking by RMSE at 0 ms: ' + ', '.join(name[k] for k in rank0) + '; at 100 ms: '
               + ', '.join(name[k] for k in rank100) + '; at 300 ms: '
               + ', '.join(name[k] for k in rank300) + '.')
    gains = []
    for k in laws:
        p = {r['value']: r['rmse_mean'] for r in _curve(rows, k, 'delay', True)}
        gains.append(f'{name[k]} {at[k][300.0]:.3f} -> {p[300.0]:.3f} m')
    out.append('At 300 ms, RMSE without -> with the delay predictor: ' + '; '.join(gains) + '.')
    better = [name[k] for k in laws if pred[k] > plain[k]]
    if better:
        out.append('The predictor moves the delay margin past the sweep\'s range or further out '
                   'for: ' + ', '.join(better) + '.')
    worse = [name[k] for k in laws if pred[k] < plain[k]]
    if worse:
        out.append('The predictor brings the delay margin in for: ' + ', '.join(worse) + '.')
    ref = cfg.report.reference_law
    if ref in laws:
        shown = [d for d in dict.fromkeys((0.0, 100.0, 300.0, max(at[ref]))) if d in at[ref]]
        out.append(f'{name[ref]} ranks ' + ', '.join(
            f'{sorted(laws, key=lambda k: at[k][d]).index(ref) + 1} of {len(laws)} at {d:g} ms'
            for d in shown) + ' (by mean RMSE).')
    tau = {d: kendall_tau([at[k][0.0] for k in laws], [at[k][d] for k in laws])
           for d in sorted(at[laws[0]]) if d > 0.0} if len(laws) > 1 else {}
    if tau:
        out.append('Rank agreement with the 0 ms ranking (Kendall tau, 1 = the same order): '
                   + ', '.join(f'{tau[d]:.2f} at {d:g} ms' for d in sorted(tau)
                               if d in (100.0, 300.0, max(tau))) + '.')
    return out


def kendall_tau(a: Sequence[float], b: Sequence[float]) -> float:
    """Kendall's tau-a of two equally long sequences (ties count as neither concordant nor
    discordant)."""
    n = len(a)
    s = 0
    for i in range(n):
        for j in range(i + 1, n):
            s += int(np.sign(a[i] - a[j]) * np.sign(b[i] - b[j]))
    return 2.0 * s / (n * (n - 1)) if n > 1 else 1.0


def page_section(result: StudyResult, rows: Sequence[dict[str, Any]], figures: dict[str, str],
                 command: str) -> str:
    fig_md = '\n\n'.join(f'![{t}]({p})' for t, p in figures.items())
    facts = '\n'.join(f'- {s}' for s in discussion(result, rows))
    cfg = result.config
    top = max(r['value'] for r in rows if r['kind'] == 'delay')
    rate = math.pi / 2 / (top / 1000.0) if top > 0 else math.inf
    return f'''## Delay and lag sweeps

Generated by `{command}`: every law with its frozen gains under `noise` (white pose noise, no
slip), on {", ".join(cfg.trajectory_names)}, {cfg.study.trials} trials per point (seed
{cfg.study.seed}, the same noise for every law and setting). The loop delay d = d_s + d_a runs
from 0 to {top:g} ms (the protocol's range is 0 to 300 ms; the longer delays find the margins
beyond it), split as in `latency` (a third actuation delay, rounded to steps, the rest sensing
delay); with the predictor the law acts on the measured pose integrated over the loop delay with
the command history (`plant.predictor: model`). Delay margin: the smallest swept delay at which
the mean RMSE exceeds {MARGIN_RMSE:g} m or a run diverges (final error above {DIVERGED_FINAL:g} m).

{margins_markdown(result, rows)}
The last column reads the margin as a loop rate: a first-order loop e' = -k e(t - tau) is
stable for k tau < pi / 2, so pi / (2 margin) is the rate of a loop that would break at that delay,
a measure of how hard a law's gains drive its slowest-damped error.

### RMSE against the wheel lag (m)

{lag_markdown(result, rows)}
### What the sweep shows

{facts}

Why: a pure delay adds a phase lag of omega tau at every frequency without changing the gain;
a loop whose error decays at rate k tolerates a delay of about pi / (2 k), so the laws that
correct fastest break first. A law whose margin lies beyond the sweep has no mode faster than
pi / (2 x {top:g} ms), about {rate:.1f} 1/s, that the delay could destabilise: there the delay
costs accuracy (the later correction, the overshoot it causes) before it costs stability. The
timed laws evaluate the reference at the measurement's stamp (protocol step 4'), so their
feedforward is only late, not wrong. The predictor removes the delay from the feedback path as
far as the nominal model is right (here: no lag, no slip, white pose noise); what it cannot
remove is the error a law makes with a current pose.

{fig_md}
'''


def run_sweep(config: StudyConfig, out: Path, *, trials: int = 4,
              trajectories: Sequence[str] = TRAJECTORIES, workers: int | None = None,
              docs: Path | None = None, progress: bool = True,
              command: str = '') -> tuple[StudyResult, list[dict[str, Any]]]:
    points = settings(config.loop.dt)
    cfg = sweep_config(config, points, trajectories=trajectories, trials=trials)
    result = run_study(cfg, workers=workers, progress=progress, keep=False)
    rows = summarize(result, points)
    out.mkdir(parents=True, exist_ok=True)
    (out / 'sweep.csv').write_text(sweep_csv(rows), encoding='utf-8')
    (out / 'timing.csv').write_text(report.timing_csv(result), encoding='utf-8')
    (out / 'margins.md').write_text('# Delay margins\n\n' + margins_markdown(result, rows),
                                    encoding='utf-8')
    write_figures(result, rows, out)
    if docs is not None:
        import os

        from pkblc_ros.study import realistic_page
        fig_dir = docs.parent / 'figures'
        fig_dir.mkdir(parents=True, exist_ok=True)
        figs = {}
        for title, name in zip(('Figure 4: RMSE against loop delay',
                                'Figure 5: RMSE against wheel lag'), FIGURES):
            dst = fig_dir / f'realistic_{name}'
            shutil.copyfile(out / name, dst)
            figs[title] = os.path.relpath(dst, docs.parent)
        realistic_page.replace_sweep(docs, page_section(result, rows, figs, command))
    return result, rows
