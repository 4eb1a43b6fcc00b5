"""``pkblc-study``: the paper's Monte Carlo study and the gain tuning, from one YAML file.

::

    pkblc-study run config/study_paper.yaml --out results/paper [--trials N] [--laws a,b]
                [--workers W] [--scheduler tcp://host:8786] [--docs docs/study.md]
    pkblc-study tune [config/tuning.yaml] [--laws a,b] [--workers W] [--scheduler URL]
                     [--apply-defaults]
    pkblc-study sweep config/study_realistic.yaml --out results/sweep [--trials N] [--laws a,b]
                [--docs docs/realistic.md]

``run`` prints the Table-1 summary and writes the results folder. A bad config or option exits with
status 2 and one line on stderr naming the problem, before anything is simulated.
"""
from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from pkblc_ros.errors import ConfigError, PkblcError

PROG = 'pkblc-study'


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line usage error and exit status 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f'{self.prog}: error: {message}\n')


def _integer(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'{text!r} is not an integer') from None
    return value


def _laws(text: str) -> list[str]:
    names = [n.strip() for n in text.split(',') if n.strip()]
    if not names:
        raise argparse.ArgumentTypeError('needs at least one law name')
    return names


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog=PROG, description='Monte Carlo study of the tracking laws (Table 1).')
    sub = parser.add_subparsers(dest='command', required=True, parser_class=_Parser)
    run = sub.add_parser('run', help='run a study and write its results folder')
    run.add_argument('config', help='study YAML, e.g. config/study_paper.yaml')
    run.add_argument('--out', help='results folder (default results/<study.name>)')
    run.add_argument('--trials', type=_integer, help='trials per (law, trajectory, scenario)')
    run.add_argument('--laws', type=_laws, help='comma-separated subset of the config\'s laws')
    run.add_argument('--seed', type=_integer, help='base seed of the noise and slip streams')
    run.add_argument('--workers', type=_integer, help='local worker processes (default: all '
                     'cores)')
    run.add_argument('--scheduler', help='Dask scheduler address, e.g. tcp://host:8786')
    run.add_argument('--no-figures', action='store_true', help='skip Figures 1-3')
    run.add_argument('--no-rerun', action='store_true', help='skip the Rerun recording')
    run.add_argument('--docs', help='also write the results page (Markdown) to this path')
    run.add_argument('--quiet', action='store_true', help='no progress bar, no table')
    sweep = sub.add_parser('sweep', help='RMSE against loop delay and wheel lag per law '
                           '(Figures 4-5, delay margins)')
    sweep.add_argument('config', help='study YAML whose laws and gains are swept, e.g. '
                       'config/study_realistic.yaml')
    sweep.add_argument('--out', help='results folder (default results/sweep)')
    sweep.add_argument('--trials', type=_integer, default=4, help='trials per point (default 4)')
    sweep.add_argument('--laws', type=_laws, help='comma-separated subset of the config\'s laws')
    sweep.add_argument('--workers', type=_integer, help='local worker processes')
    sweep.add_argument('--docs', help='also write the sweep section of this page')
    sweep.add_argument('--quiet', action='store_true', help='no progress bar, no table')
    tune = sub.add_parser('tune', help='tune every law\'s gains (protocol) and freeze them')
    tune.add_argument('config', nargs='?', default='config/tuning.yaml',
                      help='tuning YAML (default config/tuning.yaml)')
    tune.add_argument('--laws', type=_laws, help='tune only these laws')
    tune.add_argument('--workers', type=_integer, help='local worker processes')
    tune.add_argument('--scheduler', help='Dask scheduler address')
    tune.add_argument('--gains-out', help='frozen gains YAML (default: the tuning config\'s)')
    tune.add_argument('--log', help='tuning log Markdown (default: the tuning config\'s)')
    tune.add_argument('--quiet', action='store_true', help='no progress output')
    tune.add_argument('--apply-defaults', action='store_true',
                      help='also write the tuned gains as the defaults of the law classes and of '
                      'config/controller.yaml (next to the tuning config)')
    return parser


def _check_workers(workers: int | None) -> None:
    if workers is not None and workers < 1:
        raise ConfigError(f'--workers with value {workers} must be at least 1')


def _import_early(names: Sequence[str]) -> None:
    """Import modules now if they can be (an error shows where the module is used)."""
    for name in names:
        try:
            importlib.import_module(name)
        except ImportError:
            pass


