#!/usr/bin/env python3
"""Benchmark of the Monte Carlo study: wall time, peak memory, throughput beside numpy ceilings.

Measures, on this machine, in one run:

* the full paper study (8 laws x 5 trajectories x 3 scenarios x 8 trials = 960 runs), and
* 100 trials per combination (12 000 runs),

each as the real command (``pkblc-study run ... --workers W``, figures and Rerun included), with
the peak memory of the whole process tree (psutil, sampled every 50 ms) and the study's own
robot-step throughput. Beside it, in the same run and on the same number of worker processes, the
core benchmark's bare numpy ceilings (``scripts/bench_core.py: BARE``, one hand-written loop per
law, shown to end at the core law's poses in the ideal case by test/unit/test_bench_bare.py) run
the SAME batches: every work unit's (law, trajectory, rows, steps) from the study's
``timing.csv``. A unit holds the rows of all three scenarios, so the loops draw noise and slip for
every row (the same numpy calls per step as for the disturbed rows only). The ceiling's time is
the sum of the loops' own timed seconds over the workers (no pool, no set-up: the most favourable
figure for the ceiling). Three ratios ceiling / study:

* same law mix (the target, <= 2): each batch on its own law's bare loop;
* ideal-only bound: the same loops without noise or slip (less work than the study: the ratio's
  upper bound);
* P-KBLC only (the old figure, kept for honesty): every batch on the bare unicycle + P-KBLC.

Per-law compute time comes from ``timing.csv``. Figures, never assertions (targets: paper study
< 10 s, 12 000 runs < 2 min, peak < 4 GiB, same-law-mix ratio <= 2).

    python scripts/bench_study.py [--workers 2] [--skip-large] [--docs docs/study.md]
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import csv
import importlib.util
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

ROOT = Path(__file__).resolve().parents[1]
GIB = 1024 ** 3


def _bench_core():
    spec = importlib.util.spec_from_file_location('bench_core', ROOT / 'scripts' / 'bench_core.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


_BENCH_CORE = None


def bare_batch(law: str, trajectory: str, rows: int, steps: int, noisy: bool = True) -> float:
    """Seconds of the timed loop of ``law``'s bare ceiling for one batch (runs in a worker)."""
    global _BENCH_CORE
    if _BENCH_CORE is None:
        _BENCH_CORE = _bench_core()
    rate = _BENCH_CORE.BARE[law](rows, steps, noisy, trajectory)[0]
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
    runs, study_s = int(m.group(1)), float(m.group(2))
    timing = list(csv.DictReader((out / 'timing.csv').open()))
    robot_steps = sum(int(t['rows']) * int(t['steps']) for t in timing)
    per_law: dict[str, dict[str, float]] = {}
    for t in timing:
        d = per_law.setdefault(t['law'], {'law_seconds': 0.0, 'wall_seconds': 0.0,
                                          'robot_steps': 0})
        d['law_seconds'] += float(t['law_seconds'])
        d['wall_seconds'] += float(t['wall_seconds'])
        d['robot_steps'] += int(t['rows']) * int(t['steps'])
    busy = sum(float(t['wall_seconds']) for t in timing) / workers
    return {'runs': runs, 'command_seconds': wall, 'study_seconds': study_s,
            'peak_rss_bytes': peak, 'robot_steps': robot_steps,
            'throughput': robot_steps / study_s, 'busy_throughput': robot_steps / busy,
            'per_law': per_law,
            'batches': [(t['law'], t['trajectory'], int(t['rows']), int(t['steps']))
                        for t in timing]}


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


