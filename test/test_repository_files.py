"""Every markdown file the repository names (in code, docs, tests, config) is in the repository."""
from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCES = ('.py', '.md', '.sh', '.yaml', '.cfg', '.xml', '.txt', '')
LINK = re.compile(r'\]\(([^)#\s]+\.md)(?:#[^)]*)?\)')            # a markdown link
PATH = re.compile(r'(?<![\w./-])((?:[\w.-]+/)+[\w.-]+\.md)\b')      # a path with a directory
UPPER = re.compile(r'(?<![\w./-])([A-Z_]{4,}\.md)\b')               # README.md and the like
GENERATED = ('results/', '/tmp/', 'tmp/')                           # outputs, not sources


SKIP = {'.git', 'build', 'install', 'log', 'results', '__pycache__', '.hypothesis',
        '.mypy_cache', '.pytest_cache'}


def _tracked() -> list[Path]:
    """The repository's own files (a clean clone, a worktree or an exported tree alike)."""
    return [p for p in ROOT.rglob('*') if p.is_file() and p.suffix in SOURCES
            and not any(part in SKIP or part.startswith('.venv')
                        for part in p.relative_to(ROOT).parts)]


def _named(files: list[Path]) -> list[tuple[Path, str, list[Path]]]:
    """(file, name, candidate locations) for every markdown path named in ``files``."""
    found = []
    for f in files:
        text = f.read_text(encoding='utf-8', errors='replace')
        for m in LINK.finditer(text) if f.suffix == '.md' else ():
            if '://' not in m.group(1):
                found.append((f, m.group(1), [f.parent / m.group(1)]))
        for m in PATH.finditer(text):
            name = m.group(1)
            if not name.startswith(GENERATED):
                # relative to the root, to the file, or to a directory beside the root's
                found.append((f, name, [ROOT / name, f.parent / name,
                                        ROOT / re.sub(r'^(\.\./)+', '', name)]))
        for m in UPPER.finditer(text):
            found.append((f, m.group(1), [p for p in ROOT.rglob(m.group(1))
                                          if '.venv' not in p.parts] or [ROOT / m.group(1)]))
    return found


def test_every_markdown_file_named_exists() -> None:
    files = _tracked()
    assert any(f.name == 'README.md' for f in files)
    missing = sorted({f'{f.relative_to(ROOT)}: {name}' for f, name, where in _named(files)
                      if not any(p.resolve().is_file() for p in where)})
    assert missing == []


def test_the_check_sees_a_missing_file(tmp_path: Path) -> None:
    page = tmp_path / 'page.md'
    md = '.md'   # split, so that this file names none of them itself
    page.write_text(f'See [the notes](NOTES{md}), docs/absent{md} and DESIGN_NOTES{md}.\n')
    names = {name for _, name, where in _named([page])
             if not any(p.resolve().is_file() for p in where)}
    assert names == {f'NOTES{md}', f'docs/absent{md}', f'DESIGN_NOTES{md}'}
