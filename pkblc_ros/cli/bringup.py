"""``pkblc-bringup``: the closed loop over ROS without the ros2 CLI, beside the core simulation.

    pkblc-bringup --law pkblc --trajectory figure_eight --scenario noise_slip --mode lockstep
    pkblc-bringup --law lqr --mode realtime --rate 50 --steps 1000 --set lqr.q_y=30

Starts ``reference``, ``controller`` (and any extra process, e.g. the recorder, waiting until it is
ready) and then ``kinematic_sim`` as separate processes on a loopback-only DDS
(``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` unless ``--discovery-range`` says otherwise) and on
the caller's ``ROS_DOMAIN_ID`` (or a free one claimed for the run). It stops every process
cleanly when the trajectory ends, computes the run's metrics with :mod:`pkblc_ros.core.metrics`
from the simulator's report (true poses, commands) and the controller's ``~/tracking`` (saturation
flags, collected here) and prints them beside the core simulation of the same seed.

In lock-step the controller's reference is the core trajectory itself (its ``trajectory``
parameter: pose, v_d and omega_d exact at every step), so the run equals the core simulation;
``--reference path`` has it track the reference node's ``reference/path`` instead, a spline through
the trajectory's samples (about 1e-7 off in v_d and omega_d, which quantised encoders can carry
into micrometres). The reference node publishes the path in either case.
Exit status: 0 when every process ended cleanly, 1 otherwise, 2 on a usage or config error.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, IO, NoReturn, TYPE_CHECKING

import numpy as np
import yaml

from pkblc_ros import topics
from pkblc_ros.core.laws import LAW_NAMES
from pkblc_ros.core.metrics import METRIC_NAMES, run_record, sim_metrics
from pkblc_ros.core.params import Params
from pkblc_ros.core.sim import simulate
from pkblc_ros.core.trajectories import TRAJECTORIES
from pkblc_ros.dds import claim_domain  # noqa: F401 (re-exported)
from pkblc_ros.errors import ConfigError, PkblcError
from pkblc_ros.runconfig import parse_sets, resolve_run, RunConfig, scenario_names

if TYPE_CHECKING:
    from pkblc_ros.ros.collector import Collector

MODULES = {
    'reference': 'pkblc_ros.ros.reference_node',
    'controller': 'pkblc_ros.ros.controller_node',
    'kinematic_sim': 'pkblc_ros.ros.kinematic_sim_node',
    'recorder': 'pkblc_ros.ros.recorder_node',
    'estimator': 'pkblc_ros.ros.estimator_node',
}
DISCOVERY_RANGES = ('LOCALHOST', 'SUBNET', 'SYSTEM_DEFAULT', 'OFF')


@dataclasses.dataclass
class Extra:
    """An extra process started before the simulator (e.g. the bag recorder).

    ``ready_file``: the bring-up waits until this file exists (the process writes it once it is
    ready); ``odom_subscribers``, ``truth_subscribers``: how many odometry and ground-truth
    subscriptions it adds; ``matched_file``: a file it writes once its subscriptions have matched
    the simulator's publishers (its side of the match). The simulator waits for all of them before
    step 0, so nothing of step 0 is missed. ``sim_params``, ``controller_params``: added to those
    nodes' parameters (e.g. deeper publisher histories for a recorder).
    """

    name: str
    module: str
    params: dict[str, Any]
    ready_file: str = ''
    odom_subscribers: int = 0
    ready_timeout: float = 30.0
    truth_subscribers: int = 0
    matched_file: str = ''
    sim_params: dict[str, Any] = dataclasses.field(default_factory=dict)
    controller_params: dict[str, Any] = dataclasses.field(default_factory=dict)


RECORD_DEPTH = 1000
"""Publisher history depth of the recorded topics of the simulator and the controller with a
recorder: a lock-step run outpaces a recorder on a loaded machine, and a keep-last writer
overwrites what its reader has not acknowledged yet (the default depth is 10)."""


def recorder_extra(output: str, metadata: dict[str, Any], *, ready_dir: str,
                   params: dict[str, Any] | None = None) -> Extra:
    """The recorder as an :class:`Extra` (``--record DIR``): bag ``output``, run metadata.

    The bring-up's controller publishes TwistStamped, hence ``stamped``.
    """
    ready = str(Path(ready_dir) / 'recorder.ready')
    matched = str(Path(ready_dir) / 'recorder.matched')
    merged = {'output': output, 'metadata_json': json.dumps(metadata, sort_keys=True),
              'ready_file': ready, 'stamped': True, **(params or {})}
    recorded = merged.get('topics') or [topics.ODOM, topics.GROUND_TRUTH]   # the default has both
    # the simulator's topics: it starts after the recorder, which must have matched it first
    match = [t for t in (topics.ODOM, topics.GROUND_TRUTH) if t in recorded]
    if match:
        merged.update(matched_file=matched, match_topics=match)
    deep = {f'qos_overrides./{t}.publisher.depth': RECORD_DEPTH
            for t in (topics.ODOM, topics.GROUND_TRUTH, topics.CLOCK.lstrip('/'))}
    return Extra(name='recorder', module=MODULES['recorder'], params=merged, ready_file=ready,
                 odom_subscribers=int(topics.ODOM in recorded),
                 truth_subscribers=int(topics.GROUND_TRUTH in recorded),
                 matched_file=matched if match else '', sim_params=deep,
                 controller_params={f'qos_overrides./{topics.CMD_VEL}.publisher.depth':
                                    RECORD_DEPTH})


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line on stderr and exit status 2."""

    def error(self, message: str) -> NoReturn:
        print(f'{self.prog}: error: {message}', file=sys.stderr)
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog='pkblc-bringup',
        description='Run sim + reference + controller as ROS processes and compare the run with '
                    'the core simulation of the same seed.')
    p.add_argument('--law', default='pkblc', help=f'one of: {", ".join(LAW_NAMES)}')
    p.add_argument('--trajectory', default='figure_eight',
                   help=f'one of: {", ".join(TRAJECTORIES)}')
    p.add_argument('--scenario', default='noise_slip',
                   help=f'one of: {", ".join(scenario_names())}')
    p.add_argument('--mode', default='lockstep', help='lockstep or realtime')
    p.add_argument('--reference', default=None,
                   help="the controller's reference: trajectory (the core trajectory itself, "
                        'evaluated exactly at each step; lock-step only, its default) or path '
                        "(the reference node's reference/path, a spline through the "
                        "trajectory's samples; real time's default)")
    p.add_argument('--rate', type=float, default=None,
                   help='control rate in Hz (dt = 1 / rate; default 1 / loop.dt = 50)')
    p.add_argument('--seed', type=int, default=0, help='base seed of the disturbance streams')
    p.add_argument('--trial', type=int, default=0, help='trial index')
    p.add_argument('--steps', type=int, default=0, help='steps to run (0 = the whole trajectory)')
    p.add_argument('--set', dest='sets', action='append', default=[], metavar='NAME=VALUE',
                   help='override a gain or protocol value, e.g. pkblc.k_y=30, robot.v_max=0.8, '
                        'scenario.sigma_xy=0.01, figure_eight.period=30 (repeatable)')
    p.add_argument('--discovery-range', default='LOCALHOST',
                   help='ROS_AUTOMATIC_DISCOVERY_RANGE of the processes (default LOCALHOST)')
    p.add_argument('--timeout', type=float, default=0.0,
                   help='give up after this many seconds (default: 60 s + 3 x the run length)')
    p.add_argument('--json', metavar='FILE', help='write both metric sets and run facts as JSON')
    p.add_argument('--log-dir', metavar='DIR', help='keep every process log in DIR')
    p.add_argument('--quiet', action='store_true', help='print only the metric table')
    p.add_argument('--record', metavar='DIR',
                   help='also record the run with the recorder into the bag directory DIR '
                        "(must not exist) and print the bag's metrics beside the core's")
    return p


