"""Bare numpy ceilings: one hand-written closed loop per law (:data:`BARE`).

Each function here is the unicycle of the protocol (saturation of v, omega and the wheel
speeds, exact arc integration) with ONE law written out by hand in plain numpy: no Law objects,
no Reference / PathGeometry classes, no validation, no histories. The maths and the default
gains are the core law's (``make_law(name).params``, read once before the loop); what the core
computes once per reference (the LQR gain schedule through its DARE, the path polyline of the
geometric laws) is computed here once before the timed loop too. ``noisy`` adds measurement
noise (sigma 0.02) and per-step wheel slip (per-robot mean U(0.05, 0.25), jitter 0.05, clip to
[0, 0.9]) drawn from one generator; the normalised sinc is ``core.arrays.sinc`` (np.sinc bit
for bit, without its Python-level overhead). The benchmarks divide a throughput by that of
these loops; test/unit/test_bench_bare.py checks that in the ideal case every loop ends at the
core simulator's final poses (the same law, not a cheaper one).
"""
from __future__ import annotations

import math
import time
from typing import Any

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from pkblc_ros.core.arrays import sinc
from pkblc_ros.core.laws import make_law
from pkblc_ros.core.laws.lqr import lqr_designs
from pkblc_ros.core.laws.mpc_grid import grid_offsets
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.sim import initial_pose, LoopParams
from pkblc_ros.core.trajectories import make_trajectory


BareRun = tuple[float, np.ndarray]
"""(robot-steps per second of the timed loop, final poses (N, 3))."""


def _start(trajectory: str, n: int, steps: int, dt: float,
           pose0: np.ndarray | None) -> tuple[Any, list[list[float]], list[np.ndarray]]:
    """The trajectory, the reference table t_k = t_start + k dt as float lists (t, x, y, theta,
    v, omega) and the initial pose columns (the protocol's offset unless ``pose0`` is given)."""
    traj = make_trajectory(trajectory)
    ref = traj.sample(traj.t_start + np.arange(steps, dtype=np.float64) * dt)
    cols = [np.asarray(getattr(ref, f), dtype=np.float64).tolist()
            for f in ('t', 'x', 'y', 'theta', 'v', 'omega')]
    pose = initial_pose(traj, LoopParams(), n) if pose0 is None else np.array(pose0, dtype=float)
    return traj, cols, [pose[:, 0].copy(), pose[:, 1].copy(), pose[:, 2].copy()]


def _robot() -> tuple[float, float, float, float, float]:
    """(v_max, omega_max, wheel separation L, wheel radius r, wheel speed limit) as floats."""
    r = RobotParams()
    return r.v_max, r.omega_max, r.wheel_separation, r.wheel_radius, r.wheel_speed_max


def _noise(n: int) -> tuple[np.random.Generator, np.ndarray]:
    rng = np.random.default_rng(0)
    return rng, rng.uniform(0.05, 0.25, size=(n, 2))


def _gains(law: str) -> Any:
    return make_law(law).params


def bare_pkblc(n: int, steps: int, noisy: bool, trajectory: str = 'figure_eight',
               dt: float = 0.02, pose0: np.ndarray | None = None) -> BareRun:
    """P-KBLC: v = v_d cos e_th + k_x e_x, omega = omega_d + v_d (k_y e_y + k_th sin e_th),
    k_x = k_x0 + k_x1 |e_x|, k_th = k_th0 + k_th1 |e_th|."""
    _, (_, xr, yr, thr, vr, wr), (x, y, th) = _start(trajectory, n, steps, dt, pose0)
    vmax, wmax, sep, rad, whmax = _robot()
    two_r = 2.0 * rad
    g = _gains('pkblc')
    kx0, kx1, ky, kt0, kt1 = g.k_x0, g.k_x1, g.k_y, g.k_theta0, g.k_theta1
    rng, slip = _noise(n)
    pi, two_pi, half_dt, cpi = np.pi, 2.0 * np.pi, 0.5 * dt, np.pi
    t0 = time.perf_counter()
    for k in range(steps):
        if noisy:
            nz = rng.standard_normal((3, n)) * 0.02
            xm, ym, tm = x + nz[0], y + nz[1], th + nz[2]
        else:
            xm, ym, tm = x, y, th
        c, s = np.cos(tm), np.sin(tm)
        dx, dy = xr[k] - xm, yr[k] - ym
        ex = c * dx + s * dy
        ey = c * dy - s * dx
        et = np.mod(thr[k] - tm + pi, two_pi) - pi
        v = vr[k] * np.cos(et) + (kx0 + kx1 * np.abs(ex)) * ex
        w = wr[k] + vr[k] * (ky * ey + (kt0 + kt1 * np.abs(et)) * np.sin(et))
        # saturation: v, omega, then the wheel speeds
        v = np.minimum(np.maximum(v, -vmax), vmax)
        w = np.minimum(np.maximum(w, -wmax), wmax)
        two_v, lw = 2.0 * v, sep * w
        hit = (np.abs(two_v) + np.abs(lw)) / two_r > whmax     # = max |wheel speed| > limit
        if hit.any():
            w_r = np.minimum(np.maximum((two_v + lw) / two_r, -whmax), whmax)
            w_l = np.minimum(np.maximum((two_v - lw) / two_r, -whmax), whmax)
            v = np.where(hit, rad * (w_r + w_l) * 0.5, v)
            w = np.where(hit, rad * (w_r - w_l) / sep, w)
        if noisy:
            sl = np.minimum(np.maximum(slip + 0.05 * rng.standard_normal((n, 2)), 0.0), 0.9)
            v = v * (1.0 - sl[:, 0])
            w = w * (1.0 - sl[:, 1])
        h = half_dt * w
        cc = dt * v * sinc(h / cpi)
        mid = th + h
        x = x + cc * np.cos(mid)
        y = y + cc * np.sin(mid)
        th = th + 2.0 * h
    return n * steps / (time.perf_counter() - t0), np.stack((x, y, th), axis=1)


