"""Timed reference trajectories (the public face of this package: import from here).

* :mod:`~pkblc_ros.core.trajectories.base`: the :class:`Trajectory` interface and the
  :class:`RefSample` it gives (paper section III: heading, speed, turn rate from the
  derivatives);
* :mod:`~pkblc_ros.core.trajectories.curves`: the five analytic trajectories of the protocol
  (docs/protocol.md), :data:`TRAJECTORIES` and :func:`make_trajectory`;
* :mod:`~pkblc_ros.core.trajectories.timed_path`: :class:`TimedPath`, timed waypoints (a
  stamped nav_msgs/Path, a CSV) through a C2 cubic spline;
* :mod:`~pkblc_ros.core.trajectories.geometry`: :class:`PathGeometry`, the arc-length and
  closest-point queries of the geometric laws.
"""
from pkblc_ros.core.trajectories.base import (OMEGA_EPS, RefSample, sample_from_derivatives,
                                              sample_from_derivatives_scalar, Trajectory,
                                              TrajectorySampler)
from pkblc_ros.core.trajectories.curves import (Circle, Ellipse, FigureEight, Line,
                                                make_trajectory, Sine, trajectory_key,
                                                TRAJECTORIES)
from pkblc_ros.core.trajectories.geometry import Closest, PathGeometry
from pkblc_ros.core.trajectories.timed_path import PathSampler, TimedPath

__all__ = ['Circle', 'Closest', 'Ellipse', 'FigureEight', 'Line', 'make_trajectory', 'OMEGA_EPS',
           'PathGeometry', 'PathSampler', 'RefSample', 'sample_from_derivatives',
           'sample_from_derivatives_scalar', 'Sine', 'TimedPath', 'Trajectory', 'trajectory_key',
           'TrajectorySampler', 'TRAJECTORIES']
