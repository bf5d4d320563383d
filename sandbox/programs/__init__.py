"""Robot programs: what decides the four motor powers each control tick.

`gamepad` holds the gamepad state programs read (`robot.gamepad1`).
"""

from sandbox.programs.gamepad import GamepadState

__all__ = ["GamepadState"]
