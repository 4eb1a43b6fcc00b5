"""The algorithm never imports ROS (docs/style.md rule 1)."""
from __future__ import annotations

import ast
import pathlib

from fresh_process import fresh_python  # noqa: I100 (test-local module)

CORE = pathlib.Path(__file__).resolve().parents[2] / 'pkblc_ros' / 'core'
FORBIDDEN = ('rclpy', 'rosidl', 'rosbags', 'mcap', 'rerun', 'matplotlib')


def _imported_modules(path: pathlib.Path) -> set[str]:
    tree = ast.parse(path.read_text(), filename=str(path))
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return names


def test_core_sources_import_no_ros_or_message_package():
    files = sorted(CORE.rglob('*.py'))
    assert files, 'core sources not found'
    offenders = []
    for f in files:
        for name in _imported_modules(f):
            top = name.split('.')[0]
            if top in FORBIDDEN or top.endswith('_msgs') or top.endswith('_msgs_py'):
                offenders.append(f'{f.relative_to(CORE)}: {name}')
    assert offenders == []


def test_importing_every_core_module_and_the_wire_format_loads_no_ros_module():
    mods = [f'pkblc_ros.core.{p.relative_to(CORE).with_suffix("").as_posix().replace("/", ".")}'
            for p in sorted(CORE.rglob('*.py')) if p.name != '__init__.py'] + ['pkblc_ros.cdr']
    code = ('import importlib, sys\n'
            f'for m in {mods!r}: importlib.import_module(m)\n'
            'bad = [m for m in sys.modules if m.split(".")[0] == "rclpy" or '
            'm.split(".")[0].endswith("_msgs")]\n'
            'print(",".join(bad))\n')
    assert fresh_python(code) == []
