"""Timed waypoint files: CSV (``t,x,y``) or YAML (``waypoints: [[t, x, y], ...]``), read into a
core :class:`~pkblc_ros.core.trajectories.TimedPath`.

CSV: an optional header row naming the columns ``t``, ``x``, ``y`` (any order, other columns
ignored; without a header the first three values of a row are t, x, y); blank lines and lines
starting with ``#`` are skipped. YAML: a list under ``waypoints`` (or the document itself), each
waypoint ``[t, x, y]`` or ``{t: .., x: .., y: ..}``.

Every problem is one :class:`~pkblc_ros.errors.ConfigError` line naming the file, the line (and,
where there is one, the column), as compilers do::

    waypoints.csv:7: column t: 'abc' is not a number
    waypoints.csv:1: missing column y (have t, x)
    waypoints.csv:4: 2 values, expected 3 (t, x, y)
    waypoints.csv:6: column t: 1.5 is not after 2.0 (line 5): times must increase
    waypoints.yaml:3:12: waypoint needs t, x, y (has t, x)
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import yaml

from pkblc_ros.core.trajectories import TimedPath
from pkblc_ros.errors import ConfigError

COLUMNS = ('t', 'x', 'y')


def _number(where: str, column: str, text: object) -> float:
    if isinstance(text, bool) or not isinstance(text, (str, int, float)):
        raise ConfigError(f'{where}: column {column}: {text!r} is not a number')
    try:
        value = float(text)
    except ValueError:
        raise ConfigError(f'{where}: column {column}: {text!r} is not a number') from None
    if not math.isfinite(value):
        raise ConfigError(f'{where}: column {column}: {text!r} is not finite')
    return value


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _read_csv(name: str, text: str) -> list[tuple[int, list[float]]]:
    rows: list[tuple[int, list[float]]] = []
    header: list[int] | None = None
    for lineno, rec in enumerate(csv.reader(text.splitlines()), start=1):
        if not rec or not ''.join(rec).strip() or rec[0].lstrip().startswith('#'):
            continue
        where = f'{name}:{lineno}'
        if header is None and not rows and not _is_number(rec[0].strip()):
            have = [h.strip().lower() for h in rec]
            missing = [c for c in COLUMNS if c not in have]
            if missing:
                raise ConfigError(f'{where}: missing column {", ".join(missing)} '
                                  f'(have {", ".join(h for h in have if h)})')
            header = [have.index(c) for c in COLUMNS]
            continue
        if header is not None:
            short = [c for c, i in zip(COLUMNS, header) if i >= len(rec) or not rec[i].strip()]
            if short:
                raise ConfigError(f'{where}: no value in column {", ".join(short)}')
            rows.append((lineno, [_number(where, c, rec[i].strip())
                                  for c, i in zip(COLUMNS, header)]))
        else:
            values = [v.strip() for v in rec]
            if len(values) < 3 or not all(values[:3]):
                n = sum(1 for v in values if v)
                raise ConfigError(f'{where}: {n} value{"s" if n != 1 else ""}, expected 3 '
                                  '(t, x, y)')
            rows.append((lineno, [_number(where, c, v) for c, v in zip(COLUMNS, values)]))
    return rows


def _yaml_scalar(node: yaml.Node) -> object:
    """A scalar's text (converted by :func:`_number`); a list or mapping where a number belongs
    is shown as such."""
    if isinstance(node, yaml.ScalarNode):
        return node.value
    return '[...]' if isinstance(node, yaml.SequenceNode) else '{...}'


def _read_yaml(name: str, text: str) -> list[tuple[int, list[float]]]:
    try:
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as err:
        mark = getattr(err, 'problem_mark', None)
        where = f'{name}:{mark.line + 1}:{mark.column + 1}' if mark is not None else name
        problem = getattr(err, 'problem', None) or str(err).splitlines()[0]
        raise ConfigError(f'{where}: not valid YAML ({problem})') from None
    if root is None:
        raise ConfigError(f'{name}:1: no waypoints (the file is empty)')
    seq = root
    if isinstance(root, yaml.MappingNode):
        found = [v for k, v in root.value if isinstance(k, yaml.ScalarNode)
                 and k.value == 'waypoints']
        if not found:
            keys = ', '.join(k.value for k, _ in root.value if isinstance(k, yaml.ScalarNode))
            raise ConfigError(f'{name}:{root.start_mark.line + 1}: no key waypoints '
                              f'(have {keys})')
        seq = found[0]
    if not isinstance(seq, yaml.SequenceNode):
        raise ConfigError(f'{name}:{seq.start_mark.line + 1}: waypoints must be a list of '
                          '[t, x, y] or {t, x, y}')
    rows: list[tuple[int, list[float]]] = []
    for wp in seq.value:
        line = wp.start_mark.line + 1
        where = f'{name}:{line}:{wp.start_mark.column + 1}'
        if isinstance(wp, yaml.MappingNode):
            fields = {k.value: v for k, v in wp.value if isinstance(k, yaml.ScalarNode)}
            missing = [c for c in COLUMNS if c not in fields]
            if missing:
                raise ConfigError(f'{where}: waypoint needs t, x, y (has '
                                  f'{", ".join(fields) or "none"})')
            nodes = [fields[c] for c in COLUMNS]
        elif isinstance(wp, yaml.SequenceNode):
            if len(wp.value) < 3:
                n = len(wp.value)
                raise ConfigError(f'{where}: {n} value{"s" if n != 1 else ""}, expected 3 '
                                  '(t, x, y)')
            nodes = wp.value[:3]
        else:
            raise ConfigError(f'{where}: a waypoint is [t, x, y] or {{t, x, y}}, got '
                              f'{wp.value!r}')
        values = []
        for c, node in zip(COLUMNS, nodes):
            at = f'{name}:{node.start_mark.line + 1}:{node.start_mark.column + 1}'
            values.append(_number(at, c, _yaml_scalar(node)))
        rows.append((line, values))
    return rows


def load_waypoints(path: str) -> TimedPath:
    """A TimedPath from a CSV or YAML waypoint file (see the module docstring).

    Raises
    ------
    ConfigError
        One line naming the file and line: a missing file, a value that is not a finite number,
        a missing column, a short row, fewer than two waypoints, times that do not increase.
    """
    file = Path(path)
    if not file.is_file():
        raise ConfigError(f'{path}: no such waypoint file')
    try:
        text = file.read_text(encoding='utf-8')
    except (OSError, UnicodeDecodeError) as err:
        raise ConfigError(f'{path}: cannot read the waypoint file ({err})') from None
    is_yaml = file.suffix.lower() in ('.yaml', '.yml')
    rows = _read_yaml(path, text) if is_yaml else _read_csv(path, text)
    end = text.count('\n') + (0 if text.endswith('\n') or not text else 1)
    if not rows:
        what = 'the file is empty' if not text.strip() else 'no data rows'
        raise ConfigError(f'{path}:{max(end, 1)}: no waypoints ({what})')
    if len(rows) < 2:
        raise ConfigError(f'{path}:{rows[0][0]}: only one waypoint; a timed path needs at '
                          'least 2')
    for (prev_line, prev), (line, row) in zip(rows, rows[1:]):
        if not row[0] > prev[0]:
            raise ConfigError(f'{path}:{line}: column t: {row[0]:g} is not after {prev[0]:g} '
                              f'(line {prev_line}): times must increase')
    arr = np.array([r for _, r in rows], dtype=np.float64)
    return TimedPath(arr[:, 0], arr[:, 1], arr[:, 2])
