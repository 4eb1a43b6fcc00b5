"""Benchmark of the Monte Carlo study: wall time, peak memory, throughput beside numpy ceilings.

Measures, on this machine, in one run:

* the full paper study (8 laws x 5 trajectories x 3 scenarios x 8 trials = 960 runs),
* 100 trials per combination (12 000 runs; ``--skip-large`` leaves it out), and
* the paper study of P-KBLC alone (no figures, no Rerun),

each as the real command (``pkblc-study run ... --workers W``, figures and Rerun included), with
the peak memory of the whole process tree (psutil, sampled every 50 ms) and the study's own
robot-step throughput (simulated robots: the study simulates the runs of a scenario that draws
no random number, the ideal one, once per unit). Beside it, in the same run and on the same number
of worker processes, the bare numpy ceilings (:data:`benchmarks.bare.BARE`, one hand-written loop
per law) run the SAME batches: every work unit's (law, trajectory, simulated rows, steps) from the
study's ``timing.csv``. A unit holds the rows of all three scenarios, so the loops draw noise and
slip for every row (the same numpy calls per step as for the disturbed rows only). The study's
loop runs its hot paths compiled (numba) where the bare loops are numpy, so a ratio below 1 is
possible. The ceiling's time is the sum of the loops'
own timed seconds over the workers (no pool, no set-up: the most favourable figure for the
ceiling). Two ceilings:

* same law mix (the target: ratio <= 2): each batch on its own law's bare loop;
* ideal-only bound: the same loops without noise or slip (less work than the study: an upper
  bound on the ratio).

Per-law compute time comes from ``timing.csv``. Figures, never assertions (targets: paper study
< 10 s, 12 000 runs < 2 min, peak < 4 GiB, same-law-mix ratio <= 2).

``--realistic`` also times the realistic-plant study (``config/study_realistic.yaml``, or the
config given) with the paper's eight laws (8 laws x 5 trajectories x 5 scenarios x 8 trials, the
figure its target of 30 s is stated for) and with every law; ``--sweep`` times ``pkblc-study
sweep`` on that config (target 2 min); ``--skip-paper`` leaves the paper-study cases out (then
only those timings are printed, and no page section is written).

    python -m benchmarks.bench_study [--workers 2] [--skip-large] [--docs docs/benchmarks.md]
                                     [--realistic [CONFIG]] [--sweep] [--skip-paper]
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import csv
import json
import multiprocessing
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

from benchmarks import docpage
from benchmarks.bare import BARE
from pkblc_ros.core.laws import LAW_NAMES
from pkblc_ros.study.config import load_config

ROOT = Path(__file__).resolve().parents[1]
GIB = 1024 ** 3


def bare_batch(law: str, trajectory: str, rows: int, steps: int, noisy: bool = True) -> float:
    """Seconds of the timed loop of ``law``'s bare ceiling for one batch (runs in a worker)."""
    rate = BARE[law](rows, steps, noisy, trajectory)[0]
    return rows * steps / rate


class TreeMemory:
    """Peak resident memory of a process and all its descendants (sampled)."""

    def __init__(self, pid: int, period: float = 0.05) -> None:
        import psutil
        self._root = psutil.Process(pid)
        self._psutil = psutil
        self.peak = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, args=(period,), daemon=True)
        self._thread.start()

    def _run(self, period: float) -> None:
        while not self._stop.is_set():
            try:
                procs = [self._root] + self._root.children(recursive=True)
                total = 0
                for p in procs:
                    try:
                        total += p.memory_info().rss
                    except self._psutil.Error:
                        pass
                self.peak = max(self.peak, total)
            except self._psutil.Error:
                return
            time.sleep(period)

    def stop(self) -> int:
        self._stop.set()
        self._thread.join()
        return self.peak


