"""Heading wrapping: an angle reduced into (-pi, pi] against the true 2*pi, not the float one.

Reducing by the float ``2 * math.pi`` (which is 2.4e-16 short of 2*pi) is off by that much
per turn, so a heading a million radians in (159155 turns) came back 3.9e-11 rad wrong.
:func:`wrap_angle` instead subtracts the nearest whole number of turns from the angle's exact
binary value in integer arithmetic, with 2*pi held to 200 bits more than the angle needs, and
rounds once at the end: the result is the float nearest the true remainder.

The cut: the result lies in the float interval (-math.pi, math.pi]. A remainder that rounds
to -math.pi is returned as math.pi, as WPILib's ``angleModulus`` does, so one side of the
cut is used everywhere, for floats and arrays alike.

>>> wrap_angle(math.radians(-190)) == math.radians(170)
True
>>> wrap_angle(-math.pi) == math.pi
True

The float ``2 * math.pi`` is itself 2.4e-16 short of 2*pi, so it wraps to just below 0, and
``3 * math.pi / 2`` to one unit in the last place beyond ``-math.pi / 2``: those are the true
remainders of the floats given.

>>> wrap_angle(2 * math.pi)
-2.4492935982947064e-16
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from kinematics import _validate

__all__ = ["wrap_angle"]

# Fraction bits kept of 2*pi: the largest double is 2^1024, and each wrap uses only as many
# as its own exponent needs plus _GUARD_BITS.
_PI_BITS = 1300
_GUARD_BITS = 200


def _pi_fixed(bits: int) -> int:
    """floor(pi * 2^bits) (to within a unit), from Machin's formula in integers."""
    guard = 32
    one = 1 << (bits + guard)

    def arctan_of_inverse(n: int) -> int:
        # arctan(1/n) = sum (-1)^k / ((2k + 1) n^(2k + 1)); each term 25 or more times smaller.
        total = power = one // n
        k = 1
        while power:
            power //= n * n
            term = power // (2 * k + 1)
            total += -term if k % 2 else term
            k += 1
        return total

    return (16 * arctan_of_inverse(5) - 4 * arctan_of_inverse(239)) >> guard


_TWO_PI_FIXED = 2 * _pi_fixed(_PI_BITS)


def _wrap_float(theta: float) -> float:
    if -math.pi < theta <= math.pi:
        return theta
    numerator, denominator = theta.as_integer_ratio()  # theta = numerator / 2^shift
    shift = denominator.bit_length() - 1
    bits = max(math.frexp(theta)[1], 0) + _GUARD_BITS
    two_pi = _TWO_PI_FIXED >> (_PI_BITS - bits)
    scaled = numerator << (bits - shift)  # theta * 2^bits, exactly (|theta| > pi: shift < 52)
    turns = (2 * scaled + two_pi) // (2 * two_pi)  # the nearest whole number of turns
    # int / int is correctly rounded in Python: the one rounding of the whole reduction.
    wrapped = (scaled - turns * two_pi) / (1 << bits)
    return math.pi if wrapped <= -math.pi else wrapped


def wrap_angle(theta: Any) -> Any:
    """Wrap an angle (rad) into (-pi, pi]; a float in gives a float, an array an array.

    Parameters
    ----------
    theta : float or array_like
        Angle(s) in radians, any size.

    Returns
    -------
    float or numpy.ndarray
        The float nearest ``theta - 2*pi*k`` for the whole k that puts it in (-pi, pi]
        (see the module docstring for the cut). An array is wrapped element by element with
        the same function, so it agrees with the scalar bit for bit; elements already in
        range cost nothing, the others a few microseconds each.

    >>> wrap_angle(np.array([7.0, -math.pi, 0.5]))
    array([0.71681469, 3.14159265, 0.5       ])
    """
    if type(theta) is float and math.isfinite(theta):
        # The common case, called every control tick: skip the general validation.
        return _wrap_float(theta)
    if np.ndim(theta) == 0:
        return _wrap_float(_validate.finite_float(theta, "theta"))
    array = _validate.float_array(theta, "theta")
    flat = array.reshape(-1)  # a view: float_array gave a fresh array
    outside = np.flatnonzero(~((flat > -math.pi) & (flat <= math.pi)))
    for index in outside.tolist():
        flat[index] = _wrap_float(float(flat[index]))
    return array