def bare_lqr(n: int, steps: int, noisy: bool, trajectory: str = 'figure_eight',
             dt: float = 0.02, pose0: np.ndarray | None = None) -> BareRun:
    """LQR: v = v_d cos e_th + K_k[0] . e, omega = omega_d + K_k[1] . e, with the gain K_k of
    step k from the core's DARE for (max(v_d, v_floor), omega_d) (solved before the loop)."""
    _, (_, xr, yr, thr, vr, wr), (x, y, th) = _start(trajectory, n, steps, dt, pose0)
    vmax, wmax, sep, rad, whmax = _robot()
    two_r = 2.0 * rad
    gains = [d[0].reshape(6).tolist() for d in lqr_designs(vr, wr, dt, _gains('lqr'))]
    rng, slip = _noise(n)
    pi, two_pi, half_dt, cpi = np.pi, 2.0 * np.pi, 0.5 * dt, np.pi
    t0 = time.perf_counter()
    for k in range(steps):
        if noisy:
            nz = rng.standard_normal((3, n)) * 0.02
            xm, ym, tm = x + nz[0], y + nz[1], th + nz[2]
        else:
            xm, ym, tm = x, y, th
        c, s = np.cos(tm), np.sin(tm)
        dx, dy = xr[k] - xm, yr[k] - ym
        ex = c * dx + s * dy
        ey = c * dy - s * dx
        et = np.mod(thr[k] - tm + pi, two_pi) - pi
        k0, k1, k2, k3, k4, k5 = gains[k]
        v = vr[k] * np.cos(et) + (k0 * ex + k1 * ey + k2 * et)
        w = wr[k] + (k3 * ex + k4 * ey + k5 * et)
        v = np.minimum(np.maximum(v, -vmax), vmax)
        w = np.minimum(np.maximum(w, -wmax), wmax)
        two_v, lw = 2.0 * v, sep * w
        hit = (np.abs(two_v) + np.abs(lw)) / two_r > whmax     # = max |wheel speed| > limit
        if hit.any():
            w_r = np.minimum(np.maximum((two_v + lw) / two_r, -whmax), whmax)
            w_l = np.minimum(np.maximum((two_v - lw) / two_r, -whmax), whmax)
            v = np.where(hit, rad * (w_r + w_l) * 0.5, v)
            w = np.where(hit, rad * (w_r - w_l) / sep, w)
        if noisy:
            sl = np.minimum(np.maximum(slip + 0.05 * rng.standard_normal((n, 2)), 0.0), 0.9)
            v = v * (1.0 - sl[:, 0])
            w = w * (1.0 - sl[:, 1])
        h = half_dt * w
        cc = dt * v * sinc(h / cpi)
        mid = th + h
        x = x + cc * np.cos(mid)
        y = y + cc * np.sin(mid)
        th = th + 2.0 * h
    return n * steps / (time.perf_counter() - t0), np.stack((x, y, th), axis=1)


