"""The study's Rerun recording (rerun-sdk 0.41): the kept run of every (law, trajectory, scenario).

Entity layout, per ``<trajectory>/<scenario>``::

    xy/reference            LineStrips2D (static)       the reference path
    xy/<law>/path           LineStrips2D (static)       the robot's true path
    xy/<law>/robot          Points2D over time          the robot position
    error/<law>             Scalars over time           position error e_k (m)
    error/tolerance         Scalars over time           the tolerance band edge
    cmd/<law>/v, .../omega  Scalars over time           commanded (saturated) v, omega
    V/<law>                 Scalars over time           the law's Lyapunov function, if it has one

Whole runs are logged column-wise with ``send_columns`` on the ``time`` timeline (seconds). The
blueprint has one tab per trajectory/scenario, the figure pair first.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from pkblc_ros.study.runner import StudyResult

APP_ID = 'pkblc_study'


def _blueprint(result: StudyResult) -> rrb.Blueprint:
    cfg = result.config
    pairs = [(t, s) for t in cfg.trajectory_names for s in cfg.scenario_names]
    first = (cfg.report.figure_trajectory, cfg.report.figure_scenario)
    pairs.sort(key=lambda p: p != first)
    tabs = []
    for traj, scen in pairs:
        root = f'/{traj}/{scen}'
        tabs.append(rrb.Horizontal(
            rrb.Spatial2DView(origin=f'{root}/xy', name='x, y (m)'),
            rrb.Vertical(
                rrb.TimeSeriesView(origin=f'{root}/error', name='position error (m)'),
                rrb.TimeSeriesView(origin=f'{root}/cmd', name='commands'),
                rrb.TimeSeriesView(origin=f'{root}/V', name='Lyapunov V'),
            ),
            column_shares=[1, 1], name=f'{traj} / {scen}'))
    return rrb.Blueprint(rrb.Tabs(*tabs), collapse_panels=True)


def write_recording(result: StudyResult, path: str | Path) -> Path:
    """Write ``study.rrd`` with the kept runs and a blueprint; returns the path."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    cfg = result.config
    rec = rr.RecordingStream(APP_ID, recording_id=f'{APP_ID}-{cfg.study.name}-{cfg.study.seed}',
                             send_properties=False)
    rec.save(str(out), default_blueprint=_blueprint(result))
    tol = cfg.metrics.tolerance
    logged_ref: set[tuple[str, str]] = set()
    for spec in cfg.laws:
        for traj in cfg.trajectory_names:
            for scen in cfg.scenario_names:
                tr = result.traces.get((spec.label, traj, scen))
                if tr is None:
                    continue
                root = f'{traj}/{scen}'
                times = [rr.TimeColumn('time', duration=np.asarray(tr['t']))]
                if (traj, scen) not in logged_ref:
                    logged_ref.add((traj, scen))
                    rec.log(f'{root}/xy/reference',
                            rr.LineStrips2D([tr['ref'][:, :2]], colors=[[150, 150, 150]],
                                            radii=0.01), static=True)
                    rec.send_columns(f'{root}/error/tolerance', indexes=times,
                                     columns=rr.Scalars.columns(
                                         scalars=np.full(len(tr['t']), tol)))
                    rec.log(f'{root}/error/tolerance',
                            rr.SeriesLines(colors=[[0, 160, 0]], names=[f'{tol:g} m band']),
                            static=True)
                law = spec.label
                rec.log(f'{root}/xy/{law}/path', rr.LineStrips2D([tr['pose'][:, :2]],
                                                                 radii=0.005), static=True)
                rec.send_columns(f'{root}/xy/{law}/robot', indexes=times,
                                 columns=rr.Points2D.columns(positions=tr['pose'][:, :2]))
                rec.send_columns(f'{root}/error/{law}', indexes=times,
                                 columns=rr.Scalars.columns(scalars=tr['error']))
                rec.send_columns(f'{root}/cmd/{law}/v', indexes=times,
                                 columns=rr.Scalars.columns(scalars=tr['cmd'][:, 0]))
                rec.send_columns(f'{root}/cmd/{law}/omega', indexes=times,
                                 columns=rr.Scalars.columns(scalars=tr['cmd'][:, 1]))
                v = np.asarray(tr['V'])
                if np.isfinite(v).any():
                    rec.send_columns(f'{root}/V/{law}', indexes=times,
                                     columns=rr.Scalars.columns(scalars=v))
    rec.flush()
    rec.disconnect()
    return out
