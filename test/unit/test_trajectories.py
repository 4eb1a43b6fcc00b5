from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pkblc_ros.core import compiled
from pkblc_ros.core.trajectories import (make_trajectory, OMEGA_EPS, PathGeometry, TimedPath,
                                         TRAJECTORIES)
from pkblc_ros.errors import ConfigError, ShapeError

NAMES = sorted(TRAJECTORIES)


@pytest.mark.parametrize('name', NAMES)
def test_derivatives_agree_with_central_differences(name):
    traj = make_trajectory(name)
    t = np.linspace(0.3, traj.t_end - 0.3, 97)
    h = 1e-5
    x, y, dx, dy, ddx, ddy = traj.derivatives(t)
    xp, yp, dxp, dyp = traj.derivatives(t + h)[:4]
    xm, ym, dxm, dym = traj.derivatives(t - h)[:4]
    np.testing.assert_allclose(dx, (xp - xm) / (2 * h), atol=1e-8)
    np.testing.assert_allclose(dy, (yp - ym) / (2 * h), atol=1e-8)
    np.testing.assert_allclose(ddx, (dxp - dxm) / (2 * h), atol=1e-8)
    np.testing.assert_allclose(ddy, (dyp - dym) / (2 * h), atol=1e-8)


@pytest.mark.parametrize('name', NAMES)
def test_reference_heading_speed_and_turn_rate_follow_section_iii(name):
    traj = make_trajectory(name)
    t = np.linspace(0.0, traj.t_end, 41)
    s = traj.sample(t)
    np.testing.assert_array_equal(s.theta, np.arctan2(s.dy, s.dx))
    np.testing.assert_array_equal(s.v, np.sqrt(s.dx ** 2 + s.dy ** 2))
    np.testing.assert_allclose(s.omega, (s.dx * s.ddy - s.dy * s.ddx)
                               / (s.dx ** 2 + s.dy ** 2 + OMEGA_EPS), rtol=1e-15)
    # omega_d is the time derivative of the (unwrapped) heading
    tt = np.linspace(0.5, traj.t_end - 0.5, 50)
    h = 1e-5
    dtheta = (np.unwrap(traj.sample(tt + h).theta - traj.sample(tt - h).theta)) / (2 * h)
    np.testing.assert_allclose(traj.sample(tt).omega, dtheta, atol=1e-6)


def test_protocol_geometry_of_the_five_trajectories():
    circle = make_trajectory('circle')
    np.testing.assert_allclose(circle.positions([0.0, 10.0, 20.0]),
                               [[0, 0], [2, 2], [0, 4]], atol=1e-12)
    eight = make_trajectory('figure_eight')
    np.testing.assert_allclose(eight.positions([10.0]), [[2.0, 0.0]], atol=1e-12)
    assert make_trajectory('sine').sample(np.array([5.0])).x[0] == pytest.approx(1.5)
    line = make_trajectory('line').sample(np.array([10.0]))
    assert line.theta[0] == pytest.approx(math.pi / 6)
    assert line.v[0] == pytest.approx(0.3)
    assert make_trajectory('ellipse').positions([10.0])[0] == pytest.approx([2.5, 1.5])


@pytest.mark.parametrize('name', NAMES)
def test_timed_path_reproduces_the_analytic_trajectory(name):
    traj = make_trajectory(name)
    path = TimedPath.from_trajectory(traj, spacing=0.02)
    t = np.linspace(0.05, traj.t_end - 0.05, 333) + 0.0071   # off the knots
    t = t[t < traj.t_end]
    a, b = traj.sample(t), path.sample(t)
    np.testing.assert_allclose(b.x, a.x, atol=1e-9)
    np.testing.assert_allclose(b.y, a.y, atol=1e-9)
    np.testing.assert_allclose(b.v, a.v, atol=1e-6)
    np.testing.assert_allclose(b.omega, a.omega, atol=1e-5)
    np.testing.assert_allclose(np.unwrap(b.theta - a.theta), 0.0, atol=1e-6)


