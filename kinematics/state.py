"""Pose, twist and state: the lecture's q, xi and x = [x y theta vx vy omega].

A pose lives in the field frame; a twist is a body-frame (robot-frame) velocity. The two
meet in the SE(2) exponential: :meth:`Pose.exp` moves a pose along a twist held constant
for ``dt``, which is exactly what a robot driving with constant wheel speeds does.

>>> import math
>>> start = Pose(0, 0, 0)
>>> quarter = start.exp(Twist(vx=math.pi / 2, vy=0, omega=math.pi / 2), dt=1.0)
>>> quarter
Pose(x=1, y=1, θ=90°)
"""

from __future__ import annotations

import math  # noqa: F401 - the doctests use it
from dataclasses import dataclass
from typing import Any

import numpy as np

from kinematics import _validate
from kinematics.angles import wrap_angle
from kinematics.rotation import cos_sin, rotate, rotate_by, unrotate
from kinematics.transforms import Transform, _degrees_text

__all__ = ["Pose", "State", "Twist"]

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
    (dx, dy, dtheta), for a loop that would rather not build a Pose per step;
    `Pose.exp` itself is this function.

    >>> exp_coordinates(0.0, 0.0, 0.0, math.pi, 0.0, math.pi)
    (0.0, 2.0, 3.141592653589793)
    """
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


@dataclass(frozen=True, slots=True)
class Twist:
    """A body-frame velocity xi = (vx, vy, omega).

    Attributes
    ----------
    vx, vy : float
        Velocity along the robot's +x (forward) and +y (left), length unit per second.
    omega : float
        Counter-clockwise turn rate, rad/s.

    Multiplying by a time gives the body displacement over it, itself a ``Twist``:

    >>> Twist(1.0, 0.5, 0.25) * 2
    Twist(vx=2, vy=1, ω=0.5 rad/s)
    """

    vx: float = 0.0
    vy: float = 0.0
    omega: float = 0.0

    # numpy scalars on the left (np.float64(2) * x) defer to __rmul__ and keep the type.
    __array_priority__ = 1.0

    def __post_init__(self) -> None:
        for name in ("vx", "vy", "omega"):
            object.__setattr__(self, name, _validate.finite_float(getattr(self, name), name))

    @classmethod
    def from_vector(cls, xi: Any) -> Twist:
        """From the lecture's xi = [vx, vy, omega], shape (3,)."""
        v = _validate.vector(xi, 3, "xi")
        return cls(v[0], v[1], v[2])

    def as_vector(self) -> np.ndarray:
        """xi = [vx, vy, omega], shape (3,)."""
        return np.array([self.vx, self.vy, self.omega])

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        # np.asarray(x) gives the lecture's vector, not an object array.
        vector = self.as_vector()
        return vector if dtype is None else vector.astype(dtype)

    @classmethod
    def from_field_velocity(cls, velocity_field: Any, omega: float, theta: float) -> Twist:
        """The body twist of a robot at heading ``theta`` moving at ``velocity_field``.

        Parameters
        ----------
        velocity_field : array_like, shape (2,)
            Velocity of the robot's origin in field coordinates (length unit per second).
        omega : float
            Turn rate, rad/s (the same in both frames in the plane).
        theta : float
            Heading, rad.

        >>> Twist.from_field_velocity([0, 2], omega=0.5, theta=math.pi / 2)
        Twist(vx=2, vy=0, ω=0.5 rad/s)
        """
        v = _validate.vector(velocity_field, 2, "velocity_field")
        return cls(*unrotate(_validate.finite_float(theta, "theta"), float(v[0]), float(v[1])), omega)

    def field_velocity(self, theta: float) -> np.ndarray:
        """(vx, vy) rotated into the field frame for a robot at heading ``theta``; shape (2,).

        >>> Twist(2, 0, 0).field_velocity(math.pi / 2)
        array([0., 2.])
        """
        return np.array(rotate(_validate.finite_float(theta, "theta"), self.vx, self.vy))

    def __mul__(self, factor: Any) -> Twist:
        k = _validate.finite_float(factor, "factor")
        return Twist(self.vx * k, self.vy * k, self.omega * k)

    __rmul__ = __mul__

    def __truediv__(self, divisor: Any) -> Twist:
        k = _validate.finite_float(divisor, "divisor")
        if k == 0.0:
            raise ValueError("divisor must not be 0")
        return Twist(self.vx / k, self.vy / k, self.omega / k)

    def __add__(self, other: Any) -> Twist:
        # Twists of one body, both in its frame, add; anything else is not a twist sum.
        if not isinstance(other, Twist):
            return NotImplemented
        return Twist(self.vx + other.vx, self.vy + other.vy, self.omega + other.omega)

    def __sub__(self, other: Any) -> Twist:
        if not isinstance(other, Twist):
            return NotImplemented
        return Twist(self.vx - other.vx, self.vy - other.vy, self.omega - other.omega)

    def __neg__(self) -> Twist:
        return Twist(-self.vx, -self.vy, -self.omega)

    def __repr__(self) -> str:
        return f"Twist(vx={self.vx:.6g}, vy={self.vy:.6g}, ω={self.omega:.6g} rad/s)"


