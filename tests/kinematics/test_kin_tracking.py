"""Tracking-wheel odometry: hand-worked motions, a seeded round trip, and refused layouts.

The layout used by hand: a left and a right pod 7 in either side of the centre rolling
forward, and a back pod 4 in behind it rolling to the left. Their rows (cos h, sin h, r x d)
are (1, 0, -7), (1, 0, 7) and (0, 1, -4): a turn by a rolls them -7a, +7a and -4a.
"""

import math

import numpy as np
import pytest

from kinematics import Pose, Twist, wrap_angle
from kinematics.tracking import ThreePodOdometry, TrackingPod, TwoPodImuOdometry

LEFT = TrackingPod(0, 7, 0)
RIGHT = TrackingPod(0, -7, 0)
BACK = TrackingPod(-4, 0, math.pi / 2)
PARALLEL = TrackingPod(0, -3, 0)
PERPENDICULAR = TrackingPod(-4, 0, math.pi / 2)


def three(start=Pose(0, 0, 0)):
    return ThreePodOdometry((LEFT, RIGHT, BACK), start=start)


def two(start=Pose(0, 0, 0)):
    return TwoPodImuOdometry((PARALLEL, PERPENDICULAR), start=start)


def assert_pose(pose, x, y, theta, tol=1e-12):
    assert pose.x == pytest.approx(x, abs=tol)
    assert pose.y == pytest.approx(y, abs=tol)
    assert pose.theta == pytest.approx(theta, abs=tol)


def test_pod_rolls_along_its_direction_at_its_mount():
    # (v + omega x r) . d by hand: omega x r = omega (-y, x).
    assert LEFT.speed_from_twist(Twist(2, 5, 1)) == 2 - 7
    assert BACK.speed_from_twist(Twist(2, 5, 1)) == 5 + (-4)
    diagonal = TrackingPod(1, 2, math.pi / 4)  # (v + omega (-2, 1)) . (1, 1)/sqrt 2
    assert diagonal.speed_from_twist(Twist(3, 1, 2)) == pytest.approx((3 - 4 + 1 + 2) / math.sqrt(2))


def test_pure_translation_is_exact():
    odometry = three()
    assert odometry.update((10, 10, 0)) == Pose(10, 0, 0)  # forward: both side pods roll 10
    assert odometry.update((10, 10, 5)) == Pose(10, 5, 0)  # then left: only the back pod
    # From a start turned a quarter left, forward is the field's +y.
    assert three(Pose(1, 2, math.pi / 2)).update((3, 3, 0)) == Pose(1, 5, math.pi / 2)


@pytest.mark.parametrize("turn", [math.pi / 2, -1.0, 3 * math.pi])
def test_pure_rotation_about_the_centre(turn):
    pose = three(Pose(2, -1, 0.5)).update((-7 * turn, 7 * turn, -4 * turn))
    assert_pose(pose, 2, -1, 0.5 + turn)


@pytest.mark.parametrize("steps", [1, 9])
def test_quarter_circle_lands_on_the_arc(steps):
    # A left turn on a circle of radius 20 about (0, 20): vx = 20 omega, a quarter turn ends
    # at (20, 20) facing +y. Each pod rolls (20 -/+ 7, 0, -4) . (1, 0, 1) * pi/2 in all,
    # split here into uneven reads (the twist is constant, so distances grow linearly).
    totals = np.array([(20 - 7), (20 + 7), -4]) * (math.pi / 2)
    odometry = three()
    fractions = np.cumsum(np.arange(1, steps + 1)) / np.sum(np.arange(1, steps + 1))
    for fraction in fractions:
        pose = odometry.update(totals * fraction)
    assert_pose(pose, 20, 20, math.pi / 2)


def random_layout(rng):
    while True:
        pods = [TrackingPod(*rng.uniform(-9, 9, 2), rng.uniform(-math.pi, math.pi)) for _ in range(3)]
        rows = np.array([pod.row for pod in pods])
        if abs(np.linalg.det(rows)) > 1.0:  # well clear of singular, so 1e-9 is fair
            return pods


def ideal_readings(pods, twists, dts):
    """Cumulative distances each pod rolls over a run of constant-twist intervals."""
    rows = np.array([pod.row for pod in pods])
    increments = np.array([rows @ twist.as_vector() * dt for twist, dt in zip(twists, dts)])
    return np.cumsum(increments, axis=0)


def random_run(rng, count=200):
    twists = [Twist(*rng.normal(0, 20, 2), rng.normal(0, 3)) for _ in range(count)]
    dts = rng.uniform(0.005, 0.1, count)
    return twists, dts


def test_three_pods_round_trip():
    rng = np.random.default_rng(90)
    for _ in range(5):
        pods = random_layout(rng)
        twists, dts = random_run(rng)
        start = Pose(*rng.uniform(-50, 50, 2), rng.uniform(-3, 3))
        odometry = ThreePodOdometry(pods, start=start)
        truth = start
        for twist, dt, reading in zip(twists, dts, ideal_readings(pods, twists, dts)):
            truth = truth.exp(twist, dt)
            pose = odometry.update(reading)
            assert_pose(pose, truth.x, truth.y, truth.theta, tol=1e-9)


def test_two_pods_and_imu_round_trip_through_the_imu_wrap():
    rng = np.random.default_rng(91)
    pods = (TrackingPod(1.5, -3, 0.2), TrackingPod(-4, 0.5, 1.9))
    twists, dts = random_run(rng)
    start = Pose(10, -20, 3.0)
    odometry = TwoPodImuOdometry(pods, start=start)
    truth = start
    for twist, dt, reading in zip(twists, dts, ideal_readings(pods, twists, dts)):
        truth = truth.exp(twist, dt)
        # What a program hands over: the start heading plus an IMU yaw wrapped to (-pi, pi].
        imu = wrap_angle(truth.theta - start.theta)
        pose = odometry.update(reading, heading=start.theta + imu)
        assert_pose(pose, truth.x, truth.y, truth.theta, tol=1e-9)
    assert abs(truth.theta - start.theta) > 2 * math.pi  # the run did cross the cut