def bare_sliding_mode(n: int, steps: int, noisy: bool, trajectory: str = 'figure_eight',
                      dt: float = 0.02, pose0: np.ndarray | None = None) -> BareRun:
    """Sliding mode: s_1 = e_x, s_2 = e_th + arctan(k_0 e_y),
    omega = omega_d + k_0 / (1 + (k_0 e_y)^2) v_d sin e_th + q_2 s_2 + p_2 sat(s_2 / phi_2),
    v = v_d cos e_th + omega e_y + q_1 s_1 + p_1 sat(s_1 / phi_1)."""
    _, (_, xr, yr, thr, vr, wr), (x, y, th) = _start(trajectory, n, steps, dt, pose0)
    vmax, wmax, sep, rad, whmax = _robot()
    two_r = 2.0 * rad
    g = _gains('sliding_mode')
    k_0, q_1, p_1, phi_1, q_2, p_2, phi_2 = g.k_0, g.q_1, g.p_1, g.phi_1, g.q_2, g.p_2, g.phi_2
    rng, slip = _noise(n)
    pi, two_pi, half_dt, cpi = np.pi, 2.0 * np.pi, 0.5 * dt, np.pi
    t0 = time.perf_counter()
    for k in range(steps):
        if noisy:
            nz = rng.standard_normal((3, n)) * 0.02
            xm, ym, tm = x + nz[0], y + nz[1], th + nz[2]
        else:
            xm, ym, tm = x, y, th
        c, s = np.cos(tm), np.sin(tm)
        dx, dy = xr[k] - xm, yr[k] - ym
        ex = c * dx + s * dy
        ey = c * dy - s * dx
        et = np.mod(thr[k] - tm + pi, two_pi) - pi
        ky = k_0 * ey
        s_2 = et + np.arctan(ky)
        w = wr[k] + (k_0 / (1.0 + ky * ky) * (vr[k] * np.sin(et)) + q_2 * s_2
                     + p_2 * np.minimum(np.maximum(s_2 / phi_2, -1.0), 1.0))
        v = vr[k] * np.cos(et) + (w * ey + q_1 * ex
                                  + p_1 * np.minimum(np.maximum(ex / phi_1, -1.0), 1.0))
        v = np.minimum(np.maximum(v, -vmax), vmax)
        w = np.minimum(np.maximum(w, -wmax), wmax)
        two_v, lw = 2.0 * v, sep * w
        hit = (np.abs(two_v) + np.abs(lw)) / two_r > whmax     # = max |wheel speed| > limit
        if hit.any():
            w_r = np.minimum(np.maximum((two_v + lw) / two_r, -whmax), whmax)
            w_l = np.minimum(np.maximum((two_v - lw) / two_r, -whmax), whmax)
            v = np.where(hit, rad * (w_r + w_l) * 0.5, v)
            w = np.where(hit, rad * (w_r - w_l) / sep, w)
        if noisy:
            sl = np.minimum(np.maximum(slip + 0.05 * rng.standard_normal((n, 2)), 0.0), 0.9)
            v = v * (1.0 - sl[:, 0])
            w = w * (1.0 - sl[:, 1])
        h = half_dt * w
        cc = dt * v * sinc(h / cpi)
        mid = th + h
        x = x + cc * np.cos(mid)
        y = y + cc * np.sin(mid)
        th = th + 2.0 * h
    return n * steps / (time.perf_counter() - t0), np.stack((x, y, th), axis=1)