def run_study(config: Path, out: Path, workers: int, extra: list[str]) -> dict:
    cmd = [sys.executable, '-m', 'pkblc_ros.cli.study', 'run', str(config), '--out', str(out),
           '--workers', str(workers)] + extra
    env = {**os.environ, 'MPLBACKEND': 'Agg'}
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env)
    mem = TreeMemory(proc.pid)
    stdout, stderr = proc.communicate()
    wall = time.perf_counter() - t0
    peak = mem.stop()
    if proc.returncode != 0:
        raise SystemExit(f'study failed ({proc.returncode}): {stderr.strip()}')
    m = re.search(r'(\d+) runs in ([0-9.]+) s', stdout)
    if m is None:
        raise SystemExit(f'the study printed no run count: {stdout[-500:]}')
    runs, study_s = int(m.group(1)), float(m.group(2))
    timing = list(csv.DictReader((out / 'timing.csv').open()))
    # simulated robots: the runs of a scenario that draws no random number are simulated once
    robot_steps = sum(int(t['simulated_rows']) * int(t['steps']) for t in timing)
    per_law: dict[str, dict[str, float]] = {}
    for t in timing:
        d = per_law.setdefault(t['law'], {'law_seconds': 0.0, 'wall_seconds': 0.0,
                                          'robot_steps': 0})
        d['law_seconds'] += float(t['law_seconds'])
        d['wall_seconds'] += float(t['wall_seconds'])
        d['robot_steps'] += int(t['simulated_rows']) * int(t['steps'])
    return {'runs': runs, 'command_seconds': wall, 'study_seconds': study_s,
            'peak_rss_bytes': peak, 'robot_steps': robot_steps,
            'throughput': robot_steps / study_s,
            'per_law': per_law,
            'batches': [(t['law'], t['trajectory'], int(t['simulated_rows']),
                         int(t['steps'])) for t in timing]}


def bare(batches: list[tuple[str, str, int, int]], workers: int,
         noisy: bool = True) -> list[float]:
    """Timed-loop seconds of every batch's bare ceiling, run on ``workers`` processes at once
    (largest batches first, as the study schedules them)."""
    from pkblc_ros.study.runner import COST_HINT
    order = sorted(range(len(batches)), key=lambda i: -batches[i][2] ** 0.5 * batches[i][3]
                   * COST_HINT.get(batches[i][0], 1.0))
    ctx = multiprocessing.get_context('forkserver')
    with cf.ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        list(pool.map(bare_batch, ['pkblc'] * workers, ['line'] * workers, [1] * workers,
                      [10] * workers))   # start the workers before timing
        futures = {pool.submit(bare_batch, *batches[i], noisy): i for i in order}
        seconds = [0.0] * len(batches)
        for fut in cf.as_completed(futures):
            seconds[futures[fut]] = fut.result()
    return seconds


def _law_rows(res: dict, case: str) -> list[docpage.Row]:
    total = sum(d['law_seconds'] for d in res['per_law'].values())
    rows = []
    for law, d in sorted(res['per_law'].items(), key=lambda kv: -kv[1]['law_seconds']):
        law_us = 1e6 * d['law_seconds'] / d['robot_steps']
        rows.append(docpage.Row(
            f'{case}, `{law}`: batch wall per robot-step (law alone {law_us:.2f} us, '
            f'{100 * d["law_seconds"] / total:.1f} % of the law time)',
            1e6 * d['wall_seconds'] / d['robot_steps'], 1e6 * d['bare_seconds'] / d['robot_steps'],
            'us', "the law's bare loop, same batches", higher=False, digits=2))
    return rows


