"""The compiled loops' switch and decorator (core/compiled.py)."""
from __future__ import annotations

import pytest

from pkblc_ros.core import compiled


def test_a_loop_compiles_in_memory_where_numba_cannot_cache(monkeypatch):
    """numba refuses ``cache=True`` when no cache directory is writable (a read-only install
    with a read-only home): the loop is compiled without a cache instead of failing the import
    of every law."""
    if compiled.numba is None:
        pytest.skip('numba is not installed')
    real = compiled.numba.njit
    asked = []

    def njit(*args, **options):
        asked.append(options.get('cache'))
        if options.get('cache'):
            raise RuntimeError('cannot cache function: no locator available for file')
        return real(*args, **options)

    monkeypatch.setattr(compiled.numba, 'njit', njit)

    def twice(x):
        return 2.0 * x

    loop = compiled.jit(twice)
    assert asked == [True, False]
    assert loop(1.5) == 3.0 and loop.py_func is twice
