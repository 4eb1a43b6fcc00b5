"""The study config: one YAML file, validated through the core's own parameter dataclasses.

Layout (every section optional except ``laws``; see ``config/study_paper.yaml``)::

    study:        name, seed, trials, batch_rows, keep_trial          (StudyParams)
    robot:        wheel_radius, wheel_separation, limits              (core RobotParams)
    loop:         dt, initial offsets                                 (core LoopParams)
    metrics:      tolerance, accept_fraction                          (core MetricParams)
    trajectories: {name: {type?, <trajectory params>}}                (core TRAJECTORIES classes)
    scenarios:    {name: {base?, <scenario overrides>, plant?, robot?}}  (core make_scenario;
                  plant: core PlantParams keys; robot: the rate limits accel_v, accel_omega)
    gains:        path of a gains YAML (relative to this file) or {law: {gain: value}}
    laws:         {label: {law?, gains?, trials?}}                    (law_class(law).Params)
    report:       reference law, bootstrap, figures, Rerun            (ReportParams)

Everything is checked when the file is loaded, before anything runs: an unknown key (with the
closest valid spelling), a value out of range, an unknown law, trajectory or scenario name is one
:class:`~pkblc_ros.errors.ConfigError` whose message names the key.
"""
from __future__ import annotations

import dataclasses
import difflib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, TypeVar

import yaml

from pkblc_ros.core.disturbances import SCENARIOS, ScenarioParams, make_scenario
from pkblc_ros.core.laws import LAW_NAMES, law_class
from pkblc_ros.core.metrics import MetricParams
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.plant import PlantParams
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.sim import LoopParams
from pkblc_ros.core.trajectories import Trajectory, TRAJECTORIES
from pkblc_ros.errors import ConfigError

SECTIONS = ('study', 'robot', 'loop', 'metrics', 'trajectories', 'scenarios', 'gains', 'laws',
            'report')


@dataclasses.dataclass(frozen=True)
class StudyParams(Params):
    """Size, seeding and batching of a Monte Carlo study."""

    PREFIX = 'study'

    name: str = spec('paper', description='study name (default results folder results/<name>)')
    seed: int = spec(0, description='base seed of every noise and slip stream', gt_eq=0)
    trials: int = spec(8, description='Monte Carlo trials per (law, trajectory, scenario)', gt=0)
    batch_rows: int = spec(256, description='most robots simulated in one vectorised batch '
                           '(bounds memory; results do not depend on it)', gt=0)
    keep_trial: int = spec(0, description='trial whose full traces feed the figures and the '
                           'Rerun recording', gt_eq=0)


@dataclasses.dataclass(frozen=True)
class ReportParams(Params):
    """What the report contains and how the paired comparisons are computed."""

    PREFIX = 'report'

    reference_law: str = spec('pkblc', description='law every other law is compared with')
    bootstrap: int = spec(10000, description='bootstrap resamples of the paired RMSE difference',
                          gt_eq=100)
    bootstrap_seed: int = spec(20260101, description='seed of the bootstrap resampling', gt_eq=0)
    confidence: float = spec(0.95, description='confidence level of the bootstrap interval',
                             gt=0.0, lt=1.0)
    figures: bool = spec(True, description='write Figures 1-3 as PNG')
    rerun: bool = spec(True, description='write the Rerun recording study.rrd')
    figure_trajectory: str = spec('figure_eight', description='trajectory of Figures 1 and 2')
    figure_scenario: str = spec('noise_slip', description='scenario of Figures 1 and 2')
    table2: bool = spec(False, description='also report the steady state and the transient '
                        'apart (Table 2; the steady_rmse and transient_iae columns of the '
                        'results files)')
    table1_from: str = spec('', description='page of the paper study whose Table 1 is shown '
                            'beside Table 2 (relative to the config file; empty: none)')


@dataclasses.dataclass(frozen=True)
class TrajectorySpec:
    """A named trajectory of the study: ``name`` also keys the random streams."""

    name: str
    type: str
    params: Params

    @property
    def trajectory(self) -> Trajectory:
        """``params`` as the trajectory it is (every registered trajectory class is both)."""
        assert isinstance(self.params, Trajectory)
        return self.params


SCENARIO_ROBOT_KEYS = ('accel_v', 'accel_omega')
"""Robot keys a scenario may set (protocol v3: the rate limits are robot limits, set per
scenario)."""


