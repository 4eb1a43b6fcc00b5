"""The parameter files and the launch file name only what exists, and load into the dataclasses."""
from __future__ import annotations

import ast
from pathlib import Path

import yaml

from pkblc_ros.core.health import DiagnosticsParams
from pkblc_ros.core.laws import LAW_NAMES, law_class
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.ros.controller_node import ControllerNodeParams
from pkblc_ros.ros.estimator_node import EstimatorParams
from pkblc_ros.ros.kinematic_sim_node import SimNodeParams
from pkblc_ros.ros.param_files import FILES
from pkblc_ros.ros.reference_node import ReferenceNodeParams

ROOT = Path(__file__).resolve().parents[2]


def _params(name: str, node: str) -> dict:
    data = yaml.safe_load((ROOT / 'config' / name).read_text())
    return data[node]['ros__parameters']


def _console_scripts() -> set[str]:
    tree = ast.parse((ROOT / 'setup.py').read_text())
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and ' = ' in node.value:
            names.add(node.value.split(' = ')[0].strip())
    return names


def test_controller_yaml_holds_every_law_with_valid_gains() -> None:
    p = _params('controller.yaml', 'controller')
    node = {k: v for k, v in p.items() if not isinstance(v, dict)}
    ControllerNodeParams.from_mapping(node)
    RobotParams.from_mapping(p['robot'])
    assert DiagnosticsParams.from_mapping(p['diagnostics']) == DiagnosticsParams()
    for law in LAW_NAMES:
        cls = law_class(law).Params
        assert set(p[law]) == {f.name for f in cls.fields()}, law
        gains = cls.from_mapping(p[law])
        for f in cls.fields():   # floats written as floats (a ROS double parameter)
            assert type(p[law][f.name]) is f.kind, (law, f.name)
        assert gains == cls(), f'{law}: controller.yaml differs from the documented defaults'


def test_controller_and_sim_yaml_are_what_the_writer_makes_of_the_dataclasses() -> None:
    for name, text in FILES.items():
        assert (ROOT / 'config' / name).read_text() == text(), \
            f'config/{name} is stale: run python -m pkblc_ros.ros.param_files'
    node = _params('controller.yaml', 'controller')
    assert {k: v for k, v in node.items() if not isinstance(v, dict)} == \
        ControllerNodeParams().as_dict()
    sim = _params('sim.yaml', 'kinematic_sim')
    assert {k: v for k, v in sim.items() if not isinstance(v, dict)} == SimNodeParams().as_dict()


def test_param_writer_cli(tmp_path, capsys) -> None:
    from pkblc_ros.ros.param_files import main
    assert main([str(tmp_path)]) == 0
    assert (tmp_path / 'sim.yaml').read_text() == FILES['sim.yaml']()
    assert main([str(tmp_path / 'missing')]) == 2
    assert 'is not a directory' in capsys.readouterr().err


def test_sim_and_reference_yaml_load() -> None:
    p = _params('sim.yaml', 'kinematic_sim')
    SimNodeParams.from_mapping({k: v for k, v in p.items() if not isinstance(v, dict)})
    RobotParams.from_mapping(p['robot'])
    ReferenceNodeParams.from_mapping(_params('reference.yaml', 'reference'))
    assert EstimatorParams.from_mapping(_params('estimator.yaml', 'estimator')) == \
        EstimatorParams()


def test_launch_file_compiles_and_names_existing_executables_and_files() -> None:
    src = (ROOT / 'launch' / 'sim.launch.py').read_text()
    tree = ast.parse(src)
    compile(tree, 'sim.launch.py', 'exec')
    executables = {kw.value.value for node in ast.walk(tree) if isinstance(node, ast.Call)
                   for kw in node.keywords
                   if kw.arg == 'executable' and isinstance(kw.value, ast.Constant)}
    assert executables == {'kinematic_sim', 'reference', 'controller', 'estimator'}
    assert executables <= _console_scripts()
    files = next(ast.literal_eval(n.value) for n in ast.walk(tree) if isinstance(n, ast.Assign)
                 and any(isinstance(t, ast.Name) and t.id == 'PARAM_FILES' for t in n.targets))
    assert set(files) == executables
    for name in files.values():
        assert (ROOT / 'config' / name).is_file(), name
    setup = (ROOT / 'setup.py').read_text()
    assert "glob('config/*.yaml')" in setup and "glob('launch/*.launch.py')" in setup
