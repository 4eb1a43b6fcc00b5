"""Copy the generated study tables into README.md's marked blocks (``python -m`` this module).

``<!-- table1:begin -->`` / ``<!-- table1:end -->`` get Table 1 of ``docs/study.md`` and
``<!-- table2:begin -->`` / ``<!-- table2:end -->`` the steady-state RMSE per scenario of
``docs/realistic.md`` (what tells a law for a robot apart: Table 2's all-scenario means are
mostly the encoders' drift); tests check that the README's tables equal the pages', and the pages
are written by ``pkblc-study run``.
"""
from __future__ import annotations

import sys
from pathlib import Path

BLOCKS = (('table1', 'docs/study.md', '## Table 1: this study beside the paper'),
          ('table2', 'docs/realistic.md', '### Steady-state RMSE by scenario (m)'))


def table_after(text: str, heading: str) -> list[str]:
    """The Markdown table rows right after ``heading``."""
    lines = text.splitlines()
    start = lines.index(heading)
    rows: list[str] = []
    for line in lines[start + 1:]:
        if line.startswith('|'):
            rows.append(line)
        elif rows:
            break
    return rows


def update(readme: Path, root: Path) -> None:
    text = readme.read_text(encoding='utf-8')
    for name, page, heading in BLOCKS:
        begin, end = f'<!-- {name}:begin -->', f'<!-- {name}:end -->'
        if begin not in text or not (root / page).exists():
            continue
        rows = table_after((root / page).read_text(encoding='utf-8'), heading)
        head, rest = text.split(begin, 1)
        _, tail = rest.split(end, 1)
        text = head + begin + '\n' + '\n'.join(rows) + '\n' + end + tail
    readme.write_text(text, encoding='utf-8')


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    readme = Path(args[0] if args else 'README.md')
    update(readme, readme.resolve().parent)
    return 0


if __name__ == '__main__':
    sys.exit(main())
