"""docs/ros.md's topic and parameter tables: equal to what the params dataclasses generate, and
listing what a running controller and reference node create."""
from __future__ import annotations

from pathlib import Path
from typing import Any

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


def _type_name(cls: Any) -> str:
    pkg = cls.__module__.split('.')[0]
    kind = cls.__module__.split('.')[1]
    return f'{pkg}/{kind}/{cls.__name__}'


def _resolve(name: str, node: str) -> str:
    if name.startswith('~/'):
        return f'/{node}/{name[2:]}'
    return name if name.startswith('/') else f'/{name}'


STANDARD = ('/rosout', '/parameter_events')


def _live(node: Any) -> set[tuple[str, str, str]]:
    out = {('pub', p.topic_name, _type_name(p.msg_type)) for p in node.publishers}
    out |= {('sub', s.topic_name, _type_name(s.msg_type)) for s in node.subscriptions}
    out |= {('srv', node.resolve_service_name(s.srv_name), _type_name(s.srv_type))
            for s in node.services}
    return {e for e in out if e[1] not in STANDARD and not e[1].endswith((
        '_parameters', '_parameter_types', '/describe_parameters', '_atomically',
        '/get_type_description'))}


def _table(name: str) -> tuple[set[tuple[str, str, str]], set[tuple[str, str, str]]]:
    """(every endpoint the table lists, those it lists as always there)."""
    node = next(n for n in interfaces._nodes() if n.executable == name)
    every, always = set(), set()
    for e in node.endpoints:
        entry = (e.kind, _resolve(e.name, name), e.type)
        every.add(entry)
        if 'TwistStamped with' in e.when:
            every.add((e.kind, entry[1], 'geometry_msgs/msg/TwistStamped'))
        if e.when in ('', 'configured'):
            always.add(entry)
    return every, always


@pytest.mark.parametrize('stamped', [False, True])
def test_the_controller_table_lists_what_a_running_controller_has(probe: Any,
                                                                  stamped: bool) -> None:
    from rclpy.parameter import Parameter

    from pkblc_ros.ros.controller_node import Controller
    node = Controller(context=probe.context, parameter_overrides=[
        Parameter('publish_wheel_speeds', value=True),
        Parameter('enable_stamped_cmd_vel', value=stamped)])
    try:
        live = _live(node)
        every, always = _table('controller')
        assert live <= every, live - every
        assert always <= live, always - live
    finally:
        node.on_stop()
        node.destroy_node()


def test_the_reference_table_lists_what_a_running_reference_node_has(probe: Any) -> None:
    from rclpy.parameter import Parameter

    from pkblc_ros.ros.reference_node import ReferenceNode
    for start in ('now', 'first_odom'):
        node = ReferenceNode(context=probe.context,
                             parameter_overrides=[Parameter('start', value=start)])
        try:
            live = _live(node)
            every, always = _table('reference')
            assert live <= every, live - every
            assert always <= live, always - live
        finally:
            node.destroy_node()
