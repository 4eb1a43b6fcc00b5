"""A recorded run as a Rerun recording (``.rrd`` with a blueprint) and as a matplotlib PNG.

Both show the same four things: the reference path and the driven trajectory in 2D, the position
error with the tolerance band, the commands (v, omega), and the law's Lyapunov function V (from
the controller's tracking topic, when the law has one). Written for rerun-sdk 0.41 (pinned: its
API names change between releases); whole runs are logged with ``send_columns``.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from pkblc_ros.core.arrays import FloatArray
from pkblc_ros.errors import ConfigError
from pkblc_ros.offline.metrics import BagRun

RERUN_VERSION = '0.41'


@dataclasses.dataclass(frozen=True)
class ViewData:
    t: FloatArray
    ref_xy: FloatArray       # (K, 2) reference at the sample times
    path_xy: FloatArray      # (M, 2) whole reference path
    pose_xy: FloatArray      # (K, 2)
    error: FloatArray        # (K,)
    cmd: FloatArray | None   # (K, 2)
    V: FloatArray | None     # (K,)
    tolerance: float
    title: str


def view_data(run: BagRun, tolerance: float = 0.05) -> ViewData:
    ref = run.reference.sample(run.t)
    ref_xy = np.stack((np.asarray(ref.x), np.asarray(ref.y)), axis=1)
    err = np.hypot(ref_xy[:, 0] - run.pose[:, 0], ref_xy[:, 1] - run.pose[:, 1])
    v = run.tracking.get('V')
    if v is not None and not np.isfinite(v).any():
        v = None
    desc = run.run
    title = ' / '.join(str(desc[k]) for k in ('law', 'trajectory', 'scenario') if k in desc)
    return ViewData(t=run.t, ref_xy=ref_xy, path_xy=run.reference.geometry.points,
                    pose_xy=run.pose[:, :2], error=err, cmd=run.cmd, V=v, tolerance=tolerance,
                    title=title or run.name)


def write_rrd(data: ViewData, path: Path | None, *, spawn: bool = False) -> None:
    """Log the run to ``path`` (.rrd) and/or a spawned viewer, with a blueprint."""
    import rerun as rr
    import rerun.blueprint as rrb
    if not rr.__version__.startswith(RERUN_VERSION):
        raise ConfigError(f'rerun-sdk {RERUN_VERSION} is required, found {rr.__version__}')
    rec = rr.RecordingStream('pkblc_ros')
    if path is not None:
        rec.save(str(path))
    if spawn:
        rec.spawn()
    blueprint = rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial2DView(origin='/world', name='path and driven trajectory'),
            rrb.Vertical(
                rrb.TimeSeriesView(origin='/error', name='position error [m]'),
                rrb.TimeSeriesView(origin='/cmd', name='commands'),
                rrb.TimeSeriesView(origin='/lyapunov', name='Lyapunov V'),
            ),
            column_shares=[3, 2]),
        collapse_panels=True)
    rec.send_blueprint(blueprint)
    rec.log('/world/reference', rr.LineStrips2D([data.path_xy], colors=[(120, 120, 120)],
                                                radii=[0.005]), static=True)
    rec.log('/world/driven', rr.LineStrips2D([data.pose_xy], colors=[(30, 120, 220)],
                                             radii=[0.005]), static=True)
    times = [rr.TimeColumn('time', duration=data.t)]
    rec.send_columns('/world/robot', indexes=times,
                     columns=rr.Points2D.columns(positions=data.pose_xy).partition(
                         np.ones(len(data.t), dtype=np.int64)))
    rec.send_columns('/world/target', indexes=times,
                     columns=rr.Points2D.columns(positions=data.ref_xy).partition(
                         np.ones(len(data.t), dtype=np.int64)))

    def series(entity: str, values: FloatArray, name: str, color: tuple[int, int, int]) -> None:
        rec.log(entity, rr.SeriesLines(names=[name], colors=[color]), static=True)
        rec.send_columns(entity, indexes=times, columns=rr.Scalars.columns(scalars=values))
    series('/error/position', data.error, 'e', (220, 60, 60))
    series('/error/tolerance', np.full(len(data.t), data.tolerance), 'tolerance', (60, 160, 60))
    if data.cmd is not None:
        series('/cmd/v', data.cmd[:, 0], 'v [m/s]', (30, 120, 220))
        series('/cmd/omega', data.cmd[:, 1], 'omega [rad/s]', (230, 140, 20))
    if data.V is not None:
        series('/lyapunov/V', data.V, 'V', (140, 60, 200))
    rec.flush()
    if path is not None:
        rec.disconnect()


def write_png(data: ViewData, path: Path) -> None:
    """The same four panels as a PNG for reports."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    ax = axes[0, 0]
    ax.plot(data.path_xy[:, 0], data.path_xy[:, 1], color='0.5', lw=1.5, label='reference')
    ax.plot(data.pose_xy[:, 0], data.pose_xy[:, 1], color='tab:blue', lw=1.0, label='driven')
    ax.set_aspect('equal', adjustable='datalim')
    ax.set_xlabel('x [m]')
    ax.set_ylabel('y [m]')
    ax.legend(loc='best')
    ax.set_title('path and driven trajectory')
    ax = axes[0, 1]
    ax.plot(data.t, data.error, color='tab:red', lw=1.0, label='position error')
    ax.axhspan(0.0, data.tolerance, color='tab:green', alpha=0.15,
               label=f'tolerance {data.tolerance:g} m')
    ax.set_xlabel('t [s]')
    ax.set_ylabel('e [m]')
    ax.legend(loc='best')
    ax.set_title('position error')
    ax = axes[1, 0]
    if data.cmd is not None:
        ax.plot(data.t, data.cmd[:, 0], lw=1.0, label='v [m/s]')
        ax.plot(data.t, data.cmd[:, 1], lw=1.0, label='omega [rad/s]')
        ax.legend(loc='best')
    else:
        ax.text(0.5, 0.5, 'no commands in the bag', ha='center', transform=ax.transAxes)
    ax.set_xlabel('t [s]')
    ax.set_title('commands')
    ax = axes[1, 1]
    if data.V is not None:
        ax.semilogy(data.t, np.maximum(data.V, 1e-12), color='tab:purple', lw=1.0)
    else:
        ax.text(0.5, 0.5, 'no Lyapunov function for this law', ha='center',
                transform=ax.transAxes)
    ax.set_xlabel('t [s]')
    ax.set_title('Lyapunov V')
    fig.suptitle(data.title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
