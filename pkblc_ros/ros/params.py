"""ROS parameters declared from a core :class:`~pkblc_ros.core.params.Params` dataclass.

Each field becomes a parameter ``<prefix>.<field>`` with a ``ParameterDescriptor`` carrying its
description (with unit and rule), its range (when both bounds are finite) and ``read_only``. A set
request is validated in the on-set callback by building the candidate dataclass (the one validation
the study YAML also goes through): a violation is rejected with the dataclass's reason, the node
keeps running. The accepted value is applied in the post-set callback.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any, Generic, TypeVar

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.exceptions import (InvalidParameterTypeException, InvalidParameterValueException,
                              ParameterException)
from rclpy.node import Node
from rclpy.parameter import Parameter

from pkblc_ros.core.params import FieldInfo, Params
from pkblc_ros.errors import ConfigError

P = TypeVar('P', bound=Params)


def descriptor(info: FieldInfo, *, read_only: bool = False) -> ParameterDescriptor:
    """The ParameterDescriptor of one dataclass field."""
    text = info.description
    if info.unit:
        text += f' [{info.unit}]'
    rule = info.rule()
    desc = ParameterDescriptor(description=text, read_only=bool(info.read_only or read_only))
    if rule:
        desc.additional_constraints = rule
    lo, hi = info.lower, info.upper
    if lo is not None and hi is not None and math.isfinite(lo) and math.isfinite(hi):
        if info.kind is float:
            desc.floating_point_range = [FloatingPointRange(
                from_value=float(lo), to_value=float(hi), step=0.0)]
        elif info.kind is int:
            desc.integer_range = [IntegerRange(from_value=int(math.ceil(lo)),
                                               to_value=int(math.floor(hi)), step=0)]
    return desc


def _default(info: FieldInfo, value: Any) -> Any:
    if info.kind is float:
        return float(value)
    if info.kind is int:
        return int(value)
    if info.kind is bool:
        return bool(value)
    return str(value)


class ParamsBinding(Generic[P]):
    """A Params dataclass bound to a node's parameters, kept current on every accepted set.

    Parameters
    ----------
    node : the node that declares the parameters.
    cls : the Params dataclass.
    prefix : parameter namespace (``'pkblc'`` -> ``pkblc.k_y``); defaults to ``cls.PREFIX``;
        ``''`` declares the fields at the top level.
    defaults : per-field defaults overriding the dataclass's (e.g. a named scenario's).
    read_only : field names fixed after start-up (besides the fields marked read_only).
    on_change : ``callback(old, new)`` called after an accepted change.

    Raises
    ------
    ConfigError
        A start-up value (parameter override) of the wrong type or violating a rule.
    """

    def __init__(self, node: Node, cls: type[P], *, prefix: str | None = None,
                 defaults: Mapping[str, Any] | None = None, read_only: tuple[str, ...] = (),
                 on_change: Callable[[P, P], None] | None = None) -> None:
        self.node = node
        self.cls = cls
        self.prefix = cls.PREFIX if prefix is None else prefix
        self.on_change = on_change
        infos = cls.fields()
        self._names = {self.param_name(i.name): i for i in infos}
        defaults = dict(defaults or {})
        values: dict[str, Any] = {}
        for info in infos:
            name = self.param_name(info.name)
            default = _default(info, defaults.get(info.name, info.default))
            try:
                param = node.declare_parameter(
                    name, default, descriptor(info, read_only=info.name in read_only))
            except InvalidParameterTypeException as err:
                raise ConfigError(
                    f'parameter {name} must be of type {info.kind.__name__} '
                    f'(default {default!r}): {err}') from err
            except (InvalidParameterValueException, ParameterException) as err:
                raise ConfigError(f'parameter {name}: {err}') from err
            values[info.name] = param.value
        self.value: P = cls.from_mapping(values)
        self._pending: P | None = None
        node.add_on_set_parameters_callback(self._validate)
        node.add_post_set_parameters_callback(self._apply)

    def param_name(self, field: str) -> str:
        return f'{self.prefix}.{field}' if self.prefix else field

    def _mine(self, params: list[Parameter]) -> dict[str, Any]:
        return {self._names[p.name].name: p.value for p in params if p.name in self._names}

    def _candidate(self, params: list[Parameter]) -> P | None:
        changes = self._mine(params)
        if not changes:
            return None
        return self.value.replace(**changes)

    def _validate(self, params: list[Parameter]) -> SetParametersResult:
        try:
            self._candidate(params)
        except ConfigError as err:
            return SetParametersResult(successful=False, reason=str(err))
        return SetParametersResult(successful=True)

    def _apply(self, params: list[Parameter]) -> None:
        try:
            new = self._candidate(params)
        except ConfigError:   # cannot happen: the on-set callback accepted it
            return
        if new is None:
            return
        old, self.value = self.value, new
        if self.on_change is not None:
            self.on_change(old, new)
