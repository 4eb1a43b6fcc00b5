"""docs/ros.md's topic and parameter tables equal what the params dataclasses generate."""
from __future__ import annotations

from pathlib import Path

import pytest

from pkblc_ros.ros import interfaces

PAGE = Path(__file__).resolve().parents[2] / 'docs' / 'ros.md'


def test_docs_tables_are_generated_from_the_params_dataclasses() -> None:
    text = PAGE.read_text()
    assert interfaces.update(text) == text, (
        'docs/ros.md is out of date: python -m pkblc_ros.ros.interfaces --write docs/ros.md')


def test_every_declared_field_has_a_row(tmp_path: Path) -> None:
    from pkblc_ros.ros.controller_node import ControllerNodeParams
    block = interfaces.render()
    for info in ControllerNodeParams.fields():
        assert f'| `{info.name}` |' in block
    assert '| `robot.v_max` | float | `1.0` | m/s | > 0.0 | yes |' in block
    assert '| `rate_hz` | float | `50.0` | Hz | > 0.0 | no |' in block
    page = tmp_path / 'page.md'
    page.write_text('intro\n')
    assert interfaces.main(['--check', str(page)]) == 2
    page.write_text(f'intro\n{interfaces.BEGIN}\nold\n{interfaces.END}\ntail\n')
    assert interfaces.main(['--check', str(page)]) == 1
    assert interfaces.main(['--write', str(page)]) == 0
    assert interfaces.main(['--check', str(page)]) == 0
    assert page.read_text().endswith(f'{interfaces.END}\ntail\n')


@pytest.mark.parametrize('name', ['controller', 'reference', 'kinematic_sim', 'recorder',
                                  'replay'])
def test_each_node_has_a_section(name: str) -> None:
    assert f'### `{name}`' in interfaces.render()
