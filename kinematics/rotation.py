"""The plane rotation R(theta), written once: every module of ``kinematics`` rotates through here.

- :func:`cos_sin` gives (cos theta, sin theta), exact at whole quarter turns, for one angle
  or an array of them (the same bits either way);
- :func:`rotate` applies R(theta), :func:`unrotate` applies its inverse R(theta)^T;
- :func:`rotate_by` is the formula itself, for callers that already hold the cosine and
  sine (or another (a, b) pair of the form ``[[a, -b], [b, a]]``, like the SE(2)
  exponential's V matrix).

All three take plain floats (for the loops that run every tick) or arrays that broadcast,
so a batch of vectors, a batch of angles, or both, rotate in one call.

>>> rotate(math.pi / 2, 1.0, 0.0)
(0.0, 1.0)
>>> unrotate(np.array([0.0, math.pi / 2]), 1.0, 0.0)
(array([1., 0.]), array([ 0., -1.]))
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["cos_sin", "rotate", "rotate_by", "unrotate"]

_QUARTER_TURN = math.pi / 2.0
# Quarter turns snapped either way: the first 16 whole turns. Beyond that the float nearest
# k * pi/2 sits far enough from the true multiple that snapping would cost more accuracy
# than it saves.
_SNAPPED_QUARTERS = 64
_QUARTER_COS = np.array([1.0, 0.0, -1.0, 0.0])
_QUARTER_SIN = np.array([0.0, 1.0, 0.0, -1.0])
_QUARTER_COS.setflags(write=False)
_QUARTER_SIN.setflags(write=False)


def cos_sin(theta: Any) -> tuple[Any, Any]:
    """``(cos(theta), sin(theta))``, exact at whole quarter turns.

    ``math.cos(math.pi / 2)`` is 6.1e-17, not 0, so a robot turned 90 degrees would map
    integer points to 71.99999999999999. Snapping the float multiples of pi/2 keeps the
    lecture's examples exact and quarter-turn rotations exactly orthogonal; every other
    angle goes straight to the libm functions.

    Parameters
    ----------
    theta : float or array_like
        Angle(s) in radians. A Python float gives two floats; an array gives two arrays of
        its shape, equal element for element to the scalar results.

    >>> cos_sin(math.pi / 2)
    (0.0, 1.0)
    >>> cos_sin(-math.pi)
    (-1.0, 0.0)
    """
    if isinstance(theta, float):
        k = round(theta / _QUARTER_TURN)
        if abs(k) <= _SNAPPED_QUARTERS and k * _QUARTER_TURN == theta:
            return float(_QUARTER_COS[k % 4]), float(_QUARTER_SIN[k % 4])
        return math.cos(theta), math.sin(theta)
    angles = np.asarray(theta, dtype=float)
    k = np.round(angles / _QUARTER_TURN)  # half to even, as round() does
    snap = (np.abs(k) <= _SNAPPED_QUARTERS) & (k * _QUARTER_TURN == angles)
    quarter = np.where(snap, k, 0.0).astype(np.int64) % 4
    c = np.where(snap, _QUARTER_COS[quarter], np.cos(angles))
    s = np.where(snap, _QUARTER_SIN[quarter], np.sin(angles))
    if c.ndim == 0:
        return float(c), float(s)
    return c, s


def rotate_by(c: Any, s: Any, x: Any, y: Any) -> tuple[Any, Any]:
    """``[[c, -s], [s, c]] @ (x, y)``: the one place the rotation formula is written."""
    return c * x - s * y, s * x + c * y


def rotate(theta: Any, x: Any, y: Any) -> tuple[Any, Any]:
    """``R(theta) @ (x, y)``: a robot-frame vector into the field frame of a robot at ``theta``.

    ``x`` and ``y`` (and ``theta``) are floats or arrays that broadcast together.

    >>> rotate(math.pi, 2.0, 1.0)
    (-2.0, -1.0)
    """
    c, s = cos_sin(theta)
    return rotate_by(c, s, x, y)


def unrotate(theta: Any, x: Any, y: Any) -> tuple[Any, Any]:
    """``R(theta)^T @ (x, y)``: a field-frame vector into the robot frame; undoes :func:`rotate`.

    >>> unrotate(math.pi / 2, 0.0, 2.0)
    (2.0, 0.0)
    """
    c, s = cos_sin(theta)
    return rotate_by(c, -s, x, y)