def run_sweep(config: Path, out: Path, workers: int) -> dict:
    """Wall time of ``pkblc-study sweep`` (the whole command and the runs alone)."""
    cmd = [sys.executable, '-m', 'pkblc_ros.cli.study', 'sweep', str(config), '--out', str(out),
           '--workers', str(workers)]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True,
                          env={**os.environ, 'MPLBACKEND': 'Agg'}, check=False)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f'sweep failed ({proc.returncode}): {proc.stderr.strip()}')
    m = re.search(r'(\d+) runs in ([0-9.]+) s', proc.stdout)
    if m is None:
        raise SystemExit(f'the sweep printed no run count: {proc.stdout[-500:]}')
    return {'runs': int(m.group(1)), 'study_seconds': float(m.group(2)), 'command_seconds': wall}


def time_realistic(config: Path, tmp: Path, workers: int, sweep: bool) -> dict[str, dict]:
    """The realistic study with the paper's eight laws and with every law (and the sweep)."""
    labels = [s.label for s in load_config(config).laws]
    eight = [label for label in labels if label in LAW_NAMES[:8]]
    out: dict[str, dict] = {}
    for key, laws in ((f'realistic, the paper\'s {len(eight)} laws', eight),
                      ('realistic, every law', labels)):
        res = run_study(config, tmp / key.split(', ')[1].replace(' ', '_').replace("'", ''),
                        workers, ['--laws', ','.join(laws)])
        out[key] = {k: res[k] for k in ('runs', 'study_seconds', 'command_seconds',
                                        'peak_rss_bytes')}
    if sweep:
        out['sweep'] = run_sweep(config, tmp / 'sweep', workers)
    return out


def _timed(whole: dict[str, dict]) -> str:
    return '; '.join(f'{k}: {v["runs"]} runs, study {v["study_seconds"]:.2f} s, whole command '
                     f'{v["command_seconds"]:.2f} s'
                     + (f', peak {v["peak_rss_bytes"] / GIB:.2f} GiB'
                        if 'peak_rss_bytes' in v else '')
                     for k, v in whole.items())


