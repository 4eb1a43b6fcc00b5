"""A batched extended Kalman filter (N robots at once, numpy): encoders + gyro + a delayed fix.

State per robot ``X = [x, y, theta, b, s]``: the pose, the gyro bias b (rad/s) and the distance
scale s (ground distance / encoder distance: wheel slip and wheel-radius error; 1 when neither).

Motion inputs of step k (local to the robot, no delay): the encoders' distance ds_k (nominal r)
and the gyro's rate omega_g,k. The encoders' heading change is not used: under slip and a wrong
wheel separation it is the worst heading source, while the gyro measures the ground's rate.
With dth = (omega_g - b) dt and h = dth / 2 the prediction is the exact arc

    x' = x + s ds sinc(h) cos(theta + h),  y' = y + s ds sinc(h) sin(theta + h),
    theta' = theta + dth,  b' = b,  s' = s,

with Jacobians (sinc's derivative is O(h^2) and dropped; h < 0.03 rad at 50 Hz)

    F = d f / d X:  d(x', y') / d theta = (-c sin(theta + h), c cos(theta + h)), c = s ds sinc(h),
                    d(x', y') / d b = (c sin(theta + h), -c cos(theta + h)) dt / 2,
                    d theta' / d b = -dt,
                    d(x', y') / d s = ds sinc(h) (cos(theta + h), sin(theta + h));
    G = d f / d (ds, omega_g):  d(x', y') / d ds = s sinc(h) (cos, sin),
                    d(x', y') / d omega_g = (-c sin, c cos) dt / 2,  d theta' / d omega_g = dt;

P' = F P F^T + G diag(sigma_ds^2, sigma_g^2) G^T + diag(0, 0, 0, q_b dt, q_s dt) with
sigma_ds^2 = ekf_ds_sigma^2 + (ekf_ds_rel ds)^2 (quantisation, slip jitter), sigma_g the gyro's
noise, and random walks q_b = ekf_bias_walk^2, q_s = ekf_scale_walk^2.

The fix z = [x, y, theta] + noise is a direct measurement, H = [I_3 0], R = diag(fix sigmas^2),
the heading innovation wrapped; the update uses the Joseph form. A fix taken at step j arrives at
step k = j + d_s: the filter goes back to its buffered state at j (it keeps the last d_s + 1
states and motion inputs), applies the fix there and re-runs the motion inputs j .. k-1,
rewriting the buffer (robot_localization's history approach).
"""
from __future__ import annotations

import numpy as np

from pkblc_ros.core.arrays import FloatArray, sinc, wrap
from pkblc_ros.core.plant import PlantParams

DIM = 5