# ---- environment ------------------------------------------------------------------------------
def ros_env(discovery_range: str) -> dict[str, str]:
    """The environment of every process of the run (also applied to this process)."""
    if discovery_range not in DISCOVERY_RANGES:
        raise ConfigError(f'--discovery-range {discovery_range!r} must be one of '
                          f'{", ".join(DISCOVERY_RANGES)}')
    env = dict(os.environ)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = discovery_range
    dom = env.get('ROS_DOMAIN_ID', '').strip()
    if not dom:
        env['ROS_DOMAIN_ID'] = str(claim_domain())
    elif not dom.isdigit():
        raise ConfigError(f'ROS_DOMAIN_ID {dom!r} must be an integer')
    env['PYTHONUNBUFFERED'] = '1'
    return env


def _ros_value(value: Any) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else str(value)
    if isinstance(value, str):
        if not value:
            return "''"
        try:   # ROS parses a -p value as YAML: quote a string that would not read back as itself
            same = yaml.safe_load(value) == value
        except yaml.YAMLError:
            same = False
        return value if same else "'" + value.replace("'", "''") + "'"
    return str(value)


def ros_args(params: dict[str, Any]) -> list[str]:
    out = ['--ros-args']
    for name, value in params.items():
        out += ['-p', f'{name}:={_ros_value(value)}']
    return out


