"""The protocol's gain tuning (v3, "Fair tuning"): one documented, deterministic procedure for
every law.

Objective: the minimum mean RMSE over a training subset (by default circle and figure_eight under
ideal, noise AND noise_slip, with their own seed), subject to a control-energy budget: for every
training trajectory and scenario, the mean E_u of the law must not exceed ``budget_factor`` (1.5)
times the reference's own energy on the same runs, so that no law wins by chattering. The
reference's own energy is that of the command that executes the reference exactly on the run's
plant: ``E_ref = sum (v_d^2 + omega_d^2) dt`` without slip, and under slip (v_exec = (1 - s_v) v)
``E_ref = sum ((v_d / (1 - s_v[k]))^2 + (omega_d / (1 - s_w[k]))^2) dt`` with the run's own slip
draws (about 1.4 x the nominal value for the protocol's slip). A budget on the nominal value would
be exceeded by every law that keeps time under slip and would reward the ones that fall behind.
Score = (budget excess, mean RMSE), compared lexicographically: a feasible gain set beats every
infeasible one.

Search: CMA-ES (Hansen and Ostermeier, Evol. Comput. 9(2), 2001; Hansen, "The CMA evolution
strategy: a tutorial", arXiv:1604.00772) from the ``cma`` package, in log-gain space
``x = log(g / g_start)`` from the law's documented starting point (its Params defaults, or
``start`` in the tuning config), initial step ``sigma0`` (in log units), population ``popsize``,
seeded, and a fixed budget of ``evaluations`` per law. Each generation is one batch of runs
through the study executor. CMA-ES uses only the ranking of the candidates, so the lexicographic
score is passed as the number ``rmse`` (feasible) or ``1e6 (1 + excess)`` (infeasible); a gain set
the law's Params reject (a cross-field rule) ranks last. The result is the best gain set
evaluated (not the final mean). A one-gain law gets a second, unused coordinate (``cma`` needs
two). Everything is deterministic: the same config gives the same gains on any machine and any
number of workers.

Laws whose cost per run puts them out of the budget are listed with ``hand_set: <reason>``: their
documented Params defaults are frozen as they are, and the log says so.

Output: the frozen gains (a YAML the study configs reference as ``gains:``) and the tuning log
(Markdown: every generation's best, the final per-combination RMSE and energy against the budget).
With ``apply_defaults`` the gains are also written back as the defaults of the law sources and of
``config/controller.yaml`` (:mod:`pkblc_ros.study.defaults`).
"""
from __future__ import annotations

import dataclasses
import math
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from pkblc_ros.core.disturbances import Disturbances
from pkblc_ros.core.laws import LAW_NAMES
from pkblc_ros.core.metrics import METRIC_NAMES
from pkblc_ros.core.params import Params, spec
from pkblc_ros.core.sim import n_steps, reference_table
from pkblc_ros.errors import ConfigError
from pkblc_ros.study.config import (LawSpec, StudyConfig, _load_law_class, _mapping, _params,
                                    load_config, read_yaml, unknown_keys)
from pkblc_ros.study.runner import Executor, plan

_RMSE = METRIC_NAMES.index('rmse')
_ENERGY = METRIC_NAMES.index('energy')


@dataclasses.dataclass(frozen=True)
class TrainParams(Params):
    """The training subset."""

    PREFIX = 'train'

    trajectories: str = spec('circle,figure_eight', description='comma-separated trajectories')
    scenarios: str = spec('ideal,noise,noise_slip', description='comma-separated scenarios')
    trials: int = spec(4, description='trials per (trajectory, scenario)', gt=0)
    seed: int = spec(1, description='base seed of the training draws (not the study seed)',
                     gt_eq=0)


