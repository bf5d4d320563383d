"""Mecanum kinematics: the lecture's matrices, their identities, geometry and traction."""

import math

import numpy as np
import pytest

from kinematics import MecanumKinematics, Twist, WheelSpeeds

R, L, B = 0.048, 0.168, 0.152  # wheel radius, half track, half wheelbase (m)


@pytest.fixture
def drive():
    return MecanumKinematics(wheel_radius=R, half_track=L, half_wheelbase=B)


def test_matrices_are_the_lectures(drive):
    k = L + B
    forward = R / 4 * np.array([[1, 1, 1, 1], [-1, 1, -1, 1], [-1 / k, -1 / k, 1 / k, 1 / k]])
    inverse = 1 / R * np.array([[1, -1, -k], [1, 1, -k], [1, -1, k], [1, 1, k]])
    np.testing.assert_allclose(drive.forward_matrix, forward, rtol=1e-15, atol=0)
    np.testing.assert_allclose(drive.inverse_matrix, inverse, rtol=1e-15, atol=0)
    assert drive.forward_matrix.shape == (3, 4)
    assert drive.inverse_matrix.shape == (4, 3)


def test_forward_times_inverse_is_identity(drive):
    np.testing.assert_allclose(drive.forward_matrix @ drive.inverse_matrix, np.eye(3), atol=1e-15)


def test_inverse_times_forward_is_projector(drive):
    # Wheel speeds along u = (1, -1, -1, 1) make no motion: H_ik H_fk drops exactly that.
    u = np.array([1.0, -1.0, -1.0, 1.0])
    expected = np.eye(4) - np.outer(u, u) / 4
    np.testing.assert_allclose(drive.inverse_matrix @ drive.forward_matrix, expected, atol=1e-15)
    assert drive.twist_from_wheel_speeds(u * 7.0).as_vector().tolist() == [0.0, 0.0, 0.0]


def test_forward_is_pseudo_inverse_of_inverse(drive):
    np.testing.assert_allclose(np.linalg.pinv(drive.inverse_matrix), drive.forward_matrix, atol=1e-12)


def test_inverse_forward_round_trip_random_twists(drive):
    rng = np.random.default_rng(20)
    for xi in rng.normal(size=(100, 3)):
        speeds = drive.wheel_speeds_from_twist(Twist.from_vector(xi))
        np.testing.assert_allclose(drive.twist_from_wheel_speeds(speeds).as_vector(), xi, atol=1e-12)


def test_hand_worked_motions():
    drive = MecanumKinematics(wheel_radius=0.05, half_track=0.2, half_wheelbase=0.15)
    # 1 m/s forward: every wheel at v / r = 20 rad/s.
    assert drive.wheel_speeds_from_twist(Twist(1, 0, 0)) == WheelSpeeds(20, 20, 20, 20)
    # 1 m/s left: lf and rb backwards, lb and rf forwards.
    assert np.asarray(drive.wheel_speeds_from_twist(Twist(0, 1, 0))).tolist() == [-20, 20, -20, 20]
    # 1 rad/s counter-clockwise: left side backwards at (l + b) / r = 7 rad/s.
    spin = np.asarray(drive.wheel_speeds_from_twist(Twist(0, 0, 1)))
    np.testing.assert_allclose(spin, [-7, -7, 7, 7], rtol=1e-15)
    assert drive.twist_from_wheel_speeds([7, 7, -7, -7]).omega == pytest.approx(-1.0)


def test_twist_accepts_array(drive):
    assert drive.wheel_speeds_from_twist([1.0, 0.2, -0.3]) == drive.wheel_speeds_from_twist(Twist(1.0, 0.2, -0.3))


