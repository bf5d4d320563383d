"""Pose, twist, displacement and state: the lecture's q, xi and x = [x y theta vx vy omega].

A pose lives in the field frame; a twist is a body-frame (robot-frame) velocity; a
displacement is a body-frame step (dx, dy, dtheta), a twist times a time. Pose and step
meet in the SE(2) exponential: :meth:`Pose.exp` moves a pose along a twist held constant
for ``dt`` (or along a displacement), which is exactly what a robot driving with constant
wheel speeds does; ``start.log(end)`` is its inverse.

>>> import math
>>> start = Pose(0, 0, 0)
>>> quarter = start.exp(Twist(vx=math.pi / 2, vy=0, omega=math.pi / 2), dt=1.0)
>>> quarter
Pose(x=1, y=1, θ=90°)
>>> start.log(quarter)
Twist(vx=1.5708, vy=0, ω=1.5708 rad/s)
"""

from __future__ import annotations

import math  # noqa: F401 - the doctests use it
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from kinematics import _deprecation, _validate
from kinematics._components import Components, VectorComponents
from kinematics.rotation import rotate, unrotate
from kinematics.se2 import exp_coordinates, log_coordinates
from kinematics.transforms import Transform, _degrees_text, poses_close

__all__ = ["Displacement", "Pose", "State", "Twist"]


@dataclass(frozen=True, slots=True, repr=False)
class Twist(VectorComponents):
    """A body-frame velocity xi = (vx, vy, omega).

    Attributes
    ----------
    vx, vy : float
        Velocity along the robot's +x (forward) and +y (left), length unit per second.
    omega : float
        Counter-clockwise turn rate, rad/s.

    Twists of one body add and scale like vectors (``twist * 2`` is twice as fast); the
    step a twist makes in a time is a :class:`Displacement`:

    >>> Twist(1.0, 0.5, 0.25) * 2
    Twist(vx=2, vy=1, ω=0.5 rad/s)
    >>> Twist(1.0, 0.5, 0.25).displacement(dt=2)
    Displacement(dx=2, dy=1, dθ=0.5 rad)
    """

    vx: float = 0.0
    vy: float = 0.0
    omega: float = 0.0

    _FIELDS: ClassVar[tuple[str, ...]] = ("vx", "vy", "omega")
    _VECTOR_NAME: ClassVar[str] = "xi"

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

    def displacement(self, dt: float) -> Displacement:
        """The body displacement of this twist held for ``dt`` seconds: (vx, vy, omega) * dt."""
        dt = _validate.finite_float(dt, "dt")
        return Displacement(self.vx * dt, self.vy * dt, self.omega * dt)

    def __repr__(self) -> str:
        return f"Twist(vx={self.vx:.6g}, vy={self.vy:.6g}, ω={self.omega:.6g} rad/s)"


@dataclass(frozen=True, slots=True, repr=False)
class Displacement(VectorComponents):
    """A body-frame step (dx, dy, dtheta): how far a robot moved over an interval, in the
    robot frame at the interval's start. WPILib's and Road Runner's ``Twist2d``.

    Attributes
    ----------
    dx, dy : float
        Along the robot's +x (forward) and +y (left), length unit.
    dtheta : float
        Counter-clockwise turn, rad.

    :meth:`Pose.exp` takes it as a whole step, along the arc of a constant twist:

    >>> Pose(0, 0, 0).exp(Displacement(math.pi, 0, math.pi))
    Pose(x=0, y=2, θ=180°)
    >>> Displacement(2, 0, 1).twist(dt=0.5)
    Twist(vx=4, vy=0, ω=2 rad/s)
    """

    dx: float = 0.0
    dy: float = 0.0
    dtheta: float = 0.0

    _FIELDS: ClassVar[tuple[str, ...]] = ("dx", "dy", "dtheta")
    _VECTOR_NAME: ClassVar[str] = "displacement"

    def twist(self, dt: float) -> Twist:
        """The constant twist that makes this step in ``dt`` seconds (> 0)."""
        dt = _validate.positive_float(dt, "dt")
        return Twist(self.dx / dt, self.dy / dt, self.dtheta / dt)

    # Until 0.x displacements were Twists holding distances; these names kept them working.
    @property
    def vx(self) -> float:
        """Deprecated: ``dx``."""
        return self._deprecated("vx", "dx")

    @property
    def vy(self) -> float:
        """Deprecated: ``dy``."""
        return self._deprecated("vy", "dy")

    @property
    def omega(self) -> float:
        """Deprecated: ``dtheta``."""
        return self._deprecated("omega", "dtheta")

    def _deprecated(self, old: str, new: str) -> float:
        message = f"Displacement.{old} is deprecated: a displacement is a step, not a velocity; use .{new}"
        _deprecation.warn(message, stacklevel=4)
        return getattr(self, new)

    def __repr__(self) -> str:
        return f"Displacement(dx={self.dx:.6g}, dy={self.dy:.6g}, dθ={self.dtheta:.6g} rad)"


def as_displacement(step: Any, name: str) -> Displacement:
    """``step`` as a Displacement: a Displacement, or (deprecated) a Twist holding one."""
    if isinstance(step, Displacement):
        return step
    if isinstance(step, Twist):
        _deprecation.warn(
            f"{name} given as a Twist is deprecated: a Twist is a velocity; pass a Displacement "
            "(twist.displacement(dt), or Displacement(dx, dy, dtheta))",
            stacklevel=4,
        )
        return Displacement(step.vx, step.vy, step.omega)
    raise ValueError(f"{name} must be a Displacement, got {type(step).__name__}")