CASES = {'paper': 'paper study', 'large': '100 trials per combination',
         'pkblc_only': 'paper study, P-KBLC alone'}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--config', default=str(ROOT / 'config' / 'study_paper.yaml'))
    parser.add_argument('--workers', type=int, default=len(os.sched_getaffinity(0)))
    parser.add_argument('--large-trials', type=int, default=100)
    parser.add_argument('--skip-large', action='store_true')
    parser.add_argument('--trials', type=int, help='trials of the paper case (default: the '
                        "config's; fewer for a short check)")
    parser.add_argument('--json', help='write the figures as JSON here')
    parser.add_argument('--docs', metavar='PAGE', help='write the section "study" of this page')
    parser.add_argument('--realistic', nargs='?', metavar='CONFIG',
                        const=str(ROOT / 'config' / 'study_realistic.yaml'),
                        help="also time the realistic study: the paper's eight laws and every law")
    parser.add_argument('--sweep', action='store_true',
                        help='also time pkblc-study sweep on the realistic config')
    parser.add_argument('--skip-paper', action='store_true',
                        help='leave the paper-study cases out (no page section is written)')
    args = parser.parse_args(argv)
    if args.sweep and not args.realistic:
        args.realistic = str(ROOT / 'config' / 'study_realistic.yaml')
    os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
    host = docpage.machine()
    results: dict = {'workers': args.workers, 'machine': host}
    few = ['--trials', str(args.trials)] if args.trials else []
    # the ratio needs a bare loop for every law of the mix: the cases run the config's laws that
    # have one; the whole study (every law but nmpc, and every law) is timed on its own below
    specs = load_config(args.config).laws
    ceiled = ['--laws', ','.join(s.label for s in specs if s.law in BARE)]
    uncapped = [s.label for s in specs if s.law not in BARE]
    rows: list[docpage.Row] = []
    whole: dict[str, dict] = {}
    with tempfile.TemporaryDirectory(prefix='bench_study_') as tmp:
        realistic = (time_realistic(Path(args.realistic), Path(tmp), args.workers, args.sweep)
                     if args.realistic else {})
        if realistic:
            results['realistic'] = realistic
            print(_timed(realistic))
        if args.skip_paper:
            if args.json:
                Path(args.json).parent.mkdir(parents=True, exist_ok=True)
                Path(args.json).write_text(json.dumps(results, indent=2) + '\n',
                                           encoding='utf-8')
            return 0
        for key, labels in (('all but nmpc', [s.label for s in specs if s.law != 'nmpc']),
                            ('every law', [s.label for s in specs])):
            whole[key] = run_study(Path(args.config), Path(tmp) / key.replace(' ', '_'),
                                   args.workers, few + ['--laws', ','.join(labels)])
        cases = [('paper', few + ceiled)]
        if not args.skip_large:
            cases.append(('large', ['--trials', str(args.large_trials)] + ceiled))
        cases.append(('pkblc_only', few + ['--laws', 'pkblc', '--no-figures', '--no-rerun']))
        for name, extra in cases:
            res = run_study(Path(args.config), Path(tmp) / name, args.workers, extra)
            batches = res.pop('batches')
            mix = bare(batches, args.workers)
            ideal = bare(batches, args.workers, noisy=False)
            for (law, *_), sec in zip(batches, mix):
                d = res['per_law'][law]
                d['bare_seconds'] = d.get('bare_seconds', 0.0) + sec
            for key, secs in (('mix', mix), ('ideal', ideal)):
                ceiling = res['robot_steps'] / (sum(secs) / args.workers)
                res[f'bare_{key}_throughput'] = ceiling
                res[f'ratio_{key}'] = ceiling / res['throughput']
            results[name] = res
            what = (f'{CASES[name]}, {res["runs"]} runs (study {res["study_seconds"]:.2f} s, '
                    f'whole command {res["command_seconds"]:.2f} s, peak '
                    f'{res["peak_rss_bytes"] / GIB:.2f} GiB)')
            rows.append(docpage.Row(what, res['throughput'], res['bare_mix_throughput'],
                                    'robot-steps/s', "each batch on its law's bare loop"))
            rows.append(docpage.Row(f'{CASES[name]}, the same', res['throughput'],
                                    res['bare_ideal_throughput'], 'robot-steps/s',
                                    'the same loops without disturbances (upper bound)'))
    for name in ('paper', 'large'):
        if name in results:
            rows += _law_rows(results[name], CASES[name])
    keep = ('runs', 'study_seconds', 'command_seconds', 'peak_rss_bytes')
    results['whole'] = {k: {f: v[f] for f in keep} for k, v in whole.items()}
    timed = _timed({**whole, **realistic})
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(results, indent=2) + '\n', encoding='utf-8')
    docpage.publish(
        args.docs, 'study', 'Monte Carlo study against the bare numpy loops',
        'benchmarks.bench_study', host, rows,
        f'{args.workers} worker processes. Study: the runs alone; whole command: `pkblc-study '
        'run` with start-up, pool, report, figures and Rerun. Robot-steps count simulated robots '
        '(the ideal scenario\'s trials are one run, simulated once per unit). The ceiling runs '
        'the study\'s own batches (law, trajectory, simulated rows x steps from `timing.csv`) on '
        'the same number of processes; its time is the loops\' own seconds summed over the '
        'workers. Every study batch holds the rows of all three scenarios, so the bare loop '
        'draws noise and slip for every row. The bare loops are numpy; the study runs its hot '
        'paths compiled (numba, the same bits), so a ratio below 1 is possible. Batch wall: the '
        'whole work unit (disturbances, histories, metrics). '
        'Targets: paper study < 10 s, 12 000 runs < 2 min, peak < 4 GiB, ratio <= 2 against '
        'the same-law-mix ceiling. The rows run the laws that have a bare loop (the paper\'s '
        f'eight with the classic geometric laws); {", ".join(uncapped)} have none, so the whole '
        f'paper study is timed on its own, without a ratio: {timed}.')
    return 0


if __name__ == '__main__':
    sys.exit(main())