def test_displacement_form(drive):
    # Each wheel turning one full revolution forward moves the robot 2 pi r.
    step = drive.displacement_from_wheel_deltas([2 * math.pi] * 4)
    np.testing.assert_allclose(step.as_vector(), [2 * math.pi * R, 0, 0], atol=1e-15)
    rng = np.random.default_rng(21)
    displacement = rng.normal(size=3) * [0.1, 0.1, 0.5]
    dphi = drive.wheel_deltas_from_displacement(displacement)
    np.testing.assert_allclose(drive.displacement_from_wheel_deltas(dphi).as_vector(), displacement, atol=1e-14)
    # Same matrix as the velocity form, so displacement = twist * dt.
    dt = 0.02
    u = rng.normal(size=4)
    np.testing.assert_allclose(
        drive.displacement_from_wheel_deltas(u * dt).as_vector(),
        (drive.twist_from_wheel_speeds(u) * dt).as_vector(),
        atol=1e-15,
    )


def test_desaturate_keeps_ratios(drive):
    speeds = WheelSpeeds(30, -15, 10, 0)
    out = drive.desaturate(speeds, 20.0)
    np.testing.assert_allclose(np.asarray(out), [20.0, -10.0, 20 / 3, 0.0], rtol=1e-15, atol=0)
    # Twist direction unchanged, scaled by 2/3.
    np.testing.assert_allclose(
        drive.twist_from_wheel_speeds(out).as_vector(),
        drive.twist_from_wheel_speeds(speeds).as_vector() * (2 / 3),
        atol=1e-15,
    )
    assert drive.desaturate([1, -2, 3, -4], 4.0) == WheelSpeeds(1, -2, 3, -4)
    assert drive.desaturate([0, 0, 0, 0], 1.0) == WheelSpeeds(0, 0, 0, 0)
    assert max(abs(v) for v in drive.desaturate([-50, 1, 2, 3], 1.0)) == pytest.approx(1.0, rel=1e-15)


def test_desaturate_to_zero_stops_every_wheel_as_wpilib_does(drive):
    # Peer difference, now closed: a limit of 0 used to raise; WPILib scales to zero.
    stopped = drive.desaturate([4, -2, 1, 0], 0.0)
    assert stopped == WheelSpeeds(0, 0, 0, 0)
    assert all(math.copysign(1, v) == 1 for v in stopped)  # +0, not -0, on the reversed wheel


def test_wheel_speeds_behave_as_array():
    speeds = WheelSpeeds(1, 2, 3, 4)
    assert (speeds.lf, speeds.lb, speeds.rb, speeds.rf) == (1.0, 2.0, 3.0, 4.0)
    assert len(speeds) == 4
    assert list(speeds) == [1.0, 2.0, 3.0, 4.0]
    assert speeds[2] == 3.0
    assert speeds[1:3].tolist() == [2.0, 3.0]
    assert np.asarray(speeds).tolist() == [1.0, 2.0, 3.0, 4.0]
    assert np.asarray(speeds, dtype=np.float32).dtype == np.float32
    assert (np.ones((3, 4)) @ np.asarray(speeds)).tolist() == [10.0, 10.0, 10.0]
    assert WheelSpeeds.from_array(np.arange(4)) == WheelSpeeds(0, 1, 2, 3)
    assert repr(WheelSpeeds(1, -2.5, 0, 4)) == "WheelSpeeds(lf=1, lb=-2.5, rb=0, rf=4)"


def test_wheel_positions(drive):
    assert drive.wheel_positions.tolist() == [[B, L], [-B, L], [-B, -L], [B, -L]]


def test_traction_directions_match_inverse_rows(drive):
    directions = drive.traction_directions
    assert directions.shape == (4, 2)
    np.testing.assert_allclose(np.linalg.norm(directions, axis=1), 1.0, atol=1e-15)
    # lf and rb push along (1, -1), lb and rf along (1, 1).
    np.testing.assert_allclose(directions * math.sqrt(2), [[1, -1], [1, 1], [1, -1], [1, 1]], atol=1e-15)
    # Row i of H_ik (times r) is (1, s_i, moment arm); the moment of a force (1, s_i) at the
    # wheel's contact point about the centre must equal that arm (virtual work).
    rows = drive.inverse_matrix * R
    np.testing.assert_allclose(directions * math.sqrt(2), rows[:, :2], atol=1e-15)
    pos = drive.wheel_positions
    force = directions * math.sqrt(2)
    moment = pos[:, 0] * force[:, 1] - pos[:, 1] * force[:, 0]
    np.testing.assert_allclose(moment, rows[:, 2], atol=1e-15)