def bare_pid(n: int, steps: int, noisy: bool, trajectory: str = 'figure_eight',
             dt: float = 0.02, pose0: np.ndarray | None = None) -> BareRun:
    """PID: v = v_d cos e_th + k_px e_x + k_ix I_x + k_dx D_x,
    omega = omega_d + k_py e_y + k_pth e_th + k_iy I_y + k_dth D_th; integrators clamped to
    +-i_max and frozen where the command saturates (unless the error unwinds them); D filtered
    with a = tau_d / (tau_d + dt), zero on the first step."""
    _, (_, xr, yr, thr, vr, wr), (x, y, th) = _start(trajectory, n, steps, dt, pose0)
    vmax, wmax, sep, rad, whmax = _robot()
    two_r = 2.0 * rad
    g = _gains('pid')
    k_px, k_ix, k_dx, k_py, k_iy = g.k_px, g.k_ix, g.k_dx, g.k_py, g.k_iy
    k_pth, k_dth, i_max = g.k_ptheta, g.k_dtheta, g.i_max
    a = g.tau_d / (g.tau_d + dt)
    b = 1.0 - a
    i_x = np.zeros(n)
    i_y = np.zeros(n)
    d_x = np.zeros(n)
    d_th = np.zeros(n)
    p_x = p_th = d_x
    rng, slip = _noise(n)
    pi, two_pi, half_dt, cpi = np.pi, 2.0 * np.pi, 0.5 * dt, np.pi
    t0 = time.perf_counter()
    for k in range(steps):
        if noisy:
            nz = rng.standard_normal((3, n)) * 0.02
            xm, ym, tm = x + nz[0], y + nz[1], th + nz[2]
        else:
            xm, ym, tm = x, y, th
        c, s = np.cos(tm), np.sin(tm)
        dx, dy = xr[k] - xm, yr[k] - ym
        ex = c * dx + s * dy
        ey = c * dy - s * dx
        et = np.mod(thr[k] - tm + pi, two_pi) - pi
        if k:
            d_x = a * d_x + b * ((ex - p_x) / dt)
            d_th = a * d_th + b * ((et - p_th) / dt)
        p_x, p_th = ex, et
        i_xn = np.minimum(np.maximum(i_x + ex * dt, -i_max), i_max)
        i_yn = np.minimum(np.maximum(i_y + ey * dt, -i_max), i_max)
        v_ff = vr[k] * np.cos(et)
        v_0 = v_ff + (k_px * ex + k_ix * i_xn + k_dx * d_x)
        w_0 = wr[k] + (k_py * ey + k_pth * et + k_iy * i_yn + k_dth * d_th)
        v = np.minimum(np.maximum(v_0, -vmax), vmax)
        w = np.minimum(np.maximum(w_0, -wmax), wmax)
        two_v, lw = 2.0 * v, sep * w
        hit = (np.abs(two_v) + np.abs(lw)) / two_r > whmax
        sat = (v != v_0) | (w != w_0) | hit
        keep_x = sat & (ex * i_x >= 0.0)
        keep_y = sat & (ey * i_y >= 0.0)
        i_x = np.where(keep_x, i_x, i_xn)
        i_y = np.where(keep_y, i_y, i_yn)
        redo = keep_x | keep_y
        if redo.any():      # the command again with the frozen integrators, saturated again
            v_0 = np.where(redo, v_ff + (k_px * ex + k_ix * i_x + k_dx * d_x), v_0)
            w_0 = np.where(redo, wr[k] + (k_py * ey + k_pth * et + k_iy * i_y + k_dth * d_th),
                           w_0)
            v = np.minimum(np.maximum(v_0, -vmax), vmax)
            w = np.minimum(np.maximum(w_0, -wmax), wmax)
            two_v, lw = 2.0 * v, sep * w
            hit = (np.abs(two_v) + np.abs(lw)) / two_r > whmax
        if hit.any():
            w_r = np.minimum(np.maximum((two_v + lw) / two_r, -whmax), whmax)
            w_l = np.minimum(np.maximum((two_v - lw) / two_r, -whmax), whmax)
            v = np.where(hit, rad * (w_r + w_l) * 0.5, v)
            w = np.where(hit, rad * (w_r - w_l) / sep, w)
        if noisy:
            sl = np.minimum(np.maximum(slip + 0.05 * rng.standard_normal((n, 2)), 0.0), 0.9)
            v = v * (1.0 - sl[:, 0])
            w = w * (1.0 - sl[:, 1])
        h = half_dt * w
        cc = dt * v * sinc(h / cpi)
        mid = th + h
        x = x + cc * np.cos(mid)
        y = y + cc * np.sin(mid)
        th = th + 2.0 * h
    return n * steps / (time.perf_counter() - t0), np.stack((x, y, th), axis=1)