@dataclass(frozen=True, slots=True)
class Pose:
    """The robot's position and heading in the field frame, q = (x, y, theta).

    Attributes
    ----------
    x, y : float
        Position of the robot frame's origin in field coordinates.
    theta : float
        Heading in radians, counter-clockwise from the field's +x. Kept as given (not
        wrapped) so integrated headings stay continuous; methods that compare headings
        wrap where they must.

    >>> Pose(24, 36, math.radians(90)).robot_from_field() @ [-48, 24]
    array([-12.,  72.])
    """

    x: float = 0.0
    y: float = 0.0
    theta: float = 0.0

    def __post_init__(self) -> None:
        for name in ("x", "y", "theta"):
            object.__setattr__(self, name, _validate.finite_float(getattr(self, name), name))

    @classmethod
    def from_vector(cls, q: Any) -> Pose:
        """From the lecture's q = [x, y, theta], shape (3,)."""
        v = _validate.vector(q, 3, "q")
        return cls(v[0], v[1], v[2])

    @classmethod
    def from_transform(cls, transform: Transform) -> Pose:
        """The pose a ``field_from_robot`` transform describes."""
        if not isinstance(transform, Transform):
            raise ValueError(f"transform must be a Transform, got {type(transform).__name__}")
        return cls(transform.x, transform.y, transform.theta)

    def as_vector(self) -> np.ndarray:
        """q = [x, y, theta], shape (3,)."""
        return np.array([self.x, self.y, self.theta])

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        # np.asarray(x) gives the lecture's vector, not an object array.
        vector = self.as_vector()
        return vector if dtype is None else vector.astype(dtype)

    @property
    def translation(self) -> np.ndarray:
        """(x, y), shape (2,)."""
        return np.array([self.x, self.y])

    def field_from_robot(self) -> Transform:
        """The lecture's T_{r->f}: maps robot-frame points to field-frame points."""
        return Transform(self.x, self.y, self.theta)

    def robot_from_field(self) -> Transform:
        """The lecture's T_{f->r}, the inverse of :meth:`field_from_robot`."""
        return self.field_from_robot().inverse()

    def relative_to(self, other: Pose) -> Pose:
        """This pose seen from ``other``'s frame.

        That is ``other.robot_from_field() @ self.field_from_robot()`` read back as a pose.

        The heading comes out wrapped into (-pi, pi].

        >>> Pose(2, 1, math.radians(90)).relative_to(Pose(1, 1, math.radians(90)))
        Pose(x=0, y=-1, θ=0°)
        """
        if not isinstance(other, Pose):
            raise ValueError(f"other must be a Pose, got {type(other).__name__}")
        return Pose.from_transform(other.robot_from_field() @ self.field_from_robot())

    def transform_by(self, robot_from_new: Transform) -> Pose:
        """The pose of a frame given relative to this one: ``field_from_robot @ robot_from_new``.

        The heading comes out wrapped into (-pi, pi].
        """
        return Pose.from_transform(self.field_from_robot() @ robot_from_new)

    def exp(self, twist: Twist, dt: float = 1.0) -> Pose:
        """Move along a body twist held constant for ``dt``: the SE(2) exponential.

        With a = omega * dt, the body-frame displacement is
        ``[[sin a / a, -(1 - cos a) / a], [(1 - cos a) / a, sin a / a]] @ (vx, vy) * dt``
        and the heading grows by a. This is exact for constant wheel speeds, and
        smooth as omega -> 0, where it becomes the straight line ``(vx, vy) * dt``.

        The heading is not wrapped, so a spinning robot's theta keeps counting turns.

        >>> Pose(0, 0, 0).exp(Twist(1, 0, 0), dt=2)
        Pose(x=2, y=0, θ=0°)
        >>> Pose(0, 0, 0).exp(Twist(math.pi, 0, math.pi), dt=1)
        Pose(x=0, y=2, θ=180°)
        """
        if not isinstance(twist, Twist):
            raise ValueError(f"twist must be a Twist, got {type(twist).__name__}")
        dt = _validate.finite_float(dt, "dt")
        return Pose(*exp_coordinates(self.x, self.y, self.theta, twist.vx * dt, twist.vy * dt, twist.omega * dt))

    def log(self, dt: float = 1.0) -> Twist:
        """The body twist that, held for ``dt`` from the origin, ends on this pose.

        The inverse of :meth:`exp` from ``Pose(0, 0, 0)``. It is the principal logarithm:
        the heading is first wrapped into (-pi, pi], so the twist takes the shorter turn.
        For the twist between two poses use ``end.relative_to(start).log(dt)``.

        >>> Pose(0, 2, math.pi).log()
        Twist(vx=3.14159, vy=0, ω=3.14159 rad/s)
        """
        dt = _validate.positive_float(dt, "dt")
        angle = wrap_angle(self.theta)
        h = _log_coefficient(angle)
        # V^-1 = [[h, a/2], [-a/2, h]], a rotation's shape.
        dx, dy = rotate_by(h, -angle / 2.0, self.x, self.y)
        return Twist(dx / dt, dy / dt, angle / dt)

    def __repr__(self) -> str:
        return f"Pose(x={self.x:.6g}, y={self.y:.6g}, θ={_degrees_text(self.theta)})"