def _law_table(res: dict) -> list[str]:
    lines = ['| law | law time (s) | batch wall (s) | law time per robot-step (us) | share of '
             'law time | bare per robot-step (us) | batch wall / bare |',
             '| --- | ---: | ---: | ---: | ---: | ---: | ---: |']
    total = sum(d['law_seconds'] for d in res['per_law'].values())
    for law, d in sorted(res['per_law'].items(), key=lambda kv: -kv[1]['law_seconds']):
        lines.append(f'| {law} | {d["law_seconds"]:.2f} | {d["wall_seconds"]:.2f} | '
                     f'{1e6 * d["law_seconds"] / d["robot_steps"]:.2f} | '
                     f'{100 * d["law_seconds"] / total:.1f} % | '
                     f'{1e6 * d["bare_seconds"] / d["robot_steps"]:.2f} | '
                     f'{d["wall_seconds"] / d["bare_seconds"]:.2f} |')
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--config', default=str(ROOT / 'config' / 'study_paper.yaml'))
    parser.add_argument('--workers', type=int, default=len(os.sched_getaffinity(0)))
    parser.add_argument('--large-trials', type=int, default=100)
    parser.add_argument('--skip-large', action='store_true')
    parser.add_argument('--json', help='write the figures as JSON here')
    parser.add_argument('--docs', help='update the bench block of this results page')
    args = parser.parse_args()
    os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
    results = {'workers': args.workers, 'cpus': os.cpu_count(),
               'load_average_before': os.getloadavg()}
    with tempfile.TemporaryDirectory(prefix='bench_study_') as tmp:
        cases = [('paper', [])]
        if not args.skip_large:
            cases.append(('large', ['--trials', str(args.large_trials)]))
        cases.append(('pkblc_only', ['--laws', 'pkblc', '--no-figures', '--no-rerun']))
        for name, extra in cases:
            res = run_study(Path(args.config), Path(tmp) / name, args.workers, extra + [])
            batches = res.pop('batches')
            mix = bare(batches, args.workers)
            only = bare([('pkblc',) + b[1:] for b in batches], args.workers)
            ideal = bare(batches, args.workers, noisy=False)
            for (law, *_), sec in zip(batches, mix):
                d = res['per_law'][law]
                d['bare_seconds'] = d.get('bare_seconds', 0.0) + sec
            for key, secs in (('mix', mix), ('pkblc', only), ('ideal', ideal)):
                ceiling = res['robot_steps'] / (sum(secs) / args.workers)
                res[f'bare_{key}_throughput'] = ceiling
                res[f'ratio_{key}'] = ceiling / res['throughput']
                res[f'ratio_{key}_busy'] = ceiling / res['busy_throughput']
            results[name] = res
            print(f'{name:10s} {res["runs"]:6d} runs: command {res["command_seconds"]:7.2f} s, '
                  f'study {res["study_seconds"]:7.2f} s, peak RSS '
                  f'{res["peak_rss_bytes"] / GIB:.2f} GiB, {res["throughput"]:,.0f} '
                  f'robot-steps/s; same-law-mix bare {res["bare_mix_throughput"]:,.0f} '
                  f'({res["ratio_mix"]:.2f}x, {res["ratio_mix_busy"]:.2f}x without pool '
                  f'start-up); ideal-only bound {res["bare_ideal_throughput"]:,.0f} '
                  f'({res["ratio_ideal"]:.2f}x); P-KBLC-only bare '
                  f'{res["bare_pkblc_throughput"]:,.0f} ({res["ratio_pkblc"]:.2f}x)', flush=True)
    results['load_average_after'] = os.getloadavg()
    lines = ['## Benchmark', '',
             f'`python scripts/bench_study.py` on this machine ({results["cpus"]} CPUs, '
             f'{args.workers} workers; load average before '
             f'{results["load_average_before"][0]:.2f}, after '
             f'{results["load_average_after"][0]:.2f}). Command '
             '= the whole `pkblc-study run` (start-up, pool, report, figures, Rerun); study = the '
             'runs alone. Ceiling = the core benchmark\'s bare numpy loops '
             '(`scripts/bench_core.py: BARE`, one hand-written loop per law, shown to end at the '
             'core law\'s poses in the ideal case by `test/unit/test_bench_bare.py`) over the '
             'same batches (law, trajectory, rows x steps) on the same number of processes, '
             'measured in the same run; its time is the loops\' own seconds summed over the '
             'workers. Every study batch holds the rows of all three scenarios (ideal, noise, '
             'noise + slip), so the bare loop draws noise and slip for every row: the same '
             'numpy calls per step as drawing them for the disturbed rows only, and fewer than '
             'masking them. **Same law mix** runs every batch on its own law\'s loop (the '
             'target); **ideal-only bound** runs the same loops without any disturbance (less '
             'work than the study does: an upper bound on the ratio); **P-KBLC only** runs every '
             'batch on the bare unicycle + P-KBLC (the old ceiling, for comparison).', '',
             '| case | runs | command (s) | study (s) | peak RSS (GiB) | robot-steps/s | '
             'same-law-mix ceiling | ceiling / study | without pool start-up | ideal-only bound '
             '| bound / study | P-KBLC-only ceiling | ceiling / study | without pool start-up |',
             '| --- ' + '| ---: ' * 13 + '|']
    for name in ('paper', 'large', 'pkblc_only'):
        if name not in results:
            continue
        r = results[name]
        lines.append(f'| {name} | {r["runs"]} | {r["command_seconds"]:.2f} | '
                     f'{r["study_seconds"]:.2f} | {r["peak_rss_bytes"] / GIB:.2f} | '
                     f'{r["throughput"]:,.0f} | {r["bare_mix_throughput"]:,.0f} | '
                     f'{r["ratio_mix"]:.2f} | {r["ratio_mix_busy"]:.2f} | '
                     f'{r["bare_ideal_throughput"]:,.0f} | {r["ratio_ideal"]:.2f} | '
                     f'{r["bare_pkblc_throughput"]:,.0f} | {r["ratio_pkblc"]:.2f} | '
                     f'{r["ratio_pkblc_busy"]:.2f} |')
    lines += ['', 'Throughputs in robot-steps/s. "Without pool start-up" divides by the '
              'batches\' own wall time (sum over batches / workers), i.e. it leaves out starting '
              'and importing the worker processes. Targets: paper study < 10 s, 12 000 runs '
              '< 2 min, peak memory < 4 GiB, throughput within 2x of the same-law-mix ceiling. '
              'Per-law compute time, paper study (batch wall: the whole work unit, with '
              'disturbances, histories and metrics; bare: that law\'s ceiling on the same '
              'batches):', '']
    lines += _law_table(results['paper'])
    if 'large' in results:
        lines += ['', 'Per-law compute time, 12 000 runs:', ''] + _law_table(results['large'])
    text = '\n'.join(lines) + '\n'
    print(text)
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(results, indent=2) + '\n', encoding='utf-8')
    if args.docs:
        from pkblc_ros.study.docpage import replace_bench
        replace_bench(Path(args.docs), text)
    return 0


if __name__ == '__main__':
    sys.exit(main())
