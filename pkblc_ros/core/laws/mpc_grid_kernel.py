"""Compiled loop (numba) of the grid-search MPC's cost and choice over its candidate grid, the
same values as the numpy path of :meth:`~pkblc_ros.core.laws.mpc_grid.MpcGrid.cost` and
``argmin`` (the rules it keeps: :mod:`pkblc_ros.core.compiled`)."""
from __future__ import annotations

from typing import Any

from pkblc_ros.core.compiled import jit, numba

__all__ = ['best_candidate', 'numba']


@jit
def best_candidate(v_c: Any, sq: Any, cross: Any, dist: Any, head: Any, effort: Any,
                   w_pos: float, w_theta: float, best: Any) -> None:
    """``best[i]``: the flat index ``a n_omega + b`` of the first smallest (the first NaN, if
    any) of ``J = w_pos ((v^2) sq_b - (2 v) cross_ib + dist_i) + w_theta head_ib + effort_ab``
    over the candidates ``v = v_c[i or 0, a]`` and b, per robot i (``sq`` and ``v_c`` have one
    row for every robot or one row for all)."""
    n, nw = cross.shape
    nv = v_c.shape[1]
    for r in range(n):
        rv = 0 if v_c.shape[0] == 1 else r
        rs = 0 if sq.shape[0] == 1 else r
        low = 0.0
        arg = 0
        k = 0
        nan = False
        for a in range(nv):
            vv = v_c[rv, a]
            v2 = vv * vv
            tv = 2.0 * vv
            for b in range(nw):
                total = (w_pos * ((v2 * sq[rs, b] - tv * cross[r, b]) + dist[r])
                         + w_theta * head[r, b]) + effort[a, b]
                if not nan:
                    if total != total:
                        arg = k
                        nan = True
                    elif k == 0 or total < low:
                        low = total
                        arg = k
                k += 1
        best[r] = arg
