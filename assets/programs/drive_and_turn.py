"""Drive and turn, linear style: 48 in forward by the drive encoders, then 90 deg left by the IMU.

Written the way an FTC LinearOpMode is: a plain ``while`` loop per step, each pass ending
the control tick with ``yield`` (the sandbox's stand-in for ``idle()``/``sleep``).

Params: ``distance`` (the scenario's length unit), ``power``, ``turn`` (degrees, counter-
clockwise), ``turn_power`` (the most the turn uses; it slows down near the target).
"""

import math

from kinematics.transforms import wrap_angle
from sandbox.programs import LinearOpMode


class DriveAndTurn(LinearOpMode):
    def __init__(self, distance=48.0, power=0.5, turn=90.0, turn_power=0.5):
        self.distance, self.power = distance, power
        self.turn, self.turn_power = math.radians(turn), turn_power

    def run(self, robot):
        lf = robot.lf
        # One wheel turn is cpr ticks and moves the robot 2 pi r (no slip at this power).
        ticks_per_unit = lf.cpr / (2 * math.pi * robot.kinematics.wheel_radius)
        target = self.distance * ticks_per_unit
        robot.telemetry["step"] = "drive"
        robot.set_powers(self.power, self.power, self.power, self.power)
        while sum(m.position for m in robot.motors) / 4 < target:
            robot.telemetry["inches"] = sum(m.position for m in robot.motors) / 4 / ticks_per_unit
            yield
        robot.set_powers(0, 0, 0, 0)
        yield from robot.sleep(0.5)  # brake to a stop before turning

        robot.telemetry["step"] = "turn"
        while True:
            error = wrap_angle(self.turn - robot.imu.heading)
            robot.telemetry["turn_error_deg"] = math.degrees(error)
            if abs(error) < math.radians(1.0) and abs(robot.imu.rate) < math.radians(5.0):
                break
            # Proportional, with a floor so friction cannot stall it just short of the target.
            p = max(0.08, min(self.turn_power, 1.2 * abs(error)))
            p = math.copysign(p, error)
            robot.set_powers(-p, -p, p, p)
            yield
        robot.set_powers(0, 0, 0, 0)
        robot.telemetry["step"] = "done"
        yield from robot.sleep(0.3)
