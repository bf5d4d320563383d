"""The SE(2) exponential and logarithm on plain floats: the maths behind :meth:`Pose.exp`
and :meth:`Pose.log`, for loops that would rather not build a Pose per step.

With a = dtheta, a body displacement (dx, dy, dtheta) held as a constant twist moves the
robot along the chord ``V(a) @ (dx, dy)`` of its arc, in the frame it started in, where

    V(a) = [[sin a / a, -(1 - cos a) / a], [(1 - cos a) / a, sin a / a]]

has a rotation's shape, so it is applied with :func:`~kinematics.rotation.rotate_by`.
The logarithm inverts it with ``V^-1 = [[h, a/2], [-a/2, h]]``, h = (a/2) cot(a/2).

>>> exp_coordinates(0.0, 0.0, 0.0, math.pi, 0.0, math.pi)
(0.0, 2.0, 3.141592653589793)
"""

from __future__ import annotations

import math  # noqa: F401 - the doctests use it
from typing import Any

import numpy as np

from kinematics.angles import wrap_angle
from kinematics.rotation import cos_sin, rotate, rotate_by

__all__ = ["exp_coefficients_array", "exp_coordinates", "log_coordinates"]

# Below this |omega * dt| the exponential and its inverse switch from the closed forms to
# their Taylor series. The closed forms used here (half-angle sines) stay accurate right
# down to it, and the series truncation error at it is ~1e-24, so the two branches agree
# to the last bit and the switch is invisible.
_SERIES_BELOW = 1e-3


def _sin_over_series(a2: Any) -> Any:
    """sin(a)/a from a^2, by its Taylor series (floats or arrays)."""
    return 1.0 - a2 / 6.0 * (1.0 - a2 / 20.0 * (1.0 - a2 / 42.0))


def _versine_over_series(a: Any, a2: Any) -> Any:
    """(1 - cos(a))/a by its Taylor series (floats or arrays)."""
    return a / 2.0 * (1.0 - a2 / 12.0 * (1.0 - a2 / 30.0 * (1.0 - a2 / 56.0)))


def _exp_coefficients(angle: float) -> tuple[float, float]:
    """``(sin(a)/a, (1 - cos(a))/a)``: the SE(2) exponential's translation coefficients."""
    if abs(angle) < _SERIES_BELOW:
        a2 = angle * angle
        return _sin_over_series(a2), _versine_over_series(angle, a2)
    half_sin = cos_sin(angle / 2.0)[1]
    # 1 - cos(a) = 2 sin^2(a/2) avoids the cancellation of the textbook form at small a.
    return cos_sin(angle)[1] / angle, 2.0 * half_sin * half_sin / angle


def exp_coefficients_array(angles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`_exp_coefficients` for an array of angles: the same series below `_SERIES_BELOW`,
    the closed form above it, elementwise."""
    a = np.asarray(angles, dtype=float)
    a2 = a * a
    small = np.abs(a) < _SERIES_BELOW
    safe = np.where(small, 1.0, a)  # keeps 0/0 out of the closed form's unused lanes
    half_sin = cos_sin(safe / 2.0)[1]
    sin_over = np.where(small, _sin_over_series(a2), cos_sin(safe)[1] / safe)
    versine_over = np.where(small, _versine_over_series(a, a2), 2.0 * half_sin * half_sin / safe)
    return sin_over, versine_over


def exp_coordinates(
    x: float, y: float, theta: float, dx: float, dy: float, dtheta: float
) -> tuple[float, float, float]:
    """:meth:`Pose.exp` on plain floats: pose (x, y, theta) moved by the body displacement
    (dx, dy, dtheta); `Pose.exp` itself is this function. The heading is not wrapped."""
    # V(dtheta) @ (dx, dy) is the chord in the start frame; V has a rotation's shape.
    step_x, step_y = rotate_by(*_exp_coefficients(dtheta), dx, dy)
    field_x, field_y = rotate(theta, step_x, step_y)
    return (x + field_x, y + field_y, theta + dtheta)


def _log_coefficient(angle: float) -> float:
    """``(a/2) cot(a/2)``, the diagonal of the inverse of the exponential's V matrix."""
    if abs(angle) < _SERIES_BELOW:
        a2 = angle * angle
        return 1.0 - a2 / 12.0 - a2 * a2 / 720.0 - a2 * a2 * a2 / 30240.0
    half = angle / 2.0
    c, s = cos_sin(half)
    return half * c / s


def log_coordinates(x: float, y: float, theta: float) -> tuple[float, float, float]:
    """The principal logarithm: the body displacement (dx, dy, dtheta) that carries the
    origin to the pose (x, y, theta) along one arc, with dtheta = wrap_angle(theta), the
    shorter turn."""
    angle = wrap_angle(theta)
    dx, dy = rotate_by(_log_coefficient(angle), -angle / 2.0, x, y)
    return dx, dy, angle
