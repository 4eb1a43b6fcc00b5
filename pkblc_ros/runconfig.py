"""One closed-loop run, described as data: law, trajectory, scenario, seed, trial and overrides.

Shared by ``pkblc-sim``, ``pkblc-bringup`` and the nodes so that ``--set NAME=VALUE`` means the
same everywhere. Override groups: ``<law>.<gain>`` (or a bare gain name of the chosen law),
``robot.<field>``, ``scenario.<field>``, ``plant.<field>`` (the realistic plant of protocol v3,
:class:`~pkblc_ros.core.plant.PlantParams`), ``loop.<field>``, ``metrics.<field>`` and
``trajectory.<field>`` (or ``<trajectory name>.<field>``).

A scenario is one of the core's (``ideal``, ``noise``, ``noise_slip``) or one of the realistic
scenarios of ``config/study_realistic.yaml`` (``latency``, ``actuation``, ``encoder_slip``,
``realistic``, ``realistic_ekf``): its base scenario, plant keys and robot rate limits, with any
``--set`` on top.
"""
from __future__ import annotations

import dataclasses
import functools
import sys
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any, TYPE_CHECKING

import yaml

from pkblc_ros.core.disturbances import (Disturbances, make_scenario, SCENARIOS,
                                         ScenarioParams)
from pkblc_ros.core.laws import law_class, Law
from pkblc_ros.core.metrics import MetricParams
from pkblc_ros.core.params import Params
from pkblc_ros.core.plant import PlantParams, SensorStreams
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.sim import initial_pose, LoopParams
from pkblc_ros.core.trajectories import make_trajectory, Trajectory, TRAJECTORIES
from pkblc_ros.errors import ConfigError

if TYPE_CHECKING:
    from pkblc_ros.study.config import ScenarioSpec

REALISTIC_CONFIG = 'study_realistic.yaml'
"""The study config whose scenarios a single run may name (in the package's ``config``)."""


def config_dir() -> Path:
    """The package's ``config`` folder: the source tree's, else the installed share folder."""
    here = Path(__file__).resolve().parent.parent / 'config'
    if (here / REALISTIC_CONFIG).exists():
        return here
    return Path(sys.prefix) / 'share' / 'pkblc_ros' / 'config'


@functools.lru_cache(maxsize=1)
def realistic_scenarios() -> dict[str, ScenarioSpec]:
    """The scenarios of ``config/study_realistic.yaml`` beyond the core's, by name (empty when
    the file is not there)."""
    path = config_dir() / REALISTIC_CONFIG
    if not path.exists():
        return {}
    from pkblc_ros.study.config import load_config
    return {s.name: s for s in load_config(path).scenarios if s.name not in SCENARIOS}


def scenario_names() -> tuple[str, ...]:
    """Every scenario a run may name: the core's, then the realistic study's."""
    return tuple(SCENARIOS) + tuple(realistic_scenarios())


def parse_sets(items: Iterable[str]) -> dict[str, Any]:
    """``['pkblc.k_y=30', 'robot.v_max=0.8']`` -> ``{'pkblc.k_y': 30, 'robot.v_max': 0.8}``."""
    out: dict[str, Any] = {}
    for item in items:
        name, sep, raw = item.partition('=')
        name = name.strip()
        if not sep or not name:
            raise ConfigError(f'--set expects NAME=VALUE, got {item!r}')
        try:
            value = yaml.safe_load(raw) if raw.strip() else ''
        except yaml.YAMLError as err:
            raise ConfigError(f'--set {name}: cannot parse value {raw!r}') from err
        out[name] = value
    return out