@dataclass(frozen=True, slots=True)
class State:
    """The lecture's state x = [q; xi]: a field-frame pose and a body-frame twist.

    >>> State(Pose(1, 2, 0), Twist(0.5, 0, 0)).as_vector()
    array([1. , 2. , 0. , 0.5, 0. , 0. ])
    """

    pose: Pose = Pose()
    twist: Twist = Twist()

    def __post_init__(self) -> None:
        if not isinstance(self.pose, Pose):
            raise ValueError(f"pose must be a Pose, got {type(self.pose).__name__}")
        if not isinstance(self.twist, Twist):
            raise ValueError(f"twist must be a Twist, got {type(self.twist).__name__}")

    @classmethod
    def from_vector(cls, x: Any) -> State:
        """From x = [x, y, theta, vx, vy, omega], shape (6,)."""
        v = _validate.vector(x, 6, "x")
        return cls(Pose.from_vector(v[:3]), Twist.from_vector(v[3:]))

    def as_vector(self) -> np.ndarray:
        """x = [x, y, theta, vx, vy, omega], shape (6,)."""
        return np.concatenate([self.pose.as_vector(), self.twist.as_vector()])

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        # np.asarray(x) gives the lecture's vector, not an object array.
        vector = self.as_vector()
        return vector if dtype is None else vector.astype(dtype)

    def __repr__(self) -> str:
        return f"State({self.pose!r}, {self.twist!r})"
