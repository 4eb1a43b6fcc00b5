"""Compiled loops of MPPI's float32 sample work (numba), the same values as the numpy stages.

:mod:`~pkblc_ros.core.laws.mppi` defines the arithmetic as numpy stages; each kernel here does
the same IEEE operations on the same float32 operands in the same order, one sample at a time, so
its results are those of the numpy stages bit for bit (compiled without fast-math: no reordering,
no fused multiply-add). What the kernels leave to numpy are the operations whose rounding is
numpy's own (``log``, ``cos``, ``sin``, ``exp``, the pairwise sums over the samples, the weighted
mean's ``einsum``); only exactly rounded operations (``+ - * /``, ``sqrt``, comparisons, integer
to float conversions of 24-bit integers) run compiled. The law's results therefore do not depend
on whether numba is installed; :data:`pkblc_ros.core.compiled.ENABLED`, the switch of every
compiled loop of the core, says which path runs (``PKBLC_NUMBA=0`` runs the numpy stages).

The kernels are compiled on first use and cached on disk by numba (``cache=True``: next to this
module, or in numba's user cache directory where that is read-only), so later processes load them.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from pkblc_ros.core.compiled import jit


@jit
def noise_inputs(raw: Any, out: Any) -> None:
    """Box-Muller inputs from the 64-bit words ``raw (M,)``: their 2 M 32-bit halves (in the
    order of ``raw.view(uint32)`` on a little-endian machine) shifted to 24-bit integers i;
    ``out (2, M)`` float32 gets ``u1 = (i + 1) 2^-24`` (in (0, 1]) from the first M halves and
    ``2 pi u2 = i (2 pi 2^-24)`` from the last M."""
    m = raw.shape[0]
    flat = out.reshape(2 * m)
    mask = np.uint64(0xFFFFFFFF)
    shift = np.uint64(8)
    high = np.uint64(40)
    for i in range(m):
        word = raw[i]
        flat[2 * i] = np.float32(np.int32((word & mask) >> shift))
        flat[2 * i + 1] = np.float32(np.int32(word >> high))
    scale = np.float32(2.0 ** -24)
    one = np.float32(1.0)
    u1 = out[0]
    for i in range(m):
        u1[i] = (u1[i] + one) * scale
    turn = np.float32(2.0 * np.pi * 2.0 ** -24)
    angle = out[1]
    for i in range(m):
        angle[i] = angle[i] * turn


@jit
def noise_finish(eps: Any, log_u: Any, std_v: Any, std_w: Any) -> None:
    """``eps (2, M)`` holding (cos, sin)(2 pi u2) becomes ``sqrt(-2 log u1) (cos, sin) std``,
    in place (``log_u (M,)`` = log u1, float32)."""
    m = log_u.shape[0]
    minus_two = np.float32(-2.0)
    for i in range(m):
        r = np.sqrt(log_u[i] * minus_two)
        eps[0, i] = (eps[0, i] * r) * std_v
        eps[1, i] = (eps[1, i] * r) * std_w


@jit
def samples(u: Any, eps: Any, v_max: Any, w_max: Any, lim: Any, half: Any, inv_l: Any,
            half_dt: Any, wheels: bool, vw: Any, head: Any) -> None:
    """Bounded samples ``vw (2, m, H, K) = bound(u (2, m, H) + eps (2, H, K))`` of m robots (box,
    then, if ``wheels`` (the box does not keep the wheels inside, as
    :func:`~pkblc_ros.core.laws.mppi.bound_commands` decides it), the wheel round trip where
    ``|v| + |omega| L / 2 > lim``) and their mid-step headings
    ``head (m, H, K)``: ``q_0 = w_0 dt / 2``, ``q_j = w_{j-1} dt / 2 + w_j dt / 2``, running sums
    of q (the float32 scalars rounded as the numpy stage rounds them)."""
    m, h, k = u.shape[1], eps.shape[1], eps.shape[2]
    point_five = np.float32(0.5)
    for r in range(m):
        for j in range(h):
            u0 = u[0, r, j]
            u1 = u[1, r, j]
            e0, e1, v_out, w_out, q = eps[0, j], eps[1, j], vw[0, r, j], vw[1, r, j], head[r, j]
            for i in range(k):
                v = min(max(u0 + e0[i], -v_max), v_max)
                w = min(max(u1 + e1[i], -w_max), w_max)
                fast = abs(v) + abs(w) * half
                left = w * half
                right = min(max(v + left, -lim), lim)
                left = min(max(v - left, -lim), lim)
                hit = wheels and fast > lim
                v_out[i] = (right + left) * point_five if hit else v
                w = (right - left) * inv_l if hit else w
                w_out[i] = w
                q[i] = w * half_dt
            if j > 0:
                q_prev, w_prev = head[r, j - 1], vw[1, r, j - 1]
                for i in range(k):
                    q[i] = q_prev[i] + (w_prev[i] * half_dt + q[i])


@jit
def costs(vw: Any, cs: Any, ref: Any, heading: Any, centre: Any, last: Any, c_pos: Any,
          c_smooth: Any, mode: int, cost: Any) -> None:
    """``cost (m, K)`` float64: the horizon sum (in order j = 0..H-1) of the float32 stage terms
    of every sample of m robots, from the bounded samples ``vw (2, m, H, K)`` and ``cs (2, m, H,
    K)`` = (cos, sin) of their mid-step headings: position ``c_pos |sum(v (cos, sin)) - ref|^2``
    (``ref (2, m, H)`` and the running sums in units of dt), heading ``(cos, sin) . heading[:,
    r, j]`` when ``mode & 1``, effort ``|U - centre|^2`` (``mode & 2``) or ``U . centre``
    (``mode & 4``), smoothness ``c_smooth |U_j - U_{j-1}|^2`` (``U_{-1} = last[:, r]``) when
    ``c_smooth > 0``; each term added to the stage in that order, as the numpy stage adds its
    arrays."""
    m, h, k = vw.shape[1], vw.shape[2], vw.shape[3]
    x = np.empty(k, dtype=np.float32)
    y = np.empty(k, dtype=np.float32)
    stage = np.empty(k, dtype=np.float32)
    use_head = (mode & 1) != 0
    use_quad = (mode & 2) != 0
    use_lin = (mode & 4) != 0
    for r in range(m):
        total = cost[r]
        for j in range(h):
            r0 = ref[0, r, j]
            r1 = ref[1, r, j]
            v, w, c, s = vw[0, r, j], vw[1, r, j], cs[0, r, j], cs[1, r, j]
            if j == 0:
                for i in range(k):
                    x[i] = c[i] * v[i]
                    y[i] = s[i] * v[i]
            else:
                for i in range(k):
                    x[i] = x[i] + c[i] * v[i]
                    y[i] = y[i] + s[i] * v[i]
            for i in range(k):
                ex = x[i] - r0
                ey = y[i] - r1
                stage[i] = (ex * ex + ey * ey) * c_pos
            if use_head:
                h0 = heading[0, r, j]
                h1 = heading[1, r, j]
                for i in range(k):
                    stage[i] = (stage[i] + c[i] * h0) + s[i] * h1
            if use_quad or use_lin:
                q0 = centre[0, r, j]
                q1 = centre[1, r, j]
                if use_quad:
                    for i in range(k):
                        e0 = v[i] - q0
                        e1 = w[i] - q1
                        stage[i] = (stage[i] + e0 * e0) + e1 * e1
                else:
                    for i in range(k):
                        stage[i] = (stage[i] + v[i] * q0) + w[i] * q1
            if c_smooth > 0.0:
                if j == 0:
                    l0 = last[0, r]
                    l1 = last[1, r]
                    for i in range(k):
                        d0 = v[i] - l0
                        d1 = w[i] - l1
                        stage[i] = stage[i] + (d0 * d0 + d1 * d1) * c_smooth
                else:
                    v_prev, w_prev = vw[0, r, j - 1], vw[1, r, j - 1]
                    for i in range(k):
                        d0 = v[i] - v_prev[i]
                        d1 = w[i] - w_prev[i]
                        stage[i] = stage[i] + (d0 * d0 + d1 * d1) * c_smooth
            if j == 0:
                for i in range(k):
                    total[i] = np.float64(stage[i])
            else:
                for i in range(k):
                    total[i] += np.float64(stage[i])
