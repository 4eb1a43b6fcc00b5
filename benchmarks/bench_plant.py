"""Benchmark of the realistic plant and the EKF beside bare numpy ceilings (protocol v3).

Prints the throughput of ``core.sim.simulate`` with the ``realistic`` plant (P-KBLC; delays, rate
limit, wheel lag, true geometry, encoder odometry, wheel slip) at N robots beside the same loop
written out by hand (``benchmarks.bare_plant.bare_plant_pkblc``), and of the batched EKF
(``core.ekf.BatchEkf``: predict every step, a 1 Hz fix) beside its plain-array version
(``bare_ekf``), with the ratio ceiling / figure (target: <= 2). Figures, never assertions: run
it on a quiet machine.

    python -m benchmarks.bench_plant [--n 10000] [--steps 2000] [--repeats 3] [--quick]
                                     [--docs docs/benchmarks.md]
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np

from benchmarks import docpage
from benchmarks.bare_plant import bare_ekf, bare_plant_pkblc, REALISTIC, ROBOT
from pkblc_ros.core.disturbances import Disturbances, make_scenario
from pkblc_ros.core.ekf import BatchEkf
from pkblc_ros.core.laws import make_law
from pkblc_ros.core.plant import PlantParams
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.trajectories import make_trajectory


def plant_rate(n: int, steps: int) -> float:
    """Robot-steps per second of ``simulate`` with the realistic plant and slip (no records)."""
    traj = make_trajectory('figure_eight')
    dist = Disturbances(make_scenario('noise_slip').replace(noise=False),
                        trajectory='figure_eight', trials=range(n))
    pose0 = initial_pose(traj, LoopParams(), n)
    t0 = time.perf_counter()
    simulate(make_law('pkblc', robot=ROBOT), traj, pose0, disturbances=dist, robot=ROBOT,
             steps=steps, record='none', plant=REALISTIC)
    return n * steps / (time.perf_counter() - t0)


def ekf_rates(n: int, steps: int) -> tuple[float, float]:
    """(core, bare) robot-steps per second of the EKF on the same random inputs and fixes."""
    plant = PlantParams(odometry='encoders', estimator='ekf')
    rng = np.random.default_rng(0)
    every = plant.fix_steps(0.02)
    pose0 = rng.normal(size=(n, 3))
    inputs = np.stack([rng.uniform(0.0, 0.02, (steps, n)), rng.normal(0, 0.5, (steps, n))],
                      axis=2)
    fixes = pose0 + rng.normal(0, 0.05, (steps // every + 1, n, 3))
    ekf = BatchEkf(pose0, plant, 0.02)
    t0 = time.perf_counter()
    for k in range(steps):
        if k % every == 0:
            ekf.correct(k, k, fixes[k // every])
        ekf.predict(k, inputs[k, :, 0], inputs[k, :, 1])
    core = n * steps / (time.perf_counter() - t0)
    bare = bare_ekf(pose0, inputs, fixes, every, plant, 0.02)[0]
    return core, bare


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--n', type=int, default=10_000, help='robots per batch')
    ap.add_argument('--steps', type=int, default=2000, help='steps of the plant run')
    ap.add_argument('--ekf-steps', type=int, default=500, help='steps of the EKF run')
    ap.add_argument('--repeats', type=int, default=3,
                    help='runs of each measure, core and ceiling alternating; the median is '
                    'reported (the first run of a process pays its page faults)')
    ap.add_argument('--quick', action='store_true', help='N = 1000, 200 steps (a smoke run)')
    ap.add_argument('--docs', metavar='PAGE', help='write the section "plant" of this page')
    args = ap.parse_args(argv)
    n, steps, ekf_steps = ((1000, 200, 100) if args.quick
                           else (args.n, args.steps, args.ekf_steps))
    host = docpage.machine()
    print(f'{host}; N = {n}')
    reps = 1 if args.quick else max(1, args.repeats)
    runs = [(plant_rate(n, steps), bare_plant_pkblc(n, steps, True)[0]) for _ in range(reps)]
    sim, bare = (statistics.median(r[i] for r in runs) for i in (0, 1))
    runs = [ekf_rates(n, ekf_steps) for _ in range(reps)]
    core_ekf, bare_e = (statistics.median(r[i] for r in runs) for i in (0, 1))
    nn = f'{n:,}'.replace(',', ' ')
    rows = [docpage.Row(f'realistic plant + P-KBLC, N = {nn}, {steps} steps', sim, bare,
                        'robot-steps/s', 'the same plant and law as one numpy loop'),
            docpage.Row(f'EKF predict + 1 Hz fix, N = {nn}, {ekf_steps} steps', core_ekf, bare_e,
                        'robot-steps/s', 'the same filter as plain arrays')]
    docpage.publish(
        args.docs, 'plant', 'Realistic plant and EKF against bare numpy loops',
        'benchmarks.bench_plant', host, rows,
        'Plant: `core.sim.simulate(..., plant=REALISTIC)` (40 ms sensing, 20 ms actuation delay, '
        'rate limits 1 m/s^2 and 4 rad/s^2, 80 ms wheel lag, radius and separation errors, '
        '4096-tick encoders, slip) on the figure-eight, no records; ceiling '
        '`benchmarks/bare_plant.py` (test/unit/test_bench_plant.py proves both compute the same). '
        'The core draws its slip from one seeded stream per trial (common random numbers '
        'across laws), the bare loop from one generator: at large N that draw is a large share '
        'of the plant step. EKF: `core.ekf.BatchEkf` against the same filter without its '
        f'history buffer. Each figure is the median of {reps} runs, core and ceiling alternating. '
        'Target: ratio <= 2.')
    return 0


if __name__ == '__main__':
    sys.exit(main())