def _prefixed(prefix: str, params: Params) -> dict[str, Any]:
    return {f'{prefix}.{k}': v for k, v in params.as_dict().items()}


# ---- the run ----------------------------------------------------------------------------------
@dataclasses.dataclass
class Plan:
    """What to start, with which parameters."""

    cfg: RunConfig
    mode: str
    dt: float
    steps: int
    report: str
    reference: dict[str, Any]
    controller: dict[str, Any]
    sim: dict[str, Any]
    estimator: dict[str, Any] | None = None


def make_plan(args: argparse.Namespace, work: str, extras: Sequence[Extra]) -> Plan:
    if args.mode not in ('lockstep', 'realtime'):
        raise ConfigError(f'--mode {args.mode!r} must be lockstep or realtime')
    sets = parse_sets(args.sets)
    if args.rate is not None:
        if not (math.isfinite(args.rate) and args.rate > 0.0):
            raise ConfigError(f'--rate {args.rate!r} must be a positive number of Hz')
        sets['loop.dt'] = 1.0 / args.rate
    if args.steps < 0:
        raise ConfigError(f'--steps {args.steps} must be >= 0')
    cfg = resolve_run(args.law, args.trajectory, args.scenario, seed=args.seed, trial=args.trial,
                      sets=sets)
    dt = cfg.loop.dt
    lockstep = args.mode == 'lockstep'
    traj_params = cfg.describe()['trajectory_params']
    shape = {f'{cfg.trajectory_name}.{k}': v for k, v in traj_params.items()}
    report = str(Path(work) / 'sim_report.json')
    steps = args.steps
    reference = {'trajectory': cfg.trajectory_name, 'start': 'zero' if lockstep else 'first_odom',
                 'spacing': dt, **shape}
    source = args.reference or ('trajectory' if lockstep else 'path')
    if source not in ('trajectory', 'path'):
        raise ConfigError(f'--reference {source!r} must be trajectory or path')
    if source == 'trajectory' and not lockstep:
        raise ConfigError('--reference trajectory runs in lockstep mode only (real time takes '
                          'reference/path, started on the first odometry)')
    builtin = ({'trajectory': cfg.trajectory_name, 'trajectory_start': 'zero', **shape}
               if source == 'trajectory' else {})
    controller = {'law': cfg.law, 'mode': args.mode, 'rate_hz': 1.0 / dt, 'dt': dt,
                  'enable_stamped_cmd_vel': True,
                  'report_path': str(Path(work) / 'controller_report.json'), **builtin,
                  **_prefixed(cfg.law, cfg.law_params), **_prefixed('robot', cfg.robot)}
    for e in extras:
        controller.update(e.controller_params)
    # the controller (+ the reference in real time: it starts on the announced step 0)
    odom_subs = 1 + (0 if lockstep else 1) + sum(e.odom_subscribers for e in extras)
    sim = {'mode': args.mode, 'trajectory': cfg.trajectory_name, 'scenario': cfg.scenario_name,
           'seed': cfg.seed, 'trial': cfg.trial, 'dt': dt, 'rate_hz': 1.0 / dt, 'steps': steps,
           'use_clock': lockstep, 'wait_for_subscribers': odom_subs,
           'wait_for_truth_subscribers': sum(e.truth_subscribers for e in extras),
           'wait_for_file': os.pathsep.join(e.matched_file for e in extras if e.matched_file),
           'cmd_input': 'twist_stamped', 'exit_on_end': True, 'report_path': report,
           'sync_to_reference': not lockstep,
           'initial_dx': cfg.loop.initial_dx, 'initial_dy': cfg.loop.initial_dy,
           'initial_dtheta': cfg.loop.initial_dtheta, **_prefixed('robot', cfg.robot),
           **_prefixed('scenario', cfg.scenario), **_prefixed('plant', cfg.plant), **shape}
    for e in extras:
        sim.update(e.sim_params)
    estimator = None
    if cfg.plant.estimator == 'ekf':      # the EKF over ROS; the controller reads its estimate
        estimator = {'dt': dt, **_prefixed('plant', cfg.plant)}
        sim['wait_for_sensor_subscribers'] = 1          # its imu and fix, matched before step 0
    return Plan(cfg=cfg, mode=args.mode, dt=dt, steps=steps, report=report, reference=reference,
                controller=controller, sim=sim, estimator=estimator)


