"""Wheel odometry: the exponential integrator is exact on arcs; Euler drifts as predicted."""

import math

import numpy as np
import pytest

from kinematics import Displacement, MecanumKinematics, Pose, Twist, WheelAngles
from kinematics.odometry import MecanumOdometry, euler_step

DRIVE = MecanumKinematics(wheel_radius=0.048, half_track=0.168, half_wheelbase=0.152)
RADIUS = 0.75  # m, radius of the driven circle
OMEGA = 1.2  # rad/s
DURATION = (math.pi / 2) / OMEGA  # a quarter turn
# Forward at v = R * omega while turning at omega: a circle centred at (0, R) from the
# origin, so a quarter turn ends at (R, R) facing +y.
TWIST = Twist(RADIUS * OMEGA, 0.0, OMEGA)
WHEEL_SPEEDS = np.asarray(DRIVE.wheel_speeds_from_twist(TWIST))  # constant, rad/s


def drive_quarter_circle(method, steps):
    odometry = MecanumOdometry(DRIVE, Pose(0, 0, 0), method=method)
    for k in range(1, steps + 1):
        pose = odometry.update(WHEEL_SPEEDS * (DURATION * k / steps))
    return pose


@pytest.mark.parametrize("steps", [1, 7, 100])
def test_exp_lands_on_the_arc_for_any_step_count(steps):
    end = drive_quarter_circle("exp", steps)
    assert end.x == pytest.approx(RADIUS, abs=1e-12)
    assert end.y == pytest.approx(RADIUS, abs=1e-12)
    assert end.theta == pytest.approx(math.pi / 2, abs=1e-12)


def test_exp_exact_with_uneven_encoder_reads():
    rng = np.random.default_rng(30)
    times = np.sort(rng.uniform(0, DURATION, 23))
    odometry = MecanumOdometry(DRIVE, Pose(0, 0, 0))
    for t in np.append(times, DURATION):
        odometry.update(WHEEL_SPEEDS * t)
    assert odometry.pose.x == pytest.approx(RADIUS, abs=1e-12)
    assert odometry.pose.y == pytest.approx(RADIUS, abs=1e-12)


def euler_prediction(steps):
    """Where Euler must end, worked out by hand.

    Each step moves R * d along the heading at its start, d = (pi/2) / N. As complex
    numbers the end is sum_k R d e^{i k d} = R d (e^{i N d} - 1) / (e^{i d} - 1)
    = R d (i - 1) / (e^{i d} - 1). The exact arc ends at R (1 + i), and
    (i d) / (e^{i d} - 1) = 1 - i d / 2 - d^2 / 12 + O(d^4), so the Euler error is
    R d / 2 * (1 - i)  -  R d^2 / 12 * (1 + i)  + O(d^4):
    first order in the step, overshooting in x and falling short in y (it turns late).
    """
    d = (math.pi / 2) / steps
    end = RADIUS * d * (1j - 1) / (np.exp(1j * d) - 1)
    leading = RADIUS * d / 2 * (1 - 1j)
    second = -RADIUS * d**2 / 12 * (1 + 1j)
    return end, leading, second


@pytest.mark.parametrize("steps", [1, 7, 100])
def test_euler_misses_by_its_predicted_error(steps):
    end = drive_quarter_circle("euler", steps)
    predicted_end, leading, second = euler_prediction(steps)
    assert end.x == pytest.approx(predicted_end.real, abs=1e-12)
    assert end.y == pytest.approx(predicted_end.imag, abs=1e-12)
    # Heading sums exactly even for Euler: only position drifts.
    assert end.theta == pytest.approx(math.pi / 2, abs=1e-12)
    error = complex(end.x - RADIUS, end.y - RADIUS)
    # z / (e^z - 1) has no z^3 term, so after two terms the remainder is
    # R (1 + i) * d^4 / 720 + O(d^6); even at d = pi/2 the later terms add under 7 %.
    d = (math.pi / 2) / steps
    assert abs(error - (leading + second)) < 1.1 * RADIUS * math.sqrt(2) * d**4 / 720
    if steps > 1:
        # The leading term alone explains the miss to within the d^2 term.
        assert abs(error - leading) < 1.1 * abs(second)


def test_euler_error_shrinks_as_one_over_n():
    errors = {}
    for steps in (7, 100):
        end = drive_quarter_circle("euler", steps)
        errors[steps] = math.hypot(end.x - RADIUS, end.y - RADIUS)
    # Leading term |R d / 2 (1 - i)| = R pi / (2 sqrt 2 N): error * N close to that constant.
    constant = RADIUS * math.pi / (2 * math.sqrt(2))
    assert errors[100] * 100 == pytest.approx(constant, rel=0.01)
    assert errors[7] * 7 == pytest.approx(constant, rel=0.1)
    assert errors[7] / errors[100] == pytest.approx(100 / 7, rel=0.1)