@dataclasses.dataclass(frozen=True)
class ScenarioSpec:
    """A named scenario: the disturbances, the v3 plant keys and the robot keys it sets."""

    name: str
    base: str
    params: ScenarioParams
    plant: PlantParams = PlantParams()
    robot: tuple[tuple[str, float], ...] = ()

    def robot_params(self, robot: RobotParams) -> RobotParams:
        """The study's robot with this scenario's keys applied."""
        return robot.replace(**dict(self.robot)) if self.robot else robot

    def as_mapping(self) -> dict[str, Any]:
        out: dict[str, Any] = {'base': self.base, **self.params.as_dict()}
        if self.plant != PlantParams():
            out['plant'] = self.plant.as_dict()
        if self.robot:
            out['robot'] = dict(self.robot)
        return out


@dataclasses.dataclass(frozen=True)
class LawSpec:
    """A law of the study: ``label`` names it in every table, ``law`` is the registry name.

    ``trials`` (optional) runs the law on the first ``trials`` trials only, for laws whose cost
    per run is out of the study's budget (the tables say so); the pairs it has are still paired.
    """

    label: str
    law: str
    params: Params
    trials: int | None = None

    def trial_count(self, study_trials: int) -> int:
        """The trials this law runs in a study of ``study_trials``."""
        return study_trials if self.trials is None else min(self.trials, study_trials)


@dataclasses.dataclass(frozen=True)
class StudyConfig:
    """A fully validated study."""

    study: StudyParams
    robot: RobotParams
    loop: LoopParams
    metrics: MetricParams
    report: ReportParams
    trajectories: tuple[TrajectorySpec, ...]
    scenarios: tuple[ScenarioSpec, ...]
    laws: tuple[LawSpec, ...]
    source: str = ''
    gains_source: str = ''

    def law(self, label: str) -> LawSpec:
        for spec_ in self.laws:
            if spec_.label == label:
                return spec_
        raise KeyError(label)

    @property
    def law_labels(self) -> tuple[str, ...]:
        return tuple(s.label for s in self.laws)

    @property
    def trajectory_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.trajectories)

    @property
    def scenario_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.scenarios)

    def as_mapping(self) -> dict[str, Any]:
        """The resolved config (every value explicit, gains included); loads back equal."""
        return {
            'study': self.study.as_dict(),
            'robot': self.robot.as_dict(),
            'loop': self.loop.as_dict(),
            'metrics': self.metrics.as_dict(),
            'trajectories': {s.name: {'type': s.type, **s.params.as_dict()}
                             for s in self.trajectories},
            'scenarios': {s.name: s.as_mapping() for s in self.scenarios},
            'laws': {s.label: {'law': s.law, 'gains': s.params.as_dict(),
                               **({} if s.trials is None else {'trials': s.trials})}
                     for s in self.laws},
            'report': self.report.as_dict(),
        }

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.as_mapping(), sort_keys=False, default_flow_style=False)

    def with_overrides(self, *, trials: int | None = None, laws: Sequence[str] | None = None,
                       seed: int | None = None) -> StudyConfig:
        """A copy with the command-line overrides applied (validated)."""
        out = self
        changes: dict[str, Any] = {}
        if trials is not None:
            changes['trials'] = trials
        if seed is not None:
            changes['seed'] = seed
        if changes:
            out = dataclasses.replace(out, study=out.study.replace(**changes))
        if laws is not None:
            picked: list[LawSpec] = []
            for label in laws:
                if label not in out.law_labels:
                    raise ConfigError(f'unknown law {label!r} in --laws; this study has: '
                                      f'{", ".join(out.law_labels)}')
                if label in [p.label for p in picked]:
                    raise ConfigError(f'law {label!r} is listed twice in --laws')
                picked.append(out.law(label))
            if not picked:
                raise ConfigError('--laws must name at least one law')
            out = dataclasses.replace(out, laws=tuple(picked))
        _cross_check(out)
        return out


class _UniqueKeyLoader(getattr(yaml, 'CSafeLoader', yaml.SafeLoader)):  # type: ignore[misc]
    """A SafeLoader (libyaml's parser when PyYAML has it) that rejects duplicate mapping keys (a
    silent typo source)."""


def _construct_mapping(loader: yaml.SafeLoader, node: yaml.MappingNode) -> dict[Any, Any]:
    loader.flatten_mapping(node)
    out: dict[Any, Any] = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node)
        if key in out:
            mark = key_node.start_mark
            raise ConfigError(f'duplicate key {key!r} at line {mark.line + 1}')
        out[key] = loader.construct_object(value_node, deep=True)
    return out


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG,
                                 _construct_mapping)