@dataclasses.dataclass(frozen=True)
class SearchParams(Params):
    """The CMA-ES search."""

    PREFIX = 'search'

    budget_factor: float = spec(1.5, description='energy budget as a multiple of E_ref', gt=0.0)
    evaluations: int = spec(96, description='gain sets evaluated per law (the fixed budget)',
                            gt=0)
    popsize: int = spec(8, description='CMA-ES population (candidates per generation, one batch)',
                        gt=1)
    sigma0: float = spec(0.5, description='initial CMA-ES step in log-gain units (0.5: a factor '
                         'of e^0.5 = 1.65)', gt=0.0)
    seed: int = spec(1, description='seed of the CMA-ES sampling', gt=0)


@dataclasses.dataclass(frozen=True)
class LawTuning:
    law: str
    tune: tuple[str, ...]
    start: Params
    hand_set: str = ''


@dataclasses.dataclass(frozen=True)
class TuningConfig:
    study: StudyConfig
    train: TrainParams
    search: SearchParams
    laws: tuple[LawTuning, ...]
    gains_out: Path
    log_out: Path
    source: str


def load_tuning(path: str | Path, *, laws: Sequence[str] | None = None) -> TuningConfig:
    """Read and validate a tuning config (everything is checked before anything runs)."""
    p = Path(path)
    top = _mapping(read_yaml(p), str(p))
    unknown_keys('', top, ['study', 'train', 'search', 'laws', 'output'])
    base_dir = p.parent
    study_path = top.get('study')
    if not isinstance(study_path, str):
        raise ConfigError(f'{p}: study must be the path of a study config')
    study = load_config(base_dir / study_path)
    train = _params(TrainParams, top.get('train'), 'train')
    search = _params(SearchParams, top.get('search'), 'search')
    trajs = _names(train.trajectories, study.trajectory_names, 'train.trajectories')
    scens = _names(train.scenarios, study.scenario_names, 'train.scenarios')
    study = dataclasses.replace(
        study, trajectories=tuple(t for t in study.trajectories if t.name in trajs),
        scenarios=tuple(s for s in study.scenarios if s.name in scens),
        study=study.study.replace(trials=train.trials, seed=train.seed, keep_trial=0),
        report=study.report.replace(figure_trajectory=trajs[0], figure_scenario=scens[0]))
    entries = _mapping(top.get('laws'), 'laws')
    if not entries:
        raise ConfigError('laws: name the laws to tune and their gains')
    out = []
    for name, entry in entries.items():
        where = f'laws.{name}'
        if name not in LAW_NAMES:
            raise ConfigError(f'{where}: unknown law {name!r}; valid laws: {", ".join(LAW_NAMES)}')
        item = _mapping(entry, where)
        unknown_keys(f'{where}.', item, ['tune', 'start', 'hand_set'])
        cls = _load_law_class(name, where)
        fields = {f.name: f for f in cls.Params.fields()}
        hand_set = item.get('hand_set', '')
        if not isinstance(hand_set, str):
            raise ConfigError(f'{where}.hand_set must be the reason, as a string')
        if hand_set:
            if 'tune' in item or 'start' in item:
                raise ConfigError(f'{where}: a hand-set law has no tune or start')
            out.append(LawTuning(law=name, tune=(), start=cls.Params(), hand_set=hand_set))
            continue
        tune = item.get('tune')
        if not isinstance(tune, list) or not tune:
            raise ConfigError(f'{where}.tune must be a non-empty list of gains')
        for g in tune:
            if g not in fields:
                unknown_keys(f'{where}.tune: ', {g: None}, list(fields))
            if fields[g].kind is not float:
                raise ConfigError(f'{where}.tune: {g} is not a float gain')
        start = _mapping(item.get('start'), f'{where}.start')
        unknown_keys(f'{where}.start.', start, list(fields))
        try:
            params = cls.Params.from_mapping(start)
        except ConfigError as err:
            raise ConfigError(f'{where}.start: {err}') from err
        out.append(LawTuning(law=name, tune=tuple(tune), start=params))
    if laws is not None:
        known = [t.law for t in out]
        for name in laws:
            if name not in known:
                raise ConfigError(f'unknown law {name!r} in --laws; this tuning config has: '
                                  f'{", ".join(known)}')
        out = [t for t in out if t.law in laws]
    outputs = _mapping(top.get('output'), 'output')
    unknown_keys('output.', outputs, ['gains', 'log'])
    gains_out = base_dir / str(outputs.get('gains', 'tuned_gains.yaml'))
    log_out = base_dir / str(outputs.get('log', '../docs/tuning_log.md'))
    return TuningConfig(study=study, train=train, search=search, laws=tuple(out),
                        gains_out=gains_out, log_out=log_out, source=str(p))