def _run(args: argparse.Namespace) -> int:
    from pkblc_ros.study.config import load_config
    _check_workers(args.workers)
    config = load_config(args.config).with_overrides(trials=args.trials, laws=args.laws,
                                                     seed=args.seed)
    out = Path(args.out) if args.out else Path('results') / config.study.name
    if out.exists() and not out.is_dir():
        raise ConfigError(f'--out {out} exists and is not a directory')
    from pkblc_ros.study import report
    from pkblc_ros.study.runner import Early, run_study, StudyResult
    later = []            # imported while the workers run (matplotlib and rerun are slow to load)
    draw = config.report.figures and not args.no_figures
    if draw:
        later.append('pkblc_ros.study.figures')
    if config.report.rerun and not args.no_rerun:
        later.append('pkblc_ros.study.rerun_log')
    drawn: list[object] = []

    def trace_figures(part: StudyResult) -> None:   # Figures 1-2 while the other units run
        from pkblc_ros.study import figures
        drawn.extend(figures.write_figures(part, out, slice(0, figures.TRACE_FIGURES)))

    figure_trajectory = config.report.figure_trajectory
    early = Early(wants=lambda unit: unit.trajectory == figure_trajectory,
                  then=trace_figures) if draw else None
    result = run_study(config, workers=args.workers, scheduler=args.scheduler,
                       progress=not args.quiet, idle=lambda: _import_early(later), early=early)
    report.write_report(result, out)
    if draw:
        from pkblc_ros.study import figures
        figures.write_figures(result, out, slice(figures.TRACE_FIGURES if drawn else 0, None))
    if config.report.rerun and not args.no_rerun:
        from pkblc_ros.study import rerun_log
        rerun_log.write_recording(result, out / 'study.rrd')
    if args.docs:
        if config.report.table1_from:   # the realistic study: Table 2 beside the paper's Table 1
            from pkblc_ros.study import realistic_page
            realistic_page.write_page(result, out, Path(args.docs))
        else:
            from pkblc_ros.study import docpage
            docpage.write_page(result, out, Path(args.docs))
    if not args.quiet:
        print(report.table1_markdown(result), end='')
        if config.report.table2:
            from pkblc_ros.study import table2
            t1, src = table2.load_table1(result)
            print('\nTable 2: steady state and transient apart\n')
            print(table2.table2_markdown(result, t1, src), end='')
        runs = len(result.table)
        print(f'{runs} runs in {result.wall_seconds:.2f} s ({result.executor}); results in {out}')
    return 0


def _sweep(args: argparse.Namespace) -> int:
    from pkblc_ros.study.config import load_config
    _check_workers(args.workers)
    if args.trials < 1:
        raise ConfigError(f'--trials with value {args.trials} must be at least 1')
    config = load_config(args.config).with_overrides(laws=args.laws)
    out = Path(args.out) if args.out else Path('results') / 'sweep'
    if out.exists() and not out.is_dir():
        raise ConfigError(f'--out {out} exists and is not a directory')
    from pkblc_ros.study import sweep
    command = f'{PROG} sweep {args.config} --trials {args.trials}' + (
        f' --laws {",".join(args.laws)}' if args.laws else '') + (
        f' --docs {args.docs}' if args.docs else '')
    result, rows = sweep.run_sweep(config, out, trials=args.trials, workers=args.workers,
                                   docs=Path(args.docs) if args.docs else None,
                                   progress=not args.quiet, command=command)
    if not args.quiet:
        print(sweep.margins_markdown(result, rows), end='')
        print(f'{len(result.table)} runs in {result.wall_seconds:.2f} s ({result.executor}); '
              f'results in {out}')
    return 0


def _tune(args: argparse.Namespace) -> int:
    from pkblc_ros.study import tuning
    _check_workers(args.workers)
    cfg = tuning.load_tuning(args.config, laws=args.laws)
    tuning.run_tuning(cfg, workers=args.workers, scheduler=args.scheduler,
                      gains_out=args.gains_out, log_out=args.log, progress=not args.quiet,
                      apply=args.apply_defaults)
    return 0


def _terminate(signum: int, frame: object) -> None:
    raise KeyboardInterrupt   # SIGTERM: unwind, so the worker pool is shut down with us


def main(argv: Sequence[str] | None = None) -> int:
    os.environ.setdefault('MPLBACKEND', 'Agg')
    for name in ('OPENBLAS_NUM_THREADS', 'OMP_NUM_THREADS', 'MKL_NUM_THREADS'):
        os.environ.setdefault(name, '1')   # before numpy loads: one thread is faster here
    parser = build_parser()
    args = parser.parse_args(argv)
    if argv is None:   # the console script: SIGTERM unwinds like Ctrl-C
        signal.signal(signal.SIGTERM, _terminate)
    try:
        return {'run': _run, 'sweep': _sweep, 'tune': _tune}[args.command](args)
    except ConfigError as err:
        print(f'{PROG}: error: {err}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f'{PROG}: interrupted', file=sys.stderr)
        return 130
    except PkblcError as err:
        print(f'{PROG}: error: {err}', file=sys.stderr)
        return 1
    except Exception as err:  # noqa: BLE001 - main(): one line, no traceback
        print(f'{PROG}: error: {type(err).__name__}: {err}', file=sys.stderr)
        return 1


if __name__ == '__main__':
    sys.exit(main())
