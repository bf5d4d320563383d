"""TeleOp: drive the robot from gamepad1, robot-centric or field-centric.

Left stick translates, right stick x turns. Field-centric (param ``field_centric``, or a
press of ``back`` to toggle) pushes the robot along the field as the driver sees it: the
stick's "up" is the robot's heading at the start, whichever way the robot faces now,
which the IMU heading (zero at the start) gives.

Stick y reads negative when pushed forward and x positive to the right, as on a real
gamepad; in the robot frame +y is to the left and turns are counter-clockwise positive.
"""

from kinematics.transforms import rotate_field_to_robot


class TeleOp:
    def __init__(self, field_centric=False):
        self.field_centric = bool(field_centric)
        self.back_was_down = False

    def init(self, robot):
        robot.telemetry["mode"] = self.mode()

    def mode(self):
        return "field-centric" if self.field_centric else "robot-centric"

    def loop(self, robot):
        pad = robot.gamepad1
        if pad.back and not self.back_was_down:  # a press toggles, holding it does not
            self.field_centric = not self.field_centric
        self.back_was_down = pad.back

        forward = -pad.left_stick_y
        strafe = -pad.left_stick_x
        turn = -pad.right_stick_x
        if self.field_centric:
            # The stick asks for motion in the field frame; the wheels need the robot frame.
            forward, strafe = rotate_field_to_robot(robot.imu.heading, forward, strafe)

        # Mecanum mixing (rows of the inverse kinematics, lf lb rb rf); dividing by the
        # largest possible sum keeps every power in [-1, 1] and the direction of motion.
        scale = max(abs(forward) + abs(strafe) + abs(turn), 1.0)
        robot.set_powers(
            (forward - strafe - turn) / scale,
            (forward + strafe - turn) / scale,
            (forward - strafe + turn) / scale,
            (forward + strafe + turn) / scale,
        )
        robot.telemetry["mode"] = self.mode()
        robot.telemetry["heading_deg"] = round(robot.imu.heading * 57.29577951308232, 2)
