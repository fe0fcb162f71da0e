"""The one angle convention (envs/transport/angles.py): (-pi, pi], identity inside it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from envs.transport.angles import angle_between, wrap_angle

PI = math.pi


@pytest.mark.parametrize("angle", [PI, -PI, 3 * PI, -3 * PI, 5 * PI, -5 * PI])
def test_odd_multiples_of_pi_wrap_to_plus_pi_exactly(angle):
    assert wrap_angle(angle) == PI
    assert wrap_angle(np.array([angle]))[0] == PI


def test_values_inside_the_range_come_back_bit_for_bit():
    rng = np.random.default_rng(3)
    inside = np.concatenate([rng.uniform(-PI, PI, 1000), [np.nextafter(-PI, 0.0), 0.0, -0.0, 1e-300, PI]])
    out = wrap_angle(inside)
    assert np.array_equal(out, inside)
    assert np.array_equal(wrap_angle(out), out)  # idempotent


def test_outside_values_move_by_whole_turns_into_the_range():
    rng = np.random.default_rng(4)
    angles = rng.uniform(-50.0, 50.0, 2000)
    out = wrap_angle(angles)
    assert np.all(out > -PI) and np.all(out <= PI)
    turns = (angles - out) / (2 * PI)
    np.testing.assert_allclose(turns, np.round(turns), atol=1e-12)
    # just past the ends
    assert wrap_angle(PI + 1e-9) == pytest.approx(-PI + 1e-9, abs=1e-15)
    assert wrap_angle(-PI - 1e-9) == pytest.approx(PI - 1e-9, abs=1e-15)
    # a tiny negative multiple of 2 pi must not round to -pi
    assert -PI < wrap_angle(-2 * PI - 1e-17) <= PI


def test_scalar_in_scalar_out_and_nan_stays_nan():
    assert isinstance(wrap_angle(0.5), float)
    assert math.isnan(wrap_angle(float("nan")))
    assert wrap_angle(np.zeros((2, 3))).shape == (2, 3)


def test_angle_between():
    assert angle_between(np.array([1.0, 0.0]), np.array([0.0, 2.0])) == pytest.approx(PI / 2)
    assert angle_between(np.array([1.0, 0.0]), np.array([-3.0, 0.0])) == pytest.approx(PI)
    assert angle_between(np.array([1.0, 1.0]), np.array([2.0, 2.0])) == pytest.approx(0.0, abs=1e-7)


def test_scalar_and_array_paths_agree_bit_for_bit_and_inputs_stay_untouched():
    rng = np.random.default_rng(5)
    angles = np.concatenate([rng.uniform(-100.0, 100.0, 20000), [-1e-20, -2 * PI - 1e-17, 3 * PI, -PI, PI]])
    as_array = wrap_angle(angles)
    assert np.array_equal(as_array, [wrap_angle(float(a)) for a in angles])
    assert np.array_equal(as_array, [wrap_angle(np.float64(a)) for a in angles])
    inside = np.array([0.1, -2.0, 3.0])
    out = wrap_angle(inside)
    out[0] = 9.0  # a new array, also on the fast path
    assert inside[0] == 0.1
    assert wrap_angle(np.array([])).shape == (0,)


def test_the_round_up_guard_and_signed_zero():
    # (pi - x) % 2 pi rounds up to 2 pi for x just above pi, which without the guard gives -pi
    just_above = float(np.nextafter(PI, 4.0))
    assert -PI < wrap_angle(just_above) <= PI
    assert wrap_angle(np.array([just_above]))[0] == wrap_angle(just_above)
    # "unchanged, bit for bit" includes the sign of zero, and NaN through the array path
    assert np.signbit(wrap_angle(-0.0)) and np.signbit(wrap_angle(np.array([-0.0, 1.0]))[0])
    assert np.isnan(wrap_angle(np.array([np.nan, 0.1]))[0])