def _names(text: str, valid: Sequence[str], where: str) -> list[str]:
    names = [n.strip() for n in text.split(',') if n.strip()]
    if not names:
        raise ConfigError(f'{where} must name at least one entry')
    for n in names:
        if n not in valid:
            raise ConfigError(f'{where}: {n!r} is not in the study (valid: {", ".join(valid)})')
    return names


def reference_energy(config: StudyConfig) -> dict[str, float]:
    """Nominal E_ref = sum (v_d^2 + omega_d^2) dt over the protocol's samples, per trajectory."""
    dt = config.loop.dt
    out = {}
    for t in config.trajectories:
        table = reference_table(t.trajectory, dt, n_steps(t.trajectory, dt))
        v, w = np.asarray(table.v), np.asarray(table.omega)
        out[t.name] = float(np.sum((v * v + w * w) * dt))
    return out


def run_reference_energy(config: StudyConfig) -> dict[tuple[str, str], float]:
    """The reference's own energy on the runs of each (trajectory, scenario), trial mean: the
    energy of the command that executes the reference exactly on each run's plant, i.e. the
    feedforward divided by the run's own slip factors ``1 - s[k]`` (the nominal E_ref without
    slip). The slip draws are the runs' own (same streams, seed and trials as the study's)."""
    dt = config.loop.dt
    trials = list(range(config.study.trials))
    out: dict[tuple[str, str], float] = {}
    for t in config.trajectories:
        n = n_steps(t.trajectory, dt)
        table = reference_table(t.trajectory, dt, n)
        ff = np.stack([np.asarray(table.v), np.asarray(table.omega)], axis=1)   # (n, 2)
        for sc in config.scenarios:
            if not sc.params.slip:
                out[(t.name, sc.name)] = float(np.sum(ff * ff) * dt)
                continue
            dist = Disturbances(sc.params, trajectory=t.name, trials=trials,
                                base_seed=config.study.seed)
            ones = np.ones((len(trials), 2))
            energy = np.zeros(len(trials))
            for k in range(n):
                need = ff[k] / dist.actuate(k, ones)       # (trials, 2): v_d / (1 - s_v), ...
                energy += np.sum(need * need, axis=1) * dt
            out[(t.name, sc.name)] = float(energy.mean())
    return out


@dataclasses.dataclass
class Evaluation:
    gains: dict[str, Any]
    rmse: float
    excess: float
    combos: list[dict[str, Any]]

    @property
    def score(self) -> tuple[float, float]:
        return (self.excess, self.rmse)


