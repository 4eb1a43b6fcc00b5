"""Per-step cost of every law at N = 1, and the time of the whole gain tuning.

``python -m benchmarks.bench_laws [--steps K] [--laws a,b] [--tune] [--short] [--docs PAGE]``

For each law, one robot tracks the figure-eight (ideal, from the protocol's initial offset) for
``--steps`` control steps; every call of ``law.step`` is timed alone (``time.perf_counter``), and
the median and the 99th percentile are reported beside the P-KBLC step measured in the same run
(the cheapest model-based law: the ratio is the law's cost in P-KBLC steps). The solver and
sampling laws are also set against their targets (``nmpc`` median 5 ms / p99 15 ms, ``mppi``
with 1 000 samples x 30 steps 3 ms median). ``--tune`` times ``pkblc-study tune
config/tuning.yaml`` (every law, written to a temporary folder, the repository's files untouched)
against the 10-minute target. ``--short`` is a smoke run: 40 steps per law and, with ``--tune``,
one law on a budget of 9 evaluations.
"""
from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from benchmarks import docpage
from pkblc_ros.core.laws import Law, LAW_NAMES, make_law, Reference
from pkblc_ros.core.robot import integrate_arc, saturate
from pkblc_ros.core.sim import initial_pose, LoopParams
from pkblc_ros.core.trajectories import make_trajectory

ROOT = Path(__file__).resolve().parents[1]
TARGETS_MS = {('nmpc', 'median'): 5.0, ('nmpc', 'p99'): 15.0, ('mppi', 'median'): 3.0}
TUNE_TARGET_S = 600.0


def step_times(name: str, steps: int, dt: float = 0.02) -> np.ndarray:
    """Seconds of each ``law.step`` call of one robot along the figure-eight (closed loop)."""
    traj = make_trajectory('figure_eight')
    law = make_law(name)
    told = type(law).commanded is not Law.commanded
    pose = initial_pose(traj, LoopParams())
    state = law.init_state(1)
    out = np.empty(steps)
    clock = time.perf_counter
    for k in range(steps):
        t = k * dt
        ref = Reference.of(traj, t)
        t0 = clock()
        cmd, state = law.step(t, pose, ref, state, dt)
        out[k] = clock() - t0
        cmd, _ = saturate(cmd, law.robot)
        if told:
            state = law.commanded(state, cmd)
        pose = integrate_arc(pose, cmd, dt)
    return out


def tune_seconds(short: bool, workers: int) -> float:
    """Wall time of the tuning procedure of config/tuning.yaml, written to a temporary folder."""
    from pkblc_ros.study import tuning
    cfg = tuning.load_tuning(ROOT / 'config' / 'tuning.yaml',
                             laws=['pkblc'] if short else None)
    if short:
        cfg = dataclasses.replace(cfg, search=cfg.search.replace(evaluations=9, popsize=4))
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        tuning.run_tuning(cfg, workers=workers, gains_out=str(Path(tmp) / 'gains.yaml'),
                          log_out=str(Path(tmp) / 'log.md'), progress=False)
        return time.perf_counter() - t0


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog='python -m benchmarks.bench_laws',
                                     description=__doc__.split('\n\n')[0])
    parser.add_argument('--steps', type=int, default=500, help='timed steps per law (500)')
    parser.add_argument('--laws', help='comma-separated laws (default: every law)')
    parser.add_argument('--tune', action='store_true', help='also time the whole tuning')
    parser.add_argument('--workers', type=int, default=2, help='tuning workers (2)')
    parser.add_argument('--short', action='store_true', help='a smoke run (see the module doc)')
    parser.add_argument('--docs', help='write the section of this page (docs/benchmarks.md)')
    args = parser.parse_args(argv)
    host = docpage.machine()
    steps = 40 if args.short else args.steps
    names = list(LAW_NAMES) if not args.laws else [n.strip() for n in args.laws.split(',')]
    unknown = [n for n in names if n not in LAW_NAMES]
    if unknown or steps < 10:
        parser.error(f'unknown law(s): {", ".join(unknown)}' if unknown
                     else '--steps must be at least 10')
    skip = min(5, steps // 4)          # the first calls build caches, solvers, cold starts
    ref = step_times('pkblc', steps)[skip:]
    ref_med, ref_p99 = float(np.median(ref)) * 1e6, float(np.percentile(ref, 99)) * 1e6
    rows = []
    for name in names:
        t = step_times(name, steps)[skip:] * 1e6
        med, p99 = float(np.median(t)), float(np.percentile(t, 99))
        rows.append(docpage.Row(f'{name} step, N = 1, median', med, ref_med, 'us',
                                'P-KBLC step, same run', higher=False, digits=1))
        rows.append(docpage.Row(f'{name} step, N = 1, p99', p99, ref_p99, 'us',
                                'P-KBLC step, same run', higher=False, digits=1))
        for stat, value in (('median', med), ('p99', p99)):
            target = TARGETS_MS.get((name, stat))
            if target is not None:
                rows.append(docpage.Row(f'{name} step, N = 1, {stat} (target)', value / 1e3,
                                        target, 'ms', 'the target', higher=False, digits=2))
    notes = (f'{steps} steps per law along the figure-eight (ideal), the first {skip} left out '
             '(caches, solver construction, cold starts); one robot, every `law.step` call timed '
             'alone. A ratio below 1 is a law cheaper than P-KBLC, against a target below 1 is '
             'inside it.')
    if args.tune:
        sec = tune_seconds(args.short, args.workers)
        rows.append(docpage.Row('tuning, every law' if not args.short
                                else 'tuning, pkblc, 9 evaluations (short)', sec, TUNE_TARGET_S,
                                's', 'the target', higher=False, digits=1))
        notes += (f' Tuning: `pkblc-study tune config/tuning.yaml` with {args.workers} workers, '
                  'written to a temporary folder.')
    docpage.publish(args.docs, 'laws', 'Per-step cost of every law, and the tuning',
                    'benchmarks.bench_laws', host, rows, notes)
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