def controller_tracking(report_path: str) -> list[dict[str, float]]:
    """The controller's ``~/tracking`` rows from its report file (``report_path``)."""
    report = json.loads(Path(report_path).read_text())
    names = report['fields']
    return [dict(zip(names, row)) for row in report['rows']]


class Processes:
    """The child processes of the run, each with its log file."""

    def __init__(self, env: dict[str, str], log_dir: str) -> None:
        self.env = env
        self.log_dir = Path(log_dir)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.procs: dict[str, subprocess.Popen[bytes]] = {}
        self._logs: dict[str, IO[bytes]] = {}

    def start(self, name: str, module: str, params: dict[str, Any],
              remaps: Sequence[str] = ()) -> None:
        log = open(self.log_dir / f'{name}.log', 'wb')  # noqa: SIM115 (closed in stop_all)
        self._logs[name] = log
        cmd = [sys.executable, '-m', module, *ros_args(params)]
        for remap in remaps:
            cmd += ['-r', remap]
        self.procs[name] = subprocess.Popen(cmd, env=self.env, stdout=log,
                                            stderr=subprocess.STDOUT, start_new_session=True)

    def dead(self) -> list[str]:
        return [n for n, p in self.procs.items() if p.poll() is not None]

    def stop_all(self, grace: float = 10.0, last: Sequence[str] = ()) -> dict[str, int]:
        """SIGINT to every process, those named in ``last`` (the recorder) once the others
        have exited (so it has what they sent last); each gets ``grace`` seconds, then SIGKILL."""
        codes: dict[str, int] = {}
        first = [n for n in self.procs if n not in last]
        for names in (first, [n for n in self.procs if n in last]):
            for name in names:
                if self.procs[name].poll() is None:
                    self.procs[name].send_signal(signal.SIGINT)
            deadline = time.monotonic() + grace
            for name in names:
                p = self.procs[name]
                try:
                    codes[name] = p.wait(timeout=max(0.1, deadline - time.monotonic()))
                except subprocess.TimeoutExpired:
                    p.kill()
                    codes[name] = p.wait()
        for log in self._logs.values():
            log.close()
        return codes

    def tail(self, name: str, lines: int = 5) -> str:
        path = self.log_dir / f'{name}.log'
        if not path.exists():
            return ''
        return '\n'.join(path.read_text(errors='replace').splitlines()[-lines:])