def test_lever_arm_only_enters(drive):
    other = MecanumKinematics(R, L + 0.05, B - 0.05)
    np.testing.assert_allclose(other.forward_matrix, drive.forward_matrix, atol=1e-15)


# --- bad input ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((0.0, 0.2, 0.2), r"wheel_radius must be > 0, got 0\.0"),
        ((-0.05, 0.2, 0.2), r"wheel_radius must be > 0, got -0\.05"),
        ((0.05, 0.0, 0.2), r"half_track must be > 0, got 0\.0"),
        ((0.05, 0.2, -1), r"half_wheelbase must be > 0, got -1\.0"),
        ((float("nan"), 0.2, 0.2), r"wheel_radius must be finite, got nan"),
        (("big", 0.2, 0.2), r"wheel_radius must be a finite number, got 'big'"),
    ],
)
def test_bad_geometry(args, message):
    with pytest.raises(ValueError, match=message):
        MecanumKinematics(*args)


def test_bad_speeds_and_twists(drive):
    with pytest.raises(ValueError, match=r"wheel speeds u must have shape \(4,\), got shape \(3,\)"):
        drive.twist_from_wheel_speeds([1, 2, 3])
    with pytest.raises(ValueError, match=r"wheel speeds u must be finite, got \[1, 2, 3, nan\]"):
        drive.twist_from_wheel_speeds([1, 2, 3, float("nan")])
    with pytest.raises(ValueError, match=r"twist must have shape \(3,\), got shape \(4,\)"):
        drive.wheel_speeds_from_twist([1, 2, 3, 4])
    with pytest.raises(ValueError, match=r"wheel deltas dphi must have shape \(4,\), got shape \(2, 4\)"):
        drive.displacement_from_wheel_deltas(np.zeros((2, 4)))
    with pytest.raises(ValueError, match=r"max_speed must be >= 0, got -1\.0"):
        drive.desaturate([1, 2, 3, 4], -1.0)
    with pytest.raises(ValueError, match=r"speeds must have shape \(4,\), got shape \(5,\)"):
        drive.desaturate([1, 2, 3, 4, 5], 1.0)
    with pytest.raises(ValueError, match=r"rb must be finite, got inf"):
        WheelSpeeds(0, 0, math.inf, 0)


def test_wheel_speeds_scale_add_and_subtract_and_keep_their_names():
    speeds = WheelSpeeds(1, 2, 3, 4)
    assert speeds * 2 == 2 * speeds == np.float64(2) * speeds == WheelSpeeds(2, 4, 6, 8)
    assert speeds + speeds - speeds == speeds
    assert -speeds / 2 == WheelSpeeds(-0.5, -1, -1.5, -2)
    with pytest.raises(ValueError, match="divisor must not be 0"):
        speeds / 0


def test_text_is_not_a_wheel_speed():
    with pytest.raises(ValueError, match=r"wheel speeds u must be numeric, got \['1', '2', '3', '4'\]"):
        MecanumKinematics(0.05, 0.2, 0.2).twist_from_wheel_speeds(["1", "2", "3", "4"])


def test_a_pose_is_not_a_twist():
    from kinematics import Pose

    with pytest.raises(ValueError, match="twist must be a Twist or \\(vx, vy, omega\\), got a Pose"):
        MecanumKinematics(0.05, 0.2, 0.2).wheel_speeds_from_twist(Pose(1.0, 0.0, 0.0))