def test_one_euler_step_by_hand():
    # One step of the quarter circle: straight ahead by the arc length R pi / 2.
    end = drive_quarter_circle("euler", 1)
    assert (end.x, end.y) == pytest.approx((RADIUS * math.pi / 2, 0.0), abs=1e-12)


def test_methods_agree_on_straight_lines():
    rng = np.random.default_rng(31)
    exp_odo = MecanumOdometry(DRIVE, Pose(1, -1, 0.3), method="exp")
    euler_odo = MecanumOdometry(DRIVE, Pose(1, -1, 0.3), method="euler")
    angles = np.zeros(4)
    for _ in range(20):
        # Translation only (no turn): wheel deltas from a random (dx, dy, 0).
        angles = angles + np.asarray(DRIVE.wheel_deltas_from_displacement([*rng.normal(size=2) * 0.05, 0.0]))
        a, b = exp_odo.update(angles), euler_odo.update(angles)
        assert (a.x, a.y, a.theta) == pytest.approx((b.x, b.y, b.theta), abs=1e-12)


def test_start_angles_and_reset():
    odometry = MecanumOdometry(DRIVE, Pose(0, 0, 0), start_wheel_angles=[10, 10, 10, 10])
    assert odometry.update(WheelAngles(10, 10, 10, 10)) == Pose(0, 0, 0)
    odometry.update([11, 11, 11, 11])
    assert odometry.pose.x == pytest.approx(DRIVE.wheel_radius)
    odometry.reset(Pose(5, 5, 0), [0, 0, 0, 0])
    assert odometry.pose == Pose(5, 5, 0)
    assert odometry.wheel_angles.tolist() == [0, 0, 0, 0]
    assert odometry.method == "exp"


def test_euler_step_by_hand():
    end = euler_step(Pose(1, 1, math.pi / 2), Displacement(2, 1, 0.5))
    assert (end.x, end.y, end.theta) == pytest.approx((0, 3, math.pi / 2 + 0.5), abs=1e-15)


def test_bad_odometry_input():
    with pytest.raises(ValueError, match=r"method must be 'exp' or 'euler', got 'rk4'"):
        MecanumOdometry(DRIVE, Pose(), method="rk4")
    with pytest.raises(ValueError, match=r"kinematics must be a MecanumKinematics, got dict"):
        MecanumOdometry({}, Pose())
    with pytest.raises(ValueError, match=r"pose must be a Pose, got tuple"):
        MecanumOdometry(DRIVE, (0, 0, 0))
    odometry = MecanumOdometry(DRIVE, Pose())
    with pytest.raises(ValueError, match=r"wheel_angles must have shape \(4,\), got shape \(3,\)"):
        odometry.update([1, 2, 3])
    with pytest.raises(ValueError, match=r"wheel_angles must be finite, got \[0, 0, nan, 0\]"):
        odometry.update([0, 0, float("nan"), 0])
    with pytest.raises(ValueError, match=r"displacement must be a Displacement, got list"):
        euler_step(Pose(), [0, 0, 0])


@pytest.mark.parametrize("method", ["exp", "euler"])
def test_update_many_matches_one_update_per_reading(method):
    rng = np.random.default_rng(20261214)
    drive = MecanumKinematics(wheel_radius=0.048, half_track=0.168, half_wheelbase=0.168)
    angles = np.cumsum(rng.normal(0.0, 0.3, size=(200, 4)), axis=0)
    one_by_one = MecanumOdometry(drive, Pose(0.3, -0.2, 0.5), method=method)
    batched = MecanumOdometry(drive, Pose(0.3, -0.2, 0.5), method=method)
    expected = np.array([one_by_one.update(a).as_vector() for a in angles])
    # Split in two so the second call must continue from the first one's state.
    got = np.vstack([batched.update_many(angles[:77]), batched.update_many(angles[77:])])
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)
    assert batched.pose.theta == pytest.approx(one_by_one.pose.theta, abs=1e-12)


def test_update_many_rejects_wrong_shape():
    drive = MecanumKinematics(wheel_radius=0.048, half_track=0.168, half_wheelbase=0.168)
    with pytest.raises(ValueError, match=r"wheel_angles must have shape \(N, 4\), got shape \(4,\)"):
        MecanumOdometry(drive, Pose(0, 0, 0)).update_many([1.0, 2.0, 3.0, 4.0])