def test_timed_path_holds_its_end_points_outside_its_span():
    path = TimedPath([1.0, 2.0, 3.0, 4.0], [0.0, 1.0, 2.0, 3.0], [0.0, 0.0, 0.0, 0.0])
    s = path.sample(np.array([0.0, 5.0]))
    assert s.x.tolist() == [0.0, 3.0]
    assert s.v.tolist() == [0.0, 0.0]
    assert s.theta.tolist() == pytest.approx([0.0, 0.0])


@pytest.mark.parametrize('t, x, y, err', [
    ([0.0], [0.0], [0.0], ConfigError),
    ([0.0, 1.0, 1.0], [0.0, 1.0, 2.0], [0.0, 0.0, 0.0], ConfigError),
    ([0.0, 1.0], [0.0, float('nan')], [0.0, 0.0], ConfigError),
    ([0.0, 1.0], [0.0, 1.0, 2.0], [0.0, 0.0], ShapeError),
])
def test_timed_path_rejects_bad_waypoints(t, x, y, err):
    with pytest.raises(err):
        TimedPath(t, x, y)


def test_unknown_trajectory_lists_the_valid_ones():
    with pytest.raises(ConfigError, match='unknown trajectory .*circle, ellipse, figure_eight'):
        make_trajectory('spiral')
    with pytest.raises(ConfigError, match='circle.radius with value -1.0 must be greater'):
        make_trajectory('circle', {'radius': -1})
    with pytest.raises(ConfigError, match='unknown parameter circle.radios'):
        make_trajectory('circle', {'radios': 1})


def test_geometry_closest_point_and_distance_on_a_circle():
    geo = make_trajectory('circle').geometry
    assert geo.length == pytest.approx(2 * math.pi * 2.0, rel=1e-5)
    pts = np.array([[0.0, -0.5], [2.5, 2.0], [0.0, 2.0]])
    np.testing.assert_allclose(geo.distance(pts), [0.5, 0.5, 2.0], atol=1e-5)
    c = geo.closest(pts[:2])
    np.testing.assert_allclose(c.point, [[0.0, 0.0], [2.0, 2.0]], atol=1e-5)
    # outside a counter-clockwise circle = right of the path: negative cross-track
    np.testing.assert_allclose(c.cross_track, [-0.5, -0.5], atol=1e-5)
    np.testing.assert_allclose(c.t, [0.0, 10.0], atol=1e-3)


def test_windowed_search_keeps_the_branch_at_the_figure_eight_crossing():
    traj = make_trajectory('figure_eight')
    geo = traj.geometry
    # just before the crossing at t = 20 s the robot is exactly on the path
    before = traj.positions([19.9])
    hint = geo.closest(before).index
    at = geo.closest(np.array([[0.0, 0.0]]), hint)
    assert at.t[0] == pytest.approx(20.0, abs=0.05)


def _same_bits(a, b):
    """Equal values, NaN where NaN and the same sign of every number (zeros included; a NaN's
    sign is no bit of a result)."""
    a, b = np.asarray(a), np.asarray(b)
    number = ~np.isnan(b) if b.dtype.kind == 'f' else np.ones(b.shape, dtype=bool)
    return (np.array_equal(a, b, equal_nan=True)
            and np.array_equal(np.signbit(a[number]), np.signbit(b[number])))


