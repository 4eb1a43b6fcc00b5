"""What a reference asks of the robot, and the part of it a controller shows as its local plan.

:func:`limit_excesses` is the one check "this timed path is beyond the robot's limits": the
reference speed ``v_d``, turn rate ``omega_d`` and the wheel speeds ``(v_d -+ L omega_d / 2) / r``
they imply, sampled densely over the path, against ``RobotParams.v_max``, ``omega_max`` and
``wheel_speed_max``. Each limit that is exceeded gives one :class:`LimitExcess` with the worst
point's time and value, so a node can warn in one line (:func:`describe_excesses`). A tracking law
cannot follow such a path: the command saturates and the robot falls behind.

:func:`plan_window` samples the reference over the next ``horizon`` seconds (the part being
tracked), as a Nav2 controller publishes its local plan.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import numpy.typing as npt

from pkblc_ros.core.robot import RobotParams
from pkblc_ros.core.trajectories import Trajectory

FloatArray = npt.NDArray[np.float64]

CHECK_SPACING = 0.01
"""Time between the samples of :func:`limit_excesses` (s)."""
MAX_SAMPLES = 20_000
"""At most this many evenly spread times in :func:`limit_excesses` (a long path is checked more
coarsely between its waypoints; every waypoint time and the middle of every segment are checked
whatever the length)."""


@dataclasses.dataclass(frozen=True)
class LimitExcess:
    """One robot limit a reference exceeds, at its worst point.

    Attributes
    ----------
    quantity : ``'speed'`` (|v_d|, m/s), ``'turn rate'`` (|omega_d|, rad/s) or
        ``'wheel speed'`` (the larger |wheel speed|, rad/s).
    t : time of the worst point, on the trajectory's own clock (s).
    value : the reference's value there (absolute, in the quantity's unit).
    limit : the robot's limit.
    unit : ``'m/s'`` or ``'rad/s'``.
    """

    quantity: str
    t: float
    value: float
    limit: float
    unit: str

    def describe(self) -> str:
        return (f'{self.quantity} {self.value:.3g} {self.unit} at t = {self.t:.3f} s '
                f'(limit {self.limit:.3g} {self.unit})')


def limit_excesses(traj: Trajectory, robot: RobotParams, *, spacing: float = CHECK_SPACING,
                   max_samples: int = MAX_SAMPLES) -> list[LimitExcess]:
    """The robot limits a trajectory exceeds, each with its worst point.

    Parameters
    ----------
    traj : any core trajectory (a :class:`~pkblc_ros.core.trajectories.TimedPath` from a file or
        a planner's stamped path, or an analytic one).
    robot : the limits ``v_max``, ``omega_max``, ``wheel_speed_max`` and the geometry
        ``wheel_radius``, ``wheel_separation``.
    spacing : time between samples (s); a TimedPath's waypoint times and the middle of each of
        its segments are sampled too.
    max_samples : at most this many evenly spread times.

    Returns
    -------
    list of LimitExcess
        In the order speed, turn rate, wheel speed; empty when the robot can follow the path
        (a relative tolerance of 1e-9 absorbs rounding at a limit).
    """
    n = min(max(2, int(math.ceil(traj.span / spacing)) + 1), max(2, max_samples))
    t = np.linspace(traj.t_start, traj.t_end, n)
    waypoints = getattr(traj, 'waypoints', None)
    if waypoints is not None:
        knots = np.asarray(waypoints)[:, 0]
        t = np.concatenate((t, knots, 0.5 * (knots[1:] + knots[:-1])))
    v, omega = traj.speed_and_turn_rate(t)
    v, omega = np.abs(np.asarray(v)), np.abs(np.asarray(omega))
    half_l = 0.5 * robot.wheel_separation * omega
    wheel = (v + half_l) / robot.wheel_radius   # the larger |wheel speed| of |v|, |omega|
    out = []
    for quantity, values, limit, unit in (('speed', v, robot.v_max, 'm/s'),
                                          ('turn rate', omega, robot.omega_max, 'rad/s'),
                                          ('wheel speed', wheel, robot.wheel_speed_max, 'rad/s')):
        k = int(np.argmax(values))
        if values[k] > limit * (1.0 + 1e-9):
            out.append(LimitExcess(quantity, float(t[k]), float(values[k]), float(limit), unit))
    return out


def describe_excesses(excesses: list[LimitExcess]) -> str:
    """One line for a warning: ``'timed path beyond the robot's limits: speed 50 m/s at ...'``."""
    return "timed path beyond the robot's limits: " + '; '.join(e.describe() for e in excesses)


def plan_window(traj: Trajectory, t_now: float, *, horizon: float = 2.0,
                spacing: float = 0.1) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """The reference from ``t_now`` to ``t_now + horizon``, clipped to the trajectory's span.

    Parameters
    ----------
    traj : the reference being tracked.
    t_now : the current reference time (s, the trajectory's clock).
    horizon : how far ahead (s).
    spacing : time between poses (s); the window's end is always included.

    Returns
    -------
    t, x, y, theta : arrays (K,), K >= 2 while any of the window lies inside the span, K = 0
        when it lies wholly after the end (the path is done: an empty plan).
    """
    t0 = max(t_now, traj.t_start)
    t1 = min(t_now + horizon, traj.t_end)
    if t1 < t0:
        empty = np.zeros(0)
        return empty, empty.copy(), empty.copy(), empty.copy()
    n = max(2, int(math.ceil((t1 - t0) / spacing - 1e-9)) + 1)
    t = np.linspace(t0, t1, n)
    s = traj.sample(t)
    return (t, np.asarray(s.x, dtype=np.float64), np.asarray(s.y, dtype=np.float64),
            np.asarray(s.theta, dtype=np.float64))
