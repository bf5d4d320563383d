"""Mecanum drive kinematics: the lecture's H_fk and H_ik, wheel geometry and traction.

Wheel order is always lf, lb, rb, rf (left-front, left-back, right-back, right-front).
Wheel speeds are wheel angular velocities in rad/s; the wheel radius turns them into
surface speed. Half track l is measured along the robot's y axis, half wheelbase b along
x; only l + b enters the matrices.

>>> drive = MecanumKinematics(wheel_radius=0.05, half_track=0.2, half_wheelbase=0.15)
>>> drive.wheel_speeds_from_twist(Twist(vx=1.0, vy=0.0, omega=0.0))
WheelSpeeds(lf=20, lb=20, rb=20, rf=20)
>>> drive.twist_from_wheel_speeds([-20, 20, -20, 20])
Twist(vx=0, vy=1, ω=0 rad/s)
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np

from kinematics import _validate
from kinematics.state import Pose, State, Twist

__all__ = ["WHEEL_NAMES", "MecanumKinematics", "WheelSpeeds"]

WHEEL_NAMES: tuple[str, str, str, str] = ("lf", "lb", "rb", "rf")

# The strafe sign s_i of each wheel's row of H_ik, (1, s_i, ...): the direction its rollers
# let it push. lf and rb push along (1, -1), lb and rf along (1, 1).
_STRAFE_SIGNS = np.array([-1.0, 1.0, -1.0, 1.0])
_STRAFE_SIGNS.setflags(write=False)  # shared by every kinematics object: never to be written
# Which side each wheel turns the robot from: left wheels driving forward turn it clockwise.
_TURN_SIGNS = np.array([-1.0, -1.0, 1.0, 1.0])
_TURN_SIGNS.setflags(write=False)


@dataclass(frozen=True, slots=True)
class WheelSpeeds:
    """One value per wheel, named, in the order lf, lb, rb, rf.

    Usually wheel angular speeds in rad/s, but any per-wheel quantity (powers, torques,
    encoder deltas) fits. It behaves as a length-4 sequence and converts with
    ``np.asarray``:

    >>> speeds = WheelSpeeds(1, 2, 3, 4)
    >>> speeds.rb, len(speeds), np.asarray(speeds) * 2
    (3.0, 4, array([2., 4., 6., 8.]))
    """

    lf: float
    lb: float
    rb: float
    rf: float

    # numpy scalars on the left (np.float64(2) * x) defer to __rmul__ and keep the type.
    __array_priority__ = 1.0

    def __post_init__(self) -> None:
        for name in WHEEL_NAMES:
            object.__setattr__(self, name, _validate.finite_float(getattr(self, name), name))

    @classmethod
    def from_array(cls, u: Any) -> WheelSpeeds:
        """From the lecture's u = [lf, lb, rb, rf], shape (4,)."""
        v = _validate.vector(u, 4, "wheel speeds u")
        return cls(v[0], v[1], v[2], v[3])

    def as_array(self) -> np.ndarray:
        """u = [lf, lb, rb, rf], shape (4,)."""
        return np.array([self.lf, self.lb, self.rb, self.rf])

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        array = self.as_array()
        return array if dtype is None else array.astype(dtype)

    def __len__(self) -> int:
        return 4

    def __mul__(self, factor: Any) -> WheelSpeeds:
        k = _validate.finite_float(factor, "factor")
        return WheelSpeeds(self.lf * k, self.lb * k, self.rb * k, self.rf * k)

    __rmul__ = __mul__

    def __truediv__(self, divisor: Any) -> WheelSpeeds:
        k = _validate.finite_float(divisor, "divisor")
        if k == 0.0:
            raise ValueError("divisor must not be 0")
        return WheelSpeeds(self.lf / k, self.lb / k, self.rb / k, self.rf / k)

    def __add__(self, other: Any) -> WheelSpeeds:
        if not isinstance(other, WheelSpeeds):
            return NotImplemented
        return WheelSpeeds(self.lf + other.lf, self.lb + other.lb, self.rb + other.rb, self.rf + other.rf)

    def __sub__(self, other: Any) -> WheelSpeeds:
        if not isinstance(other, WheelSpeeds):
            return NotImplemented
        return WheelSpeeds(self.lf - other.lf, self.lb - other.lb, self.rb - other.rb, self.rf - other.rf)

    def __neg__(self) -> WheelSpeeds:
        return WheelSpeeds(-self.lf, -self.lb, -self.rb, -self.rf)

    def __iter__(self) -> Iterator[float]:
        return iter((self.lf, self.lb, self.rb, self.rf))

    def __getitem__(self, index: Any) -> Any:
        return self.as_array()[index] if not isinstance(index, int) else tuple(self)[index]

    def __repr__(self) -> str:
        parts = ", ".join(f"{name}={getattr(self, name):.6g}" for name in WHEEL_NAMES)
        return f"WheelSpeeds({parts})"


def _wheel_speed_array(speeds: Any, name: str) -> np.ndarray:
    if isinstance(speeds, WheelSpeeds):
        return speeds.as_array()
    return _validate.vector(speeds, 4, name)


def _twist_array(twist: Any) -> np.ndarray:
    if isinstance(twist, Twist):
        return twist.as_vector()
    if isinstance(twist, (Pose, State)):
        # Both turn into 3 or 6 numbers, but a pose is a place, not a velocity.
        raise ValueError(f"twist must be a Twist or (vx, vy, omega), got a {type(twist).__name__}")
    return _validate.vector(twist, 3, "twist")