def ros_metrics(report: dict[str, Any], cfg: RunConfig, tracking: list[dict[str, float]],
                origin_ns: int | None) -> dict[str, np.ndarray]:
    """Metrics of the ROS run (core definitions) from the simulator's report and the tracking."""
    traj = cfg.trajectory
    dt = float(report['dt'])
    pose = np.asarray(report['pose'], dtype=np.float64)
    cmd = np.asarray(report['cmd'], dtype=np.float64)
    stamps = np.asarray(report['stamp_ns'], dtype=np.int64)
    k = pose.shape[0]
    origin = stamps[0] if origin_ns is None else origin_ns
    tau = traj.t_start + (stamps - origin).astype(np.float64) * 1e-9
    saturated = np.zeros(k, dtype=bool)
    if report['mode'] == 'lockstep':
        by_stamp = {int(round(m['odom_stamp'] * 1e9)): m['saturated'] for m in tracking
                    if math.isfinite(m['odom_stamp'])}
        # the odometry each step's command answered (t_{k-d_s} under a sensing delay; -1: none)
        answered = report.get('odom_stamp_ns', report['stamp_ns'])
        for i, s in enumerate(answered):
            saturated[i] = by_stamp.get(int(s), 0.0) > 0.5
    else:
        by_cmd = {(m['v'], m['omega']): m['saturated'] for m in tracking}
        for i in range(k):
            saturated[i] = by_cmd.get((float(cmd[i, 0]), float(cmd[i, 1])), 0.0) > 0.5
    from pkblc_ros.offline.metrics import sampled_metrics   # the bag tools' alignment
    return sampled_metrics(tau, dt, pose, cmd, saturated, traj, cfg.metrics)


def core_metrics(cfg: RunConfig, steps: int) -> dict[str, np.ndarray]:
    law = cfg.make_law()
    res = simulate(law, cfg.trajectory, cfg.initial_pose(1), disturbances=cfg.disturbances(),
                   robot=cfg.robot, dt=cfg.loop.dt, steps=steps, record='metrics',
                   plant=cfg.plant,
                   sensors=cfg.sensors() if cfg.plant.estimator == 'ekf' else None)
    return sim_metrics(res, cfg.trajectory, cfg.metrics)


def missed_periods(tracking: list[dict[str, float]], dt: float) -> int:
    """Control periods without a command, from the odometry stamps the commands answered."""
    stamps = sorted({m['odom_stamp'] for m in tracking if math.isfinite(m['odom_stamp'])})
    missed = 0
    for a, b in zip(stamps, stamps[1:]):
        gap = (b - a) / dt
        if gap > 1.5:
            missed += int(round(gap)) - 1
    return missed


def print_table(ros: dict[str, Any], core: dict[str, Any], out: IO[str]) -> None:
    print(f'{"metric":<18} {"ros":>14} {"core":>14} {"ros - core":>12}', file=out)
    for name in METRIC_NAMES:
        a, b = ros[name], core[name]
        if isinstance(a, bool) or isinstance(b, bool):
            print(f'{name:<18} {str(a):>14} {str(b):>14} {"":>12}', file=out)
            continue
        fa = 'n/a' if a is None else f'{a:.9g}'
        fb = 'n/a' if b is None else f'{b:.9g}'
        diff = '' if a is None or b is None else f'{a - b:.3g}'
        print(f'{name:<18} {fa:>14} {fb:>14} {diff:>12}', file=out)


