"""Bare numpy ceilings of the realistic plant and of the EKF (protocol v3).

:func:`bare_plant_pkblc` is the closed loop of P-KBLC with the whole v3 plant chain of the
``realistic`` scenario written out by hand (sensing and actuation delays as ring buffers, the
rate limit, the first-order wheel lag, the true wheel radii and separation, quantised encoder
odometry as the measurement, optional wheel slip from one generator): no Law objects, no
PlantBlock bookkeeping, no histories. :func:`bare_ekf` is the EKF of ``core.ekf`` as plain arrays
(predict with encoder distance and gyro rate, a fix every ``fix_every`` steps arriving on time),
without the history buffer. test/unit/test_bench_plant.py checks that both end where the core
ends (the same computation, not a cheaper one).
"""
from __future__ import annotations

import math
import time

import numpy as np

from pkblc_ros.core.arrays import sinc
from pkblc_ros.core.laws import make_law
from pkblc_ros.core.plant import PlantParams
from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.sim import initial_pose, LoopParams
from pkblc_ros.core.trajectories import make_trajectory

REALISTIC = PlantParams(sensing_delay=0.04, actuation_delay=0.02, lag_tau=0.08,
                        odometry='encoders', encoder_ticks=4096, radius_error=0.002,
                        separation_error=0.01)
ROBOT = RobotParams(accel_v=1.0, accel_omega=4.0)


