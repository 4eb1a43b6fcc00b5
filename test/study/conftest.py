"""Fixtures of the study tests (helpers live in study_helpers.py)."""
from __future__ import annotations

import copy
from pathlib import Path

import pytest

from study_helpers import SMALL, write_config


@pytest.fixture
def small_config(tmp_path: Path) -> Path:
    return write_config(tmp_path, SMALL)


@pytest.fixture
def small_data() -> dict:
    return copy.deepcopy(SMALL)
