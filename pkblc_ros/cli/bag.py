"""``pkblc-bag``: metrics of recorded runs, recovery of killed recordings, Rerun / PNG views.

::

    pkblc-bag metrics BAG... [--json] [--csv FILE] [--odom-topic T] [--truth-topic T]
                     [--reference-topic T] [--cmd-topic T] [--tracking-topic T] [--tolerance M]
    pkblc-bag recover BAG [--no-backup]
    pkblc-bag view BAG [--save FILE.rrd] [--png FILE.png] [--spawn] [--tolerance M]

Exit status: 0 on success, 2 on a usage error or a bag that cannot be used (one line on stderr).
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
from typing import NoReturn
from collections.abc import Sequence
from pathlib import Path

from pkblc_ros import topics
from pkblc_ros.core.metrics import METRIC_NAMES, MetricParams
from pkblc_ros.errors import PkblcError

PROG = 'pkblc-bag'


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:   # one line, exit 2 (argparse prints usage too)
        print(f'{self.prog}: error: {message}', file=sys.stderr)
        raise SystemExit(2)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog=PROG, description='Metrics, recovery and views of pkblc_ros MCAP bags.')
    sub = p.add_subparsers(dest='command', required=True, parser_class=_Parser)
    m = sub.add_parser('metrics', help='every metric of core.metrics for each bag; Table 1')
    m.add_argument('bags', nargs='+', metavar='BAG', help='bag directories or .mcap files')
    m.add_argument('--json', action='store_true', help='print JSON instead of text')
    m.add_argument('--csv', metavar='FILE', help='also write one CSV row per bag')
    m.add_argument('--odom-topic', default=topics.ODOM)
    m.add_argument('--truth-topic', default=topics.GROUND_TRUTH)
    m.add_argument('--reference-topic', default=topics.REFERENCE_PATH)
    m.add_argument('--cmd-topic', default=topics.CMD_VEL)
    m.add_argument('--tracking-topic', default=topics.TRACKING)
    m.add_argument('--tolerance', type=float, default=MetricParams().tolerance,
                   help='tolerance band [m] (default %(default)s)')
    m.add_argument('--accept-fraction', type=float, default=MetricParams().accept_fraction)
    r = sub.add_parser('recover', help='rebuild truncated MCAP files from their finished chunks')
    r.add_argument('bag', metavar='BAG')
    r.add_argument('--no-backup', action='store_true',
                   help='do not keep the truncated originals as <file>.truncated')
    v = sub.add_parser('view', help='a Rerun recording (.rrd) and/or a PNG of one bag')
    v.add_argument('bag', metavar='BAG')
    v.add_argument('--save', metavar='FILE.rrd', help='write a Rerun recording')
    v.add_argument('--png', metavar='FILE.png', help='write a matplotlib figure')
    v.add_argument('--spawn', action='store_true', help='open a live Rerun viewer')
    v.add_argument('--tolerance', type=float, default=MetricParams().tolerance)
    for sp in (m, v):
        sp.add_argument('--quiet', action='store_true', help=argparse.SUPPRESS)
    return p


def _metrics(args: argparse.Namespace) -> int:
    from pkblc_ros.offline.metrics import bag_metrics, BagTopics, check_topics, format_runs
    from pkblc_ros.offline.metrics import format_table
    params = MetricParams(tolerance=args.tolerance, accept_fraction=args.accept_fraction)
    tp = BagTopics(odom=args.odom_topic, truth=args.truth_topic,
                   reference=args.reference_topic, cmd=args.cmd_topic,
                   tracking=args.tracking_topic)
    check_topics(tp)
    records = bag_metrics(args.bags, tp, params)
    if args.csv:
        keys = ['bag', 'path', 'law', 'trajectory', 'scenario', 'seed', 'trial', 'samples', 'dt',
                'pose_source']
        with open(args.csv, 'w', newline='', encoding='utf-8') as f:
            w = csv.writer(f)
            w.writerow(keys + list(METRIC_NAMES))
            for rec in records:
                w.writerow([rec[k] for k in keys] + [rec['metrics'][k] for k in METRIC_NAMES])
    if args.json:
        print(json.dumps({'runs': records, 'tolerance': params.tolerance,
                          'accept_fraction': params.accept_fraction}, indent=2))
    else:
        print(format_runs(records))
        print()
        print(format_table(records))
        print(f'(acceptance: at least {100 * params.accept_fraction:g} % of the samples within '
              f'{params.tolerance:g} m; our rule, the paper defines none)')
    return 0


def _recover(args: argparse.Namespace) -> int:
    from pkblc_ros.offline.recover import recover
    results = recover(args.bag, keep_original=not args.no_backup)
    for r in results:
        print(r.report(), file=sys.stderr if r.truncated else sys.stdout)
    return 0


def _view(args: argparse.Namespace) -> int:
    from pkblc_ros.errors import ConfigError
    from pkblc_ros.offline.metrics import load_run
    from pkblc_ros.offline.view import view_data, write_png, write_rrd
    if not (args.save or args.png or args.spawn):
        raise ConfigError('view needs --save FILE.rrd, --png FILE.png or --spawn')
    data = view_data(load_run(args.bag), tolerance=args.tolerance)
    if args.save or args.spawn:
        write_rrd(data, Path(args.save) if args.save else None, spawn=args.spawn)
    if args.png:
        write_png(data, Path(args.png))
    written = [x for x in (args.save, args.png) if x]
    if written:
        print('wrote ' + ', '.join(written))
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return {'metrics': _metrics, 'recover': _recover, 'view': _view}[args.command](args)
    except PkblcError as err:
        print(f'{PROG} {args.command}: error: {err}'.splitlines()[0], file=sys.stderr)
        return 2
    except OSError as err:
        print(f'{PROG} {args.command}: error: {err}'.splitlines()[0], file=sys.stderr)
        return 2
    except Exception as err:  # noqa: BLE001 (a damaged bag must never print a traceback)
        print(f'{PROG} {args.command}: error: {type(err).__name__}: {err}'.splitlines()[0],
              file=sys.stderr)
        return 2


if __name__ == '__main__':
    sys.exit(main())