def read_yaml(path: str | Path) -> Any:
    """Parse a YAML file; a missing file or a syntax error is a one-line ConfigError."""
    p = Path(path)
    try:
        text = p.read_text(encoding='utf-8')
    except OSError as err:
        raise ConfigError(f'cannot read {p}: {err.strerror or err}') from err
    try:
        return yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 (a SafeLoader subclass)
    except ConfigError as err:
        raise ConfigError(f'{p}: {err}') from err
    except yaml.YAMLError as err:
        mark = getattr(err, 'problem_mark', None)
        where = f' at line {mark.line + 1}' if mark is not None else ''
        problem = getattr(err, 'problem', None) or str(err).splitlines()[0]
        raise ConfigError(f'{p}: invalid YAML{where}: {problem}') from err


def unknown_keys(where: str, given: Mapping[str, Any], valid: Sequence[str]) -> None:
    """ConfigError for keys of ``given`` not in ``valid``, with the closest valid spelling."""
    bad = [k for k in given if k not in valid]
    if not bad:
        return
    parts = []
    for k in bad:
        close = difflib.get_close_matches(str(k), list(valid), n=1)
        hint = f' (did you mean {close[0]!r}?)' if close else ''
        parts.append(f'{where}{k}{hint}' if where else f'{k}{hint}')
    raise ConfigError(f'unknown key {", ".join(parts)}; valid: {", ".join(valid)}')