def bare_plant_pkblc(n: int, steps: int, slip: bool, trajectory: str = 'figure_eight',
                     dt: float = 0.02, pose0: np.ndarray | None = None,
                     plant: PlantParams = REALISTIC,
                     robot: RobotParams = ROBOT) -> tuple[float, np.ndarray]:
    """(robot-steps per second, final true poses (N, 3)) of P-KBLC on the realistic plant."""
    traj = make_trajectory(trajectory)
    ref = traj.sample(traj.t_start + np.arange(steps, dtype=np.float64) * dt)
    xr, yr, thr, vr, wr = (np.asarray(getattr(ref, f), dtype=np.float64).tolist()
                           for f in ('x', 'y', 'theta', 'v', 'omega'))
    p0 = initial_pose(traj, LoopParams(), n) if pose0 is None else np.array(pose0, dtype=float)
    x, y, th = p0[:, 0].copy(), p0[:, 1].copy(), p0[:, 2].copy()
    ox, oy, oth = x.copy(), y.copy(), th.copy()          # encoder odometry
    g = make_law('pkblc').params
    kx0, kx1, ky, kt0, kt1 = g.k_x0, g.k_x1, g.k_y, g.k_theta0, g.k_theta1
    vmax, wmax, sep, rad, whmax = (robot.v_max, robot.omega_max, robot.wheel_separation,
                                   robot.wheel_radius, robot.wheel_speed_max)
    two_r = 2.0 * rad
    d_s, d_a = plant.delay_steps(dt)
    a = math.exp(-dt / plant.lag_tau) if plant.lag_tau > 0 else 0.0
    r_r, r_l = rad * (1 + plant.radius_error), rad * (1 - plant.radius_error)
    sep_t = sep * (1 + plant.separation_error)
    ticks = plant.encoder_ticks
    per_tick = 2.0 * np.pi / ticks
    dv, dw = robot.accel_v * dt, robot.accel_omega * dt
    step_v, step_w = dv if dv > 0 else np.inf, dw if dw > 0 else np.inf
    meas = [(ox, oy, oth)] * (d_s + 1)
    cmds = [(np.zeros(n), np.zeros(n))] * (d_a + 1)
    pv, pw = np.zeros(n), np.zeros(n)
    phl, phr = np.zeros(n), np.zeros(n)
    ang_l, ang_r = np.zeros(n), np.zeros(n)
    cnt_l, cnt_r = np.zeros(n), np.zeros(n)
    rng = np.random.default_rng(0)
    mean_slip = rng.uniform(0.05, 0.25, size=(n, 2))
    pi, two_pi = np.pi, 2.0 * np.pi
    t0 = time.perf_counter()
    for k in range(steps):
        meas[k % (d_s + 1)] = (ox, oy, oth)
        if k >= d_s:
            j = k - d_s
            xm, ym, tm = meas[j % (d_s + 1)]
            c, s = np.cos(tm), np.sin(tm)
            ddx, ddy = xr[j] - xm, yr[j] - ym
            ex = c * ddx + s * ddy
            ey = c * ddy - s * ddx
            et = np.mod(thr[j] - tm + pi, two_pi) - pi
            v = vr[j] * np.cos(et) + (kx0 + kx1 * np.abs(ex)) * ex
            w = wr[j] + vr[j] * (ky * ey + (kt0 + kt1 * np.abs(et)) * np.sin(et))
        else:
            v, w = np.zeros(n), np.zeros(n)
        v = np.minimum(np.maximum(v, -vmax), vmax)
        w = np.minimum(np.maximum(w, -wmax), wmax)
        two_v, lw = 2.0 * v, sep * w
        hit = (np.abs(two_v) + np.abs(lw)) / two_r > whmax
        if hit.any():
            w_r = np.minimum(np.maximum((two_v + lw) / two_r, -whmax), whmax)
            w_l = np.minimum(np.maximum((two_v - lw) / two_r, -whmax), whmax)
            v = np.where(hit, rad * (w_r + w_l) * 0.5, v)
            w = np.where(hit, rad * (w_r - w_l) / sep, w)
        sv, sw = v, w                                      # saturated: the rate limit's target
        if dv > 0:
            v = pv + np.minimum(np.maximum(v - pv, -dv), dv)
        if dw > 0:
            w = pw + np.minimum(np.maximum(w - pw, -dw), dw)
        over = (np.abs(2.0 * v) + np.abs(sep * w)) / two_r > whmax
        if over.any():   # back inside the wheel limit (core.robot.rate_limit), the few such rows
            gap_v, gap_w = np.abs(sv - pv), np.abs(sw - pw)
            with np.errstate(divide='ignore', invalid='ignore'):
                mu = np.minimum(1.0, np.minimum(np.where(gap_v > 0, step_v / gap_v, np.inf),
                                                np.where(gap_w > 0, step_w / gap_w, np.inf)))
                qv, qw = pv + mu * (sv - pv), pw + mu * (sw - pw)
                lam = np.ones(n)
                for side in (1.0, -1.0):
                    rim_q, rim_r = qv + side * 0.5 * sep * qw, v + side * 0.5 * sep * w
                    bound = np.where(rim_r > 0, whmax * rad, -whmax * rad)
                    lam = np.where(np.abs(rim_r) > whmax * rad,
                                   np.minimum(lam, (bound - rim_q) / (rim_r - rim_q)), lam)
            lam = np.minimum(np.maximum(lam, 0.0), 1.0)
            v = np.where(over, qv + lam * (v - qv), v)
            w = np.where(over, qw + lam * (w - qw), w)
        pv, pw = v, w
        cmds[k % (d_a + 1)] = (v, w)
        ev, ew = cmds[(k - d_a) % (d_a + 1)] if k >= d_a else (np.zeros(n), np.zeros(n))
        tl = (2.0 * ev - sep * ew) / two_r
        tr = (2.0 * ev + sep * ew) / two_r
        phl = a * phl + (1.0 - a) * tl
        phr = a * phr + (1.0 - a) * tr
        gv = (r_r * phr + r_l * phl) * 0.5
        gw = (r_r * phr - r_l * phl) / sep_t
        if slip:
            sl = np.minimum(np.maximum(mean_slip + 0.05 * rng.standard_normal((n, 2)), 0.0), 0.9)
            gv = (1.0 - sl[:, 0]) * gv
            gw = (1.0 - sl[:, 1]) * gw
        h = 0.5 * dt * gw
        cc = dt * gv * sinc(h / pi)
        mid = th + h
        x = x + cc * np.cos(mid)
        y = y + cc * np.sin(mid)
        th = th + 2.0 * h
        # encoders: wheel angles, counts, odometry by the exact arc of the increments
        ang_l = ang_l + phl * dt
        ang_r = ang_r + phr * dt
        nl = np.floor(ang_l * (ticks / two_pi))
        nr = np.floor(ang_r * (ticks / two_pi))
        dl, dr = (nl - cnt_l) * per_tick, (nr - cnt_r) * per_tick
        cnt_l, cnt_r = nl, nr
        ds = rad * (dr + dl) * 0.5
        dth = rad * (dr - dl) / sep
        hh = 0.5 * dth
        co = ds * sinc(hh / pi)
        om = oth + hh
        ox = ox + co * np.cos(om)
        oy = oy + co * np.sin(om)
        oth = oth + dth
    return n * steps / (time.perf_counter() - t0), np.stack((x, y, th), axis=1)


