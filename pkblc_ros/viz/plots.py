"""One run-plot for every tool: the path and driven trajectory, the error with its band, commands.

Arrays in, PNG out; the caller decides where data comes from (simulator, study, bag).
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from pkblc_ros.core.arrays import FloatArray


def _pyplot():  # noqa: ANN202 (matplotlib is optional at import time)
    import matplotlib
    matplotlib.use('Agg', force=False)
    import matplotlib.pyplot as plt
    return plt


def plot_run(path: str | Path, *, t: FloatArray, ref_xy: FloatArray,
             runs: Mapping[str, tuple[FloatArray, FloatArray, FloatArray]],
             tolerance: float, title: str = '') -> Path:
    """Save a three-panel figure of one or several runs on one reference.

    Parameters
    ----------
    path : where the PNG goes (parent folders are created).
    t : (K,) sample times, s.
    ref_xy : (K, 2) reference positions, m.
    runs : label -> (xy (K, 2) driven positions, error (K,) m, cmd (K, 2) [v, omega]).
    tolerance : band drawn on the error panel, m.
    """
    plt = _pyplot()
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig = plt.figure(figsize=(12, 6.5), constrained_layout=True)
    grid = fig.add_gridspec(2, 2, width_ratios=(1.1, 1.0))
    ax_xy = fig.add_subplot(grid[:, 0])
    ax_e = fig.add_subplot(grid[0, 1])
    ax_u = fig.add_subplot(grid[1, 1], sharex=ax_e)
    ax_xy.plot(ref_xy[:, 0], ref_xy[:, 1], 'k--', lw=1.2, label='reference')
    for label, (xy, err, cmd) in runs.items():
        line, = ax_xy.plot(xy[:, 0], xy[:, 1], lw=1.1, label=label)
        ax_e.plot(t, err, lw=1.0, color=line.get_color(), label=label)
        ax_u.plot(t, cmd[:, 0], lw=0.9, color=line.get_color())
        ax_u.plot(t, cmd[:, 1], lw=0.9, color=line.get_color(), ls=':')
    ax_xy.plot(ref_xy[0, 0], ref_xy[0, 1], 'ko', ms=4)
    ax_xy.set_aspect('equal', adjustable='datalim')
    ax_xy.set_xlabel('x [m]')
    ax_xy.set_ylabel('y [m]')
    ax_xy.legend(loc='best', fontsize=8)
    ax_xy.grid(alpha=0.3)
    ax_e.axhspan(0.0, tolerance, color='tab:green', alpha=0.15,
                 label=f'{tolerance:g} m band')
    ax_e.set_ylabel('position error [m]')
    ax_e.grid(alpha=0.3)
    ax_e.legend(loc='upper right', fontsize=8)
    ax_u.set_xlabel('t [s]')
    ax_u.set_ylabel('v [m/s] (solid), omega [rad/s] (dotted)')
    ax_u.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def plot_bars(path: str | Path, labels: Sequence[str], mean: FloatArray, std: FloatArray, *,
              ylabel: str, title: str = '') -> Path:
    """Bar chart with std error bars (the paper's Figure 3 layout)."""
    plt = _pyplot()
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(9, 4.5), constrained_layout=True)
    x = np.arange(len(labels))
    ax.bar(x, mean, yerr=std, capsize=4, color='tab:blue', alpha=0.8)
    ax.set_xticks(x, labels, rotation=30, ha='right')
    ax.set_ylabel(ylabel)
    ax.grid(axis='y', alpha=0.3)
    if title:
        ax.set_title(title)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