@dataclass(frozen=True, slots=True)
class MecanumKinematics:
    """A mecanum chassis: wheel radius r, half track l and half wheelbase b.

    Parameters
    ----------
    wheel_radius : float
        r, > 0, length unit.
    half_track : float
        l, > 0: half the distance between the left and right wheels (along robot y).
    half_wheelbase : float
        b, > 0: half the distance between the front and back wheels (along robot x).

    >>> MecanumKinematics(1.0, 0.5, 0.5).forward_matrix
    array([[ 0.25,  0.25,  0.25,  0.25],
           [-0.25,  0.25, -0.25,  0.25],
           [-0.25, -0.25,  0.25,  0.25]])
    """

    wheel_radius: float
    half_track: float
    half_wheelbase: float

    def __post_init__(self) -> None:
        for name in ("wheel_radius", "half_track", "half_wheelbase"):
            object.__setattr__(self, name, _validate.positive_float(getattr(self, name), name))

    @property
    def lever_arm(self) -> float:
        """l + b, the only combination of the two lengths the matrices use."""
        return self.half_track + self.half_wheelbase

    @property
    def forward_matrix(self) -> np.ndarray:
        """H_fk, shape (3, 4): twist (vx, vy, omega) = H_fk @ u for wheel speeds u (rad/s)."""
        k = 1.0 / self.lever_arm
        return (self.wheel_radius / 4.0) * np.array(
            [np.ones(4), _STRAFE_SIGNS, _TURN_SIGNS * k]
        )

    @property
    def inverse_matrix(self) -> np.ndarray:
        """H_ik, shape (4, 3): wheel speeds u (rad/s) = H_ik @ (vx, vy, omega)."""
        return (1.0 / self.wheel_radius) * np.column_stack(
            [np.ones(4), _STRAFE_SIGNS, _TURN_SIGNS * self.lever_arm]
        )

    def twist_from_wheel_speeds(self, u: Any) -> Twist:
        """Forward kinematics: the body twist that wheel speeds u (lf, lb, rb, rf; rad/s) give.

        Speeds along (1, -1, -1, 1) cancel: the wheels fight and nothing moves.

        >>> MecanumKinematics(1.0, 0.5, 0.5).twist_from_wheel_speeds([1, -1, -1, 1])
        Twist(vx=0, vy=0, ω=0 rad/s)
        """
        return Twist.from_vector(self.forward_matrix @ _wheel_speed_array(u, "wheel speeds u"))

    def wheel_speeds_from_twist(self, twist: Any) -> WheelSpeeds:
        """Inverse kinematics: the wheel speeds (rad/s) that drive the body twist ``twist``.

        ``twist`` is a :class:`~kinematics.Twist` or an array (vx, vy, omega).

        >>> MecanumKinematics(1.0, 0.5, 0.5).wheel_speeds_from_twist(Twist(0, 0, 1))
        WheelSpeeds(lf=-1, lb=-1, rb=1, rf=1)
        """
        return WheelSpeeds.from_array(self.inverse_matrix @ _twist_array(twist))

    def displacement_from_wheel_deltas(self, dphi: Any) -> Twist:
        """The lecture's displacement form: wheel angle changes (rad) -> body displacement.

        The result is a ``Twist`` holding (dx, dy, dtheta) over the interval, in the
        robot frame at its start; feed it to ``Pose.exp(displacement, 1.0)``.

        >>> MecanumKinematics(0.5, 0.5, 0.5).displacement_from_wheel_deltas([4, 4, 4, 4])
        Twist(vx=2, vy=0, ω=0 rad/s)
        """
        dphi_array = _wheel_speed_array(dphi, "wheel deltas dphi")
        return Twist.from_vector(self.forward_matrix @ dphi_array)

    def wheel_deltas_from_displacement(self, displacement: Any) -> WheelSpeeds:
        """Wheel angle changes (rad) that a body displacement (dx, dy, dtheta) implies."""
        return WheelSpeeds.from_array(self.inverse_matrix @ _twist_array(displacement))

    def desaturate(self, speeds: Any, max_speed: float) -> WheelSpeeds:
        """Scale all four speeds down together so none exceeds ``max_speed`` in magnitude.

        The ratios between wheels, and so the direction of the motion, are kept; speeds
        already within the limit come back unchanged.

        >>> MecanumKinematics(1.0, 0.5, 0.5).desaturate([4, -2, 1, 0], max_speed=2)
        WheelSpeeds(lf=2, lb=-1, rb=0.5, rf=0)
        """
        u = _wheel_speed_array(speeds, "speeds")
        limit = _validate.positive_float(max_speed, "max_speed")
        peak = float(np.max(np.abs(u)))
        if peak > limit:
            u = u * limit / peak
        return WheelSpeeds.from_array(u)

    @property
    def wheel_positions(self) -> np.ndarray:
        """Wheel contact points in the robot frame, shape (4, 2), order lf, lb, rb, rf.

        lf (b, l), lb (-b, l), rb (-b, -l), rf (b, -l).
        """
        b, l = self.half_wheelbase, self.half_track
        return np.array([[b, l], [-b, l], [-b, -l], [b, -l]])

    @property
    def traction_directions(self) -> np.ndarray:
        """Unit vectors (1, s_i)/sqrt(2) along which each wheel pushes, robot frame, (4, 2).

        s = (-1, +1, -1, +1) for lf, lb, rb, rf: the rows of H_ik without the moment
        term. By virtual work a wheel torque tau_i gives the chassis a force
        ``(tau_i / r) * (1, s_i)`` at the wheel, i.e. ``sqrt(2) * tau_i / r`` along this
        direction.
        """
        return np.column_stack([np.ones(4), _STRAFE_SIGNS]) / math.sqrt(2.0)