@pytest.mark.skipif(not compiled.ENABLED, reason='numba not installed or switched off')
@pytest.mark.parametrize('name', ['circle', 'figure_eight', 'line'])
def test_compiled_path_queries_equal_the_numpy_paths_bit_for_bit(name, monkeypatch):
    """Noisy robots along the path, hints at both ends and out of range (edge-padded windows:
    tied candidates), robots exactly on vertices, far away and non-finite, contiguous and strided
    positions; arc lengths before, at and past the ends, on vertices, -0.0 and non-finite: the
    same values, sign of zero included."""
    geo = make_trajectory(name).geometry
    nseg = len(geo.seg)
    rng = np.random.default_rng(4)
    h = np.concatenate((np.array([0, 1, nseg - 1, nseg - 2, 0, nseg - 1, -3, nseg + 5]),
                        rng.integers(0, nseg, 60))).astype(np.intp)
    xy = geo.points[np.clip(h, 0, nseg)] + rng.normal(0.0, 0.05, (len(h), 2))
    xy[:8] = geo.points[np.clip(h[:8], 0, nseg)]
    xy[8:12] = [[np.nan, 0.0], [np.inf, 1.0], [1e6, -1e6], [-np.inf, np.inf]]
    strided = np.column_stack((xy, np.ones(len(xy))))[:, :2]
    for pts in (xy, strided):
        with np.errstate(invalid='ignore'):
            want = geo.closest(pts, h, compiled=False)
        got = geo.closest(pts, h, compiled=True)
        for f in dataclasses.fields(want):
            assert _same_bits(getattr(got, f.name), getattr(want, f.name)), f.name
    s = np.concatenate((geo.s[::97], geo.s[-3:], [-1.0, -0.0, 0.0, geo.length, 1e9, np.nan,
                                                  np.inf, -np.inf], rng.uniform(0.0, geo.length,
                                                                                50)))
    monkeypatch.setattr(compiled, 'ENABLED', False)
    with np.errstate(invalid='ignore'):
        want_s = geo.at_arclength(s)
    monkeypatch.setattr(compiled, 'ENABLED', True)
    for got_a, want_a in zip(geo.at_arclength(s), want_s):
        assert _same_bits(got_a, want_a)
    # a path heading down-left: a robot on its first vertex projects to u = -0.0 before the clip
    s = np.linspace(0.0, 1.0, 200)
    geo = PathGeometry(s, -np.column_stack((s, 0.5 * s)))
    pts = np.array([geo.points[0], geo.points[5], [-2.0, -1.0]])
    hint = np.array([0, 5, 198], dtype=np.intp)
    want = geo.closest(pts, hint, compiled=False)
    got = geo.closest(pts, hint, compiled=True)
    for f in dataclasses.fields(want):
        assert _same_bits(getattr(got, f.name), getattr(want, f.name)), f.name


def test_geometry_arclength_lookup_is_consistent():
    geo = PathGeometry.from_trajectory(make_trajectory('line'))
    p, heading, t = geo.at_arclength(np.array([0.0, 3.0, 100.0]))
    np.testing.assert_allclose(p[1], [3 * math.cos(math.pi / 6), 3 * math.sin(math.pi / 6)],
                               atol=1e-9)
    np.testing.assert_allclose(t, [0.0, 10.0, 30.0], atol=1e-9)
    np.testing.assert_allclose(heading, math.pi / 6, atol=1e-12)


@pytest.mark.parametrize('name', NAMES)
def test_distance_is_the_smaller_projection_onto_the_nearest_vertex_segments(name):
    """distance() (column-wise, the hot metric path) equals _project on the two segments that
    meet at the nearest vertex, bit for bit, and is never below the brute-force distance to
    every segment (it cannot find a point nearer than the path has)."""
    geo = make_trajectory(name).geometry
    rng = np.random.default_rng(7)
    base = geo.points[rng.integers(0, len(geo.points), 400)]
    pts = base + rng.normal(scale=0.3, size=base.shape)
    _, vert = geo._tree.query(pts)
    last = len(geo.seg) - 1
    cand = np.stack((np.clip(vert - 1, 0, last), np.clip(vert, 0, last)), axis=1)
    _, d2 = geo._project(pts[:, None, :], cand)
    got = geo.distance(pts.reshape(20, 20, 2))
    assert got.shape == (20, 20)
    np.testing.assert_array_equal(got.ravel(), np.sqrt(d2.min(axis=1)))
    every = np.broadcast_to(np.arange(len(geo.seg)), (len(pts), len(geo.seg)))
    _, d2_all = geo._project(pts[:, None, :], every)
    assert np.all(got.ravel() >= np.sqrt(d2_all.min(axis=1)) - 1e-12)
