"""Writing frozen gains back as the defaults everywhere: the law sources and the controller YAML.

The tuned gains are the defaults of every entry point: the ``Params`` dataclasses of the laws
(``core/laws/*``), ``config/tuned_gains.yaml`` (which the studies reference) and the law sections
of ``config/controller.yaml`` (the node's parameter file). ``pkblc-study tune`` writes the first
file; :func:`apply_defaults` carries its gains into the other two, so that a re-tune is one
command. The source rewrite only changes the literal default of a field declared in the law's own
``Params`` class body (``name: float = <helper>(<literal>, ...)``); anything else is an error.
"""
from __future__ import annotations

import re
import textwrap
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from pkblc_ros.core.laws import LAW_NAMES, law_class
from pkblc_ros.core.params import Params
from pkblc_ros.errors import ConfigError

_WIDTH = 99


def _value_text(value: Any) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str):   # quoted when YAML would read it as something else ('' = null)
        return str(yaml.safe_dump(value, default_flow_style=True, width=1000).splitlines()[0])
    return str(value)


def law_section(params: Params, indent: str = '    ') -> str:
    """The YAML section of one law in ``config/controller.yaml``'s layout (a comment per gain:
    description, [unit], (rule); inline when it fits in 99 columns, else wrapped above)."""
    return f'{indent}{params.PREFIX}:\n' + field_lines(params, indent + '  ')


def field_lines(params: Params, inner: str) -> str:
    """One ``name: value  # comment`` line per field of ``params`` (its current values), indented
    by ``inner``; the comment (description, [unit], (rule)) is wrapped above when too long."""
    lines = []
    for info in params.fields():
        note = info.description
        if info.unit:
            note += f' [{info.unit}]'
        rule = info.rule()
        if rule:
            note += f' ({rule})'
        entry = f'{inner}{info.name}: {_value_text(getattr(params, info.name))}'
        inline = f'{entry}  # {note}'
        if len(inline) <= _WIDTH:
            lines.append(inline)
        else:
            lines += textwrap.wrap(note, width=_WIDTH - 1, initial_indent=inner + '# ',
                                   subsequent_indent=inner + '# ', break_on_hyphens=False)
            lines.append(entry)
    return '\n'.join(lines) + '\n'


def controller_yaml(text: str, params: Mapping[str, Params]) -> str:
    """``config/controller.yaml`` with every law section replaced (laws in registry order; the
    law sections are the last part of the file, after the node's and the robot's parameters)."""
    first = min((m.start() for name in LAW_NAMES
                 for m in re.finditer(rf'^    {name}:\n', text, flags=re.M)), default=None)
    if first is None:
        raise ConfigError('controller.yaml: no law section found')
    return text[:first] + ''.join(law_section(params[name]) for name in LAW_NAMES)


def _params_class_span(source: str, prefix: str) -> tuple[int, int]:
    m = re.search(rf"^    PREFIX = '{re.escape(prefix)}'\n", source, flags=re.M)
    if m is None:
        raise ConfigError(f'no Params class with PREFIX {prefix!r}')
    end = re.search(r'^\S', source[m.end():], flags=re.M)
    return m.end(), m.end() + (end.start() if end else len(source) - m.end())


def rewrite_source(source: str, prefix: str, gains: Mapping[str, Any]) -> str:
    """``source`` with the literal defaults of the fields ``gains`` of the Params class whose
    ``PREFIX`` is ``prefix`` set to the given values."""
    start, end = _params_class_span(source, prefix)
    body = source[start:end]
    for name, value in gains.items():
        pat = re.compile(rf'^(    {re.escape(name)}: \w+ = \w+\(\s*)([^,()\s]+)', flags=re.M)
        if not pat.search(body):
            raise ConfigError(f'{prefix}.{name}: no literal default in its Params class body')
        text = repr(value)

        def put(m: re.Match[str], literal: str = text) -> str:
            return m.group(1) + literal
        body = pat.sub(put, body, count=1)
    return source[:start] + _hang_long_calls(body) + source[end:]


def _hang_long_calls(body: str) -> str:
    """A field declaration whose first line grew past 99 columns is rewritten with a hanging
    indent: ``name: float = spec(`` alone, then its arguments (each of its lines) 8 spaces in."""
    lines = body.split('\n')
    out: list[str] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        m = re.match(r'^(    \w+: \w+ = \w+\()(.*)$', line)
        if m is None or len(line) <= _WIDTH or not m.group(2):
            out.append(line)
            i += 1
            continue
        out.append(m.group(1))
        out.append('        ' + m.group(2))
        i += 1
        while i < len(lines) and lines[i].startswith('     ') and not re.match(
                r'^    \w+: ', lines[i]) and out[-1].count('(') - out[-1].count(')') >= 0 \
                and not _closed(out, m.group(1)):
            out.append('        ' + lines[i].strip())
            i += 1
    return '\n'.join(out)


def _closed(out: list[str], head: str) -> bool:
    """Whether the call opened by ``head`` (the last one in ``out``) is closed."""
    k = len(out) - 1
    while not out[k].startswith(head):
        k -= 1
    text = ''.join(out[k:])
    return text.count('(') <= text.count(')')


def apply_defaults(gains: Mapping[str, Mapping[str, Any]], controller: Path,
                   package: Path) -> list[str]:
    """Make ``gains`` ({law: {gain: value}}) the defaults of the law sources under ``package``
    and of ``controller``; returns the files changed."""
    changed = []
    for law, values in gains.items():
        cls = law_class(law)
        current = cls.Params().as_dict()
        diff = {k: v for k, v in values.items() if current.get(k) != v}
        if not diff:
            continue
        path = package / Path(*cls.__module__.split('.')[1:]).with_suffix('.py')
        if not path.exists():
            raise ConfigError(f'{law}: cannot find the source of {cls.__module__}')
        src = path.read_text(encoding='utf-8')
        new = rewrite_source(src, cls.Params.PREFIX, diff)
        if new != src:
            path.write_text(new, encoding='utf-8')
            changed.append(str(path))
    params = {}
    for law in LAW_NAMES:
        cls = law_class(law)
        base = cls.Params().as_dict()
        params[law] = cls.Params.from_mapping({**base, **dict(gains.get(law, {}))})
    text = controller.read_text(encoding='utf-8')
    new_text = controller_yaml(text, params)
    if new_text != text:
        controller.write_text(new_text, encoding='utf-8')
        changed.append(str(controller))
    return changed