def bare_ekf(pose0: np.ndarray, inputs: np.ndarray, fixes: np.ndarray, fix_every: int,
             plant: PlantParams, dt: float) -> tuple[float, np.ndarray, np.ndarray]:
    """(robot-steps per second, final X (N, 5), final P (N, 5, 5)) of the EKF fed ``inputs
    (K, N, 2)`` [encoder distance, gyro rate] and ``fixes (F, N, 3)`` (fix f at step f *
    fix_every, on time): the filter of core.ekf as plain arrays."""
    n = pose0.shape[0]
    steps = inputs.shape[0]
    x = np.zeros((n, 5))
    x[:, :3] = pose0
    x[:, 4] = 1.0
    p = np.zeros((n, 5, 5))
    p[:, 0, 0] = p[:, 1, 1] = p[:, 2, 2] = 1e-6
    p[:, 3, 3] = plant.gyro_bias_sigma ** 2
    p[:, 4, 4] = plant.ekf_scale_sigma ** 2
    r = np.diag([plant.fix_sigma_xy ** 2, plant.fix_sigma_xy ** 2, plant.fix_sigma_theta ** 2])
    q_walk = np.array([0.0, 0.0, 0.0, plant.ekf_bias_walk ** 2, plant.ekf_scale_walk ** 2]) * dt
    var_g = plant.gyro_sigma ** 2
    eye = np.eye(5)
    diag = np.arange(5)
    t0 = time.perf_counter()
    for k in range(steps):
        if k % fix_every == 0:
            y = fixes[k // fix_every] - x[:, :3]
            y[:, 2] = np.mod(y[:, 2] + np.pi, 2.0 * np.pi) - np.pi
            gain = np.linalg.solve(p[:, :3, :3] + r, p[:, :3, :]).transpose(0, 2, 1)
            x = x + np.einsum('nij,nj->ni', gain, y)
            ikh = np.broadcast_to(eye, p.shape).copy()
            ikh[:, :, :3] -= gain
            p = ikh @ p @ ikh.transpose(0, 2, 1) + gain @ r @ gain.transpose(0, 2, 1)
            p = 0.5 * (p + p.transpose(0, 2, 1))
        ds, wg = inputs[k, :, 0], inputs[k, :, 1]
        th, b, s = x[:, 2], x[:, 3], x[:, 4]
        dth = (wg - b) * dt
        h = 0.5 * dth
        sc = sinc(h / np.pi)
        cm, sm = np.cos(th + h), np.sin(th + h)
        c = s * ds * sc
        xn = x.copy()
        xn[:, 0] += c * cm
        xn[:, 1] += c * sm
        xn[:, 2] += dth
        f = np.broadcast_to(eye, (n, 5, 5)).copy()
        f[:, 0, 2], f[:, 1, 2] = -c * sm, c * cm
        f[:, 0, 3], f[:, 1, 3], f[:, 2, 3] = c * sm * 0.5 * dt, -c * cm * 0.5 * dt, -dt
        f[:, 0, 4], f[:, 1, 4] = ds * sc * cm, ds * sc * sm
        g = np.zeros((n, 5, 2))
        g[:, 0, 0], g[:, 1, 0] = s * sc * cm, s * sc * sm
        g[:, 0, 1], g[:, 1, 1], g[:, 2, 1] = -c * sm * 0.5 * dt, c * cm * 0.5 * dt, dt
        var_ds = plant.ekf_ds_sigma ** 2 + (plant.ekf_ds_rel * ds) ** 2
        pn = f @ p @ f.transpose(0, 2, 1)
        pn += (g[:, :, 0, None] * g[:, None, :, 0]) * var_ds[:, None, None]
        pn += (g[:, :, 1, None] * g[:, None, :, 1]) * var_g
        pn[:, diag, diag] += q_walk
        x, p = xn, pn
    return n * steps / (time.perf_counter() - t0), x, p
