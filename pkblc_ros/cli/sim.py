"""``pkblc-sim``: one closed-loop core simulation, its metrics, optionally a plot.

    pkblc-sim --law pkblc --trajectory figure_eight --scenario noise_slip --seed 0 --trial 0 \\
        --set pkblc.k_y=30 --json --plot run.png
"""
from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from typing import Any

from pkblc_ros.core.disturbances import SCENARIOS
from pkblc_ros.core.laws import LAW_NAMES
from pkblc_ros.core.metrics import ALL_METRIC_NAMES, run_record, sim_metrics
from pkblc_ros.core.sim import simulate
from pkblc_ros.core.trajectories import TRAJECTORIES
from pkblc_ros.errors import PkblcError
from pkblc_ros.runconfig import parse_sets, resolve_run, RunConfig


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog='pkblc-sim', description='Run one closed-loop core simulation and print its metrics.')
    p.add_argument('--law', default='pkblc', help=f'one of: {", ".join(LAW_NAMES)}')
    p.add_argument('--trajectory', default='figure_eight',
                   help=f'one of: {", ".join(TRAJECTORIES)}')
    p.add_argument('--scenario', default='noise_slip', help=f'one of: {", ".join(SCENARIOS)}')
    p.add_argument('--trial', type=int, default=0, help='trial index (selects the random draws)')
    p.add_argument('--seed', type=int, default=0, help='base seed of the random streams')
    p.add_argument('--set', dest='sets', action='append', default=[], metavar='NAME=VALUE',
                   help='override a gain or protocol value, e.g. pkblc.k_y=30, robot.v_max=0.8, '
                        'scenario.sigma_xy=0.01, plant.sensing_delay=0.04, loop.dt=0.01, '
                        'trajectory.period=30 (repeatable)')
    p.add_argument('--json', action='store_true', help='print the metrics as one JSON object')
    p.add_argument('--plot', metavar='FILE.png', help='write a plot of the run')
    return p


def run(cfg: RunConfig) -> tuple[dict[str, Any], Any]:
    """Simulate one run; return (JSON-ready record, SimResult)."""
    law = cfg.make_law()
    result = simulate(law, cfg.trajectory, cfg.initial_pose(1), disturbances=cfg.disturbances(),
                      robot=cfg.robot, dt=cfg.loop.dt, record='full', plant=cfg.plant,
                      sensors=cfg.sensors() if cfg.plant.estimator == 'ekf' else None)
    metrics = sim_metrics(result, cfg.trajectory, cfg.metrics)
    steps = len(result.t)
    record = {'law': cfg.law, 'trajectory': cfg.trajectory_name, 'scenario': cfg.scenario_name,
              'trial': cfg.trial, 'seed': cfg.seed, 'steps': steps, **run_record(metrics, 0),
              'compute_us_per_step': 1e6 * result.law_seconds / max(steps, 1)}
    return record, result


def _table(record: dict[str, Any], tolerance: float) -> str:
    units = {'rmse': 'm', 'mae': 'm', 'max_error': 'm', 'iae': 'm s', 'energy': '(m/s)^2 s',
             'in_tolerance_pct': '%', 'heading_rmse': 'rad', 'cross_track_rmse': 'm',
             'final_error': 'm', 'settling_time': 's', 'saturated_pct': '%',
             'omega_tv': 'rad/s^2', 'compute_us_per_step': 'us'}
    head = (f"{record['law']} on {record['trajectory']} / {record['scenario']} "
            f"(trial {record['trial']}, seed {record['seed']}, {record['steps']} steps, "
            f'band {tolerance:g} m)')
    lines = [head]
    for key in (*ALL_METRIC_NAMES, 'compute_us_per_step'):
        val = record[key]
        text = ('never' if key == 'settling_time' else 'n/a') if val is None else (
            str(val).lower() if isinstance(val, bool) else f'{val:.4f}')
        lines.append(f'  {key:<20} {text:>12} {units.get(key, "")}')
    return '\n'.join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        cfg = resolve_run(args.law, args.trajectory, args.scenario, seed=args.seed,
                          trial=args.trial, sets=parse_sets(args.sets))
        record, result = run(cfg)
    except PkblcError as err:
        print(f'pkblc-sim: error: {err}', file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(record, sort_keys=False))
    else:
        print(_table(record, cfg.metrics.tolerance))
    if args.plot:
        from pkblc_ros.viz.plots import plot_run
        error = result.position_error()[0]
        out = plot_run(args.plot, t=result.t, ref_xy=result.ref[:, :2],
                       runs={cfg.law: (result.pose[0, :, :2], error, result.cmd[0])},
                       tolerance=cfg.metrics.tolerance,
                       title=f'{cfg.law}: {cfg.trajectory_name} / {cfg.scenario_name} '
                             f'(RMSE {record["rmse"]:.4f} m)')
        if not args.json:
            print(f'plot: {out}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
