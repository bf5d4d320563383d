"""One rotation: the helper's own values, and every module's rotations agreeing with it to the bit."""

import math

import numpy as np
import pytest

from kinematics import Displacement, MecanumKinematics, MecanumOdometry, Pose, Transform, Twist
from kinematics.odometry import euler_step
from kinematics.rotation import cos_sin, rotate, rotate_by, unrotate
from kinematics.se2 import _exp_coefficients, exp_coefficients_array
from kinematics.transforms import (
    field_to_robot,
    field_to_robot_many,
    robot_to_camera,
    robot_to_field,
    rotate_field_to_robot,
    rotate_robot_to_field,
)

RNG_SEED = 70


def angles(rng, count=60):
    """Random angles of every size plus exact quarter turns, where cos_sin snaps."""
    return np.concatenate([rng.uniform(-4, 4, count), rng.normal(0, 200, count), np.arange(-9, 10) * math.pi / 2])


def test_quarter_turns_are_exact():
    assert cos_sin(math.pi / 2) == (0.0, 1.0)
    assert cos_sin(-math.pi) == (-1.0, 0.0)
    assert cos_sin(3 * math.pi / 2) == (0.0, -1.0)
    assert rotate(math.pi / 2, 3.0, 4.0) == (-4.0, 3.0)
    assert unrotate(math.pi / 2, -4.0, 3.0) == (3.0, 4.0)
    # Beyond 16 turns the float multiple is too far from the true one to snap.
    far = 65 * math.pi / 2
    assert cos_sin(far) == (math.cos(far), math.sin(far))


def test_batched_cos_sin_equals_the_scalar_bit_for_bit():
    theta = angles(np.random.default_rng(RNG_SEED))
    c, s = cos_sin(theta)
    scalar = np.array([cos_sin(value) for value in theta.tolist()])
    assert c.tobytes() == scalar[:, 0].tobytes() and s.tobytes() == scalar[:, 1].tobytes()
    assert cos_sin(np.float64(0.3)) == cos_sin(0.3)


def test_rotate_and_unrotate_undo_each_other_and_keep_length():
    rng = np.random.default_rng(RNG_SEED + 1)
    theta = angles(rng)
    x, y = rng.normal(size=theta.size), rng.normal(size=theta.size)
    rx, ry = rotate(theta, x, y)
    np.testing.assert_allclose(np.hypot(rx, ry), np.hypot(x, y), rtol=1e-15)
    bx, by = unrotate(theta, rx, ry)
    np.testing.assert_allclose(np.stack([bx, by]), np.stack([x, y]), atol=1e-15)
    # a 30 degree turn by hand
    assert rotate(math.radians(30), 2.0, 0.0) == pytest.approx((math.sqrt(3), 1.0), abs=1e-15)


def same(a, b):
    assert np.asarray(a, dtype=float).tobytes() == np.asarray(b, dtype=float).tobytes()


@pytest.mark.parametrize("trial", range(3))
def test_every_module_rotates_with_the_one_helper(trial):
    rng = np.random.default_rng(RNG_SEED + 10 + trial)
    for theta in angles(rng, 10).tolist():
        x, y, px, py = rng.normal(0, 30, 4).tolist()
        pose = Pose(x, y, theta)
        # transforms: apply, compose, inverse and the pose conversions
        t = Transform(x, y, theta)
        rx, ry = rotate(theta, px, py)
        same(t @ [px, py], [rx + x, ry + y])
        same(robot_to_field(pose, [px, py]), [rx + x, ry + y])
        composed = t @ Transform(px, py, 0.25)
        same([composed.x, composed.y], [x + rx, y + ry])
        ux, uy = unrotate(theta, x, y)
        same([t.inverse().x, t.inverse().y], [-ux, -uy])
        same(field_to_robot(pose, [px, py]), unrotate(theta, px - x, py - y))
        same(field_to_robot_many([[x, y, theta]], [[px, py]])[0, 0], unrotate(theta, px - x, py - y))
        same(robot_to_camera((x, y, theta), [px, py]), unrotate(theta, px - x, py - y))
        # the per-tick float versions: the same formula on libm's values, unsnapped
        same(rotate_robot_to_field(theta, px, py), rotate_by(math.cos(theta), math.sin(theta), px, py))
        same(rotate_field_to_robot(theta, px, py), rotate_by(math.cos(theta), -math.sin(theta), px, py))
        # state: twists between frames, and the exponential's chord rotated into the field
        twist = Twist(px, py, 0.0)
        same(twist.field_velocity(theta), rotate(theta, px, py))
        back = Twist.from_field_velocity([px, py], omega=0.0, theta=theta)
        same([back.vx, back.vy], unrotate(theta, px, py))
        turn = float(rng.normal())
        moved = pose.exp(Twist(px, py, turn), 1.0)
        chord = rotate_by(*_exp_coefficients(turn), px, py)
        fx, fy = rotate(theta, *chord)
        same([moved.x, moved.y], [x + fx, y + fy])
        # odometry: Euler's step
        stepped = euler_step(pose, Displacement(px, py, turn))
        same([stepped.x, stepped.y], [x + rx, y + ry])


def test_batched_odometry_rotates_with_the_helper():
    rng = np.random.default_rng(RNG_SEED + 20)
    drive = MecanumKinematics(0.048, 0.168, 0.152)
    wheel_angles = np.cumsum(rng.normal(0, 2, (30, 4)), axis=0)
    poses = MecanumOdometry(drive, Pose(1, 2, 0.5)).update_many(wheel_angles)
    deltas = np.diff(wheel_angles, axis=0, prepend=np.zeros((1, 4)))
    dx, dy, dtheta = (deltas @ drive.forward_matrix.T).T
    theta = np.cumsum(np.concatenate(([0.5], dtheta)))
    fx, fy = rotate(theta[:-1], *rotate_by(*exp_coefficients_array(dtheta), dx, dy))
    same(poses[:, 0], np.cumsum(np.concatenate(([1.0], fx)))[1:])
    same(poses[:, 1], np.cumsum(np.concatenate(([2.0], fy)))[1:])
