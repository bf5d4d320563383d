"""Colours (BGR, as OpenCV wants them) and sizes scaled to the image height.

Frame axes follow the RGB = xyz habit: x red, y green. The lecture draws the field
frame in orange and the robot frame in purple; the position vectors take those colours
by the frame they start from.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2

FONT = cv2.FONT_HERSHEY_SIMPLEX

# BGR colours.
PANEL = (38, 32, 30)
PANEL_RULE = (80, 72, 68)
TEXT = (235, 235, 235)
TEXT_DIM = (165, 160, 155)
TEXT_OUTLINE = (25, 25, 25)
OFF_FIELD = (52, 48, 46)
TILE_A = (150, 150, 150)
TILE_B = (141, 141, 141)
TILE_SEAM = (112, 112, 112)
WALL = (62, 62, 66)
WALL_EDGE = (195, 195, 200)
OBSTACLE = (105, 92, 84)
OBSTACLE_EDGE = (45, 40, 38)
ELEMENT = (40, 175, 235)
ELEMENT_EDGE = (20, 80, 120)
CHASSIS = (110, 78, 52)
CHASSIS_EDGE = (235, 225, 215)
WHEEL = (34, 34, 36)
ROLLER = (175, 175, 180)
FRONT = (60, 230, 255)
AXIS_X = (0, 0, 225)
AXIS_Y = (0, 165, 0)
AXIS_X_TEXT = (90, 90, 255)
AXIS_Y_TEXT = (90, 220, 90)
FIELD_POINT_TEXT = (60, 215, 255)
ROBOT_VECTOR_TEXT = (235, 130, 220)
CAMERA = (215, 200, 40)
POINT = (200, 40, 200)
FIELD_VECTOR = (0, 130, 255)
FIELD_POINT_VECTOR = (0, 200, 255)
ROBOT_VECTOR = (180, 50, 150)
FORCE = (255, 150, 20)
SLIP = (40, 40, 255)
TRAIL = (80, 230, 150)  # lime: apart from the yellow field->p vector
ODOMETRY = (255, 255, 255)
BAR = (200, 160, 60)
BAR_NEGATIVE = (60, 140, 230)


@dataclass(frozen=True, slots=True)
class Sizes:
    """Line widths and font scales for an image `height` pixels tall (tuned at 720)."""

    height: int

    @property
    def k(self) -> float:
        return self.height / 720.0

    @property
    def line(self) -> int:
        return max(1, int(round(2 * self.k)))

    @property
    def thin(self) -> int:
        return max(1, int(round(1 * self.k)))

    @property
    def text_thickness(self) -> int:
        return max(1, int(round(1.2 * self.k)))

    @property
    def title_scale(self) -> float:
        return 0.78 * self.k

    @property
    def hud_scale(self) -> float:
        return 0.55 * self.k

    @property
    def small_scale(self) -> float:
        return 0.46 * self.k

    @property
    def label_scale(self) -> float:
        # Field labels sit on chips with room around them, so below 720 px they shrink less
        # than the rest: at 0.5 * k a 360 px frame's labels would be 6 px tall, unreadable.
        return max(0.5 * self.k, 0.34)
