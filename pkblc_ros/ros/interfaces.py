"""Each node's ROS interface (topics, services, parameters) as data, and the tables of
``docs/ros.md`` rendered from it.

The parameter tables come from the params dataclasses the nodes declare their parameters from
(name, type, default, unit, rule, description and whether it can change at run time), as
diff_drive_controller's parameter docs come from its parameter YAML. The topic tables list what
each node creates; a test compares them with a running node's publishers, subscriptions and
services.

``python -m pkblc_ros.ros.interfaces --write docs/ros.md`` rewrites the block between
``<!-- interfaces:begin -->`` and ``<!-- interfaces:end -->``; ``--check`` exits 1 when the page
differs (a test runs it).
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import re
import sys
from collections.abc import Sequence
from pathlib import Path

from pkblc_ros.core.disturbances import ScenarioParams
from pkblc_ros.core.health import DiagnosticsParams
from pkblc_ros.core.params import FieldInfo, Params
from pkblc_ros.core.plant import PlantParams
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.offline.writer import WriterParams

BEGIN, END = '<!-- interfaces:begin -->', '<!-- interfaces:end -->'
_BLOCK = re.compile(re.escape(BEGIN) + r'.*?' + re.escape(END), re.S)

LATCHED = 'reliable, transient-local, depth 1'
RELIABLE = 'reliable, volatile, depth 10'
DEEP = 'reliable, volatile, depth 100'
SENSOR = 'best-effort, volatile, depth 10 (matches reliable and best-effort publishers)'
_WITH_ODOM = ('with each odometry message, with the sensing delay (lock-step, and real time '
              'with the plant on)')


@dataclasses.dataclass(frozen=True)
class Endpoint:
    """A topic or service of a node: ``kind`` is ``pub``, ``sub`` or ``srv``."""

    kind: str
    name: str
    type: str
    qos: str
    what: str
    when: str = ''


@dataclasses.dataclass(frozen=True)
class ParamGroup:
    """Parameters declared from one dataclass: ``prefix`` (``''`` = top level; ``<law>`` style
    placeholders are shown as written), ``read_only`` = every field fixed in this node."""

    prefix: str
    cls: type[Params] | None
    note: str = ''
    read_only: bool = False


@dataclasses.dataclass(frozen=True)
class ExtraParam:
    """A parameter declared without a dataclass (a string array)."""

    name: str
    type: str
    default: str
    what: str


@dataclasses.dataclass(frozen=True)
class NodeInterface:
    executable: str
    endpoints: tuple[Endpoint, ...]
    groups: tuple[ParamGroup, ...]
    extras: tuple[ExtraParam, ...] = ()


def _nodes() -> tuple[NodeInterface, ...]:
    from pkblc_ros.ros.controller_node import ControllerNodeParams
    from pkblc_ros.ros.estimator_node import EstimatorParams
    from pkblc_ros.ros.kinematic_sim_node import SimNodeParams
    from pkblc_ros.ros.recorder_node import RecorderParams
    from pkblc_ros.ros.reference_node import ReferenceNodeParams
    from pkblc_ros.ros.replay_node import ReplayParams
    odom = 'nav_msgs/msg/Odometry'
    path = 'nav_msgs/msg/Path'
    array = 'std_msgs/msg/Float64MultiArray'
    return (
        NodeInterface('controller', (
            Endpoint('sub', 'odom', odom, SENSOR, 'the robot pose (stamp, frame, pose)',
                     'configured'),
            Endpoint('sub', 'reference/path', path, LATCHED + ' (volatile with '
                     'path_durability:=volatile)', 'the reference: timed by its stamps or '
                     'profiled (path_timing)', 'configured; taken by a helper process '
                     '(pkblc_ros.ros.path_receiver) unless path_receiver:=false'),
            Endpoint('pub', 'cmd_vel', 'geometry_msgs/msg/Twist', RELIABLE, 'the command',
                     'configured; geometry_msgs/msg/TwistStamped with enable_stamped_cmd_vel'),
            Endpoint('pub', 'wheel_speeds', array, RELIABLE, '[left, right] wheel speeds (rad/s)',
                     'configured, publish_wheel_speeds'),
            Endpoint('pub', '~/tracking', array, 'reliable, volatile, depth 100',
                     'one row per command (pkblc_ros.core.tracking.TRACKING_FIELDS)',
                     'configured; computed only while it has a subscriber'),
            Endpoint('pub', '/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray', RELIABLE,
                     'OK / WARN / ERROR of odometry, reference, command, limits, tracking '
                     '(pkblc_ros.core.health)', 'configured, every diagnostics.period'),
            Endpoint('pub', '~/local_plan', path, RELIABLE, 'the next local_plan_horizon '
                     'seconds of the reference, each pose stamped with its time',
                     'configured; built only while it has a subscriber'),
            Endpoint('srv', '~/enable', 'std_srvs/srv/SetBool', 'services', 'false: pause (a '
                     'zero command through the rate limit); true: track the current path'),
            Endpoint('srv', '~/change_state', 'lifecycle_msgs/srv/ChangeState', 'services',
                     'lifecycle transitions (configure, activate, deactivate, cleanup, '
                     'shutdown)'),
            Endpoint('srv', '~/get_state', 'lifecycle_msgs/srv/GetState', 'services',
                     'the lifecycle state'),
            Endpoint('srv', '~/get_available_states', 'lifecycle_msgs/srv/GetAvailableStates',
                     'services', 'the lifecycle states'),
            Endpoint('srv', '~/get_available_transitions',
                     'lifecycle_msgs/srv/GetAvailableTransitions', 'services',
                     'the transitions from the current state'),
            Endpoint('srv', '~/get_transition_graph',
                     'lifecycle_msgs/srv/GetAvailableTransitions', 'services',
                     'every transition'),
            Endpoint('pub', '~/transition_event', 'lifecycle_msgs/msg/TransitionEvent',
                     'reliable, volatile', 'each lifecycle transition',
                     'always (rcl_lifecycle\'s own publisher)'),
        ), (
            ParamGroup('', ControllerNodeParams),
            ParamGroup('robot', RobotParams, 'the limits the command is saturated and '
                       'rate-limited to'),
            ParamGroup('diagnostics', DiagnosticsParams, 'the thresholds of /diagnostics '
                       '(pkblc_ros.core.health)'),
            ParamGroup('<law>', None, 'the gains of the selected law, declared from its params '
                       'dataclass (see docs/laws.md), e.g. `pkblc.k_y`; all writable at run '
                       'time'),
            ParamGroup('<trajectory>', None, 'with `trajectory` set: the shape of that '
                       'trajectory, e.g. `figure_eight.amplitude` (read-only)'),
        )),
        NodeInterface('reference', (
            Endpoint('pub', 'reference/path', path, LATCHED,
                     'the timed reference, published once'),
            Endpoint('sub', 'odom', odom, SENSOR, 'the first odometry stamp starts the '
                     'reference', 'start:=first_odom, until the first message'),
        ), (
            ParamGroup('', ReferenceNodeParams),
            ParamGroup('robot', RobotParams, 'the limits the path is checked against (a '
                       'warning names the worst point of each exceeded)', read_only=True),
            ParamGroup('<trajectory>', None, 'the shape of the selected trajectory, e.g. '
                       '`figure_eight.amplitude` (read-only)'),
        )),
        NodeInterface('kinematic_sim', (
            Endpoint('sub', 'cmd_vel', 'geometry_msgs/msg/Twist', RELIABLE, 'the command',
                     'TwistStamped with cmd_input:=twist_stamped'),
            Endpoint('sub', 'wheel_speeds', array, RELIABLE, 'wheel speed command',
                     'cmd_input:=wheel_speeds'),
            Endpoint('sub', 'reference/path', path, LATCHED, 'the reference to start on',
                     'sync_to_reference'),
            Endpoint('pub', 'odom', odom, RELIABLE, 'measured odometry (with the noise '
                     'covariance): true pose + noise, or wheel-encoder dead reckoning '
                     '(plant.odometry:=encoders), stamped when taken',
                     'lock-step: the measurement of step k - d_s at step k'),
            Endpoint('pub', 'imu', 'sensor_msgs/msg/Imu', RELIABLE, 'the gyro: '
                     'angular_velocity.z over the step stamped, with its covariance',
                     _WITH_ODOM),
            Endpoint('pub', 'fix', 'geometry_msgs/msg/PoseWithCovarianceStamped', RELIABLE,
                     'the absolute fix, every plant.fix_period, stamped when taken',
                     _WITH_ODOM),
            Endpoint('pub', 'ground_truth/odom', odom, RELIABLE, 'the true pose',
                     'built only while it has a subscriber'),
            Endpoint('pub', '/clock', 'rosgraph_msgs/msg/Clock', RELIABLE, 'sim time',
                     'use_clock'),
        ), (
            ParamGroup('', SimNodeParams),
            ParamGroup('robot', RobotParams, 'the robot model', read_only=True),
            ParamGroup('scenario', ScenarioParams, 'the disturbances; the defaults are those of '
                       'the named `scenario` (shown: ideal)', read_only=True),
            ParamGroup('plant', PlantParams, 'the realistic plant (docs/protocol.md v3), in '
                       'lock-step and real time; the defaults are those of a realistic '
                       '`scenario` (shown: every key off)', read_only=True),
            ParamGroup('<trajectory>', None, 'the shape of the selected trajectory (read-only)'),
        )),
        NodeInterface('estimator', (
            Endpoint('sub', 'odom', odom, DEEP, 'wheel-encoder odometry'),
            Endpoint('sub', 'imu', 'sensor_msgs/msg/Imu', DEEP, 'the gyro (angular_velocity.z)'),
            Endpoint('sub', 'fix', 'geometry_msgs/msg/PoseWithCovarianceStamped', DEEP,
                     'the absolute fix'),
            Endpoint('pub', 'odometry/filtered', odom, DEEP, 'the EKF\'s estimate with its pose '
                     'covariance, stamped like the odometry it answers', 'one per odometry'),
        ), (
            ParamGroup('', EstimatorParams),
            ParamGroup('plant', PlantParams, 'the plant the EKF is tuned to (sensing delay, fix '
                       'period, noise, ekf_* keys); the defaults are those of `scenario`',
                       read_only=True),
        )),
        NodeInterface('recorder', (
            Endpoint('sub', '(each recorded topic)', '(its type)', 'reliable (best-effort once '
                     'a best-effort publisher appears), depth queue_depth; reference/path '
                     'transient-local', 'raw CDR bytes into the bag'),
        ), (
            ParamGroup('', RecorderParams),
            ParamGroup('', WriterParams, 'the bag writer', read_only=True),
        ), (
            ExtraParam('topics', 'string[]', 'the closed loop\'s topics',
                       'topics to record'),
            ExtraParam('topic_types', 'string[]', "['']",
                       'extra topics with their type: `name:package/msg/Type`'),
            ExtraParam('match_topics', 'string[]', "['']",
                       'topics whose subscriptions must each match a publisher before '
                       'matched_file is written'),
        )),
        NodeInterface('replay', (
            Endpoint('pub', '(each replayed topic)', '(its recorded type)', 'as recorded '
                     '(reliability, durability), depth queue_depth', 'the bag\'s raw bytes'),
            Endpoint('pub', '/clock', 'rosgraph_msgs/msg/Clock', 'reliable, depth queue_depth',
                     'playback time', 'clock'),
        ), (
            ParamGroup('', ReplayParams),
        ), (
            ExtraParam('topics', 'string[]', "['']", 'topics to replay (empty = all)'),
            ExtraParam('remap', 'string[]', "['']", 'renames, `/odom:=/robot1/odom`'),
        )),
    )


def _default(info: FieldInfo) -> str:
    value = info.default
    if isinstance(value, str):
        return f"`'{value}'`" if value else "`''`"
    if isinstance(value, bool):
        return f'`{str(value).lower()}`'
    if isinstance(value, float):
        return f'`{value!r}`' if math.isfinite(value) else f'`{value}`'
    return f'`{value!r}`'


def _rule(info: FieldInfo) -> str:
    rule = info.rule()
    return rule.replace('|', '\\|') if rule else ''


def _cell(text: str) -> str:
    return text.replace('|', '\\|').replace('\n', ' ')


def _param_rows(group: ParamGroup) -> list[str]:
    assert group.cls is not None
    rows = []
    for info in group.cls.fields():
        name = f'{group.prefix}.{info.name}' if group.prefix else info.name
        writable = not (info.read_only or group.read_only)
        rows.append(f'| `{name}` | {info.kind.__name__} | {_default(info)} | {info.unit} | '
                    f'{_cell(_rule(info))} | {"yes" if writable else "no"} | '
                    f'{_cell(info.description)} |')
    return rows


def render_node(node: NodeInterface) -> str:
    out = [f'### `{node.executable}`', '']
    out += ['| | name | type | QoS | what | when |', '| --- | --- | --- | --- | --- | --- |']
    for e in node.endpoints:
        out.append(f'| {e.kind} | `{e.name}` | `{e.type}` | {_cell(e.qos)} | {_cell(e.what)} | '
                   f'{_cell(e.when) or "always"} |')
    out += ['', '| parameter | type | default | unit | rule | run time | description |',
            '| --- | --- | --- | --- | --- | --- | --- |']
    notes = []
    for group in node.groups:
        if group.cls is None:
            out.append(f'| `{group.prefix}.*` | | | | | | {_cell(group.note)} |')
            continue
        out += _param_rows(group)
        if group.note:
            notes.append(f'`{group.prefix or "(top level)"}' + ('.*`' if group.prefix else '`')
                         + f': {group.note}.')
    for extra in node.extras:
        out.append(f'| `{extra.name}` | {extra.type} | {extra.default} | | | no | '
                   f'{_cell(extra.what)} |')
    if notes:
        out += [''] + notes
    return '\n'.join(out)


def render() -> str:
    """The generated block of docs/ros.md, markers included."""
    intro = ('Generated by `python -m pkblc_ros.ros.interfaces --write docs/ros.md` from the '
             "nodes' params dataclasses; do not edit by hand. Topic names are relative (a "
             'namespace per robot just works) and remappable; `~/` is the node\'s private '
             'namespace. "run time": the parameter can be set while the node runs '
             '(`ros2 param set`), validated by its rule (a violation is refused with its '
             'reason); an integer is accepted for a float.')
    body = '\n\n'.join(render_node(n) for n in _nodes())
    return f'{BEGIN}\n{intro}\n\n{body}\n{END}'


def update(text: str) -> str:
    """``text`` with its generated block replaced (the block must be there)."""
    if not _BLOCK.search(text):
        raise ValueError(f'no {BEGIN} ... {END} block')
    return _BLOCK.sub(lambda _: render(), text, count=1)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog='python -m pkblc_ros.ros.interfaces',
                                     description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument('--write', metavar='PAGE', help='rewrite the block of this page')
    group.add_argument('--check', metavar='PAGE', help='exit 1 when the block differs')
    group.add_argument('--print', action='store_true', help='print the block')
    args = parser.parse_args(argv)
    if args.print:
        print(render())
        return 0
    page = Path(args.write or args.check)
    try:
        text = page.read_text()
        new = update(text)
    except (OSError, ValueError) as err:
        print(f'interfaces: error: {page}: {err}', file=sys.stderr)
        return 2
    if args.check:
        if new != text:
            print(f'interfaces: {page} is out of date: run python -m pkblc_ros.ros.interfaces '
                  f'--write {page}', file=sys.stderr)
            return 1
        return 0
    page.write_text(new)
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
