"""Python code run in a fresh interpreter: what a test of first-use behaviour (imports, compiled
loops loaded or not) needs, since the test process has long loaded everything."""
from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Sequence
from typing import Any


def fresh_python(code: str, *, numba: bool = True, timeout: float = 120.0) -> list[str]:
    """Run ``code`` in a fresh interpreter with the compiled loops switched on or off
    (``PKBLC_NUMBA``); return the words it printed. Its failure fails the test, with its
    stderr."""
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         timeout=timeout, env={**os.environ, 'PKBLC_NUMBA': '1' if numba else '0'})
    assert out.returncode == 0, out.stderr
    return out.stdout.split()


def loaded_by_prepare(law: str, module: str, kernels: Sequence[str],
                      params: dict[str, Any] | None = None) -> tuple[list[bool], list[bool]]:
    """In a fresh process: whether each compiled loop ``module.kernel`` has a compiled version
    before, then after, ``make_law(law, params).prepare(circle, 0.02)`` (what a node calls when
    a path is installed)."""
    code = ('import importlib\n'
            'from pkblc_ros.core.laws import make_law\n'
            'from pkblc_ros.core.trajectories import make_trajectory\n'
            f'k = importlib.import_module({module!r})\n'
            f'ks = [getattr(k, name) for name in {list(kernels)!r}]\n'
            "print(*['1' if f.signatures else '0' for f in ks])\n"
            f"make_law({law!r}, {params or {}!r}).prepare(make_trajectory('circle'), 0.02)\n"
            "print(*['1' if f.signatures else '0' for f in ks])\n")
    words = fresh_python(code)
    n = len(kernels)
    return [w == '1' for w in words[:n]], [w == '1' for w in words[n:]]