def run(args: argparse.Namespace, extras: Sequence[Extra] = ()) -> int:
    work = tempfile.mkdtemp(prefix='pkblc_bringup_')
    if getattr(args, 'record', None):
        extras = [*extras, _record_extra(args, work)]
    plan = make_plan(args, work, extras)
    env = ros_env(args.discovery_range)
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = env['ROS_AUTOMATIC_DISCOVERY_RANGE']
    os.environ['ROS_DOMAIN_ID'] = env['ROS_DOMAIN_ID']
    say = (lambda *a: None) if args.quiet else (lambda *a: print(*a, file=sys.stderr))
    steps = plan.steps or int(round(plan.cfg.trajectory.span / plan.dt))
    timeout = args.timeout or 60.0 + 3.0 * steps * plan.dt
    procs = Processes(env, args.log_dir or work)
    say(f'pkblc-bringup: {plan.mode} run of {plan.cfg.law} on {plan.cfg.trajectory_name} '
        f'({plan.cfg.scenario_name}, seed {plan.cfg.seed}, trial {plan.cfg.trial}), '
        f'domain {env["ROS_DOMAIN_ID"]}, logs in {procs.log_dir}')
    from pkblc_ros.ros.collector import Collector   # rclpy only once a run starts
    collector = Collector()
    codes: dict[str, int] = {}
    failed = ''
    wall = float('nan')
    try:
        procs.start('reference', MODULES['reference'], plan.reference)
        if plan.estimator is not None:
            procs.start('estimator', MODULES['estimator'], plan.estimator)
            procs.start('controller', MODULES['controller'], plan.controller,
                        remaps=(f'odom:={topics.ODOM_FILTERED}',))
        else:
            procs.start('controller', MODULES['controller'], plan.controller)
        for extra in extras:
            procs.start(extra.name, extra.module, extra.params)
        failed = _wait_ready(procs, collector, extras)
        if not failed:
            procs.start('kinematic_sim', MODULES['kinematic_sim'], plan.sim)
            t0 = time.monotonic()
            failed = _wait_sim(procs, t0 + timeout)
            wall = time.monotonic() - t0
    finally:
        origin = collector.origin()   # the latched path, while its publisher is still up
        codes = procs.stop_all(last=[e.name for e in extras])
        collector.close()
    if failed:
        print(f'pkblc-bringup: error: {failed}', file=sys.stderr)
        return 1
    try:
        collector_tracking = controller_tracking(plan.controller['report_path'])
    except (OSError, ValueError, KeyError) as err:
        print(f'pkblc-bringup: error: no controller report ({err}); exit codes {codes}',
              file=sys.stderr)
        return 1
    report = json.loads(Path(plan.report).read_text())
    ros = run_record(ros_metrics(report, plan.cfg, collector_tracking, origin), 0)
    core = run_record(core_metrics(plan.cfg, int(report['steps'])), 0)
    missed = missed_periods(collector_tracking, plan.dt)
    print_table(ros, core, sys.stdout)
    bag = _print_bag_metrics(args.record, core, plan.cfg) if getattr(args, 'record', None) \
        else None
    facts = {'mode': plan.mode, 'law': plan.cfg.law, 'trajectory': plan.cfg.trajectory_name,
             'scenario': plan.cfg.scenario_name, 'seed': plan.cfg.seed, 'trial': plan.cfg.trial,
             'dt': plan.dt, 'steps': int(report['steps']), 'wall_s': wall,
             'loop_s': report['loop_s'], 'sim_wait_s': report.get('wait_s'),
             'steps_per_s': int(report['steps']) / report['loop_s'] if report['loop_s'] > 0
             else None,
             'missed_periods': missed, 'sim_missed': report['missed'],
             'sim_late': report['late'], 'sim_stale': report.get('stale', 0),
             'resent': report['resent'],
             'tracking_rows': len(collector_tracking), 'exit_codes': codes,
             'domain_id': int(env['ROS_DOMAIN_ID']), 'sim_report': plan.report}
    say(f'{facts["steps"]} steps in {report["loop_s"]:.2f} s ({facts["steps_per_s"]:.0f} steps/s; '
        f'{wall:.2f} s with start-up), '
        f'missed periods {missed}, exit codes {codes}')
    if args.json:
        Path(args.json).write_text(json.dumps({'ros': ros, 'core': core, **facts,
                                               **({'bag': bag} if bag else {})}, indent=1))
    bad = {n: c for n, c in codes.items() if c != 0}
    if bad:
        print(f'pkblc-bringup: error: processes ended with {bad}', file=sys.stderr)
        return 1
    return 0


