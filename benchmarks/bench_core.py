"""Benchmark of the core: per-law step cost and closed-loop throughput beside bare numpy ceilings.

Prints, per law, the cost of one control step for N = 1 (microseconds, median), the simulator's
throughput for N = 1, 100, 10 000 (robot-steps per second) and, measured in the same run, that
law's bare numpy ceiling (:data:`benchmarks.bare.BARE`: the same law written out by hand as one
numpy loop with the unicycle), with the ratio ceiling / simulator. Figures, never assertions:
run it on a quiet machine.

    python -m benchmarks.bench_core [--steps 2000] [--laws pkblc,lqr | --laws all] [--quick]
                                    [--docs docs/benchmarks.md]

The default law set is every law but the sampling and solver ones (``mppi``, ``nmpc``): they pay
per robot, so their throughput runs at N = 100 take minutes; ``benchmarks.bench_laws`` times
their steps at N = 1, and ``--laws mppi,nmpc`` (or ``all``) runs them here too.
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time

from benchmarks import docpage
from benchmarks.bare import BARE
from pkblc_ros.core.disturbances import Disturbances, make_scenario
from pkblc_ros.core.laws import LAW_NAMES, make_law, Reference
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.trajectories import make_trajectory

PER_ROBOT = ('mppi', 'nmpc')
"""Laws whose step costs per robot (sampling, a solver): left out of the default set."""
DEFAULT_LAWS = tuple(name for name in LAW_NAMES if name not in PER_ROBOT)


def sim_rate(law_name: str, n: int, steps: int, scenario: str) -> float:
    """Robot-steps per second of ``simulate`` (figure-eight, no records)."""
    traj = make_trajectory('figure_eight')
    law = make_law(law_name)
    pose0 = initial_pose(traj, LoopParams(), n)
    dist = (Disturbances(make_scenario(scenario), trajectory='figure_eight', trials=range(n))
            if scenario != 'ideal' else None)
    t0 = time.perf_counter()
    simulate(law, traj, pose0, disturbances=dist, steps=steps, record='none')
    return n * steps / (time.perf_counter() - t0)


def step_cost_us(law_name: str, n: int = 1, repeats: int = 300) -> float:
    """Median microseconds per robot of one ``Law.step`` for ``n`` robots."""
    traj = make_trajectory('figure_eight')
    law = make_law(law_name)
    pose = initial_pose(traj, LoopParams(), n)
    state = law.init_state(n)
    samples = []
    for j in range(repeats):
        t = 5.0 + 0.02 * j
        ref = Reference.of(traj, t)
        t0 = time.perf_counter()
        _, state = law.step(t, pose, ref, state, 0.02)
        samples.append(time.perf_counter() - t0)
    return 1e6 * statistics.median(samples[repeats // 10:]) / n


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--steps', type=int, default=2000,
                    help='steps per throughput run (2000 = a 40 s protocol run)')
    ap.add_argument('--laws', default=','.join(DEFAULT_LAWS),
                    help='comma-separated law names, or all (default: every law but '
                         + ', '.join(PER_ROBOT) + ')')
    ap.add_argument('--quick', action='store_true', help='N = 10 000 only for pkblc')
    ap.add_argument('--docs', metavar='PAGE', help='write the section "core" of this page')
    args = ap.parse_args(argv)
    laws = list(LAW_NAMES) if args.laws == 'all' else [s for s in args.laws.split(',') if s]
    unknown = [name for name in laws if name not in LAW_NAMES]
    if unknown:
        ap.error(f'unknown law {", ".join(unknown)} (known: {", ".join(LAW_NAMES)})')
    steps = args.steps
    host = docpage.machine()
    print(f'{host}; {steps} steps per run')
    print('bare = that law\'s hand-written numpy loop (benchmarks.bare.BARE), same N and steps, '
          'same run; ratio = bare / simulator')
    print()
    head = (f'{"law":<22} {"step N=1 [us]":>14} {"N=1 [steps/s]":>14} {"N=100":>12} '
            f'{"N=10k ideal":>12} {"bare":>12} {"ratio":>6} {"N=10k n+s":>12} {"bare":>12} '
            f'{"ratio":>6}')
    print(head)
    print('-' * len(head))
    rows: list[docpage.Row] = []
    for name in laws:
        cost = step_cost_us(name)
        r1 = sim_rate(name, 1, steps, 'ideal')
        r100 = sim_rate(name, 100, steps, 'ideal')
        big = name in BARE and (name == 'pkblc' or not args.quick)   # a law with a ceiling
        n_big, s_big = (10_000, steps) if name != 'mpc_grid' else (1_000, min(steps, 100))
        cells = []
        for scenario, noisy in (('ideal', False), ('noise_slip', True)):
            if big:
                rate = sim_rate(name, n_big, s_big, scenario)
                ceiling = BARE[name](n_big, s_big, noisy)[0]
                cells.append(f'{rate:>12,.0f} {ceiling:>12,.0f} {ceiling / rate:>6.2f}')
                rows.append(docpage.Row(
                    f'`{name}`, N = ' + f'{n_big:,}'.replace(',', ' ') + f', {s_big} steps, '
                    f'{scenario}',
                    rate, ceiling, 'robot-steps/s', "the law's bare numpy loop"))
            else:
                cells.append(f'{"-":>12} {"-":>12} {"-":>6}')
        tag = '' if n_big == 10_000 else f' (N=1k, {s_big} steps)'
        print(f'{name:<22} {cost:>14.1f} {r1:>14,.0f} {r100:>12,.0f} {cells[0]} {cells[1]}{tag}')
    print()
    docpage.publish(
        args.docs, 'core', 'Core simulator against the bare numpy loops', 'benchmarks.bench_core',
        host, rows,
        'Simulator: `core.sim.simulate` on the figure-eight, no records. Ceiling: the same law '
        'hand-written as one numpy loop with the unicycle (`benchmarks/bare.py`), the same N, '
        'steps and disturbances, measured in the same run. The simulator saturates and '
        'integrates through compiled loops (numba, the same bits) where the ceiling is numpy, so '
        'a ratio below 1 is possible. Target: ratio <= 2.')
    return 0


if __name__ == '__main__':
    sys.exit(main())