@dataclass(frozen=True, slots=True, repr=False)
class Pose(Components):
    """The robot's position and heading in the field frame, q = (x, y, theta).

    Attributes
    ----------
    x, y : float
        Position of the robot frame's origin in field coordinates.
    theta : float
        Heading in radians, counter-clockwise from the field's +x. Kept as given (not
        wrapped) so integrated headings stay continuous; methods that compare headings
        wrap where they must.

    ``==`` is exact, heading included, so ``Pose(0, 0, -pi) != Pose(0, 0, pi)``; compare
    with :meth:`isclose` to allow rounding and whole turns. ``a @ b`` composes: ``b`` read in
    ``a``'s frame, as :meth:`transform_by`.

    >>> Pose(24, 36, math.radians(90)).robot_from_field() @ [-48, 24]
    array([-12.,  72.])
    >>> Pose(1, 0, math.pi / 2) @ Pose(2, 0, 0)   # 2 ahead of a robot facing +y
    Pose(x=1, y=2, θ=90°)
    """

    x: float = 0.0
    y: float = 0.0
    theta: float = 0.0

    _FIELDS: ClassVar[tuple[str, ...]] = ("x", "y", "theta")
    _VECTOR_NAME: ClassVar[str] = "q"

    @classmethod
    def from_transform(cls, transform: Transform) -> Pose:
        """The pose a ``field_from_robot`` transform describes."""
        if not isinstance(transform, Transform):
            raise ValueError(f"transform must be a Transform, got {type(transform).__name__}")
        return cls(transform.x, transform.y, transform.theta)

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

    def __matmul__(self, other: Any) -> Pose:
        # field_from_a @ a_from_b: a Pose or a Transform on the right, given in this frame.
        if isinstance(other, Pose):
            return self.transform_by(other.field_from_robot())
        if isinstance(other, Transform):
            return self.transform_by(other)
        return NotImplemented

    def exp(self, twist: Twist | Displacement, dt: float | None = None) -> Pose:
        """Move along a body twist held constant for ``dt`` (default 1), or by a displacement.

        With a = omega * dt, the body-frame displacement is
        ``[[sin a / a, -(1 - cos a) / a], [(1 - cos a) / a, sin a / a]] @ (vx, vy) * dt``
        and the heading grows by a. This is exact for constant wheel speeds, and
        smooth as omega -> 0, where it becomes the straight line ``(vx, vy) * dt``.
        A :class:`Displacement` is already a whole step: give it no ``dt``.

        The heading is not wrapped, so a spinning robot's theta keeps counting turns.

        >>> Pose(0, 0, 0).exp(Twist(1, 0, 0), dt=2)
        Pose(x=2, y=0, θ=0°)
        >>> Pose(0, 0, 0).exp(Twist(math.pi, 0, math.pi), dt=1)
        Pose(x=0, y=2, θ=180°)
        """
        if isinstance(twist, Displacement):
            if dt is not None:
                raise ValueError("exp(displacement) takes no dt: a displacement is the whole step")
            step = twist._values()
        elif isinstance(twist, Twist):
            k = 1.0 if dt is None else _validate.finite_float(dt, "dt")
            step = (twist.vx * k, twist.vy * k, twist.omega * k)
        else:
            raise ValueError(f"twist must be a Twist, got {type(twist).__name__} (or a Displacement, without dt)")
        return Pose(*exp_coordinates(self.x, self.y, self.theta, *step))

    def log(self, end: Pose | None = None, dt: float = 1.0) -> Twist:
        """``start.log(end)``: the body twist that, held for ``dt``, carries this pose to ``end``.

        The inverse of :meth:`exp`: ``start.exp(start.log(end, dt), dt)`` is ``end`` (heading
        modulo 2*pi). It is the principal logarithm: the turn is wrapped into (-pi, pi], so
        the twist takes the shorter way round. Without ``end``, the twist from the origin
        ``Pose(0, 0, 0)`` to this pose. With ``dt=1`` its numbers are those of WPILib's
        ``start.log(end)`` (a ``Twist2d`` of dx, dy, dtheta); ``.displacement(1)`` makes it
        a :class:`Displacement`.

        >>> Pose(1, 1, 0).log(Pose(1, 3, math.pi))
        Twist(vx=3.14159, vy=0, ω=3.14159 rad/s)
        >>> Pose(0, 2, math.pi).log()
        Twist(vx=3.14159, vy=0, ω=3.14159 rad/s)
        """
        if end is None:
            target = self
        elif isinstance(end, Pose):
            target = end.relative_to(self)
        else:
            _deprecation.warn("Pose.log(dt) is deprecated: pass dt=...; a positional argument is the end pose")
            target, dt = self, end
        dt = _validate.positive_float(dt, "dt")
        dx, dy, dtheta = log_coordinates(target.x, target.y, target.theta)
        return Twist(dx / dt, dy / dt, dtheta / dt)

    def isclose(self, other: Pose, *, abs_tol: float = 1e-9, angle_tol: float = 1e-9) -> bool:
        """Whether ``other`` is within ``abs_tol`` (distance, length unit) and ``angle_tol``
        (rad, heading compared modulo 2*pi) of this pose: ``==`` allowing rounding.

        >>> Pose(0, 0, -math.pi).isclose(Pose(0, 0, math.pi)), Pose(0, 0, -math.pi) == Pose(0, 0, math.pi)
        (True, False)
        """
        if not isinstance(other, Pose):
            raise ValueError(f"other must be a Pose, got {type(other).__name__}")
        return poses_close(self, other, abs_tol, angle_tol)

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