class Evaluator:
    """Evaluates gain sets of one law on the training subset (batched over candidates)."""

    def __init__(self, cfg: TuningConfig, law: str, executor: Executor) -> None:
        self.cfg = cfg
        self.law = law
        self.executor = executor
        self.e_ref = run_reference_energy(cfg.study)
        self.count = 0
        self._cache: dict[tuple[tuple[str, Any], ...], Evaluation] = {}

    def evaluate(self, candidates: Sequence[Params]) -> list[Evaluation]:
        todo: list[tuple[tuple[tuple[str, Any], ...], Params]] = []
        for c in candidates:
            key = tuple(sorted(c.as_dict().items()))
            if key not in self._cache and key not in [k for k, _ in todo]:
                todo.append((key, c))
        units, owners = [], []
        for j, (_, c) in enumerate(todo):
            study = dataclasses.replace(self.cfg.study, laws=(LawSpec(self.law, self.law, c),))
            for u in plan(study, keep=False):
                units.append(u)
                owners.append(j)
        results = self.executor.run(units) if units else []
        scen = self.cfg.study.scenario_names
        budget = self.cfg.search.budget_factor
        for j, (key, c) in enumerate(todo):
            rmse, combos = [], []
            for u, r, owner in zip(units, results, owners):
                if owner != j:
                    continue
                rows = np.array([si for si, _ in u.rows])
                for si in sorted(set(rows.tolist())):
                    sel = rows == si
                    e_mean = float(r.metrics[sel, _ENERGY].mean())
                    combos.append({'trajectory': u.trajectory, 'scenario': scen[si],
                                   'rmse': float(r.metrics[sel, _RMSE].mean()),
                                   'energy': e_mean,
                                   'budget': budget * self.e_ref[(u.trajectory, scen[si])]})
                rmse.append(r.metrics[:, _RMSE])
            excess = max([0.0] + [cb['energy'] / cb['budget'] - 1.0 for cb in combos])
            self._cache[key] = Evaluation(gains=c.as_dict(),
                                          rmse=float(np.concatenate(rmse).mean()),
                                          excess=excess, combos=combos)
            self.count += 1
        return [self._cache[tuple(sorted(c.as_dict().items()))] for c in candidates]


_INFEASIBLE = 1e6
_REJECTED = 1e12


def _rank_value(e: Evaluation | None) -> float:
    """The lexicographic score as one number with the same order (CMA-ES uses ranks only)."""
    if e is None:
        return _REJECTED
    return e.rmse if e.excess <= 0.0 else _INFEASIBLE * (1.0 + e.excess)


def _better(a: Evaluation, b: Evaluation) -> bool:
    """a better than b: less budget excess, or the same excess and a lower mean RMSE."""
    if a.excess < b.excess - 1e-12:
        return True
    return abs(a.excess - b.excess) <= 1e-12 and a.rmse < b.rmse


def _candidate(start: Params, tune: Sequence[str], x: Sequence[float]) -> Params | None:
    values = {g: float(getattr(start, g) * math.exp(float(xi))) for g, xi in zip(tune, x)}
    try:
        return start.replace(**values)
    except ConfigError:
        return None


def tune_law(cfg: TuningConfig, lt: LawTuning, executor: Executor,
             progress: bool = False) -> dict[str, Any]:
    """CMA-ES for one law; returns the record written to the gains file."""
    import cma  # the optimiser, only when tuning

    if lt.hand_set:
        gains = lt.start.as_dict()
        return {'law': lt.law, 'hand_set': lt.hand_set, 'tuned': [], 'start': gains,
                'final': gains, 'evaluations': 0}
    ev = Evaluator(cfg, lt.law, executor)
    sp = cfg.search
    start_eval = ev.evaluate([lt.start])[0]
    best_params, best = lt.start, start_eval
    dim = max(len(lt.tune), 2)
    es = cma.CMAEvolutionStrategy([0.0] * dim, sp.sigma0, {
        'seed': sp.seed, 'popsize': sp.popsize, 'verbose': -9, 'maxfevals': sp.evaluations,
        'tolfun': 0.0, 'tolx': 1e-6, 'tolflatfitness': sp.evaluations})
    generations: list[dict[str, Any]] = []
    used = 1
    while used < sp.evaluations and not es.stop():
        xs = es.ask()
        xs = xs[:sp.evaluations - used]
        cands = [_candidate(lt.start, lt.tune, x[:len(lt.tune)]) for x in xs]
        valid = [c for c in cands if c is not None]
        evals = dict(zip([id(c) for c in valid], ev.evaluate(valid))) if valid else {}
        scores = [_rank_value(evals.get(id(c)) if c is not None else None) for c in cands]
        used += len(xs)
        if len(xs) == sp.popsize:
            es.tell(xs, scores)
        gen_best = None
        for c in valid:
            e = evals[id(c)]
            if gen_best is None or _better(e, gen_best[1]):
                gen_best = (c, e)
            if _better(e, best):
                best_params, best = c, e
        generations.append({'generation': len(generations) + 1, 'evaluations': used,
                            'best_rmse': gen_best[1].rmse if gen_best else float('nan'),
                            'best_excess': gen_best[1].excess if gen_best else float('nan'),
                            'so_far_rmse': best.rmse, 'so_far_excess': best.excess})
        if progress:
            print(f'  {lt.law}: generation {len(generations)}  best so far rmse '
                  f'{best.rmse:.5f}  excess {best.excess:.3f}', file=sys.stderr)
        if len(xs) < sp.popsize:
            break
    return {
        'law': lt.law, 'tuned': list(lt.tune), 'start': lt.start.as_dict(),
        'start_rmse': start_eval.rmse, 'start_excess': start_eval.excess,
        'start_combos': start_eval.combos,
        'final': best_params.as_dict(), 'final_rmse': best.rmse, 'final_excess': best.excess,
        'final_combos': best.combos, 'evaluations': used, 'generations': generations,
    }


