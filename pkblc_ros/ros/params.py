"""ROS parameters declared from a core :class:`~pkblc_ros.core.params.Params` dataclass.

Each field becomes a parameter ``<prefix>.<field>`` with a ``ParameterDescriptor`` carrying its
description (with unit and rule), its range (when both bounds are finite) and ``read_only``. A set
request is validated in the on-set callback by building the candidate dataclass (the one validation
the study YAML also goes through): a violation is rejected with the dataclass's reason, the node
keeps running. The accepted value is applied in the post-set callback.

Integers are accepted for float parameters, as people type them (``-p rate_hz:=500`` at start-up,
``ros2 param set /controller pkblc.k_y 30`` at run time): the value is coerced to a double, then
validated as any other. The parameters stay statically typed (``ros2 param describe`` says
``double``); at run time the coercion is a pre-set callback (one per node, before rclpy's type
check), at start-up a declaration whose override is an integer is made again with the float.
Every other wrong type is refused with rclpy's reason (``expected 'Type.DOUBLE' got
'Type.STRING'``).
"""
from __future__ import annotations

import math
import weakref
from collections.abc import Callable, Container, Mapping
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


def coerce_integers(params: list[Parameter], float_names: Container[str]) -> list[Parameter]:
    """``params`` with every integer value of a name in ``float_names`` made a double."""
    out = []
    for p in params:
        if p.name in float_names and p.type_ == Parameter.Type.INTEGER:
            p = Parameter(p.name, Parameter.Type.DOUBLE, float(p.value))
        out.append(p)
    return out


class _FloatCoercion:
    """The node's one pre-set callback (rclpy concatenates what each pre-set callback returns,
    so several would repeat the list): integers for the float parameters of every binding."""

    def __init__(self) -> None:
        self.names: set[str] = set()

    def __call__(self, params: list[Parameter]) -> list[Parameter]:
        return coerce_integers(params, self.names)


_COERCIONS: weakref.WeakKeyDictionary[Node, _FloatCoercion] = weakref.WeakKeyDictionary()


def _coercion(node: Node) -> _FloatCoercion:
    hook = _COERCIONS.get(node)
    if hook is None:
        hook = _COERCIONS[node] = _FloatCoercion()
        node.add_pre_set_parameters_callback(hook)
    return hook


def declare_float_tolerant(node: Node, name: str, default: Any,
                           desc: ParameterDescriptor) -> Parameter:
    """``node.declare_parameter`` that takes an integer start-up value for a float parameter.

    rclpy applies the override at declaration and refuses an INTEGER for a DOUBLE; the override
    is then read through a dynamically typed declaration (undeclared at once) and the parameter
    declared again, ignoring the override, with the value as a float. Any other type error is
    raised as rclpy raises it.
    """
    try:
        return node.declare_parameter(name, default, desc)
    except InvalidParameterTypeException:
        if not isinstance(default, float):
            raise
        probe = node.declare_parameter(name, None, ParameterDescriptor(dynamic_typing=True))
        value = probe.value
        node.undeclare_parameter(name)
        if isinstance(value, bool) or not isinstance(value, int):
            raise
        return node.declare_parameter(name, float(value), desc, ignore_override=True)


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
                param = declare_float_tolerant(
                    node, name, default, descriptor(info, read_only=info.name in read_only))
            except InvalidParameterTypeException as err:
                raise ConfigError(
                    f'parameter {name} must be of type {info.kind.__name__} '
                    f'(default {default!r}): {err}') from err
            except (InvalidParameterValueException, ParameterException) as err:
                raise ConfigError(f'parameter {name}: {err}') from err
            values[info.name] = param.value
        self.value: P = cls.from_mapping(values)
        _coercion(node).names.update(
            self.param_name(i.name) for i in infos if i.kind is float)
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