def test_two_pods_hand_worked():
    odometry = two()
    assert odometry.update((5, 2), heading=0.0) == Pose(5, 2, 0)
    # A turn a on the spot rolls the parallel pod (y = -3) by +3a and the perpendicular
    # (x = -4) by -4a; the heading comes from the IMU.
    turn = math.pi / 2
    pose = odometry.update((5 + 3 * turn, 2 - 4 * turn), heading=turn)
    assert_pose(pose, 5, 2, turn)
    assert pose.theta == turn  # the IMU's heading, not a sum of increments


def test_two_pods_quarter_circle():
    # The circle of the three-pod test: radius 20, vx = 20 omega.
    total = np.array([20 + 3, -4]) * (math.pi / 2)
    odometry = two()
    for k in range(1, 5):
        pose = odometry.update(total * k / 4, heading=math.pi / 2 * k / 4)
    assert_pose(pose, 20, 20, math.pi / 2)


def test_two_pods_heading_stays_continuous_across_the_imu_cut():
    # Spinning left on the spot, the IMU jumps from near pi to near -pi; the pose keeps
    # counting up, and lands on the IMU heading plus whole turns.
    odometry = two(Pose(0, 0, 3.0))
    theta = 3.0
    for _ in range(30):
        theta += 0.5
        pose = odometry.update((3 * (theta - 3.0), -4 * (theta - 3.0)), heading=wrap_angle(theta))
        assert_pose(pose, 0, 0, theta, tol=1e-12)


def test_start_distances_and_reset():
    odometry = ThreePodOdometry((LEFT, RIGHT, BACK), start=Pose(1, 1, 0), start_distances=(100, 200, 300))
    assert odometry.update((110, 210, 300)) == Pose(11, 1, 0)
    odometry.reset(Pose(0, 0, 0), (0, 0, 0))
    assert odometry.update((0, 0, 2)) == Pose(0, 2, 0)


@pytest.mark.parametrize(
    ("pods", "reason"),
    [
        # All three roll forward: a strafe rolls none of them.
        ((LEFT, RIGHT, TrackingPod(-4, 0, 0)), r"translation along \(0, -?1\)"),
        # Measuring lines y = 7, x = 3 and the diagonal through (3, 7) meet at (3, 7).
        ((LEFT, TrackingPod(3, 0, math.pi / 2), TrackingPod(0, 4, math.pi / 4)), r"rotation about \(3, 7\)"),
        # Three pods at the centre: a turn on the spot rolls none.
        ((TrackingPod(0, 0, 0), TrackingPod(0, 0, 1), TrackingPod(0, 0, 2)), r"rotation about \(0, 0\)"),
    ],
)
def test_singular_three_pod_layouts_are_refused_with_the_reason(pods, reason):
    with pytest.raises(ValueError, match="cannot determine the motion: .*" + reason):
        ThreePodOdometry(pods, start=Pose())
    # The same layout in metres is refused just the same: the test has no unit in it.
    metric = tuple(TrackingPod(p.x * 0.0254, p.y * 0.0254, p.heading) for p in pods)
    with pytest.raises(ValueError, match="cannot determine the motion"):
        ThreePodOdometry(metric, start=Pose())


def test_a_sound_layout_in_small_units_is_accepted():
    # The standard layout in metres: lever arms of 0.1 m must not read as "singular".
    pods = tuple(TrackingPod(p.x * 0.0254, p.y * 0.0254, p.heading) for p in (LEFT, RIGHT, BACK))
    assert_pose(ThreePodOdometry(pods, start=Pose()).update((0.254, 0.254, 0)), 0.254, 0, 0, tol=1e-15)


def test_two_parallel_pods_are_refused():
    with pytest.raises(ValueError, match="measure along one direction"):
        TwoPodImuOdometry((TrackingPod(0, 1, 0), TrackingPod(3, 1, math.pi)), start=Pose())


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: ThreePodOdometry((LEFT, RIGHT), start=Pose()), "pods must be 3 TrackingPods"),
        (lambda: ThreePodOdometry((LEFT, RIGHT, (0, 0, 1)), start=Pose()), r"pods\[2\] must be a TrackingPod"),
        (lambda: ThreePodOdometry((LEFT, RIGHT, BACK), start=(0, 0, 0)), "pose must be a Pose"),
        (lambda: three().update((1, 2)), r"distances must have shape \(3,\)"),
        (lambda: three().update((1, float("nan"), 2)), "distances must be finite"),
        (lambda: two().update((1, 2), heading=float("inf")), "heading must be finite"),
        (lambda: TrackingPod(0, "7", 0), "y must be a finite number"),
    ],
)
def test_bad_input_is_named(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_pods_rolled_between_two_poses_bring_the_odometry_there():
    # What a simulator does with the true motion of a step: the displacement between the
    # poses (one arc), and each pod's distance along it.
    rng = np.random.default_rng(92)
    start = Pose(3, -2, 0.4)
    odometry = three(start)
    readings = np.zeros(3)
    pose = start
    for _ in range(50):
        end = pose.exp(Twist(*rng.normal(0, 10, 2), rng.normal(0, 2)), 0.02)
        step = pose.log(end).displacement(1.0)
        readings = readings + [pod.distance_from_displacement(step) for pod in (LEFT, RIGHT, BACK)]
        assert odometry.update(readings).isclose(end, abs_tol=1e-9, angle_tol=1e-12)
        pose = end
