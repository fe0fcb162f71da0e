"""The fuzzy gain map of Eq. 36 against its closed forms."""

import numpy as np
import pytest

from controllers.fuzzy import LINEAR_CENTRES, FuzzyGainParams, fuzzy_gain, memberships

UNEVEN = (0.0, 0.05, 0.2, 0.5, 1.0)


def test_degenerate_map_is_the_saturated_linear_gain():
    params = FuzzyGainParams(input_scale=20.0, output_scale=0.01, output_centres=LINEAR_CENTRES)
    abs_s = np.linspace(0.0, 0.1, 1001)
    expected = 0.01 * np.clip(20.0 * abs_s, 0.0, 1.0)
    np.testing.assert_allclose(fuzzy_gain(abs_s, params), expected, rtol=0, atol=1e-15)


def test_uneven_centres_give_the_piecewise_linear_interpolation():
    # With evenly spaced triangles the memberships of neighbouring sets sum to one, so the
    # weighted average is linear interpolation between the output centres.
    params = FuzzyGainParams(input_scale=1.0 / 0.3, output_scale=0.05, output_centres=UNEVEN)
    abs_s = np.linspace(0.0, 0.5, 777)
    expected = 0.05 * np.interp(np.clip(abs_s / 0.3, 0, 1), np.linspace(0, 1, 5), UNEVEN)
    np.testing.assert_allclose(fuzzy_gain(abs_s, params), expected, rtol=0, atol=1e-15)
    # One hand value: |s| = 0.0375 -> s_hat = 0.125, halfway between VS and S -> 0.025 * h_O.
    assert fuzzy_gain(np.array([0.0375]), params)[0] == pytest.approx(0.05 * 0.025, abs=1e-15)


def test_map_is_monotone_and_within_its_output_range():
    params = FuzzyGainParams(input_scale=10.0, output_scale=0.2, output_centres=(0.1, 0.1, 0.3, 0.9, 0.95))
    abs_s = np.linspace(0.0, 0.3, 3001)
    eps = fuzzy_gain(abs_s, params)
    assert np.all(np.diff(eps) >= 0.0)
    assert eps.min() == pytest.approx(0.2 * 0.1, abs=1e-15)
    assert eps.max() == pytest.approx(0.2 * 0.95, abs=1e-15)
    assert np.all(eps[abs_s >= 0.1] == eps[-1])  # saturated input gives the VB gain


def test_memberships_are_triangles_that_partition_unity():
    scaled = np.linspace(0.0, 1.0, 401)
    mu = memberships(scaled)
    np.testing.assert_allclose(mu.sum(axis=1), 1.0, atol=1e-15)
    assert np.all((mu > 0).sum(axis=1) <= 2)
    np.testing.assert_allclose(memberships(np.array([0.6]))[0], [0.0, 0.0, 0.6, 0.4, 0.0], atol=1e-15)


def test_vectorised_over_robots_keeps_shape():
    params = FuzzyGainParams(input_scale=20.0, output_scale=0.01, output_centres=UNEVEN)
    abs_s = np.array([[0.0, 0.01, 0.03], [0.04, 0.05, 1.0]])
    eps = fuzzy_gain(abs_s, params)
    assert eps.shape == (2, 3)
    np.testing.assert_allclose(eps.ravel(), fuzzy_gain(abs_s.ravel(), params), atol=0)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"input_scale": 0.0, "output_scale": 1.0},
        {"input_scale": 1.0, "output_scale": -1.0},
        {"input_scale": 1.0, "output_scale": 1.0, "output_centres": (0.0, 0.5, 1.0)},
        {"input_scale": 1.0, "output_scale": 1.0, "output_centres": (0.0, 0.5, 0.4, 0.8, 1.0)},
        {"input_scale": 1.0, "output_scale": 1.0, "output_centres": (0.0, 0.2, 0.4, 0.8, 1.5)},
    ],
)
def test_bad_parameters_raise(kwargs):
    with pytest.raises(ValueError, match="FuzzyGainParams"):
        FuzzyGainParams(**kwargs)


def test_negative_or_nan_input_raises():
    params = FuzzyGainParams(input_scale=1.0, output_scale=1.0)
    for bad in (np.array([0.1, -0.01]), np.array([np.nan])):
        with pytest.raises(ValueError, match=r"\|s\| >= 0"):
            fuzzy_gain(bad, params)