def _polyline(traj: Any, back: float = 0.1, ahead: float = 0.25,
              spacing: float = 0.005) -> dict[str, Any]:
    """The geometric laws' path polyline, built as the core builds it once per reference.

    Vertices every ~``spacing`` m at the top speed (200 to 200 000 segments), zero-length
    segments dropped; per segment: start point a, direction d, length, arc length s and time t
    at its start, heading, cos / sin of the heading and den = max(|d|^2, 1e-24). ``win``
    (5, M, W) holds, for every window start, the W = nb + na + 1 consecutive segments' (a_x, a_y,
    d_x, d_y, den), edge-padded: row h of it is the progress window of hint segment h, the
    window clipped to the path as in the core.
    """
    t_probe = np.linspace(traj.t_start, traj.t_end, 2001)
    v_top = float(np.max(traj.sample(t_probe).v)) if traj.span > 0 else 0.0
    m = int(min(max(200, math.ceil(traj.span * v_top / spacing)), 200_000)) + 1
    t = np.linspace(traj.t_start, traj.t_end, m)
    pts = traj.positions(t)
    seg = np.diff(pts, axis=0)
    keep = np.concatenate(([True], np.hypot(seg[:, 0], seg[:, 1]) > 1e-12))
    t, pts = t[keep], pts[keep]
    seg = np.diff(pts, axis=0)
    seg_len = np.hypot(seg[:, 0], seg[:, 1])
    s = np.concatenate(([0.0], np.cumsum(seg_len)))
    heading = np.arctan2(seg[:, 1], seg[:, 0])
    nseg = len(seg)
    step = s[-1] / max(nseg, 1)
    nb = int(math.ceil(back / max(step, 1e-9)))
    na = int(math.ceil(ahead / max(step, 1e-9)))
    cols = np.stack((pts[:-1, 0], pts[:-1, 1], seg[:, 0], seg[:, 1],
                     np.maximum(seg_len ** 2, 1e-24)))
    padded = cols[:, np.clip(np.arange(-nb, nseg + na), 0, nseg - 1)]
    return {'win': sliding_window_view(padded, nb + na + 1, axis=1), 'nb': nb, 'nseg': nseg,
            'ax': pts[:-1, 0].copy(), 'ay': pts[:-1, 1].copy(), 'dx': seg[:, 0].copy(),
            'dy': seg[:, 1].copy(), 'len': seg_len, 'len_floor': np.maximum(seg_len, 1e-24),
            's': s, 't': t, 'dt': t[1:] - t[:-1], 'heading': heading, 'cos': np.cos(heading),
            'sin': np.sin(heading), 'length': float(s[-1])}


def _bare_pursuit(law: str, n: int, steps: int, noisy: bool, trajectory: str, dt: float,
                  pose0: np.ndarray | None) -> BareRun:
    """Pure pursuit (``law = 'pure_pursuit_classic'``: fixed L_d) or adaptive pure pursuit
    (L_d = clip(L_0 + k_v |v|, L_min, L_max)).

    Per step: the closest point in the progress window [hint - nb, hint + na] (u = clip(rel . d
    / den, 0, 1), first minimum of |a + u d - p|^2 within 1e-18), v = v_d(t_c) (k_s = 0), the
    goal at arc length s_c + L_d (clamped), (x_l, y_l) in the body frame and
    omega = v 2 y_l / max(x_l^2 + y_l^2, (L_d / 2)^2).
    """
    traj, (tr, _, _, _, _, _), (x, y, th) = _start(trajectory, n, steps, dt, pose0)
    vmax, wmax, sep, rad, whmax = _robot()
    two_r = 2.0 * rad
    g = _gains(law)
    if g.initial_search != 'clock':
        raise ValueError('the bare loop has the clock start only')
    adaptive = law == 'adaptive_pure_pursuit_classic'
    lk = g.lookahead_0 if adaptive else g.lookahead
    k_v = g.k_v if adaptive else 0.0
    l_min = g.lookahead_min if adaptive else 0.0
    l_max = g.lookahead_max if adaptive else 0.0
    floor2 = (0.5 * lk) * (0.5 * lk)
    geo = _polyline(traj)
    win, nb, last = geo['win'], geo['nb'], geo['nseg'] - 1
    ax, ay, sdx, sdy = geo['ax'], geo['ay'], geo['dx'], geo['dy']
    s_seg, len_seg, len_floor, t_seg, dt_seg = (geo['s'], geo['len'], geo['len_floor'],
                                                geo['t'], geo['dt'])
    length = geo['length']
    deriv = traj.derivatives
    rows = np.arange(n)
    hint = np.full(n, min(max(int(np.searchsorted(t_seg, tr[0], side='right')) - 1, 0), last))
    rng, slip = _noise(n)
    half_dt, cpi = 0.5 * dt, np.pi
    t0 = time.perf_counter()
    for k in range(steps):
        if noisy:
            nz = rng.standard_normal((3, n)) * 0.02
            xm, ym, tm = x + nz[0], y + nz[1], th + nz[2]
        else:
            xm, ym, tm = x, y, th
        # closest point in the progress window
        wa_x, wa_y, wd_x, wd_y, wden = win[:, hint]
        xc, yc = xm[:, None], ym[:, None]
        u = np.minimum(np.maximum(((xc - wa_x) * wd_x + (yc - wa_y) * wd_y) / wden, 0.0), 1.0)
        px = wa_x + u * wd_x - xc
        py = wa_y + u * wd_y - yc
        d2 = px * px + py * py
        j = np.argmax(d2 <= d2.min(axis=1, keepdims=True) + 1e-18, axis=1)
        idx = np.minimum(np.maximum(hint + (j - nb), 0), last)
        uj = u[rows, j]
        s_c = s_seg[idx] + uj * len_seg[idx]
        t_c = t_seg[idx] + uj * dt_seg[idx]
        # reference speed at the closest point: v = v_d(t_c)
        _, _, rdx, rdy, _, _ = deriv(t_c)
        v = np.sqrt(rdx * rdx + rdy * rdy)
        # lookahead goal at s_c + L_d (clamped to the path)
        if adaptive:
            dist = np.minimum(np.maximum(lk + k_v * np.abs(v), l_min), l_max)
            fl = 0.5 * dist
            fl2 = fl * fl
        else:
            dist, fl2 = lk, floor2
        sc = np.minimum(np.maximum(s_c + dist, 0.0), length)
        i2 = np.minimum(np.maximum(np.searchsorted(s_seg, sc, side='right') - 1, 0), last)
        u2 = (sc - s_seg[i2]) / len_floor[i2]
        gx = ax[i2] + u2 * sdx[i2] - xm
        gy = ay[i2] + u2 * sdy[i2] - ym
        c, s = np.cos(tm), np.sin(tm)
        x_l = c * gx + s * gy
        y_l = c * gy - s * gx
        w = v * (2.0 * y_l / np.maximum(x_l * x_l + y_l * y_l, fl2))
        hint = idx
        v = np.minimum(np.maximum(v, -vmax), vmax)
        w = np.minimum(np.maximum(w, -wmax), wmax)
        two_v, lw = 2.0 * v, sep * w
        hit = (np.abs(two_v) + np.abs(lw)) / two_r > whmax     # = max |wheel speed| > limit
        if hit.any():
            w_r = np.minimum(np.maximum((two_v + lw) / two_r, -whmax), whmax)
            w_l = np.minimum(np.maximum((two_v - lw) / two_r, -whmax), whmax)
            v = np.where(hit, rad * (w_r + w_l) * 0.5, v)
            w = np.where(hit, rad * (w_r - w_l) / sep, w)
        if noisy:
            sl = np.minimum(np.maximum(slip + 0.05 * rng.standard_normal((n, 2)), 0.0), 0.9)
            v = v * (1.0 - sl[:, 0])
            w = w * (1.0 - sl[:, 1])
        h = half_dt * w
        cc = dt * v * sinc(h / cpi)
        mid = th + h
        x = x + cc * np.cos(mid)
        y = y + cc * np.sin(mid)
        th = th + 2.0 * h
    return n * steps / (time.perf_counter() - t0), np.stack((x, y, th), axis=1)


