"""Timed waypoint files: good CSV / YAML, and one line naming file and line for each bad one."""
from __future__ import annotations

from pathlib import Path

import pytest

from pkblc_ros.errors import ConfigError
from pkblc_ros.waypoints import load_waypoints

MALFORMED = [
    # (file name, content, the whole message after the file name)
    ('nan.csv', 't,x,y\n0,0,0\n1,1,0\n2,abc,0\n', ":4: column x: 'abc' is not a number"),
    ('t_text.csv', '# comment\nt,x,y\n0,0,0\n1,1,0\n2,1,1\n3,1,1\n4,2,1\nabc,1,1\n',
     ":8: column t: 'abc' is not a number"),
    ('missing.csv', 't,x\n0,0\n1,1\n', ':1: missing column y (have t, x)'),
    ('short.csv', '0,0,0\n1,1\n', ':2: 2 values, expected 3 (t, x, y)'),
    ('short_header.csv', 't,x,y\n0,0,0\n1,1,\n', ':3: no value in column y'),
    ('empty.csv', '', ':1: no waypoints (the file is empty)'),
    ('header_only.csv', 't,x,y\n', ':1: no waypoints (no data rows)'),
    ('one.csv', 't,x,y\n0,0,0\n', ':2: only one waypoint; a timed path needs at least 2'),
    ('repeat.csv', 't,x,y\n0,0,0\n1,1,0\n1,2,0\n',
     ':4: column t: 1 is not after 1 (line 3): times must increase'),
    ('back.csv', 't,x,y\n0,0,0\n2,1,0\n1.5,2,0\n',
     ':4: column t: 1.5 is not after 2 (line 3): times must increase'),
    ('inf.csv', '0,0,0\n1,inf,0\n', ":2: column x: 'inf' is not finite"),
    ('missing_key.yaml', 'waypoints:\n  - {t: 0.0, x: 0.0, y: 0}\n  - {t: 1.0, x: 0.0}\n',
     ':3:5: waypoint needs t, x, y (has t, x)'),
    ('short.yaml', 'waypoints:\n  - [0, 0, 0]\n  - [1, 2]\n',
     ':3:5: 2 values, expected 3 (t, x, y)'),
    ('text.yaml', 'waypoints:\n  - [0, 0, 0]\n  - [1, fast, 0]\n',
     ":3:9: column x: 'fast' is not a number"),
    ('syntax.yaml', 'waypoints:\n  - [0, 0, 0\n  - [1, 1, 0]\n', ':3:'),
    ('no_key.yaml', 'points:\n  - [0, 0, 0]\n', ':1: no key waypoints (have points)'),
    ('scalar.yaml', 'waypoints: 3\n', ':1: waypoints must be a list of [t, x, y] or {t, x, y}'),
    ('empty.yaml', '', ':1: no waypoints (the file is empty)'),
    ('repeat.yaml', 'waypoints:\n  - [0, 0, 0]\n  - [0, 1, 0]\n',
     ':3: column t: 0 is not after 0 (line 2): times must increase'),
]


@pytest.mark.parametrize('name, text, message', MALFORMED, ids=[m[0] for m in MALFORMED])
def test_malformed_waypoint_file_is_one_line_with_file_and_line(
        tmp_path: Path, name: str, text: str, message: str) -> None:
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(ConfigError) as err:
        load_waypoints(str(path))
    got = str(err.value)
    assert '\n' not in got
    assert got.startswith(f'{path}:'), got
    if message.endswith(':'):   # the parser's own words follow the line and column
        assert got.startswith(f'{path}{message}') and 'not valid YAML' in got, got
    else:
        assert got == f'{path}{message}'


def test_missing_file_names_it(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match='missing.csv: no such waypoint file'):
        load_waypoints(str(tmp_path / 'missing.csv'))


def test_good_csv_any_column_order_comments_and_extra_columns(tmp_path: Path) -> None:
    path = tmp_path / 'good.csv'
    path.write_text('# header follows\n\ny, t, yaw, x\n0,0,9,0\n0,1,9,1\n\n1,2.5,9,1\n')
    p = load_waypoints(str(path))
    assert p.waypoints.tolist() == [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [2.5, 1.0, 1.0]]


def test_good_csv_without_header_and_yaml_forms(tmp_path: Path) -> None:
    path = tmp_path / 'bare.csv'
    path.write_text('0,0,0\n1,0.5,0.25\n')
    assert load_waypoints(str(path)).waypoints.tolist() == [[0, 0, 0], [1, 0.5, 0.25]]
    yml = tmp_path / 'good.yaml'
    yml.write_text('waypoints:\n  - {t: 0.0, x: 0.0, y: 0.0}\n  - [1.0, 0.5, 0.1]\n'
                   '  - {y: 0.4, t: 2.5, x: 1}\n')
    assert load_waypoints(str(yml)).waypoints.tolist() == [[0, 0, 0], [1, 0.5, 0.1],
                                                           [2.5, 1, 0.4]]
    doc = tmp_path / 'list.yml'
    doc.write_text('- [0, 0, 0]\n- [2, 1, 0]\n')
    assert load_waypoints(str(doc)).t_end == 2.0
