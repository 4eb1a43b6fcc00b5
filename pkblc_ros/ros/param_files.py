"""The parameter files of the controller and the kinematic_sim, written from their dataclasses.

    python -m pkblc_ros.ros.param_files [CONFIG_DIR]      # default: config/

writes ``controller.yaml`` (the node's parameters, ``diagnostics.*``, ``robot.*`` and every law's
default gains) and ``sim.yaml`` (the sim's parameters and ``robot.*``): every field with its
default and a comment (description, [unit], (rule)) from its ``spec()``.
``test/ros/test_config_files.py`` checks the files are what this writes.
"""
from __future__ import annotations

import sys
from pathlib import Path

from pkblc_ros.core.health import DiagnosticsParams
from pkblc_ros.core.laws import LAW_NAMES, law_class
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.ros.controller_node import ControllerNodeParams
from pkblc_ros.ros.kinematic_sim_node import SimNodeParams
from pkblc_ros.study.defaults import field_lines, law_section

_SOURCE = ('# Written from the params dataclasses by `python -m pkblc_ros.ros.param_files`; '
           'edit those\n# (test/ros/test_config_files.py checks this file is what it writes).\n')

CONTROLLER_HEADER = (
    "# controller parameters: the node, the robot limits and every law's default gains.\n"
    '# Only the section of the selected `law` is declared; the others are ignored.\n' + _SOURCE)

SIM_HEADER = (
    '# kinematic_sim parameters (docs/protocol.md defaults). scenario.* and plant.* override the '
    "named\n# scenario's; <trajectory>.* shape the trajectory (its name also keys the random "
    'streams).\n'
    + _SOURCE)


def controller_yaml() -> str:
    """The text of ``config/controller.yaml``."""
    return (CONTROLLER_HEADER + 'controller:\n  ros__parameters:\n'
            + field_lines(ControllerNodeParams(), '    ')
            + law_section(DiagnosticsParams()) + law_section(RobotParams())
            + ''.join(law_section(law_class(name).Params()) for name in LAW_NAMES))


def sim_yaml() -> str:
    """The text of ``config/sim.yaml``."""
    return (SIM_HEADER + 'kinematic_sim:\n  ros__parameters:\n'
            + field_lines(SimNodeParams(), '    ') + law_section(RobotParams()))


FILES = {'controller.yaml': controller_yaml, 'sim.yaml': sim_yaml}


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) > 1:
        print('usage: python -m pkblc_ros.ros.param_files [CONFIG_DIR]', file=sys.stderr)
        return 2
    folder = Path(args[0] if args else 'config')
    if not folder.is_dir():
        print(f'error: {folder} is not a directory', file=sys.stderr)
        return 2
    for name, text in FILES.items():
        (folder / name).write_text(text(), encoding='utf-8')
        print(folder / name)
    return 0


if __name__ == '__main__':
    sys.exit(main())