def bare_pure_pursuit(n: int, steps: int, noisy: bool, trajectory: str = 'figure_eight',
                      dt: float = 0.02, pose0: np.ndarray | None = None) -> BareRun:
    """Pure pursuit with the fixed lookahead L_d (see :func:`_bare_pursuit`)."""
    return _bare_pursuit('pure_pursuit_classic', n, steps, noisy, trajectory, dt, pose0)


def bare_adaptive_pure_pursuit(n: int, steps: int, noisy: bool, trajectory: str = 'figure_eight',
                               dt: float = 0.02, pose0: np.ndarray | None = None) -> BareRun:
    """Pure pursuit with L_d = clip(L_0 + k_v |v|, L_min, L_max) (see :func:`_bare_pursuit`)."""
    return _bare_pursuit('adaptive_pure_pursuit_classic', n, steps, noisy, trajectory, dt,
                         pose0)


def bare_stanley(n: int, steps: int, noisy: bool, trajectory: str = 'figure_eight',
                 dt: float = 0.02, pose0: np.ndarray | None = None) -> BareRun:
    """Stanley (unicycle): the closest point as in :func:`_bare_pursuit`, v = v_d(t_c),
    delta = wrap(theta_p - theta) + arctan(k_e (-e_ct) / (k_soft + |v|)),
    omega = k_ff v omega_d(t_c) / max(v_d(t_c), 1e-6) + k_delta delta, e_ct the signed
    cross-track offset (left of the path > 0)."""
    traj, (tr, _, _, _, _, _), (x, y, th) = _start(trajectory, n, steps, dt, pose0)
    vmax, wmax, sep, rad, whmax = _robot()
    two_r = 2.0 * rad
    g = _gains('stanley_classic')
    if g.initial_search != 'clock':
        raise ValueError('the bare loop has the clock start only')
    k_e, k_soft, k_delta, k_ff = g.k_e, g.k_soft, g.k_delta, g.k_ff
    geo = _polyline(traj)
    win, nb, last = geo['win'], geo['nb'], geo['nseg'] - 1
    ax, ay, sdx, sdy = geo['ax'], geo['ay'], geo['dx'], geo['dy']
    t_seg, dt_seg, heading, cos_h, sin_h = (geo['t'], geo['dt'], geo['heading'], geo['cos'],
                                            geo['sin'])
    deriv = traj.derivatives
    rows = np.arange(n)
    hint = np.full(n, min(max(int(np.searchsorted(t_seg, tr[0], side='right')) - 1, 0), last))
    rng, slip = _noise(n)
    pi, two_pi, half_dt, cpi = np.pi, 2.0 * np.pi, 0.5 * dt, np.pi
    t0 = time.perf_counter()
    for k in range(steps):
        if noisy:
            nz = rng.standard_normal((3, n)) * 0.02
            xm, ym, tm = x + nz[0], y + nz[1], th + nz[2]
        else:
            xm, ym, tm = x, y, th
        wa_x, wa_y, wd_x, wd_y, wden = win[:, hint]
        xc, yc = xm[:, None], ym[:, None]
        u = np.minimum(np.maximum(((xc - wa_x) * wd_x + (yc - wa_y) * wd_y) / wden, 0.0), 1.0)
        px = wa_x + u * wd_x - xc
        py = wa_y + u * wd_y - yc
        d2 = px * px + py * py
        j = np.argmax(d2 <= d2.min(axis=1, keepdims=True) + 1e-18, axis=1)
        idx = np.minimum(np.maximum(hint + (j - nb), 0), last)
        uj = u[rows, j]
        t_c = t_seg[idx] + uj * dt_seg[idx]
        cross = (cos_h[idx] * (ym - (ay[idx] + uj * sdy[idx]))
                 - sin_h[idx] * (xm - (ax[idx] + uj * sdx[idx])))
        _, _, rdx, rdy, rddx, rddy = deriv(t_c)
        sp2 = rdx * rdx + rdy * rdy
        v = np.sqrt(sp2)
        w_ref = (rdx * rddy - rdy * rddx) / (sp2 + 1e-9)
        delta = (np.mod(heading[idx] - tm + pi, two_pi) - pi
                 + np.arctan(k_e * -cross / (k_soft + np.abs(v))))
        w = k_ff * v * (w_ref / np.maximum(v, 1e-6)) + k_delta * delta
        hint = idx
        v = np.minimum(np.maximum(v, -vmax), vmax)
        w = np.minimum(np.maximum(w, -wmax), wmax)
        two_v, lw = 2.0 * v, sep * w
        hit = (np.abs(two_v) + np.abs(lw)) / two_r > whmax     # = max |wheel speed| > limit
        if hit.any():
            w_r = np.minimum(np.maximum((two_v + lw) / two_r, -whmax), whmax)
            w_l = np.minimum(np.maximum((two_v - lw) / two_r, -whmax), whmax)
            v = np.where(hit, rad * (w_r + w_l) * 0.5, v)
            w = np.where(hit, rad * (w_r - w_l) / sep, w)
        if noisy:
            sl = np.minimum(np.maximum(slip + 0.05 * rng.standard_normal((n, 2)), 0.0), 0.9)
            v = v * (1.0 - sl[:, 0])
            w = w * (1.0 - sl[:, 1])
        h = half_dt * w
        cc = dt * v * sinc(h / cpi)
        mid = th + h
        x = x + cc * np.cos(mid)
        y = y + cc * np.sin(mid)
        th = th + 2.0 * h
    return n * steps / (time.perf_counter() - t0), np.stack((x, y, th), axis=1)


