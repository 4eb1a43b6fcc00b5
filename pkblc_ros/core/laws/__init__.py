"""Registry of tracking laws: ``law`` name -> module. Unknown names raise a ConfigError."""
from __future__ import annotations

import importlib
from collections.abc import Mapping
from typing import Any

from pkblc_ros.core.laws.base import Law, Reference, State
from pkblc_ros.core.params import Params
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.errors import ConfigError

__all__ = ['LAW_NAMES', 'Law', 'Reference', 'State', 'law_class', 'make_law']

_MODULES = {
    'pkblc': ('pkblc_ros.core.laws.pkblc', 'Pkblc'),
    'lqr': ('pkblc_ros.core.laws.lqr', 'Lqr'),
    'sliding_mode': ('pkblc_ros.core.laws.sliding_mode', 'SlidingMode'),
    'pid': ('pkblc_ros.core.laws.pid', 'Pid'),
    'pure_pursuit': ('pkblc_ros.core.laws.pure_pursuit', 'PurePursuit'),
    'adaptive_pure_pursuit': ('pkblc_ros.core.laws.adaptive_pure_pursuit',
                              'AdaptivePurePursuit'),
    'stanley': ('pkblc_ros.core.laws.stanley', 'Stanley'),
    'mpc_grid': ('pkblc_ros.core.laws.mpc_grid', 'MpcGrid'),
    'pure_pursuit_classic': ('pkblc_ros.core.laws.pure_pursuit', 'PurePursuitClassic'),
    'adaptive_pure_pursuit_classic': ('pkblc_ros.core.laws.adaptive_pure_pursuit',
                                      'AdaptivePurePursuitClassic'),
    'stanley_classic': ('pkblc_ros.core.laws.stanley', 'StanleyClassic'),
    'pkblc_i': ('pkblc_ros.core.laws.pkblc_i', 'PkblcI'),
    'mppi': ('pkblc_ros.core.laws.mppi', 'Mppi'),
    'nmpc': ('pkblc_ros.core.laws.nmpc', 'Nmpc'),
}

LAW_NAMES: tuple[str, ...] = tuple(_MODULES)
"""Every registered law: the paper's eight in its order of presentation, then the additions."""


def law_class(name: str) -> type[Law[Any]]:
    """The law class registered under ``name``."""
    entry = _MODULES.get(name)
    if entry is None:
        raise ConfigError(f'unknown law {name!r}; valid laws: {", ".join(LAW_NAMES)}')
    module = importlib.import_module(entry[0])
    cls: type[Law[Any]] = getattr(module, entry[1])
    return cls


def make_law(name: str, params: Params | Mapping[str, Any] | None = None,
             robot: RobotParams | None = None) -> Law[Any]:
    """Instantiate a registered law with validated params (mapping or Params)."""
    return law_class(name)(params, robot)
