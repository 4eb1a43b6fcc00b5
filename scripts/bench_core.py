#!/usr/bin/env python3
"""Benchmark of the core: per-law step cost and closed-loop throughput beside a bare numpy ceiling.

Prints, per law, the cost of one control step for N = 1 (microseconds, median) and the simulator's
throughput for N = 1, 100, 10 000 (robot-steps per second), and a hand-written numpy loop of the
unicycle + P-KBLC (no framework, no histories) measured in the same run as the ceiling, with the
ratios. Figures, never assertions: run it on a quiet machine.

    python scripts/bench_core.py [--steps 400] [--laws pkblc,lqr] [--quick]
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np

from pkblc_ros.core.disturbances import Disturbances, make_scenario
from pkblc_ros.core.laws import LAW_NAMES, make_law, Reference
from pkblc_ros.core.sim import initial_pose, LoopParams, simulate
from pkblc_ros.core.trajectories import make_trajectory


def bare_loop(n: int, steps: int, noisy: bool, dt: float = 0.02) -> float:
    """Unicycle + nominal-structure P-KBLC with the protocol's gains, by hand; robot-steps/s."""
    traj = make_trajectory('figure_eight')
    t = np.arange(steps) * dt
    ref = traj.sample(t)
    xr, yr, thr, vr, wr = (np.asarray(a).tolist()
                           for a in (ref.x, ref.y, ref.theta, ref.v, ref.omega))
    pose = initial_pose(traj, LoopParams(), n)
    x, y, th = pose[:, 0].copy(), pose[:, 1].copy(), pose[:, 2].copy()
    rng = np.random.default_rng(0)
    slip = rng.uniform(0.05, 0.25, size=(n, 2))
    kx0, kx1, ky, kt0, kt1 = 1.5, 1.0, 25.0, 8.0, 2.0
    t0 = time.perf_counter()
    for k in range(steps):
        if noisy:
            nz = rng.standard_normal((3, n)) * 0.02
            xm, ym, tm = x + nz[0], y + nz[1], th + nz[2]
        else:
            xm, ym, tm = x, y, th
        c, s = np.cos(tm), np.sin(tm)
        dx, dy = xr[k] - xm, yr[k] - ym
        ex = c * dx + s * dy
        ey = c * dy - s * dx
        et = np.mod(thr[k] - tm + np.pi, 2 * np.pi) - np.pi
        v = vr[k] * np.cos(et) + (kx0 + kx1 * np.abs(ex)) * ex
        w = wr[k] + vr[k] * (ky * ey + (kt0 + kt1 * np.abs(et)) * np.sin(et))
        v = np.clip(v, -1.0, 1.0)
        w = np.clip(w, -2.5, 2.5)
        if noisy:
            sl = np.clip(slip + 0.05 * rng.standard_normal((n, 2)), 0.0, 0.9)
            v = v * (1.0 - sl[:, 0])
            w = w * (1.0 - sl[:, 1])
        h = 0.5 * dt * w
        cc = dt * v * np.sinc(h / np.pi)
        x = x + cc * np.cos(th + h)
        y = y + cc * np.sin(th + h)
        th = th + 2.0 * h
    return n * steps / (time.perf_counter() - t0)


def sim_rate(law_name: str, n: int, steps: int, scenario: str) -> float:
    traj = make_trajectory('figure_eight')
    law = make_law(law_name)
    pose0 = initial_pose(traj, LoopParams(), n)
    dist = (Disturbances(make_scenario(scenario), trajectory='figure_eight', trials=range(n))
            if scenario != 'ideal' else None)
    t0 = time.perf_counter()
    simulate(law, traj, pose0, disturbances=dist, steps=steps, record='none')
    return n * steps / (time.perf_counter() - t0)


def step_cost_us(law_name: str, n: int = 1, repeats: int = 300) -> float:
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
    ap.add_argument('--laws', default=','.join(LAW_NAMES))
    ap.add_argument('--quick', action='store_true', help='N = 10 000 only for pkblc')
    args = ap.parse_args(argv)
    laws = [s for s in args.laws.split(',') if s]
    steps = args.steps
    print(f'numpy {np.__version__}, python {sys.version.split()[0]}, {steps} steps per run')
    ceil_ideal = bare_loop(10_000, steps, noisy=False)
    ceil_noisy = bare_loop(10_000, steps, noisy=True)
    print(f'bare numpy loop (unicycle + P-KBLC), N = 10 000: {ceil_ideal:,.0f} robot-steps/s '
          f'ideal, {ceil_noisy:,.0f} with noise and slip')
    print()
    head = (f'{"law":<22} {"step N=1 [us]":>14} {"N=1 [steps/s]":>14} {"N=100":>12} '
            f'{"N=10k ideal":>12} {"ratio":>6} {"N=10k n+s":>12} {"ratio":>6}')
    print(head)
    print('-' * len(head))
    for name in laws:
        cost = step_cost_us(name)
        r1 = sim_rate(name, 1, steps, 'ideal')
        r100 = sim_rate(name, 100, steps, 'ideal')
        big = (name == 'pkblc') or not args.quick
        n_big = 10_000 if name != 'mpc_grid' else 1_000
        r_i = sim_rate(name, n_big, steps if name != 'mpc_grid' else 100, 'ideal') if big else 0.0
        r_n = (sim_rate(name, n_big, steps if name != 'mpc_grid' else 100, 'noise_slip')
               if big else 0.0)
        tag = '' if n_big == 10_000 else ' (N=1k)'

        def cell(rate: float, ceiling: float) -> str:
            return (f'{rate:>12,.0f} {ceiling / rate:>6.2f}' if rate else f'{"-":>12} {"-":>6}')
        print(f'{name:<22} {cost:>14.1f} {r1:>14,.0f} {r100:>12,.0f} {cell(r_i, ceil_ideal)} '
              f'{cell(r_n, ceil_noisy)}{tag}')
    if 'mpc_grid' in laws:
        per = step_cost_us('mpc_grid', n=1000, repeats=40)
        print(f'\nmpc_grid batched (N = 1000): {per:.1f} us per robot-step (target < 60)')
    print('\nratio = bare ceiling / simulator throughput (target for pkblc at N = 10 000: <= 2)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