def bare_mpc_grid(n: int, steps: int, noisy: bool, trajectory: str = 'figure_eight',
                  dt: float = 0.02, pose0: np.ndarray | None = None) -> BareRun:
    """Grid-search MPC: the (n_v x n_omega) constant commands around (v_d, omega_d), exact arcs
    over tau_j = j dt (j = 1..H) scored against the timed reference,
    J = w_pos sum |p_j - r_j|^2 + w_th sum 2 (1 - cos(theta_j - theta_d,j)) + effort, through
    the separated sums of the core (robot-independent arc tables); the argmin is applied."""
    traj, (tr, _, _, _, vr, wr), (x, y, th) = _start(trajectory, n, steps, dt, pose0)
    vmax, wmax, sep, rad, whmax = _robot()
    two_r = 2.0 * rad
    g = _gains('mpc_grid')
    n_w, hor, w_pos, w_th = g.n_omega, g.horizon, g.w_pos, g.w_theta
    dv = grid_offsets(g.n_v, g.v_span, g.grid_power)
    dw = grid_offsets(g.n_omega, g.omega_span, g.grid_power)
    effort = (g.w_v * dv * dv)[:, None] + (g.w_omega * dw * dw)[None, :]
    tau = dt * np.arange(1, hor + 1, dtype=np.float64)
    tau2 = tau[:, None]
    deriv = traj.derivatives
    rng, slip = _noise(n)
    half_dt, cpi, two_cpi = 0.5 * dt, np.pi, 2.0 * np.pi
    t0 = time.perf_counter()
    for k in range(steps):
        if noisy:
            nz = rng.standard_normal((3, n)) * 0.02
            xm, ym, tm = x + nz[0], y + nz[1], th + nz[2]
        else:
            xm, ym, tm = x, y, th
        v_c = vr[k] + dv
        w_c = wr[k] + dw
        a = tau2 * w_c                                       # (H, W)
        s_tab = tau2 * sinc(a / cpi)
        c_tab = tau2 * np.sin(0.5 * a) * sinc(a / two_cpi)
        fx, fy, fdx, fdy, _, _ = deriv(tr[k] + tau)
        c, s = np.cos(tm), np.sin(tm)
        gx = fx[:, None] - xm
        gy = fy[:, None] - ym
        d_x = c * gx + s * gy                                # (H, N)
        d_y = c * gy - s * gx
        b = np.arctan2(fdy, fdx)[:, None] - tm
        sq = (s_tab * s_tab + c_tab * c_tab).sum(axis=0)     # (W,)
        cross = (d_x[:, :, None] * s_tab[:, None, :]
                 + d_y[:, :, None] * c_tab[:, None, :]).sum(axis=0)      # (N, W)
        dist = (d_x * d_x + d_y * d_y).sum(axis=0)
        align = (np.cos(b)[:, :, None] * np.cos(a)[:, None, :]
                 + np.sin(b)[:, :, None] * np.sin(a)[:, None, :]).sum(axis=0)
        vv = v_c[:, None]
        j_pos = (vv * vv) * sq - 2.0 * vv * cross[:, None, :] + dist[:, None, None]
        total = w_pos * j_pos + (w_th * (2.0 * (hor - align)))[:, None, :] + effort
        i_v, i_w = np.divmod(np.argmin(total.reshape(n, -1), axis=1), n_w)
        v = v_c[i_v]
        w = w_c[i_w]
        v = np.minimum(np.maximum(v, -vmax), vmax)
        w = np.minimum(np.maximum(w, -wmax), wmax)
        two_v, lw = 2.0 * v, sep * w
        hit = (np.abs(two_v) + np.abs(lw)) / two_r > whmax     # = max |wheel speed| > limit
        if hit.any():
            w_r = np.minimum(np.maximum((two_v + lw) / two_r, -whmax), whmax)
            w_l = np.minimum(np.maximum((two_v - lw) / two_r, -whmax), whmax)
            v = np.where(hit, rad * (w_r + w_l) * 0.5, v)
            w = np.where(hit, rad * (w_r - w_l) / sep, w)
        if noisy:
            sl = np.minimum(np.maximum(slip + 0.05 * rng.standard_normal((n, 2)), 0.0), 0.9)
            v = v * (1.0 - sl[:, 0])
            w = w * (1.0 - sl[:, 1])
        h = half_dt * w
        cc = dt * v * sinc(h / cpi)
        mid = th + h
        x = x + cc * np.cos(mid)
        y = y + cc * np.sin(mid)
        th = th + 2.0 * h
    return n * steps / (time.perf_counter() - t0), np.stack((x, y, th), axis=1)


BARE = {'pkblc': bare_pkblc, 'lqr': bare_lqr, 'sliding_mode': bare_sliding_mode,
        'pid': bare_pid, 'pure_pursuit_classic': bare_pure_pursuit,
        'adaptive_pure_pursuit_classic': bare_adaptive_pure_pursuit,
        'stanley_classic': bare_stanley, 'mpc_grid': bare_mpc_grid}
"""The bare ceiling of the paper's eight laws (the geometric ones in their classic, no-clock form,
which is what the paper ran), by law name."""


def bare_loop(n: int, steps: int, noisy: bool, dt: float = 0.02, *, law: str = 'pkblc',
              trajectory: str = 'figure_eight') -> float:
    """Robot-steps per second of the bare ceiling of ``law`` (default: unicycle + P-KBLC)."""
    return BARE[law](n, steps, noisy, trajectory, dt)[0]