def _plain(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, (np.floating, float)):
        return float(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    return value


def run_tuning(cfg: TuningConfig, *, workers: int | None = None, scheduler: str | None = None,
               gains_out: str | None = None, log_out: str | None = None,
               progress: bool = True, apply: bool = False) -> dict[str, Any]:
    """Tune every law of the config, then write the frozen gains and the tuning log (and, with
    ``apply``, make them the defaults of the law sources and of config/controller.yaml)."""
    gains_path = Path(gains_out) if gains_out else cfg.gains_out
    log_path = Path(log_out) if log_out else cfg.log_out
    previous: dict[str, Any] = {}
    if gains_path.exists():
        prev = read_yaml(gains_path) or {}
        if isinstance(prev, Mapping):
            previous = dict(prev.get('tuning', {}).get('laws', {}) or {})
    records = dict(previous)
    with Executor(workers=workers, scheduler=scheduler) as ex:
        for lt in cfg.laws:
            if progress:
                what = ", ".join(lt.tune) if lt.tune else f'hand-set: {lt.hand_set}'
                print(f'tuning {lt.law} ({what})', file=sys.stderr)
            records[lt.law] = _plain(tune_law(cfg, lt, ex, progress=progress))
    ordered = {law: records[law] for law in LAW_NAMES if law in records}
    meta = {
        'config': cfg.source, 'train': cfg.train.as_dict(), 'search': cfg.search.as_dict(),
        'reference_energy': reference_energy(cfg.study),
        'objective': 'min mean RMSE over the training runs s.t. mean E_u <= budget_factor x '
                     'E_ref for every training (trajectory, scenario), E_ref the energy of the '
                     'command that executes the reference on those runs',
        'laws': ordered,
    }
    doc = {'gains': {law: rec['final'] for law, rec in ordered.items()}, 'tuning': _plain(meta)}
    gains_path.parent.mkdir(parents=True, exist_ok=True)
    header = ('# Frozen default gains of every law, written by `pkblc-study tune` '
              f'({Path(cfg.source).name}).\n# Do not edit by hand: rerun the tuning. The log is '
              'docs/tuning_log.md.\n')
    gains_path.write_text(header + yaml.safe_dump(doc, sort_keys=False, width=99),
                          encoding='utf-8')
    log_path.parent.mkdir(parents=True, exist_ok=True)
    log_path.write_text(tuning_log(meta, cfg), encoding='utf-8')
    if apply:
        from pkblc_ros.study import defaults
        package = Path(__file__).resolve().parents[1]
        controller = Path(cfg.source).resolve().parent / 'controller.yaml'
        for path in defaults.apply_defaults(doc['gains'], controller, package):
            if progress:
                print(f'defaults written: {path}', file=sys.stderr)
    return doc


def _g(v: float) -> str:
    return f'{v:.6g}'


def tuning_log(meta: Mapping[str, Any], cfg: TuningConfig) -> str:
    """The Markdown tuning log (generated from the recorded search)."""
    tr, sp = meta['train'], meta['search']
    lines = [
        '# Tuning log', '',
        'Generated by `pkblc-study tune ' + cfg.source + '`; do not edit by hand. The frozen '
        'gains are in `' + str(cfg.gains_out.name) + '`, which the study configs reference; '
        'they are also the defaults of the law classes and of `config/controller.yaml`.',
        '',
        '## Procedure', '',
        f'- Training subset: trajectories {tr["trajectories"]}, scenarios {tr["scenarios"]}, '
        f'{tr["trials"]} trials each, seed {tr["seed"]} (the study itself uses its own seed).',
        '- Objective: the minimum mean RMSE over the training runs, subject to the energy budget: '
        f'for every training trajectory and scenario the mean E_u <= {sp["budget_factor"]:g} x '
        'E_ref, E_ref the energy of the command that executes the reference exactly on the same '
        'runs: sum (v_d^2 + omega_d^2) dt without slip, sum ((v_d / (1 - s_v))^2 + (omega_d / '
        '(1 - s_w))^2) dt with each run\'s own slip draws (a law that keeps the clock under slip '
        'must spend more; a nominal budget there would reward falling behind). Score = (budget '
        'excess, mean RMSE), compared lexicographically.',
        '- Search: CMA-ES (the `cma` package) in log-gain space x = log(g / g_start) from each '
        'law\'s documented starting point (its Params defaults unless `start` is given), initial '
        f'step {sp["sigma0"]:g} (log units), population {sp["popsize"]} (one generation = one '
        f'batch of runs through the study executor), seed {sp["seed"]}, a fixed budget of '
        f'{sp["evaluations"]} evaluations per law (the start included). The result is the best '
        'gain set evaluated. Deterministic.',
        '- Nominal E_ref per trajectory: ' + ', '.join(
            f'{k} {v:.4f}' for k, v in meta['reference_energy'].items()) + '.',
        '',
        '## Result', '',
        '| Law | Tuned gains | Start RMSE | Final RMSE | Final excess | Evaluations |',
        '| --- | --- | ---: | ---: | ---: | ---: |',
    ]
    for law, rec in meta['laws'].items():
        if rec.get('hand_set'):
            lines.append(f'| {law} | hand-set: {rec["hand_set"]} | | | | 0 |')
            continue
        gains = ', '.join(f'{g} {_g(rec["start"][g])} -> {_g(rec["final"][g])}'
                          for g in rec['tuned'])
        lines.append(f'| {law} | {gains} | {rec["start_rmse"]:.5f} | {rec["final_rmse"]:.5f} | '
                     f'{rec["final_excess"]:.3f} | {rec["evaluations"]} |')
    for law, rec in meta['laws'].items():
        lines += ['', f'## {law}', '',
                  'Final gains: ' + ', '.join(f'`{k} = {v!r}`' for k, v in rec['final'].items())]
        if rec.get('hand_set'):
            lines += ['', f'Not tuned (hand-set): {rec["hand_set"]}.']
            continue
        lines += ['', '| Trajectory | Scenario | RMSE start | RMSE final | E_u final | Budget |',
                  '| --- | --- | ---: | ---: | ---: | ---: |']
        for a, b in zip(rec['start_combos'], rec['final_combos']):
            lines.append(f'| {b["trajectory"]} | {b["scenario"]} | {a["rmse"]:.5f} | '
                         f'{b["rmse"]:.5f} | {b["energy"]:.4f} | {b["budget"]:.4f} |')
        lines += ['', '| Generation | Evaluations | Generation best RMSE | Excess | Best so far '
                  'RMSE | Excess |', '| ---: | ---: | ---: | ---: | ---: | ---: |']
        for g in rec.get('generations', []):
            lines.append(f'| {g["generation"]} | {g["evaluations"]} | {g["best_rmse"]:.5f} | '
                         f'{g["best_excess"]:.3f} | {g["so_far_rmse"]:.5f} | '
                         f'{g["so_far_excess"]:.3f} |')
    lines.append('')
    return '\n'.join(lines)
