"""Parameters as data with a schema (generate_parameter_library's vocabulary).

A parameter set is a frozen dataclass whose fields are declared with :func:`spec`. It validates
itself on construction and raises one :class:`ConfigError` listing every violation, e.g.
``pkblc.k_y with value -1.0 must be greater than 0.0``. The ROS nodes declare each field as a ROS
parameter from the same metadata (description, unit, range, read_only), and the study YAML goes
through :meth:`Params.from_mapping`.
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any, ClassVar, TypeVar

from pkblc_ros.errors import ConfigError

P = TypeVar('P', bound='Params')


def spec(default: Any, *, description: str, unit: str = '', gt: float | None = None,
         gt_eq: float | None = None, lt: float | None = None, lt_eq: float | None = None,
         one_of: tuple[Any, ...] | None = None, read_only: bool = False) -> Any:
    """Declare a parameter field: default, description, unit and validation rules."""
    meta = {'description': description, 'unit': unit, 'gt': gt, 'gt_eq': gt_eq, 'lt': lt,
            'lt_eq': lt_eq, 'one_of': one_of, 'read_only': read_only}
    if isinstance(default, (list, dict)):
        raise TypeError('mutable defaults are not allowed; use a tuple')
    return dataclasses.field(default=default, metadata=meta)


@dataclasses.dataclass(frozen=True)
class FieldInfo:
    """What a ROS parameter declaration or a doc table needs to know of one field."""

    name: str
    kind: type
    default: Any
    description: str
    unit: str
    gt: float | None
    gt_eq: float | None
    lt: float | None
    lt_eq: float | None
    one_of: tuple[Any, ...] | None
    read_only: bool

    @property
    def lower(self) -> float | None:
        return self.gt if self.gt is not None else self.gt_eq

    @property
    def upper(self) -> float | None:
        return self.lt if self.lt is not None else self.lt_eq

    def rule(self) -> str:
        parts = []
        if self.gt is not None:
            parts.append(f'> {self.gt}')
        if self.gt_eq is not None:
            parts.append(f'>= {self.gt_eq}')
        if self.lt is not None:
            parts.append(f'< {self.lt}')
        if self.lt_eq is not None:
            parts.append(f'<= {self.lt_eq}')
        if self.one_of is not None:
            parts.append('one of ' + ', '.join(map(repr, self.one_of)))
        return ' and '.join(parts)


_KINDS = {'float': float, 'int': int, 'bool': bool, 'str': str}


def _kind_of(f: dataclasses.Field[Any]) -> type:
    t = f.type if isinstance(f.type, str) else getattr(f.type, '__name__', str(f.type))
    kind = _KINDS.get(str(t))
    if kind is None:
        raise TypeError(f'parameter field {f.name} has unsupported type {t!r}')
    return kind


def _violations(prefix: str, info: FieldInfo, value: Any) -> list[str]:
    name = f'{prefix}.{info.name}' if prefix else info.name
    kind = info.kind
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return [f'{name} with value {value!r} must be a number']
        if not math.isfinite(value):
            return [f'{name} with value {value!r} must be finite']
    elif kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            return [f'{name} with value {value!r} must be an integer']
    elif kind is bool:
        if not isinstance(value, bool):
            return [f'{name} with value {value!r} must be true or false']
    elif kind is str and not isinstance(value, str):
        return [f'{name} with value {value!r} must be a string']
    out = []
    if info.gt is not None and not value > info.gt:
        out.append(f'{name} with value {value!r} must be greater than {info.gt}')
    if info.gt_eq is not None and not value >= info.gt_eq:
        out.append(f'{name} with value {value!r} must be greater than or equal to {info.gt_eq}')
    if info.lt is not None and not value < info.lt:
        out.append(f'{name} with value {value!r} must be less than {info.lt}')
    if info.lt_eq is not None and not value <= info.lt_eq:
        out.append(f'{name} with value {value!r} must be less than or equal to {info.lt_eq}')
    if info.one_of is not None and value not in info.one_of:
        choices = ', '.join(map(repr, info.one_of))
        out.append(f'{name} with value {value!r} must be one of {choices}')
    return out


@dataclasses.dataclass(frozen=True)
class Params:
    """Base of every parameter dataclass. Subclasses set ``PREFIX`` (e.g. ``'pkblc'``)."""

    PREFIX: ClassVar[str] = ''

    def __post_init__(self) -> None:
        problems: list[str] = []
        for info in self.fields():
            value = getattr(self, info.name)
            if info.kind is float and isinstance(value, int) and not isinstance(value, bool):
                object.__setattr__(self, info.name, float(value))
                value = float(value)
            problems += _violations(self.PREFIX, info, value)
        problems += self._check()
        if problems:
            raise ConfigError('; '.join(problems))

    def _check(self) -> list[str]:
        """Cross-field rules; return violations as messages."""
        return []

    @classmethod
    def fields(cls) -> list[FieldInfo]:
        out = []
        for f in dataclasses.fields(cls):
            m = f.metadata
            out.append(FieldInfo(
                name=f.name, kind=_kind_of(f), default=f.default,
                description=m.get('description', ''), unit=m.get('unit', ''), gt=m.get('gt'),
                gt_eq=m.get('gt_eq'), lt=m.get('lt'), lt_eq=m.get('lt_eq'),
                one_of=m.get('one_of'), read_only=bool(m.get('read_only', False))))
        return out

    @classmethod
    def from_mapping(cls: type[P], mapping: Mapping[str, Any] | None, *,
                     prefix: str | None = None) -> P:
        """Build from a mapping; unknown keys are a ConfigError naming them and the valid ones."""
        mapping = dict(mapping or {})
        pre = cls.PREFIX if prefix is None else prefix
        names = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(mapping) - set(names))
        if unknown:
            where = f'{pre}.' if pre else ''
            raise ConfigError(
                f'unknown parameter {", ".join(where + u for u in unknown)}; valid: '
                f'{", ".join(names)}')
        return cls(**mapping)

    def replace(self: P, **changes: Any) -> P:
        """A copy with some fields changed (validated)."""
        return self.from_mapping({**self.as_dict(), **changes})

    def as_dict(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