def _record_extra(args: argparse.Namespace, work: str) -> Extra:
    """``--record DIR``: the recorder, with the run's description as the bag's metadata."""
    from pkblc_ros import __version__
    if Path(args.record).exists():
        raise ConfigError(f'--record {args.record}: exists already (a bag is never overwritten)')
    cfg = make_plan(args, work, ()).cfg
    meta = {**cfg.describe(), 'mode': args.mode, 'package_version': __version__}
    # the controller publishes TwistStamped here (enable_stamped_cmd_vel), so must the recorder
    return recorder_extra(args.record, meta, ready_dir=work, params={'stamped': True})


def _print_bag_metrics(bag_dir: str, core: dict[str, Any], cfg: RunConfig) -> dict[str, Any]:
    """The recorded bag's metrics (``pkblc-bag metrics``) beside the core simulation's."""
    from pkblc_ros.offline.metrics import bag_metrics
    rec = bag_metrics([bag_dir], params=cfg.metrics)[0]
    bag = rec['metrics']
    print(f'\nbag {bag_dir}: {rec["samples"]} samples, pose from {rec["pose_source"]}')
    print(f'{"metric":<18} {"bag":>14} {"core":>14} {"bag - core":>12}')
    for name in METRIC_NAMES:
        a, b = bag[name], core[name]
        if isinstance(a, bool) or isinstance(b, bool):
            print(f'{name:<18} {str(a):>14} {str(b):>14}')
            continue
        fa = 'n/a' if a is None else f'{a:.9g}'
        fb = 'n/a' if b is None else f'{b:.9g}'
        diff = '' if a is None or b is None else f'{a - b:.3g}'
        print(f'{name:<18} {fa:>14} {fb:>14} {diff:>12}')
    return bag


def _wait_ready(procs: Processes, collector: Collector, extras: Sequence[Extra]) -> str:
    """Wait for the extras' ready files and the controller's tracking publisher."""
    deadline = time.monotonic() + max([30.0] + [e.ready_timeout for e in extras])
    while time.monotonic() < deadline:
        dead = procs.dead()
        if dead:
            name = dead[0]
            return f'{name} exited with {procs.procs[name].returncode}: {procs.tail(name, 3)}'
        ready = all(not e.ready_file or Path(e.ready_file).exists() for e in extras)
        if ready and collector.controller_ready():
            return ''
        time.sleep(0.05)
    return 'processes not ready within the timeout'


def _wait_sim(procs: Processes, deadline: float) -> str:
    sim = procs.procs['kinematic_sim']
    while time.monotonic() < deadline:
        if sim.poll() is not None:
            if sim.returncode != 0:
                return f'kinematic_sim exited with {sim.returncode}: ' \
                       f'{procs.tail("kinematic_sim", 3)}'
            return ''
        dead = [n for n in procs.dead() if n != 'kinematic_sim']
        if dead:
            name = dead[0]
            return f'{name} exited with {procs.procs[name].returncode}: {procs.tail(name, 3)}'
        time.sleep(0.02)
    return 'the run did not finish within the timeout'


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    try:
        return run(args)
    except PkblcError as err:
        print(f'pkblc-bringup: error: {err}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print('pkblc-bringup: interrupted', file=sys.stderr)
        return 130


if __name__ == '__main__':
    raise SystemExit(main())