class BatchEkf:
    """The filter of N robots; starts at ``pose0 (N, 3)`` (the odometry's start), b = 0, s = 1."""

    def __init__(self, pose0: FloatArray, plant: PlantParams, dt: float, *,
                 history: int = 1, pose_sigma0: float = 1e-3) -> None:
        n = pose0.shape[0]
        self.n = n
        self.dt = float(dt)
        self.plant = plant
        self.history = max(1, int(history))
        x0 = np.zeros((n, DIM))
        x0[:, :3] = pose0
        x0[:, 4] = 1.0
        p0 = np.zeros((n, DIM, DIM))
        for i in range(3):
            p0[:, i, i] = pose_sigma0 ** 2
        p0[:, 3, 3] = plant.gyro_bias_sigma ** 2
        p0[:, 4, 4] = plant.ekf_scale_sigma ** 2
        h = self.history
        self.xs = np.zeros((h, n, DIM))
        self.ps = np.zeros((h, n, DIM, DIM))
        self.us = np.zeros((h, n, 2))
        self.xs[0] = x0
        self.ps[0] = p0
        self.k = 0
        self.r = np.diag([plant.fix_sigma_xy ** 2, plant.fix_sigma_xy ** 2,
                          plant.fix_sigma_theta ** 2])
        self.q_walk = np.array([0.0, 0.0, 0.0, plant.ekf_bias_walk ** 2,
                                plant.ekf_scale_walk ** 2]) * self.dt

    # -- state access -------------------------------------------------------------------------
    def state(self, k: int | None = None) -> tuple[FloatArray, FloatArray]:
        """(X (N, 5), P (N, 5, 5)) at step k (default: the newest)."""
        k = self.k if k is None else k
        if not self.k - self.history < k <= self.k:
            raise ValueError(f'step {k} is not in the buffer (steps {self.k - self.history + 1} '
                             f'to {self.k})')
        return self.xs[k % self.history], self.ps[k % self.history]

    def pose(self, k: int | None = None) -> FloatArray:
        """The estimated pose ``(N, 3)`` at step k (default: the newest)."""
        return self.state(k)[0][:, :3].copy()

    # -- the filter ---------------------------------------------------------------------------
    def _motion(self, x: FloatArray, p: FloatArray,
                u: FloatArray) -> tuple[FloatArray, FloatArray]:
        dt = self.dt
        ds, wg = u[:, 0], u[:, 1]
        th, b, s = x[:, 2], x[:, 3], x[:, 4]
        dth = (wg - b) * dt
        h = 0.5 * dth
        sc = sinc(h / np.pi)
        mid = th + h
        cm, sm = np.cos(mid), np.sin(mid)
        c = s * ds * sc
        xn = x.copy()
        xn[:, 0] += c * cm
        xn[:, 1] += c * sm
        xn[:, 2] += dth
        n = x.shape[0]
        f = np.broadcast_to(np.eye(DIM), (n, DIM, DIM)).copy()
        f[:, 0, 2] = -c * sm
        f[:, 1, 2] = c * cm
        f[:, 0, 3] = c * sm * 0.5 * dt
        f[:, 1, 3] = -c * cm * 0.5 * dt
        f[:, 2, 3] = -dt
        f[:, 0, 4] = ds * sc * cm
        f[:, 1, 4] = ds * sc * sm
        g = np.zeros((n, DIM, 2))
        g[:, 0, 0] = s * sc * cm
        g[:, 1, 0] = s * sc * sm
        g[:, 0, 1] = -c * sm * 0.5 * dt
        g[:, 1, 1] = c * cm * 0.5 * dt
        g[:, 2, 1] = dt
        pl = self.plant
        var_ds = pl.ekf_ds_sigma ** 2 + (pl.ekf_ds_rel * ds) ** 2
        var_g = pl.gyro_sigma ** 2
        pn = f @ p @ f.transpose(0, 2, 1)
        pn += (g[:, :, 0, None] * g[:, None, :, 0]) * var_ds[:, None, None]
        pn += (g[:, :, 1, None] * g[:, None, :, 1]) * var_g
        pn[:, np.arange(DIM), np.arange(DIM)] += self.q_walk
        return xn, pn

    def _update(self, x: FloatArray, p: FloatArray,
                z: FloatArray) -> tuple[FloatArray, FloatArray]:
        y = z - x[:, :3]
        y[:, 2] = wrap(y[:, 2])
        s = p[:, :3, :3] + self.r
        # K = P H^T S^-1  ->  solve S K^T = H P
        k_t = np.linalg.solve(s, p[:, :3, :])               # (N, 3, 5)
        gain = k_t.transpose(0, 2, 1)                         # (N, 5, 3)
        xn = x + np.einsum('nij,nj->ni', gain, y)
        i_kh = np.broadcast_to(np.eye(DIM), p.shape).copy()
        i_kh[:, :, :3] -= gain
        pn = i_kh @ p @ i_kh.transpose(0, 2, 1) + gain @ self.r @ gain.transpose(0, 2, 1)
        return xn, 0.5 * (pn + pn.transpose(0, 2, 1))

    def predict(self, k: int, ds: FloatArray, omega_g: FloatArray) -> None:
        """Step k's motion inputs (encoder distance ``ds (N,)``, gyro rate ``omega_g (N,)``):
        the filter moves from step k to k + 1."""
        if k != self.k:
            raise ValueError(f'the filter is at step {self.k}, not {k}')
        h = self.history
        u = np.stack((ds, omega_g), axis=1)
        self.us[k % h] = u
        xn, pn = self._motion(self.xs[k % h], self.ps[k % h], u)
        self.k = k + 1
        self.xs[self.k % h] = xn
        self.ps[self.k % h] = pn

    def correct(self, j: int, k: int, z: FloatArray) -> None:
        """A fix ``z (N, 3)`` of the pose at step j, arriving at step k = the filter's step: update
        the buffered state of step j, then re-run the motion inputs j .. k-1."""
        if k != self.k:
            raise ValueError(f'the filter is at step {self.k}, not {k}')
        h = self.history
        x, p = self.state(j)
        x, p = self._update(x, p, z)
        self.xs[j % h], self.ps[j % h] = x, p
        for i in range(j, k):
            x, p = self._motion(x, p, self.us[i % h])
            self.xs[(i + 1) % h], self.ps[(i + 1) % h] = x, p