@dataclasses.dataclass(frozen=True)
class RunConfig:
    """Every validated parameter of one run."""

    law: str
    law_params: Params
    trajectory_name: str
    trajectory: Trajectory
    scenario_name: str
    scenario: ScenarioParams
    robot: RobotParams
    loop: LoopParams
    metrics: MetricParams
    seed: int = 0
    trial: int = 0
    plant: PlantParams = PlantParams()

    def make_law(self) -> Law:
        return law_class(self.law)(self.law_params, self.robot)

    def disturbances(self, trials: Iterable[int] | None = None) -> Disturbances:
        return Disturbances(self.scenario, trajectory=self.trajectory_name,
                            trials=list(trials) if trials is not None else [self.trial],
                            base_seed=self.seed)

    def sensors(self, trials: Iterable[int] | None = None) -> SensorStreams:
        """The gyro and fix streams of the run's trial(s) (used by the EKF)."""
        return SensorStreams(self.plant, trajectory=self.trajectory_name,
                             trials=list(trials) if trials is not None else [self.trial],
                             base_seed=self.seed)

    def initial_pose(self, n: int = 1) -> Any:
        return initial_pose(self.trajectory, self.loop, n)

    def describe(self) -> dict[str, Any]:
        """A JSON-ready description (stored in bags and result folders)."""
        return {
            'law': self.law, 'gains': self.law_params.as_dict(),
            'trajectory': self.trajectory_name,
            'trajectory_params': self.trajectory.as_dict()
            if isinstance(self.trajectory, Params) else {},
            'scenario': self.scenario_name, 'scenario_params': self.scenario.as_dict(),
            'robot': self.robot.as_dict(), 'loop': self.loop.as_dict(),
            'metrics': self.metrics.as_dict(), 'seed': self.seed, 'trial': self.trial,
            **({'plant': self.plant.as_dict()} if self.plant != PlantParams() else {}),
        }


def resolve_run(law: str, trajectory: str, scenario: str, *, seed: int = 0, trial: int = 0,
                sets: Mapping[str, Any] | None = None) -> RunConfig:
    """Validate names and overrides; raise one ConfigError naming the offending key."""
    cls = law_class(law)
    if trajectory not in TRAJECTORIES:
        make_trajectory(trajectory)   # raises the ConfigError listing valid names
    base = scenario
    if scenario not in SCENARIOS:
        realistic = realistic_scenarios()
        if scenario not in realistic:
            raise ConfigError(f'unknown scenario {scenario!r}; valid: '
                              f'{", ".join(scenario_names())}')
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ConfigError(f'seed with value {seed!r} must be an integer >= 0')
    if isinstance(trial, bool) or not isinstance(trial, int) or trial < 0:
        raise ConfigError(f'trial with value {trial!r} must be an integer >= 0')
    gains = {f.name for f in cls.Params.fields()}
    groups: dict[str, dict[str, Any]] = {g: {} for g in
                                         ('law', 'robot', 'scenario', 'plant', 'loop',
                                          'metrics', 'trajectory')}
    if scenario not in SCENARIOS:      # a realistic scenario's keys, the overrides on top
        spec_ = realistic_scenarios()[scenario]
        base = spec_.base
        groups['scenario'].update(spec_.params.as_dict())
        groups['plant'].update(spec_.plant.as_dict())
        groups['robot'].update(dict(spec_.robot))
    for key, value in (sets or {}).items():
        prefix, dot, field = key.partition('.')
        if not dot:
            if key in gains:
                groups['law'][key] = value
                continue
            raise ConfigError(
                f'unknown override {key!r}; use <group>.<field> with group one of {law}, robot, '
                f'scenario, plant, loop, metrics, trajectory (or a bare {law} gain)')
        if prefix == law:
            groups['law'][field] = value
        elif prefix in ('robot', 'scenario', 'plant', 'loop', 'metrics', 'trajectory'):
            groups[prefix][field] = value
        elif prefix == trajectory:
            groups['trajectory'][field] = value
        else:
            raise ConfigError(f'unknown override group {prefix!r} in {key!r}; valid: {law}, '
                              f'robot, scenario, plant, loop, metrics, trajectory')
    problems: list[str] = []

    def build(fn: Any, *args: Any) -> Any:
        try:
            return fn(*args)
        except ConfigError as err:
            problems.append(str(err))
            return None

    law_params = build(cls.Params.from_mapping, groups['law'])
    traj = build(make_trajectory, trajectory, groups['trajectory'])
    scen = build(make_scenario, base, groups['scenario'])
    robot = build(RobotParams.from_mapping, groups['robot'])
    loop = build(LoopParams.from_mapping, groups['loop'])
    metrics = build(MetricParams.from_mapping, groups['metrics'])
    plant = build(PlantParams.from_mapping, groups['plant'])
    if problems:
        raise ConfigError('; '.join(problems))
    return RunConfig(law=law, law_params=law_params, trajectory_name=trajectory, trajectory=traj,
                     scenario_name=scenario, scenario=scen, robot=robot, loop=loop,
                     metrics=metrics, seed=seed, trial=trial, plant=plant)
