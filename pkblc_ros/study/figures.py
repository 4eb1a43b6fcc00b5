"""Figures 1-3 of the paper, from a study run (matplotlib, Agg backend, no display needed).

1. ``fig1_trajectories.png``: the representative run (``study.keep_trial``) of every law on the
   figure trajectory under the figure scenario (default: figure-eight under noise and slip), one
   panel per law, against the reference.
2. ``fig2_error.png``: the position-error response of the same runs, with the tolerance band.
3. ``fig3_rmse.png``: mean RMSE with population-std bars per law, beside the paper's Table 1.
"""
from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

from pkblc_ros.study.report import display_name, table1  # noqa: E402
from pkblc_ros.study.runner import StudyResult  # noqa: E402

FIGURES = ('fig1_trajectories.png', 'fig2_error.png', 'fig3_rmse.png')
_METADATA = {'Software': None}
"""PNG metadata left out, so a figure depends only on its data."""


def _representative(result: StudyResult) -> list[tuple[str, dict[str, np.ndarray]]]:
    rp = result.config.report
    out = []
    for spec in result.config.laws:
        tr = result.traces.get((spec.label, rp.figure_trajectory, rp.figure_scenario))
        if tr is not None:
            out.append((spec.label, tr))
    return out


def figure_trajectories(result: StudyResult, path: Path) -> None:
    runs = _representative(result)
    cfg = result.config
    n = max(len(runs), 1)
    cols = min(4, n)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(max(3.4 * cols, 7.0), 3.1 * rows), squeeze=False,
                             sharex=True, sharey=True)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    for ax, (label, tr) in zip(axes.flat, runs):
        ref = tr['ref']
        ax.plot(ref[:, 0], ref[:, 1], color='0.55', lw=2.0, ls='--', label='reference')
        ax.plot(tr['pose'][:, 0], tr['pose'][:, 1], color='tab:blue', lw=1.1, label='robot')
        ax.plot(tr['pose'][0, 0], tr['pose'][0, 1], 'o', color='tab:green', ms=4)
        ax.set_title(display_name(cfg, label), fontsize=9)
        ax.set_aspect('equal', adjustable='box')
        ax.grid(alpha=0.3)
    if runs:
        axes.flat[0].legend(fontsize=7, loc='upper right')
    rp = cfg.report
    fig.suptitle(f'Figure 1. {rp.figure_trajectory} under {rp.figure_scenario} '
                 f'(trial {cfg.study.keep_trial}, seed {cfg.study.seed}); x, y in m', fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110, metadata=_METADATA)
    plt.close(fig)


def figure_error(result: StudyResult, path: Path) -> None:
    runs = _representative(result)
    cfg = result.config
    tol = cfg.metrics.tolerance
    fig, ax = plt.subplots(figsize=(8.0, 4.2))
    colors = plt.get_cmap('tab10')
    for i, (label, tr) in enumerate(runs):
        ax.plot(tr['t'], tr['error'], lw=1.0, color=colors(i % 10),
                label=display_name(cfg, label))
    ax.axhspan(0.0, tol, color='tab:green', alpha=0.12, label=f'{tol:g} m band')
    ax.axhline(tol, color='tab:green', lw=1.0, ls='--')
    ax.set_yscale('log')
    ax.set_ylim(1e-4, None)
    ax.set_xlabel('t (s)')
    ax.set_ylabel('position error e_k (m)')
    rp = cfg.report
    ax.set_title(f'Figure 2. Position error, {rp.figure_trajectory} under {rp.figure_scenario} '
                 f'(trial {cfg.study.keep_trial})', fontsize=10)
    ax.grid(alpha=0.3, which='both')
    ax.legend(fontsize=7, ncol=3, loc='upper right')
    fig.tight_layout()
    fig.savefig(path, dpi=110, metadata=_METADATA)
    plt.close(fig)


def figure_rmse(result: StudyResult, path: Path) -> None:
    rows = table1(result)
    cfg = result.config
    x = np.arange(len(rows))
    width = 0.38
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(rows) + 2.0), 4.2))
    ax.bar(x - width / 2, [r['rmse_mean'] for r in rows], width,
           yerr=[r['rmse_std'] for r in rows], capsize=3, color='tab:blue', label='this study')
    paper = [(i, r['paper']) for i, r in enumerate(rows) if r['paper'] is not None]
    if paper:
        ax.bar([i + width / 2 for i, _ in paper], [p['rmse_mean'] for _, p in paper], width,
               yerr=[p['rmse_std'] for _, p in paper], capsize=3, color='0.7',
               label='paper, Table 1')
    ax.set_xticks(x, [r['controller'] for r in rows], rotation=30, ha='right', fontsize=8)
    ax.set_ylabel('RMSE (m), mean and population std over runs')
    st = cfg.study
    ax.set_title(f'Figure 3. Mean RMSE, {len(cfg.trajectories)} trajectories x '
                 f'{len(cfg.scenarios)} scenarios x {st.trials} trials', fontsize=10)
    ax.grid(alpha=0.3, axis='y')
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110, metadata=_METADATA)
    plt.close(fig)


TRACE_FIGURES = 2
"""Figures 1 and 2 draw only the traces of the figure trajectory and scenario (so they can be
drawn from the study of those units alone); Figure 3 draws Table 1."""


def write_figures(result: StudyResult, out: str | Path, which: slice = slice(None)
                  ) -> list[Path]:
    """Write Figures 1-3 (``which`` of them) into the folder ``out``; their paths."""
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    paths = [folder / name for name in FIGURES]
    for draw, path in list(zip((figure_trajectories, figure_error, figure_rmse), paths))[which]:
        draw(result, path)
    return paths[which]
