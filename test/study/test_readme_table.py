"""README.md's tables are the ones the study commands wrote into docs/ (no hand edits)."""
from __future__ import annotations

import pathlib

import pytest

from pkblc_ros.study import readme
from pkblc_ros.study.config import load_config

ROOT = pathlib.Path(__file__).resolve().parents[2]
CONFIGS = {'table1': 'study_paper.yaml', 'table2': 'study_realistic.yaml'}


@pytest.mark.parametrize('name, page, heading', readme.BLOCKS)
def test_readme_tables_are_the_generated_ones(name, page, heading):
    rows = readme.table_after((ROOT / page).read_text(), heading)
    text = (ROOT / 'README.md').read_text()
    block = text.split(f'<!-- {name}:begin -->')[1].split(f'<!-- {name}:end -->')[0]
    laws = load_config(ROOT / 'config' / CONFIGS[name]).laws
    assert len(rows) == 2 + len(laws)
    assert [line for line in block.splitlines() if line.startswith('|')] == rows