def _mapping(value: Any, where: str) -> dict[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise ConfigError(f'{where} must be a mapping, got {type(value).__name__}')
    for k in value:
        if not isinstance(k, str):
            raise ConfigError(f'{where} has a non-string key {k!r}')
    return dict(value)


P = TypeVar('P', bound=Params)


def _params(cls: type[P], value: Any, where: str) -> P:
    data = _mapping(value, where)
    valid = [f.name for f in cls.fields()]
    unknown_keys(f'{where}.', data, valid)
    try:
        return cls.from_mapping(data)
    except ConfigError as err:
        raise ConfigError(f'{where}: {err}') from err


def _trajectories(value: Any) -> tuple[TrajectorySpec, ...]:
    data = _mapping(value, 'trajectories')
    if not data:
        data = {name: {} for name in TRAJECTORIES}
    out = []
    for name, entry in data.items():
        where = f'trajectories.{name}'
        params = _mapping(entry, where)
        kind = params.pop('type', name)
        cls = TRAJECTORIES.get(kind)
        if cls is None:
            raise ConfigError(f'{where}: unknown trajectory type {kind!r}; valid: '
                              f'{", ".join(TRAJECTORIES)}')
        unknown_keys(f'{where}.', params, ['type'] + [f.name for f in cls.fields()])
        try:
            out.append(TrajectorySpec(name=name, type=kind, params=cls.from_mapping(params)))
        except ConfigError as err:
            raise ConfigError(f'{where}: {err}') from err
    return tuple(out)


def _scenarios(value: Any) -> tuple[ScenarioSpec, ...]:
    data = _mapping(value, 'scenarios')
    if not data:
        data = {name: {} for name in SCENARIOS}
    out = []
    for name, entry in data.items():
        where = f'scenarios.{name}'
        params = _mapping(entry, where)
        base = params.pop('base', name)
        plant = _mapping(params.pop('plant', None), f'{where}.plant')
        robot = _mapping(params.pop('robot', None), f'{where}.robot')
        if base not in SCENARIOS:
            raise ConfigError(f'{where}: unknown scenario {base!r} (give base: one of '
                              f'{", ".join(SCENARIOS)})')
        unknown_keys(f'{where}.', params,
                     ['base', 'plant', 'robot'] + [f.name for f in ScenarioParams.fields()])
        unknown_keys(f'{where}.plant.', plant, [f.name for f in PlantParams.fields()])
        unknown_keys(f'{where}.robot.', robot, list(SCENARIO_ROBOT_KEYS))
        try:
            RobotParams.from_mapping(robot)
            out.append(ScenarioSpec(name=name, base=base, params=make_scenario(base, params),
                                    plant=PlantParams.from_mapping(plant),
                                    robot=tuple((k, float(v)) for k, v in robot.items())))
        except ConfigError as err:
            raise ConfigError(f'{where}: {err}') from err
    return tuple(out)


def _load_law_class(name: str, where: str) -> type[Any]:
    try:
        return law_class(name)
    except ConfigError as err:
        raise ConfigError(f'{where}: {err}') from err
    except ImportError as err:
        raise ConfigError(f'{where}: law {name!r} is registered but cannot be imported '
                          f'({err})') from err


def _gains_table(value: Any, base_dir: Path) -> tuple[dict[str, dict[str, Any]], str]:
    """The shared gains table: a path to a YAML file with a ``gains`` section, or a mapping."""
    if value is None:
        return {}, ''
    source = 'gains'
    if isinstance(value, str):
        path = (base_dir / value) if not Path(value).is_absolute() else Path(value)
        doc = _mapping(read_yaml(path), str(path))
        unknown_keys(f'{path}: ', doc, ['gains', 'tuning'])
        value = doc.get('gains')
        source = str(path)
    table = _mapping(value, source)
    out = {}
    for law, gains in table.items():
        if law not in LAW_NAMES:
            raise ConfigError(f'{source}: unknown law {law!r}; valid laws: {", ".join(LAW_NAMES)}')
        out[law] = _mapping(gains, f'{source}: gains.{law}')
    return out, source


def _laws(value: Any, gains: Mapping[str, Mapping[str, Any]],
          gains_source: str) -> tuple[LawSpec, ...]:
    if value is None:
        raise ConfigError(f'the config needs a laws section (valid laws: {", ".join(LAW_NAMES)})')
    if isinstance(value, Sequence) and not isinstance(value, str):
        data: dict[str, Any] = {}
        for item in value:
            if not isinstance(item, str):
                raise ConfigError(f'laws entries must be law names, got {item!r}')
            data[item] = {}
    else:
        data = _mapping(value, 'laws')
    if not data:
        raise ConfigError('laws must name at least one law')
    out = []
    for label, entry in data.items():
        where = f'laws.{label}'
        item = _mapping(entry, where)
        unknown_keys(f'{where}.', item, ['law', 'gains', 'trials'])
        trials = item.get('trials')
        if trials is not None and (isinstance(trials, bool) or not isinstance(trials, int)
                                   or trials < 1):
            raise ConfigError(f'{where}.trials with value {trials!r} must be an integer >= 1')
        name = item.get('law', label)
        if not isinstance(name, str) or name not in LAW_NAMES:
            raise ConfigError(f'{where}: unknown law {name!r}; valid laws: {", ".join(LAW_NAMES)}')
        cls = _load_law_class(name, where)
        inline = _mapping(item.get('gains'), f'{where}.gains')
        valid = [f.name for f in cls.Params.fields()]
        shared = dict(gains.get(name, {}))
        unknown_keys(f'{gains_source}: gains.{name}.', shared, valid)
        unknown_keys(f'{where}.gains.', inline, valid)
        try:
            params = cls.Params.from_mapping({**shared, **inline})
        except ConfigError as err:
            raise ConfigError(f'{where}: {err}') from err
        out.append(LawSpec(label=label, law=name, params=params, trials=trials))
    return tuple(out)


def _cross_check(cfg: StudyConfig) -> None:
    st, rp = cfg.study, cfg.report
    if st.keep_trial >= st.trials:
        raise ConfigError(f'study.keep_trial with value {st.keep_trial} must be less than '
                          f'study.trials ({st.trials})')
    if rp.figure_trajectory not in cfg.trajectory_names:
        raise ConfigError(f'report.figure_trajectory {rp.figure_trajectory!r} is not one of the '
                          f'study trajectories ({", ".join(cfg.trajectory_names)})')
    if rp.figure_scenario not in cfg.scenario_names:
        raise ConfigError(f'report.figure_scenario {rp.figure_scenario!r} is not one of the '
                          f'study scenarios ({", ".join(cfg.scenario_names)})')


def config_from_mapping(data: Any, *, base_dir: str | Path = '.', source: str = '') -> StudyConfig:
    """Validate a parsed study config (see the module docstring for the layout)."""
    top = _mapping(data, source or 'config')
    unknown_keys('', top, SECTIONS)
    gains, gains_source = _gains_table(top.get('gains'), Path(base_dir))
    cfg = StudyConfig(
        study=_params(StudyParams, top.get('study'), 'study'),
        robot=_params(RobotParams, top.get('robot'), 'robot'),
        loop=_params(LoopParams, top.get('loop'), 'loop'),
        metrics=_params(MetricParams, top.get('metrics'), 'metrics'),
        report=_params(ReportParams, top.get('report'), 'report'),
        trajectories=_trajectories(top.get('trajectories')),
        scenarios=_scenarios(top.get('scenarios')),
        laws=_laws(top.get('laws'), gains, gains_source or 'gains'),
        source=source, gains_source=gains_source)
    _cross_check(cfg)
    return cfg


def load_config(path: str | Path) -> StudyConfig:
    """Read and validate a study config file."""
    p = Path(path)
    return config_from_mapping(read_yaml(p), base_dir=p.parent, source=str(p))
