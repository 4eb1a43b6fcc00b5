from __future__ import annotations

import numpy as np
import pytest

from pkblc_ros.core.disturbances import CHUNK, Disturbances, make_scenario, ScenarioParams
from pkblc_ros.errors import ConfigError

POSE = np.zeros((1, 3))
CMD = np.ones((1, 2))


def _noise(d: Disturbances, steps: int) -> np.ndarray:
    n = d.n
    return np.stack([d.measure(k, np.zeros((n, 3))) for k in range(steps)], axis=1)


def _slip(d: Disturbances, steps: int) -> np.ndarray:
    n = d.n
    return np.stack([1.0 - d.actuate(k, np.ones((n, 2))) for k in range(steps)], axis=1)


def test_streams_are_keyed_by_seed_trajectory_and_trial():
    sc = make_scenario('noise_slip')
    a = _noise(Disturbances(sc, trajectory='circle', trials=[3], base_seed=7), 10)
    b = _noise(Disturbances(sc, trajectory='circle', trials=[3], base_seed=7), 10)
    assert np.array_equal(a, b)
    for other in (dict(trajectory='line', trials=[3], base_seed=7),
                  dict(trajectory='circle', trials=[4], base_seed=7),
                  dict(trajectory='circle', trials=[3], base_seed=8)):
        c = _noise(Disturbances(sc, **other), 10)
        assert not np.allclose(a, c)


def test_a_batch_draws_what_each_trial_draws_alone():
    sc = make_scenario('noise_slip')
    steps = CHUNK + 37     # crosses a chunk boundary
    batch = Disturbances(sc, trajectory='figure_eight', trials=range(5), base_seed=1)
    nb, sb = _noise(batch, steps), None
    batch2 = Disturbances(sc, trajectory='figure_eight', trials=range(5), base_seed=1)
    sb = _slip(batch2, steps)
    for j in range(5):
        one = Disturbances(sc, trajectory='figure_eight', trials=[j], base_seed=1)
        assert np.array_equal(_noise(one, steps)[0], nb[j])
        one = Disturbances(sc, trajectory='figure_eight', trials=[j], base_seed=1)
        assert np.array_equal(_slip(one, steps)[0], sb[j])


def test_noise_and_noise_slip_share_the_noise_draws():
    a = _noise(Disturbances(make_scenario('noise'), trajectory='sine', trials=[2]), 50)
    b = _noise(Disturbances(make_scenario('noise_slip'), trajectory='sine', trials=[2]), 50)
    assert np.array_equal(a, b)


def test_ideal_changes_nothing():
    d = Disturbances(make_scenario('ideal'), trajectory='sine', trials=[0])
    pose = np.array([[1.0, 2.0, 3.0]])
    assert d.measure(0, pose) is pose
    assert np.array_equal(d.actuate(0, CMD), CMD)


def test_noise_statistics_match_the_protocol():
    d = Disturbances(make_scenario('noise'), trajectory='circle', trials=range(200))
    noise = _noise(d, 100).reshape(-1, 3)
    np.testing.assert_allclose(noise.mean(axis=0), 0.0, atol=0.002)
    np.testing.assert_allclose(noise.std(axis=0), [0.02, 0.02, 0.02], rtol=0.02)


def test_slip_is_persistent_jittering_and_clipped():
    sc = make_scenario('noise_slip')
    d = Disturbances(sc, trajectory='circle', trials=range(300))
    s = _slip(d, 200)
    assert s.min() >= 0.0 and s.max() <= sc.slip_max
    per_trial = s.mean(axis=1)        # (300, 2): close to S ~ U(0.05, 0.25)
    assert 0.04 < per_trial.min() and per_trial.max() < 0.26
    np.testing.assert_allclose(per_trial.mean(), 0.15, atol=0.01)
    np.testing.assert_allclose((s - s.mean(axis=1, keepdims=True)).std(), 0.05, rtol=0.05)


def test_streams_read_forward_only():
    d = Disturbances(make_scenario('noise'), trajectory='circle', trials=[0])
    d.measure(CHUNK * 2, POSE)
    with pytest.raises(ValueError, match='forward only'):
        d.measure(0, POSE)


def test_chunk_size_is_not_part_of_the_streams(monkeypatch):
    import pkblc_ros.core.disturbances as dist
    sc = make_scenario('noise_slip')
    ref_noise = _noise(Disturbances(sc, trajectory='ellipse', trials=[1, 4]), 300)
    ref_slip = _slip(Disturbances(sc, trajectory='ellipse', trials=[1, 4]), 300)
    monkeypatch.setattr(dist, 'CHUNK', 37)
    assert np.array_equal(_noise(Disturbances(sc, trajectory='ellipse', trials=[1, 4]), 300),
                          ref_noise)
    assert np.array_equal(_slip(Disturbances(sc, trajectory='ellipse', trials=[1, 4]), 300),
                          ref_slip)


def test_skipping_ahead_keeps_the_stream_fixed():
    sc = make_scenario('noise')
    a = Disturbances(sc, trajectory='circle', trials=[0])
    full = _noise(a, 2 * CHUNK + 3)
    b = Disturbances(sc, trajectory='circle', trials=[0])
    assert np.array_equal(b.measure(2 * CHUNK + 2, np.zeros((1, 3))), full[:, -1])


@pytest.mark.parametrize('overrides, match', [
    ({'sigma_xy': -0.1}, 'scenario.sigma_xy with value -0.1 must be greater than or equal to 0.0'),
    ({'slip_low': 0.3, 'slip_high': 0.2}, 'slip_low .* must be less than or equal'),
    ({'slip_max': 1.5}, 'scenario.slip_max with value 1.5 must be less than 1.0'),
    ({'sigma': 0.1}, 'unknown parameter scenario.sigma'),
])
def test_bad_scenarios_are_one_clear_error(overrides, match):
    with pytest.raises(ConfigError, match=match):
        make_scenario('noise', overrides)


def test_unknown_scenario_lists_the_valid_ones():
    with pytest.raises(ConfigError, match='ideal, noise, noise_slip'):
        make_scenario('storm')
    with pytest.raises(ConfigError, match='seed and trial must be >= 0'):
        Disturbances(ScenarioParams(noise=True), trajectory='circle', trials=[-1])
