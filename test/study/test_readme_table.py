"""README.md's Table 1 is the one the study command wrote into docs/study.md (no hand edits)."""
from __future__ import annotations

import pathlib

from pkblc_ros.study.config import load_config

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _table_after(text: str, heading: str) -> list[str]:
    lines = text.splitlines()
    start = lines.index(heading)
    rows = []
    for line in lines[start + 1:]:
        if line.startswith('|'):
            rows.append(line)
        elif rows:
            break
    return rows


def test_readme_table_1_is_the_generated_one():
    study = _table_after((ROOT / 'docs' / 'study.md').read_text(),
                         '## Table 1: this study beside the paper')
    readme = (ROOT / 'README.md').read_text()
    block = readme.split('<!-- table1:begin -->')[1].split('<!-- table1:end -->')[0]
    rows = [line for line in block.splitlines() if line.startswith('|')]
    laws = load_config(ROOT / 'config' / 'study_paper.yaml').laws
    assert len(study) == 2 + len(laws) and rows == study


def test_readme_table_2_is_the_generated_one():
    page = _table_after((ROOT / 'docs' / 'realistic.md').read_text(),
                        '## Table 2: steady state and transient, beside Table 1')
    readme = (ROOT / 'README.md').read_text()
    block = readme.split('<!-- table2:begin -->')[1].split('<!-- table2:end -->')[0]
    rows = [line for line in block.splitlines() if line.startswith('|')]
    laws = load_config(ROOT / 'config' / 'study_realistic.yaml').laws
    assert len(page) == 2 + len(laws) and rows == page
