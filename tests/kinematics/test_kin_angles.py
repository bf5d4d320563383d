"""wrap_angle against an exact reference: pi from the BBP series in integers, remainders in Fractions.

The reference is built here independently of kinematics.angles (which uses Machin's formula),
so a wrong constant on either side would show.
"""

import math
from fractions import Fraction

import numpy as np
import pytest

from kinematics import wrap_angle


def _pi_bbp(bits):
    # Bailey-Borwein-Plouffe: pi = sum 16^-k (4/(8k+1) - 2/(8k+4) - 1/(8k+5) - 1/(8k+6)).
    one = 1 << (bits + 16)
    total = sum(
        (4 * one // (8 * k + 1) - 2 * one // (8 * k + 4) - one // (8 * k + 5) - one // (8 * k + 6)) >> (4 * k)
        for k in range(bits // 4 + 4)
    )
    return Fraction(total, one)


TWO_PI = 2 * _pi_bbp(1400)


def exact_remainder(theta):
    value = Fraction(theta)
    return value - TWO_PI * round(value / TWO_PI)


def error_against_exact(wrapped, theta):
    """|wrapped - true remainder| as an angle (mod 2 pi), as a float."""
    difference = Fraction(wrapped) - exact_remainder(theta)
    difference -= TWO_PI * round(difference / TWO_PI)
    return abs(float(difference))


def half_ulp(value):
    return math.ulp(value) / 2


def test_a_million_radians_is_wrapped_to_the_nearest_float():
    # Reducing by the float 2*pi is off by 2.4e-16 a turn: 3.9e-11 rad after 159155 turns.
    naive = math.remainder(1e6, 2 * math.pi)
    assert error_against_exact(naive, 1e6) == pytest.approx(3.898e-11, rel=1e-3)
    wrapped = wrap_angle(1e6)
    assert error_against_exact(wrapped, 1e6) <= half_ulp(wrapped)
    assert wrapped == float(exact_remainder(1e6))  # the correctly rounded remainder


@pytest.mark.parametrize("magnitude", [1.0, 1e3, 1e6, 1e12, 1e50, 1e300])
def test_wrap_is_correctly_rounded_at_every_size(magnitude):
    rng = np.random.default_rng(int(math.log10(magnitude)) + 7)
    for theta in (rng.uniform(-1, 1, 40) * magnitude * 4).tolist():
        wrapped = wrap_angle(theta)
        assert -math.pi < wrapped <= math.pi
        assert wrapped == float(exact_remainder(theta)) or wrapped == math.pi


def test_the_cut_is_on_one_side_for_floats_and_arrays():
    above_pi = math.nextafter(math.pi, math.inf)  # just past pi: its true remainder rounds to -math.pi
    below_minus_pi = math.nextafter(-math.pi, -math.inf)
    cases = [math.pi, -math.pi, above_pi, below_minus_pi, 3 * math.pi, -3 * math.pi, 1001 * math.pi]
    for theta in cases:
        assert -math.pi < wrap_angle(theta) <= math.pi
    assert wrap_angle(-math.pi) == math.pi
    assert wrap_angle(above_pi) == math.pi  # -math.pi is not returned: the cut's other side
    np.testing.assert_array_equal(wrap_angle(np.array(cases)), [wrap_angle(theta) for theta in cases])


def test_scalar_and_array_agree_bit_for_bit():
    rng = np.random.default_rng(5)
    theta = np.concatenate([rng.normal(0, 5, 200), rng.normal(0, 1e7, 200), np.arange(-40, 40) * math.pi / 2])
    array = wrap_angle(theta)
    scalars = np.array([wrap_angle(value) for value in theta.tolist()])
    assert array.tobytes() == scalars.tobytes()
    assert wrap_angle(theta.reshape(2, -1)).tobytes() == scalars.tobytes()  # any shape


def test_in_range_angles_come_back_untouched():
    for theta in (0.0, -0.0, 1e-300, 3.0, -3.0, math.pi):
        assert wrap_angle(theta) == theta and math.copysign(1, wrap_angle(theta)) == math.copysign(1, theta)
    # numpy and int scalars give Python floats
    assert type(wrap_angle(np.float32(4.0))) is float and type(wrap_angle(7)) is float
